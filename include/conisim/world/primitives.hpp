#pragma once
// Obstacle primitives with exact signed distances, ray intersections and bounds. Shared by the FCL
// clearance queries (as the ground truth behind penetration depths), the analytic LiDAR raycaster
// and the OctoMap voxeliser, so all three see the same geometry.
#include <Eigen/Core>
#include <span>

#include "conisim/config/fields.hpp"

namespace conisim {

enum class ShapeType { cylinder, box, sphere, capsule };
inline constexpr EnumLabel<ShapeType> kShapeTypeLabels[] = {
    {ShapeType::cylinder, "cylinder"}, {ShapeType::box, "box"}, {ShapeType::sphere, "sphere"}, {ShapeType::capsule, "capsule"}};
inline std::span<const EnumLabel<ShapeType>> enum_labels(ShapeType) { return kShapeTypeLabels; }

struct Aabb {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity());
  void extend(const Aabb& o) { lo = lo.cwiseMin(o.lo), hi = hi.cwiseMax(o.hi); }
  bool empty() const { return (lo.array() > hi.array()).any(); }
};

/// One convex piece, in W. Field use by type:
///  cylinder (vertical): centre (x, y, (z_lo + z_hi)/2), radius, half_height
///  box (rotated about z by yaw): centre, half_extents, yaw
///  sphere: centre, radius
///  capsule (segment a-b, radius): a = centre, b = end, radius  -- rings are chains of capsules
struct Primitive {
  ShapeType type = ShapeType::sphere;
  int obstacle = 0;  // index of the obstacle this piece belongs to (a ring has many pieces)
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d end = Eigen::Vector3d::Zero();
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();
  double radius = 0.0;
  double half_height = 0.0;
  double yaw = 0.0;  // (rad)

  static Primitive cylinder(double x, double y, double z_lo, double z_hi, double r, int obstacle);
  static Primitive box(const Eigen::Vector3d& c, const Eigen::Vector3d& half, double yaw, int obstacle);
  static Primitive sphere(const Eigen::Vector3d& c, double r, int obstacle);
  static Primitive capsule(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r, int obstacle);
};

/// Exact signed distance from point p to the primitive's surface (m), negative inside.
double signed_distance(const Primitive& s, const Eigen::Vector3d& p);
/// Nearest ray parameter t in (t_min, t_max) where o + t d (|d| = 1) enters the primitive.
bool ray_intersect(const Primitive& s, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min, double t_max,
                   double* t);
Aabb bounds(const Primitive& s);

}  // namespace conisim
