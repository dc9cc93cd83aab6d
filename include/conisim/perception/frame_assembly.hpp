#pragma once
// UAV-side perception: a raw LiDAR frame (points in S with times) becomes the point set Phi in N
// that the planners see. Uses only what the UAV has: its sensor mounting, the relative-state
// estimates it received, and the UGV's known body box in N (for the landing self-filter).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <vector>

#include "conisim/core/fields.hpp"
#include "conisim/dynamics/relative.hpp"
#include "conisim/math/pose.hpp"
#include "conisim/msgs/lidar_scan.hpp"

namespace conisim {

struct PerceptionParams {
  double voxel_size_m = 0.1;           // voxel-grid downsampling (centroid per voxel); 0 = off (m)
  double self_filter_radius_m = 0.15;  // drop points within this distance of B's origin (m); below R = 0.2 m so
                                       // obstacle points at the collision sphere are kept
  bool filter_ugv_body = true;         // drop points inside the UGV's body box (known in N)
  double ugv_filter_margin_m = 0.05;   // grow the box by this much for the filter (m)
  bool deskew = false;                 // per-point pose from the estimate history, else the frame-end pose

  template <class A> void visit(A& a) {
    a("voxel_size_m", voxel_size_m, "m", Check::non_negative());
    a("self_filter_radius_m", self_filter_radius_m, "m", Check::non_negative());
    a("filter_ugv_body", filter_ugv_body, "", Check::any());
    a("ugv_filter_margin_m", ugv_filter_margin_m, "m", Check::non_negative());
    a("deskew", deskew, "", Check::any());
  }
};

/// Voxel-grid downsampling into a reused open-addressing table: no allocation after warm-up.
class VoxelGrid {
 public:
  /// Replaces `points` by one centroid per occupied voxel of edge `voxel` (m), in first-seen order.
  void filter(std::vector<Eigen::Vector3f>& points, double voxel);

 private:
  struct Slot {
    std::uint64_t key;
    std::int32_t index;  // into sums_, -1 empty
  };
  std::vector<Slot> table_;
  std::vector<Eigen::Vector4d> sums_;  // x, y, z, count
};

class FrameAssembler {
 public:
  /// `ugv_box_N`: the UGV body box in N as (min, max) corners (m).
  FrameAssembler(const PerceptionParams& params, const Eigen::Isometry3d& T_BS, const Eigen::Vector3d& ugv_box_min_N,
                 const Eigen::Vector3d& ugv_box_max_N);
  /// Remember an estimate (time-ordered) for deskewing; keeps the last 64.
  void push_estimate(double t, const RelativeState& x_hat);
  /// Points of `frame` in N. Without deskew all use the latest estimate (at or before the frame
  /// end); with deskew each point uses the estimate interpolated at its own time.
  void assemble(const LidarScan& frame, std::vector<Eigen::Vector3f>* points_N);
  /// Points dropped so far because a coordinate was NaN or infinite (a faulty driver): they never
  /// reach the voxel filter, whose cell index of a NaN would be undefined.
  std::int64_t nonfinite_points() const { return nonfinite_points_; }

 private:
  Pose estimate_at(double t) const;
  PerceptionParams params_;
  Eigen::Isometry3d T_BS_;
  Eigen::Vector3d box_min_, box_max_;
  std::array<std::pair<double, Pose>, 64> history_{};
  std::size_t history_size_ = 0, history_head_ = 0;
  std::int64_t nonfinite_points_ = 0;
  VoxelGrid grid_;
};

}  // namespace conisim
