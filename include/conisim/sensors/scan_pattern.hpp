#pragma once
// LiDAR scan patterns: where ray i points (unit vector in the sensor frame S) and when it fires.
// Immutable once built; one pattern can serve many sensors and threads.
#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "conisim/core/fields.hpp"

namespace conisim {

enum class ScanPatternType { livox_synthetic, csv, spinning };
inline constexpr EnumLabel<ScanPatternType> kScanPatternTypeLabels[] = {
    {ScanPatternType::livox_synthetic, "livox_synthetic"},
    {ScanPatternType::csv, "csv"},
    {ScanPatternType::spinning, "spinning"}};
inline std::span<const EnumLabel<ScanPatternType>> enum_labels(ScanPatternType) { return kScanPatternTypeLabels; }

/// Parameters of the three pattern kinds (see docs/lidar.md for their construction).
/// At most this many rays in a pattern table (a built-in pattern's, or a CSV's rows).
inline constexpr double kMaxPatternRays = 1.0e7;

struct ScanPatternParams {
  ScanPatternType type = ScanPatternType::livox_synthetic;
  double point_rate_hz = 200000.0;  // rays per second (livox_synthetic, csv) (Hz)
  // livox_synthetic: 4 beams, fast azimuth spin, slow triangular elevation sweep, incommensurate
  // rates so successive frames never repeat.
  double elevation_min_deg = -7.0;  // FOV bottom (deg)
  double elevation_max_deg = 52.0;  // FOV top (deg)
  double azimuth_rate_hz = 182.3;   // revolutions per second of the beam head (Hz)
  double elevation_sweep_hz = 9.7;  // full down-and-up sweeps per second (Hz)
  // csv: Livox scan-mode file, columns time, azimuth (deg), zenith (deg), header line optional;
  // rows are fired in order at point_rate_hz (as Livox's simulation plugin does) and repeat.
  std::string csv_file;
  // spinning: multi-channel rotating sensor (e.g. a 16-channel 10 Hz unit).
  int channels = 16;
  double channel_elevation_min_deg = -15.0;  // (deg)
  double channel_elevation_max_deg = 15.0;   // (deg)
  double azimuth_resolution_deg = 0.2;       // (deg)
  double spin_rate_hz = 10.0;                // (Hz)

  template <class A> void visit(A& a) {
    a("type", type, "", Check::any());
    a("point_rate_hz", point_rate_hz, "Hz", Check{0.0, 2.0e6, true, false});  // 10x the Mid-360
    a("elevation_min_deg", elevation_min_deg, "deg", Check::closed(-90.0, 90.0));
    a("elevation_max_deg", elevation_max_deg, "deg", Check::closed(-90.0, 90.0));
    a("azimuth_rate_hz", azimuth_rate_hz, "Hz", Check{0.0, 1.0e3, true, false});
    a("elevation_sweep_hz", elevation_sweep_hz, "Hz", Check{0.0, 1.0e3, true, false});
    a("csv_file", csv_file, "", Check::any());
    a("channels", channels, "", Check{1.0, 1024.0, false, false});
    a("channel_elevation_min_deg", channel_elevation_min_deg, "deg", Check::closed(-90.0, 90.0));
    a("channel_elevation_max_deg", channel_elevation_max_deg, "deg", Check::closed(-90.0, 90.0));
    a("azimuth_resolution_deg", azimuth_resolution_deg, "deg", Check{0.001, 90.0, false, false});
    a("spin_rate_hz", spin_rate_hz, "Hz", Check{0.0, 1.0e3, true, false});
  }
  void validate() const;
};

/// A periodic table of ray directions fired at a constant rate: ray i fires at i / rate and
/// points along direction(i % size()).
class ScanPattern {
 public:
  /// Throws std::runtime_error (naming the file and line) for an unreadable or malformed CSV.
  static ScanPattern build(const ScanPatternParams& params);
  static ScanPattern from_csv(const std::filesystem::path& file, double point_rate_hz);
  /// From azimuth/elevation tables (deg), e.g. for tests.
  static ScanPattern from_angles(std::span<const double> azimuth_deg, std::span<const double> elevation_deg,
                                 double point_rate_hz);

  double rate_hz() const { return rate_hz_; }
  std::size_t size() const { return dirs_.size(); }
  const Eigen::Vector3d& direction(std::int64_t i) const { return dirs_[static_cast<std::size_t>(i % size())]; }
  /// Entry k of the table, k < size() (callers walking the table sequentially avoid the modulo).
  const Eigen::Vector3d& entry(std::size_t k) const { return dirs_[k]; }
  double azimuth_deg(std::int64_t i) const { return az_[static_cast<std::size_t>(i % size())]; }
  double elevation_deg(std::int64_t i) const { return el_[static_cast<std::size_t>(i % size())]; }

 private:
  double rate_hz_ = 1.0;
  std::vector<Eigen::Vector3d> dirs_;
  std::vector<double> az_, el_;
};

}  // namespace conisim
