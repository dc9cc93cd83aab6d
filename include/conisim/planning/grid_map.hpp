#pragma once
// The baselines' local grid map (the paper: "a local grid map simulating LiDAR sensors"): a dense
// voxel grid in N, rebuilt from each LiDAR frame around the UAV, with an occupied layer (the
// frame's voxels) and an inflated layer (occupied cells grown by the inflation radius) that
// Ego-Planner's collision checks and A* read. A dense grid, not OctoMap: building it from a
// dense-forest frame and querying it is measured in docs/baselines.md (`conisim bench gridmap`).
#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "conisim/core/fields.hpp"

namespace conisim {

struct GridMapParams {
  double resolution_m = 0.1;      // voxel edge (m); Ego-Planner's public grid_map resolution
  double inflation_m = 0.3;       // occupied cells grown by this radius (m): UAV sphere 0.2 + 0.1 m clearance
  double half_extent_xy_m = 8.0;  // the map spans the UAV's x, y +- this (m): past the 7.5 m planning horizon
  // N's z range the UAV may use (m). N's origin is the UGV deck top 0.3 m above the ground, so the
  // ground is near z = -0.3; outside [z_min, z_max] counts as occupied (Ego-Planner's map bounds).
  double z_min_m = -0.1;
  double z_max_m = 2.5;
  // An occupied voxel blocks its whole column (2.5D, as CoNi-OA's planar field): the Mid-360 sees
  // a pillar only over its vertical FOV, and a 3D map of one frame shows free space above the
  // points the pillar has there. false: the 3D voxels as seen.
  bool planar = true;

  template <class A> void visit(A& a) {
    a("resolution_m", resolution_m, "m", Check{0.02, 1.0, false, false});
    a("inflation_m", inflation_m, "m", Check::closed(0.0, 1.0));
    a("half_extent_xy_m", half_extent_xy_m, "m", Check{0.5, 50.0, false, false});
    a("z_min_m", z_min_m, "m", Check::any());
    a("z_max_m", z_max_m, "m", Check::any());
    a("planar", planar, "", Check::any());
  }
  void validate() const {
    if (!(z_max_m > z_min_m + resolution_m))
      throw ValidationError("z_max_m", "must exceed z_min_m by more than one voxel");
  }
};

class LocalGridMap {
 public:
  explicit LocalGridMap(const GridMapParams& params);

  /// Clears the map, centres it on centre_N and inserts the points (m, N). Non-finite points and
  /// points outside the box are skipped. No allocation after the first call at a given size.
  void build(std::span<const Eigen::Vector3f> points_N, const Eigen::Vector3d& centre_N);

  /// Inflated occupancy at a point in N: true inside an inflated obstacle or outside the z range;
  /// cells beyond the map's x-y box are unknown and count as free (a local map forgets them).
  bool occupied(const Eigen::Vector3d& p_N) const;
  bool occupied(const Eigen::Vector3i& cell) const;
  bool in_box(const Eigen::Vector3i& cell) const;
  Eigen::Vector3i cell_of(const Eigen::Vector3d& p_N) const;
  Eigen::Vector3d centre_of(const Eigen::Vector3i& cell) const;
  /// Linear index of an in-box cell (for searches that keep per-cell state).
  std::int64_t index(const Eigen::Vector3i& cell) const {
    return (static_cast<std::int64_t>(cell.z()) * dims_.y() + cell.y()) * dims_.x() + cell.x();
  }
  std::int64_t cell_count() const { return static_cast<std::int64_t>(dims_.x()) * dims_.y() * dims_.z(); }
  /// Centres of the occupied (not inflated) voxels of the last frame, in insertion order (m, N);
  /// when planar, one per occupied column (at its first point's height).
  std::span<const Eigen::Vector3f> occupied_voxels() const { return voxels_; }
  const GridMapParams& params() const { return params_; }
  const Eigen::Vector3i& dims() const { return dims_; }

 private:
  /// Where a cell's state lives: its 3D index, or its column's when planar.
  std::int64_t slot(const Eigen::Vector3i& c) const {
    return params_.planar ? static_cast<std::int64_t>(c.y()) * dims_.x() + c.x() : index(c);
  }
  GridMapParams params_;
  Eigen::Vector3i dims_;
  Eigen::Vector3d origin_N_ = Eigen::Vector3d::Zero();  // corner of cell (0, 0, 0) (m)
  std::vector<std::uint8_t> occ_;         // 0 free, 1 inflated, 2 occupied (3D, or x-y columns when planar)
  std::vector<std::int64_t> touched_;     // cells set since the last clear
  std::vector<Eigen::Vector3i> stencil_;  // inflation offsets
  std::vector<Eigen::Vector3f> voxels_;
};

}  // namespace conisim
