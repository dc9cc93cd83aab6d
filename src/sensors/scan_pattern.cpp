#include "conisim/sensors/scan_pattern.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include "conisim/io/csv.hpp"
#include "conisim/math/rotation.hpp"

namespace conisim {

void ScanPatternParams::validate() const {
  if (!(elevation_min_deg < elevation_max_deg))
    throw ValidationError("elevation_max_deg", "must exceed elevation_min_deg");
  if (!(channel_elevation_min_deg <= channel_elevation_max_deg))
    throw ValidationError("channel_elevation_max_deg", "must be >= channel_elevation_min_deg");
  if (type == ScanPatternType::csv && csv_file.empty())
    throw ValidationError("csv_file", "type: csv needs a pattern file");
  // The spinning table holds channels x 360 / azimuth_resolution_deg rays (24 bytes each).
  if (type == ScanPatternType::spinning && channels * (360.0 / azimuth_resolution_deg) > kMaxPatternRays)
    throw ValidationError(
        "azimuth_resolution_deg",
        "channels x 360 / azimuth_resolution_deg = " + format_number(channels * (360.0 / azimuth_resolution_deg)) +
            " rays, more than the " + format_number(kMaxPatternRays) + " a pattern table holds");
}

ScanPattern ScanPattern::from_angles(std::span<const double> az, std::span<const double> el, double rate) {
  ScanPattern p;
  p.rate_hz_ = rate;
  p.az_.assign(az.begin(), az.end());
  p.el_.assign(el.begin(), el.end());
  p.dirs_.reserve(az.size());
  for (std::size_t i = 0; i < az.size(); ++i) {
    const double a = deg2rad(az[i]), e = deg2rad(el[i]);
    p.dirs_.emplace_back(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
  }
  return p;
}

ScanPattern ScanPattern::build(const ScanPatternParams& p) {
  std::vector<double> az, el;
  switch (p.type) {
    case ScanPatternType::livox_synthetic: {
      // 4 beams fire together; the head spins at azimuth_rate_hz while the beams' common elevation
      // sweeps the FOV in a triangle wave at elevation_sweep_hz, with the beams fanned 3 deg apart
      // at the top and 1.4 deg at the bottom (as in Livox's own Mid-360 pattern file). The table
      // holds 4 s of rays; neither rate divides the other, so frames within it never repeat.
      const int beams = 4;
      const std::int64_t n = static_cast<std::int64_t>(std::llround(4.0 * p.point_rate_hz / beams)) * beams;
      az.resize(n), el.resize(n);
      const double fan_top = 2.8, fan_bottom = 1.45;
      const double lo = p.elevation_min_deg, hi = p.elevation_max_deg;
      for (std::int64_t i = 0; i < n; ++i) {
        const int b = static_cast<int>(i % beams);
        const double t = static_cast<double>(i - b) / p.point_rate_hz;
        double phase = std::fmod(t * p.elevation_sweep_hz, 1.0);
        const double s = phase < 0.5 ? 1.0 - 2.0 * phase : 2.0 * phase - 1.0;  // 1 at the top, 0 at the bottom
        const double fan = fan_bottom + (fan_top - fan_bottom) * s;
        // The fan's outer beams reach the FOV edges: beam 0 tops out at hi, beam 3 bottoms out at lo.
        const double span_top = hi, span_bottom = lo + 3.0 * fan_bottom;
        const double base = span_bottom + (span_top - span_bottom) * s;
        el[i] = base - b * fan;
        az[i] = std::fmod(360.0 - std::fmod(360.0 * p.azimuth_rate_hz * t, 360.0) + b * 0.05, 360.0);
      }
      return from_angles(az, el, p.point_rate_hz);
    }
    case ScanPatternType::csv:
      return from_csv(p.csv_file, p.point_rate_hz);
    case ScanPatternType::spinning: {
      const int steps = static_cast<int>(std::llround(360.0 / p.azimuth_resolution_deg));
      for (int s = 0; s < steps; ++s)
        for (int c = 0; c < p.channels; ++c) {
          az.push_back(s * p.azimuth_resolution_deg);
          el.push_back(p.channels == 1
                           ? p.channel_elevation_min_deg
                           : p.channel_elevation_min_deg +
                                 (p.channel_elevation_max_deg - p.channel_elevation_min_deg) * c / (p.channels - 1));
        }
      return from_angles(az, el, static_cast<double>(steps) * p.channels * p.spin_rate_hz);
    }
  }
  throw std::logic_error("unknown scan pattern");
}

ScanPattern ScanPattern::from_csv(const std::filesystem::path& file, double rate) {
  std::vector<double> az, el;
  io::for_each_csv_row3(file, "scan-pattern file", "three numbers 'time,azimuth_deg,zenith_deg'", false,
                        kMaxScanPatternFileBytes, [&](const double(&v)[3], int line) {
                          if (v[2] < 0.0 || v[2] > 180.0)
                            throw InputError(file.string() + ":" + std::to_string(line) + ": zenith " +
                                             format_number(v[2]) + " deg outside [0, 180]");
                          if (static_cast<double>(az.size()) >= kMaxPatternRays)
                            throw InputError(file.string() + ":" + std::to_string(line) + ": more than " +
                                             format_number(kMaxPatternRays) + " pattern rows");
                          az.push_back(v[1]);
                          el.push_back(90.0 - v[2]);  // Livox files give zenith; elevation = 90 - zenith
                        });
  if (az.empty()) throw InputError(file.string() + ": no pattern rows");
  return from_angles(az, el, rate);
}

}  // namespace conisim
