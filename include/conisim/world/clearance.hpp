#pragma once
// Clearance through FCL: every obstacle piece is an fcl::CollisionObjectd in a dynamic AABB-tree
// broadphase manager (an OctoMap world is one fcl::OcTree object). Queries: the signed distance
// from the UAV's collision sphere to the nearest obstacle and its id, and UGV-box-vs-world
// collision. FCL reports -1 instead of a depth on penetration (FCL 0.7), so penetrating pairs are
// resolved with the primitives' exact signed distances (voxel boxes for OctoMap worlds).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>

#include "conisim/world/world.hpp"

namespace conisim {

struct Clearance {
  double distance_m = std::numeric_limits<double>::infinity();  // sphere surface to obstacle; < 0 penetrating
  int obstacle = -1;  // index into World::obstacles(); -1 when the world is empty (or OctoMap voxel)
};

class ClearanceQuery {
 public:
  /// Builds the FCL objects and broadphase for `world`, which must outlive this object.
  explicit ClearanceQuery(const World& world);
  ~ClearanceQuery();
  ClearanceQuery(const ClearanceQuery&) = delete;
  ClearanceQuery& operator=(const ClearanceQuery&) = delete;

  /// Signed distance from a sphere of `radius` at p_W to the nearest obstacle.
  Clearance sphere(const Eigen::Vector3d& p_W, double radius);
  /// Whether a box (full sizes, pose in W) intersects any obstacle; `obstacle` gets the first hit.
  bool box_collides(const Eigen::Vector3d& size, const Eigen::Vector3d& centre_W, const Eigen::Quaterniond& q_W,
                    int* obstacle = nullptr);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace conisim
