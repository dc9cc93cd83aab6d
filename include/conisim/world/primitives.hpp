#pragma once
// Obstacle primitives with exact signed distances, ray intersections and bounds. Shared by the FCL
// clearance queries (as the ground truth behind penetration depths), the analytic LiDAR raycaster
// and the OctoMap voxeliser, so all three see the same geometry.
#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <span>

#include "conisim/core/fields.hpp"

namespace conisim {

enum class ShapeType { cylinder, box, sphere, capsule };
inline constexpr EnumLabel<ShapeType> kShapeTypeLabels[] = {{ShapeType::cylinder, "cylinder"},
                                                            {ShapeType::box, "box"},
                                                            {ShapeType::sphere, "sphere"},
                                                            {ShapeType::capsule, "capsule"}};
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
/// Nearest ray parameter t in (0, t_max) where o + t d (|d| = 1) enters the primitive; t = 0 when
/// o is inside it.
bool ray_intersect(const Primitive& s, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max, double* t);

/// The vertical-cylinder case of ray_intersect on raw numbers (centre x-y, r^2, z range), inline
/// for the ray tracers' hot loops. A = d_x^2 + d_y^2 and inv_dz = 1 / d_z are the caller's.
inline bool ray_vertical_cylinder(double cx, double cy, double r2, double z_lo, double z_hi, const Eigen::Vector3d& o,
                                  const Eigen::Vector3d& d, double A, double inv_dz, double t_max, double* t_out) {
  const double ox = o.x() - cx, oy = o.y() - cy;
  const double C = ox * ox + oy * oy - r2;
  const bool in_slab = o.z() >= z_lo && o.z() <= z_hi;
  if (C <= 0.0 && in_slab) {  // the origin is inside the solid
    *t_out = 0.0;
    return t_max > 0.0;
  }
  if (C > 0.0 && A > 1e-24) {  // the side, entered from outside the infinite cylinder
    const double B = ox * d.x() + oy * d.y();
    if (B < 0.0) {
      const double disc = B * B - A * C;
      if (disc >= 0.0) {
        const double tA = -B - std::sqrt(disc);  // t * A: divide only for an accepted hit
        if (tA > 0.0 && tA < t_max * A) {
          const double t = tA / A;
          const double z = o.z() + t * d.z();
          if (z >= z_lo && z <= z_hi) {
            *t_out = t;
            return true;
          }
        }
      }
    }
  }
  if (!in_slab && d.z() != 0.0) {  // through the top or bottom disc
    const double t = ((o.z() > z_hi ? z_hi : z_lo) - o.z()) * inv_dz;
    if (t > 0.0 && t < t_max) {
      const double x = ox + t * d.x(), y = oy + t * d.y();
      if (x * x + y * y <= r2) {
        *t_out = t;
        return true;
      }
    }
  }
  return false;
}
Aabb bounds(const Primitive& s);

}  // namespace conisim
