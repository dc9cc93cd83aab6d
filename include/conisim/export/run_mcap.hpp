#pragma once
// A `conisim run` HDF5 file (docs/output.md) as an MCAP recording of ROS 2 messages, for Foxglove,
// Lichtblick, rerun and `ros2 bag` (docs/visualisation.md: topics, frames, how to open it).
// Frames (REP 103: x forward, y left, z up, metres, radians): `world` (W), `ugv` (N, the UGV's
// deck frame), `uav` (B from the true relative state), `uav_estimate` (B from the estimate the UAV
// stack used), `lidar` (the sensor on B). Stamps and log times are simulation time.
#include <Eigen/Geometry>
#include <cstdint>
#include <map>
#include <string>

#include "conisim/export/mcap.hpp"
#include "conisim/io/h5.hpp"

namespace conisim {

struct RunMcapOptions {
  McapWriterOptions mcap;
  Eigen::Isometry3d T_BS = Eigen::Isometry3d::Identity();  // the LiDAR on the UAV (lidar.mount_*)
  double obstacle_point_spacing_m = 0.1;                   // the obstacle map's surface samples are this far apart (m)
  double reference_dt_s = 0.1;  // spacing of the controller's reference points (uav_controller.mpc.dt_s) (s)
  /// Throws InputError naming the field.
  void validate() const;
};

enum class RunMcapStatus {
  complete,       // every LiDAR frame the UAV stack received is in the file
  partial_lidar,  // the run stored only every k-th frame (sim.record_lidar_every > 1)
};
inline constexpr EnumLabel<RunMcapStatus> kRunMcapStatusLabels[] = {{RunMcapStatus::complete, "complete"},
                                                                    {RunMcapStatus::partial_lidar, "partial_lidar"}};
inline std::span<const EnumLabel<RunMcapStatus>> enum_labels(RunMcapStatus) { return kRunMcapStatusLabels; }

struct RunMcapSummary {
  RunMcapStatus status = RunMcapStatus::complete;
  std::string message;
  std::map<std::string, std::uint64_t> messages_per_topic;
  McapStatistics statistics;
  std::uint64_t bytes = 0;
  std::int64_t lidar_frames_exported = 0, lidar_frames_received = 0;
};

/// The MCAP file's bytes. InputError when `run` is not a conisim run file (format attribute), or
/// lacks a dataset the export needs (named).
std::string export_run_mcap(const io::H5Reader& run, const RunMcapOptions& options, RunMcapSummary* summary);

}  // namespace conisim
