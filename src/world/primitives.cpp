#include "conisim/world/primitives.hpp"

#include <cmath>

namespace conisim {

Primitive Primitive::cylinder(double x, double y, double z_lo, double z_hi, double r, int obstacle) {
  Primitive s;
  s.type = ShapeType::cylinder;
  s.obstacle = obstacle;
  s.centre = Eigen::Vector3d(x, y, 0.5 * (z_lo + z_hi));
  s.radius = r;
  s.half_height = 0.5 * (z_hi - z_lo);
  return s;
}

Primitive Primitive::box(const Eigen::Vector3d& c, const Eigen::Vector3d& half, double yaw, int obstacle) {
  Primitive s;
  s.type = ShapeType::box;
  s.obstacle = obstacle;
  s.centre = c;
  s.half_extents = half;
  s.yaw = yaw;
  return s;
}

Primitive Primitive::sphere(const Eigen::Vector3d& c, double r, int obstacle) {
  Primitive s;
  s.type = ShapeType::sphere;
  s.obstacle = obstacle;
  s.centre = c;
  s.radius = r;
  return s;
}

Primitive Primitive::capsule(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r, int obstacle) {
  Primitive s;
  s.type = ShapeType::capsule;
  s.obstacle = obstacle;
  s.centre = a;
  s.end = b;
  s.radius = r;
  return s;
}

namespace {

/// Box frame: rotate by -yaw about z around the centre.
inline Eigen::Vector3d to_box(const Primitive& s, const Eigen::Vector3d& p) {
  const double c = std::cos(s.yaw), sn = std::sin(s.yaw);
  const Eigen::Vector3d q = p - s.centre;
  return {c * q.x() + sn * q.y(), -sn * q.x() + c * q.y(), q.z()};
}
inline Eigen::Vector3d dir_to_box(const Primitive& s, const Eigen::Vector3d& d) {
  const double c = std::cos(s.yaw), sn = std::sin(s.yaw);
  return {c * d.x() + sn * d.y(), -sn * d.x() + c * d.y(), d.z()};
}

/// Slab test against an axis-aligned box [-h, h] (entry parameter only; origin inside -> t_min).
bool ray_box_local(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& h, double t_min,
                   double t_max, double* t) {
  double t0 = t_min, t1 = t_max;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-300) {
      if (o[i] < -h[i] || o[i] > h[i]) return false;
      continue;
    }
    const double inv = 1.0 / d[i];
    double a = (-h[i] - o[i]) * inv, b = (h[i] - o[i]) * inv;
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) return false;
  }
  *t = t0;
  return true;
}

bool ray_sphere(const Eigen::Vector3d& c, double r, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min,
                double t_max, double* t) {
  const Eigen::Vector3d oc = o - c;
  const double b = oc.dot(d), cc = oc.squaredNorm() - r * r;
  if (cc <= 0.0) {  // the ray starts in the solid
    *t = t_min;
    return t_min < t_max;
  }
  const double disc = b * b - cc;
  if (disc < 0.0) return false;
  const double tt = -b - std::sqrt(disc);
  if (tt <= t_min || tt >= t_max) return false;
  *t = tt;
  return true;
}

/// Infinite cylinder along unit axis u through a (radius r), limited to axial coordinate [0, len].
bool ray_tube(const Eigen::Vector3d& a, const Eigen::Vector3d& u, double len, double r, const Eigen::Vector3d& o,
              const Eigen::Vector3d& d, double t_min, double t_max, double* t) {
  const Eigen::Vector3d oa = o - a;
  const Eigen::Vector3d dp = d - d.dot(u) * u, op = oa - oa.dot(u) * u;
  const double A = dp.squaredNorm(), B = op.dot(dp), C = op.squaredNorm() - r * r;
  if (A < 1e-300) return false;
  const double disc = B * B - A * C;
  if (disc < 0.0) return false;
  const double tt = (-B - std::sqrt(disc)) / A;
  if (tt <= t_min || tt >= t_max) return false;
  const double s = (oa + tt * d).dot(u);
  if (s < 0.0 || s > len) return false;
  *t = tt;
  return true;
}

}  // namespace

double signed_distance(const Primitive& s, const Eigen::Vector3d& p) {
  switch (s.type) {
    case ShapeType::cylinder: {
      const double dr = std::hypot(p.x() - s.centre.x(), p.y() - s.centre.y()) - s.radius;
      const double dz = std::abs(p.z() - s.centre.z()) - s.half_height;
      if (dr <= 0.0 && dz <= 0.0) return std::max(dr, dz);
      return std::hypot(std::max(dr, 0.0), std::max(dz, 0.0));
    }
    case ShapeType::box: {
      const Eigen::Vector3d q = to_box(s, p).cwiseAbs() - s.half_extents;
      return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
    }
    case ShapeType::sphere:
      return (p - s.centre).norm() - s.radius;
    case ShapeType::capsule: {
      const Eigen::Vector3d ab = s.end - s.centre;
      const double h = std::clamp((p - s.centre).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
      return (p - s.centre - h * ab).norm() - s.radius;
    }
  }
  return 0.0;
}

bool ray_intersect(const Primitive& s, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max, double* t) {
  const double t_min = 0.0;
  switch (s.type) {
    case ShapeType::cylinder:
      return ray_vertical_cylinder(s.centre.x(), s.centre.y(), s.radius * s.radius, s.centre.z() - s.half_height,
                                   s.centre.z() + s.half_height, o, d, d.x() * d.x() + d.y() * d.y(),
                                   d.z() != 0.0 ? 1.0 / d.z() : std::numeric_limits<double>::infinity(), t_max, t);
    case ShapeType::box:
      return ray_box_local(to_box(s, o), dir_to_box(s, d), s.half_extents, t_min, t_max, t);
    case ShapeType::sphere:
      return ray_sphere(s.centre, s.radius, o, d, t_min, t_max, t);
    case ShapeType::capsule: {
      double best = t_max, tt;
      bool hit = false;
      const Eigen::Vector3d ab = s.end - s.centre;
      const double len = ab.norm();
      if (signed_distance(s, o) <= 0.0) {
        if (t_min < t_max) {
          *t = t_min;
          return true;
        }
        return false;
      }
      if (ray_tube(s.centre, ab / len, len, s.radius, o, d, t_min, best, &tt)) best = tt, hit = true;
      if (ray_sphere(s.centre, s.radius, o, d, t_min, best, &tt)) best = tt, hit = true;
      if (ray_sphere(s.end, s.radius, o, d, t_min, best, &tt)) best = tt, hit = true;
      if (hit) *t = best;
      return hit;
    }
  }
  return false;
}

Aabb bounds(const Primitive& s) {
  Aabb b;
  switch (s.type) {
    case ShapeType::cylinder: {
      const Eigen::Vector3d h(s.radius, s.radius, s.half_height);
      b.lo = s.centre - h, b.hi = s.centre + h;
      break;
    }
    case ShapeType::box: {
      const double c = std::abs(std::cos(s.yaw)), sn = std::abs(std::sin(s.yaw));
      const Eigen::Vector3d h(c * s.half_extents.x() + sn * s.half_extents.y(),
                              sn * s.half_extents.x() + c * s.half_extents.y(), s.half_extents.z());
      b.lo = s.centre - h, b.hi = s.centre + h;
      break;
    }
    case ShapeType::sphere:
      b.lo = s.centre.array() - s.radius, b.hi = s.centre.array() + s.radius;
      break;
    case ShapeType::capsule:
      b.lo = s.centre.cwiseMin(s.end).array() - s.radius;
      b.hi = s.centre.cwiseMax(s.end).array() + s.radius;
      break;
  }
  return b;
}

}  // namespace conisim
