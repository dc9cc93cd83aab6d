#include "conisim/sensors/raycaster.hpp"

#include <octomap/OcTree.h>

#include <cmath>
#include <stdexcept>

namespace conisim {

RayHit ground_hit(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max) {
  RayHit h;
  if (d.z() < 0.0 && o.z() > 0.0) {
    const double t = -o.z() / d.z();
    if (t < t_max) h = {t, -2};
  }
  return h;
}

namespace {
/// Entry and exit of o + t d through an axis-aligned box; false when it misses.
bool clip_to_box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                 double* t0, double* t1) {
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-300) {
      if (o[i] < lo[i] || o[i] > hi[i]) return false;
      continue;
    }
    const double inv = 1.0 / d[i];
    double a = (lo[i] - o[i]) * inv, b = (hi[i] - o[i]) * inv;
    if (a > b) std::swap(a, b);
    *t0 = std::max(*t0, a);
    *t1 = std::min(*t1, b);
    if (*t0 > *t1) return false;
  }
  return true;
}
}  // namespace

GridRayTracer::GridRayTracer(const World& world, double cell_size_m)
    : world_(world), cell_(cell_size_m), inv_cell_(1.0 / cell_size_m) {
  const auto prims = world.primitives();
  if (prims.empty()) return;
  empty_ = false;
  Aabb all;
  for (const Primitive& p : prims) all.extend(bounds(p));
  lo_ = all.lo.array() - 1e-9;
  hi_ = all.hi.array() + 1e-9;
  x0_ = lo_.x(), y0_ = lo_.y();
  nx_ = std::max(1, static_cast<int>(std::ceil((hi_.x() - lo_.x()) / cell_)));
  ny_ = std::max(1, static_cast<int>(std::ceil((hi_.y() - lo_.y()) / cell_)));
  const std::size_t cells = static_cast<std::size_t>(nx_) * ny_;
  auto for_cells = [&](const Primitive& p, auto&& f) {
    const Aabb b = bounds(p);
    const int ix0 = std::clamp(static_cast<int>(std::floor((b.lo.x() - x0_) / cell_)), 0, nx_ - 1);
    const int ix1 = std::clamp(static_cast<int>(std::floor((b.hi.x() - x0_) / cell_)), 0, nx_ - 1);
    const int iy0 = std::clamp(static_cast<int>(std::floor((b.lo.y() - y0_) / cell_)), 0, ny_ - 1);
    const int iy1 = std::clamp(static_cast<int>(std::floor((b.hi.y() - y0_) / cell_)), 0, ny_ - 1);
    for (int iy = iy0; iy <= iy1; ++iy)
      for (int ix = ix0; ix <= ix1; ++ix) f(static_cast<std::size_t>(iy) * nx_ + ix);
  };
  std::vector<int> n_cyl(cells + 1, 0), n_other(cells + 1, 0);
  for (const Primitive& p : prims)
    for_cells(p, [&](std::size_t c) { ++(p.type == ShapeType::cylinder ? n_cyl : n_other)[c + 1]; });
  for (std::size_t c = 1; c <= cells; ++c) n_cyl[c] += n_cyl[c - 1], n_other[c] += n_other[c - 1];
  cyl_start_ = n_cyl;
  other_start_ = n_other;
  cyl_items_.resize(n_cyl.back());
  other_items_.resize(n_other.back());
  std::vector<int> fill_cyl(n_cyl.begin(), n_cyl.end() - 1), fill_other(n_other.begin(), n_other.end() - 1);
  for (std::size_t k = 0; k < prims.size(); ++k) {
    const Primitive& p = prims[k];
    for_cells(p, [&](std::size_t c) {
      if (p.type == ShapeType::cylinder)
        cyl_items_[fill_cyl[c]++] = {p.centre.x(), p.centre.y(), p.radius * p.radius, p.centre.z() - p.half_height,
                                     p.centre.z() + p.half_height, p.obstacle};
      else
        other_items_[fill_other[c]++] = static_cast<int>(k);
    });
  }
}

RayHit GridRayTracer::cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max) const {
  RayHit best = world_.ground_in_lidar() ? ground_hit(o, d, t_max) : RayHit{};
  if (empty_) return best;
  // One division per axis for the whole traversal (IEEE: 1/0 = inf keeps the slab logic right).
  const Eigen::Array4d inv4 = Eigen::Array4d::Ones() / Eigen::Array4d(d.x(), d.y(), d.z(), 1.0);  // one vector division
  const Eigen::Vector3d inv = inv4.head<3>().matrix();
  double t0 = 0.0, t1 = std::min(t_max, best.t);
  for (int i = 0; i < 3; ++i) {
    double a = (lo_[i] - o[i]) * inv[i], b = (hi_[i] - o[i]) * inv[i];
    if (std::isnan(a) || std::isnan(b)) {  // parallel to this slab: inside or never
      if (o[i] < lo_[i] || o[i] > hi_[i]) return best;
      continue;
    }
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
  if (t0 > t1) return best;
  const auto prims = world_.primitives();
  const double inv_cell = inv_cell_;
  const double px = o.x() + t0 * d.x(), py = o.y() + t0 * d.y();
  int ix = std::clamp(static_cast<int>((px - x0_) * inv_cell), 0, nx_ - 1);
  int iy = std::clamp(static_cast<int>((py - y0_) * inv_cell), 0, ny_ - 1);
  const int sx = d.x() > 0.0 ? 1 : -1, sy = d.y() > 0.0 ? 1 : -1;
  const double inf = std::numeric_limits<double>::infinity();
  double tmx = d.x() != 0.0 ? (x0_ + (ix + (sx > 0)) * cell_ - o.x()) * inv.x() : inf;
  double tmy = d.y() != 0.0 ? (y0_ + (iy + (sy > 0)) * cell_ - o.y()) * inv.y() : inf;
  const double dtx = d.x() != 0.0 ? cell_ * std::abs(inv.x()) : inf;
  const double dty = d.y() != 0.0 ? cell_ * std::abs(inv.y()) : inf;
  const double A = d.x() * d.x() + d.y() * d.y();
  double limit = t1;
  for (;;) {
    const std::size_t c = static_cast<std::size_t>(iy) * nx_ + ix;
    for (int k = cyl_start_[c]; k < cyl_start_[c + 1]; ++k) {
      const CylinderRecord& r = cyl_items_[k];
      double t;
      if (ray_vertical_cylinder(r.cx, r.cy, r.r2, r.z_lo, r.z_hi, o, d, A, inv.z(), limit, &t)) limit = t, best = {t, r.obstacle};
    }
    for (int k = other_start_[c]; k < other_start_[c + 1]; ++k) {
      double t;
      const Primitive& p = prims[other_items_[k]];
      if (ray_intersect(p, o, d, limit, &t)) limit = t, best = {t, p.obstacle};
    }
    const double t_exit = std::min(tmx, tmy);
    if (limit <= t_exit || t_exit >= t1) break;
    if (tmx < tmy) {
      ix += sx;
      tmx += dtx;
      if (ix < 0 || ix >= nx_) break;
    } else {
      iy += sy;
      tmy += dty;
      if (iy < 0 || iy >= ny_) break;
    }
  }
  return best;
}

namespace {

/// Monotonic stand-in for atan2 on [0, 4) (the "diamond angle"): one division, no trig.
inline double diamond_angle(double x, double y) {
  if (y >= 0.0) return x >= 0.0 ? y / (x + y) : 1.0 - x / (-x + y);
  return x < 0.0 ? 2.0 - y / (-x - y) : 3.0 + x / (x - y);
}

}  // namespace

PolarRayTracer::PolarRayTracer(const World& world, double cell_size_m, double rebuild_distance_m, int buckets)
    : world_(world), grid_(world, cell_size_m), reach_(rebuild_distance_m), buckets_(buckets) {
  if (world.primitives().empty()) return;
  empty_ = false;
  Aabb all;
  for (const Primitive& p : world.primitives()) all.extend(bounds(p));
  z_lo_ = all.lo.z();
  z_hi_ = all.hi.z();
}

void PolarRayTracer::rebuild(const Eigen::Vector3d& o) const {
  ref_ = o;
  ++rebuilds_;
  records_.clear();
  near_.clear();
  spans_.clear();
  const auto prims = world_.primitives();
  const double to_bucket = buckets_ / 4.0;
  for (std::size_t i = 0; i < prims.size(); ++i) {
    const Primitive& p = prims[i];
    double cx = 0.0, cy = 0.0, r = 0.0;
    switch (p.type) {
      case ShapeType::cylinder: cx = p.centre.x(), cy = p.centre.y(), r = p.radius; break;
      case ShapeType::box: cx = p.centre.x(), cy = p.centre.y(), r = std::hypot(p.half_extents.x(), p.half_extents.y()); break;
      case ShapeType::sphere: cx = p.centre.x(), cy = p.centre.y(), r = p.radius; break;
      case ShapeType::capsule:
        cx = 0.5 * (p.centre.x() + p.end.x()), cy = 0.5 * (p.centre.y() + p.end.y());
        r = 0.5 * std::hypot(p.end.x() - p.centre.x(), p.end.y() - p.centre.y()) + p.radius;
        break;
    }
    Record rec{cx, cy, r * r, p.centre.z() - p.half_height, p.centre.z() + p.half_height, p.obstacle,
               p.type == ShapeType::cylinder ? -1 : static_cast<int>(i)};
    const int id = static_cast<int>(records_.size());
    records_.push_back(rec);
    const double dx = cx - o.x(), dy = cy - o.y(), dist = std::hypot(dx, dy), grown = r + reach_;
    if (dist <= grown * 1.000001 + 1e-9) {  // the reference point is (nearly) inside: test always
      near_.push_back(id);
      continue;
    }
    // Tangent directions of the grown circle: the centre direction turned by +-asin(grown / dist).
    const double s = grown / dist, c = std::sqrt(1.0 - s * s);
    const double ux = dx / dist, uy = dy / dist;
    const double lo = diamond_angle(ux * c + uy * s, -ux * s + uy * c);  // clockwise tangent
    const double hi = diamond_angle(ux * c - uy * s, ux * s + uy * c);   // counter-clockwise tangent
    int b0 = std::clamp(static_cast<int>(lo * to_bucket), 0, buckets_ - 1);
    int b1 = std::clamp(static_cast<int>(hi * to_bucket), 0, buckets_ - 1);
    if (b1 < b0) b1 += buckets_;  // wraps through azimuth zero
    spans_.push_back({dist - grown, id, b0, b1});
  }
  // Counting sort into buckets, then each (short) bucket nearest first.
  start_.assign(static_cast<std::size_t>(buckets_) + 1, 0);
  for (const Span& sp : spans_)
    for (int b = sp.first; b <= sp.last; ++b) ++start_[(b % buckets_) + 1];
  for (int b = 0; b < buckets_; ++b) start_[b + 1] += start_[b];
  entries_.resize(static_cast<std::size_t>(start_[buckets_]));
  fill_.assign(start_.begin(), start_.end() - 1);
  for (const Span& sp : spans_)
    for (int b = sp.first; b <= sp.last; ++b) entries_[fill_[b % buckets_]++] = {sp.key, sp.record};
  for (int b = 0; b < buckets_; ++b)
    std::sort(entries_.begin() + start_[b], entries_.begin() + start_[b + 1],
              [](const Entry& x, const Entry& y) { return x.key < y.key; });
}

RayHit PolarRayTracer::cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max) const {
  const double A = d.x() * d.x() + d.y() * d.y();
  if (empty_ || A < 1e-8) return grid_.cast(o, d, t_max);  // empty world or a near-vertical ray
  RayHit best = world_.ground_in_lidar() ? ground_hit(o, d, t_max) : RayHit{};
  if (!((o - ref_).head<2>().squaredNorm() <= reach_ * reach_)) rebuild(o);
  double limit = std::min(t_max, best.t);
  // Leave the slab of heights where obstacles are: nothing beyond can be hit.
  const double inv_dz = d.z() != 0.0 ? 1.0 / d.z() : std::numeric_limits<double>::infinity();
  if (d.z() > 0.0) {
    if (o.z() > z_hi_) return best;
    limit = std::min(limit, (z_hi_ - o.z()) * inv_dz);
  } else if (d.z() < 0.0) {
    if (o.z() < z_lo_) return best;
    limit = std::min(limit, (z_lo_ - o.z()) * inv_dz);
  } else if (o.z() < z_lo_ || o.z() > z_hi_) {
    return best;
  }
  const auto prims = world_.primitives();
  auto test = [&](const Record& e) {
    double t;
    if (e.prim < 0) {
      if (ray_vertical_cylinder(e.cx, e.cy, e.r2, e.z_lo, e.z_hi, o, d, A, inv_dz, limit, &t)) limit = t, best = {t, e.obstacle};
    } else if (ray_intersect(prims[e.prim], o, d, limit, &t)) {
      limit = t, best = {t, e.obstacle};
    }
  };
  for (int id : near_) test(records_[id]);
  const int b = std::min(static_cast<int>(diamond_angle(d.x(), d.y()) * (buckets_ / 4.0)), buckets_ - 1);
  for (int k = start_[b]; k < start_[b + 1]; ++k) {
    const Entry& e = entries_[k];
    if (e.key * e.key >= limit * limit * A) break;  // key >= limit |d_xy|: no later candidate can be nearer
    test(records_[e.record]);
  }
  return best;
}

OctreeRayTracer::OctreeRayTracer(const World& world) : world_(world) {
  if (!world.octree()) throw std::runtime_error("the octomap ray tracer needs an OctoMap world");
}

RayHit OctreeRayTracer::cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max) const {
  RayHit best = world_.ground_in_lidar() ? ground_hit(o, d, t_max) : RayHit{};
  const octomap::OcTree& tree = *world_.octree();
  // Clip the walk to the tree's box: misses would otherwise step through hundreds of unknown voxels.
  double t0 = 0.0, t1 = std::min(t_max, best.t);
  const Aabb& b = world_.bounds();
  if (!clip_to_box(b.lo, b.hi, o, d, &t0, &t1)) return best;
  const Eigen::Vector3d start = o + t0 * d;
  octomap::point3d end;
  if (!tree.castRay(octomap::point3d(start.x(), start.y(), start.z()), octomap::point3d(d.x(), d.y(), d.z()), end, true,
                    t1 - t0))
    return best;
  const double h = 0.5 * tree.getResolution();
  const Primitive voxel = Primitive::box({end.x(), end.y(), end.z()}, Eigen::Vector3d::Constant(h), 0.0, -3);
  double t;
  if (!ray_intersect(voxel, o, d, t1 + 2.0 * h, &t)) t = (Eigen::Vector3d(end.x(), end.y(), end.z()) - o).norm();
  if (t < best.t) best = {t, -3};
  return best;
}

std::unique_ptr<RayTracer> make_ray_tracer(const World& world, RaycastBackend backend, double cell_size_m) {
  if (backend == RaycastBackend::octomap || (backend == RaycastBackend::automatic && world.octree()))
    return std::make_unique<OctreeRayTracer>(world);
  return std::make_unique<PolarRayTracer>(world, cell_size_m);
}

}  // namespace conisim
