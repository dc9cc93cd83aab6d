#include "conisim/core/simd.hpp"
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

void RayTracer::cast_batch(const RayBatch& rays, double t_max, RayHit* out) const {
  for (int i = 0; i < rays.n; ++i)
    out[i] = cast({rays.ox[i], rays.oy[i], rays.oz[i]}, {rays.dx[i], rays.dy[i], rays.dz[i]}, t_max);
}

namespace {
/// Entry and exit of o + t d through an axis-aligned box; false when it misses.
bool clip_to_box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const Eigen::Vector3d& o,
                 const Eigen::Vector3d& d, double* t0, double* t1) {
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
        cyl_items_[fill_cyl[c]++] = {
            p.centre.x(), p.centre.y(), p.radius * p.radius, p.centre.z() - p.half_height, p.centre.z() + p.half_height,
            p.obstacle};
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
      if (ray_vertical_cylinder(r.cx, r.cy, r.r2, r.z_lo, r.z_hi, o, d, A, inv.z(), limit, &t))
        limit = t, best = {t, r.obstacle};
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
      case ShapeType::cylinder:
        cx = p.centre.x(), cy = p.centre.y(), r = p.radius;
        break;
      case ShapeType::box:
        cx = p.centre.x(), cy = p.centre.y(), r = std::hypot(p.half_extents.x(), p.half_extents.y());
        break;
      case ShapeType::sphere:
        cx = p.centre.x(), cy = p.centre.y(), r = p.radius;
        break;
      case ShapeType::capsule:
        cx = 0.5 * (p.centre.x() + p.end.x()), cy = 0.5 * (p.centre.y() + p.end.y());
        r = 0.5 * std::hypot(p.end.x() - p.centre.x(), p.end.y() - p.centre.y()) + p.radius;
        break;
    }
    Record rec{cx,
               cy,
               r * r,
               p.centre.z() - p.half_height,
               p.centre.z() + p.half_height,
               p.obstacle,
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

namespace {

/// What the polar index needs to know of a ray before its candidates: written without branches
/// so that cast_batch vectorises it, and used by cast() too, so both give the same answers.
struct RaySetup {
  double A;       // d_x^2 + d_y^2
  double inv_dz;  // 1 / d_z (inf for a horizontal ray)
  double ground;  // ground-plane hit, or inf
  double limit;   // nothing can be hit beyond: t_max, the ground, the top or bottom of the obstacles
  int bucket;
  int kind;  // 0: trace candidates, 1: nothing to hit (only the ground), 2: steep ray (grid walk)
};

CONISIM_SIMD_INLINE RaySetup setup_ray(double ox, double oy, double oz, double dx, double dy, double dz, double t_max,
                                       bool ground_in_lidar, double z_lo, double z_hi, double to_bucket, int buckets) {
  const double inf = std::numeric_limits<double>::infinity();
  RaySetup r;
  r.A = dx * dx + dy * dy;
  r.inv_dz = dz != 0.0 ? 1.0 / dz : inf;
  const double t_ground = -oz * r.inv_dz;
  r.ground = (ground_in_lidar & (dz < 0.0) & (oz > 0.0) & (t_ground < t_max)) ? t_ground : inf;
  const double t_slab = ((dz > 0.0 ? z_hi : z_lo) - oz) * r.inv_dz;  // leaving the obstacles' heights
  double limit = t_max < r.ground ? t_max : r.ground;
  limit = dz != 0.0 && t_slab < limit ? t_slab : limit;
  r.limit = limit;
  const bool outside =
      ((dz > 0.0) & (oz > z_hi)) | ((dz < 0.0) & (oz < z_lo)) | ((dz == 0.0) & ((oz < z_lo) | (oz > z_hi)));
  // diamond_angle without branches: the same operations on |x|, |y| in each quadrant, so the
  // same bucket as the index's spans.
  const double ax = std::abs(dx), ay = std::abs(dy), den = ax + ay > 0.0 ? ax + ay : 1.0;
  const bool q02 = (dy >= 0.0) == (dx >= 0.0);
  const double base = dy >= 0.0 ? (dx >= 0.0 ? 0.0 : 1.0) : (dx < 0.0 ? 2.0 : 3.0);
  const double angle = base + (q02 ? ay : ax) / den;
  const double a = angle * to_bucket;  // NaN (a NaN direction) goes to bucket 0
  r.bucket = a > 0.0 ? (a < buckets - 1 ? static_cast<int>(a) : buckets - 1) : 0;
  r.kind = r.A < 1e-8 ? 2 : (outside ? 1 : 0);
  return r;
}

/// setup_ray for every ray of a batch; element-wise, so every vector level gives the same bits.
struct RaySetupBatch {
  const RayBatch* rays;
  double t_max;
  bool with_ground;
  double z_lo, z_hi, to_bucket;
  int buckets;
  double *A, *inv_dz, *ground, *limit;
  int *bucket, *kind;
};
CONISIM_SIMD_INLINE void setup_rays(const RaySetupBatch& w) {
  const RayBatch& rays = *w.rays;
  double *A = w.A, *inv_dz = w.inv_dz, *ground = w.ground, *limit = w.limit;
  int *bucket = w.bucket, *kind = w.kind;
#pragma omp simd
  for (int i = 0; i < rays.n; ++i) {
    const RaySetup r = setup_ray(rays.ox[i], rays.oy[i], rays.oz[i], rays.dx[i], rays.dy[i], rays.dz[i], w.t_max,
                                 w.with_ground, w.z_lo, w.z_hi, w.to_bucket, w.buckets);
    A[i] = r.A, inv_dz[i] = r.inv_dz, ground[i] = r.ground, limit[i] = r.limit, bucket[i] = r.bucket, kind[i] = r.kind;
  }
}
void setup_rays_baseline(const RaySetupBatch& w) { setup_rays(w); }
CONISIM_TARGET_AVX2 void setup_rays_avx2(const RaySetupBatch& w) { setup_rays(w); }
CONISIM_TARGET_AVX512 void setup_rays_avx512(const RaySetupBatch& w) { setup_rays(w); }

}  // namespace

RayHit PolarRayTracer::trace(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double A, double inv_dz, double limit,
                             int bucket, RayHit best) const {
  const auto prims = world_.primitives();
  auto test = [&](const Record& e) {
    double t;
    if (e.prim < 0) {
      if (ray_vertical_cylinder(e.cx, e.cy, e.r2, e.z_lo, e.z_hi, o, d, A, inv_dz, limit, &t))
        limit = t, best = {t, e.obstacle};
    } else if (ray_intersect(prims[e.prim], o, d, limit, &t)) {
      limit = t, best = {t, e.obstacle};
    }
  };
  for (int id : near_) test(records_[id]);
  for (int k = start_[bucket]; k < start_[bucket + 1]; ++k) {
    const Entry& e = entries_[k];
    if (e.key * e.key >= limit * limit * A) break;  // key >= limit |d_xy|: no later candidate can be nearer
    test(records_[e.record]);
  }
  return best;
}

RayHit PolarRayTracer::cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max) const {
  if (empty_) return grid_.cast(o, d, t_max);
  const RaySetup r = setup_ray(o.x(), o.y(), o.z(), d.x(), d.y(), d.z(), t_max, world_.ground_in_lidar(), z_lo_, z_hi_,
                               buckets_ / 4.0, buckets_);
  if (r.kind == 2) return grid_.cast(o, d, t_max);  // near-vertical
  const RayHit ground = r.ground < t_max ? RayHit{r.ground, -2} : RayHit{};
  if (r.kind == 1) return ground;
  if (!((o - ref_).head<2>().squaredNorm() <= reach_ * reach_)) rebuild(o);
  return trace(o, d, r.A, r.inv_dz, r.limit, r.bucket, ground);
}

void PolarRayTracer::cast_batch(const RayBatch& rays, double t_max, RayHit* out) const {
  const int n = rays.n;
  if (empty_ || n == 0) return RayTracer::cast_batch(rays, t_max, out);
  // One index for the whole batch when every origin is within reach of its reference point.
  auto worst = [&] {
    double w = 0.0;
    const double rx = ref_.x(), ry = ref_.y();
#pragma omp simd reduction(max : w)
    for (int i = 0; i < n; ++i) {
      const double ex = rays.ox[i] - rx, ey = rays.oy[i] - ry, e2 = ex * ex + ey * ey;
      w = !(e2 <= w) ? e2 : w;  // a NaN origin propagates (and forces the per-ray path)
    }
    return w;
  };
  if (rebuilds_ == 0 || !(worst() <= reach_ * reach_)) {
    rebuild({rays.ox[0], rays.oy[0], rays.oz[0]});
    if (!(worst() <= reach_ * reach_)) return RayTracer::cast_batch(rays, t_max, out);  // origins spread too far
  }
  alignas(64) double A[RayBatch::kCapacity], inv_dz[RayBatch::kCapacity], ground[RayBatch::kCapacity],
      limit[RayBatch::kCapacity];
  alignas(64) int bucket[RayBatch::kCapacity], kind[RayBatch::kCapacity];
  const bool with_ground = world_.ground_in_lidar();
  const double to_bucket = buckets_ / 4.0;
  const RaySetupBatch work{&rays, t_max,  with_ground, z_lo_, z_hi_,  to_bucket, buckets_,
                           A,     inv_dz, ground,      limit, bucket, kind};
  simd_variant<void (*)(const RaySetupBatch&)>(simd_level(), setup_rays_baseline, setup_rays_avx2,
                                               setup_rays_avx512)(work);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d o(rays.ox[i], rays.oy[i], rays.oz[i]), d(rays.dx[i], rays.dy[i], rays.dz[i]);
    const RayHit g = ground[i] < t_max ? RayHit{ground[i], -2} : RayHit{};
    if (kind[i] == 0)
      out[i] = trace(o, d, A[i], inv_dz[i], limit[i], bucket[i], g);
    else
      out[i] = kind[i] == 1 ? g : grid_.cast(o, d, t_max);
  }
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
