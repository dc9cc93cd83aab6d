#pragma once
// Ray queries against a World. FCL 0.7 has no ray query, so primitives are traced analytically
// through a uniform 2-D grid over x-y (obstacles here are mostly vertical), walked with the
// Amanatides-Woo DDA inside the world's bounding box; OctoMap worlds use OcTree::castRay.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "conisim/core/fields.hpp"
#include "conisim/world/world.hpp"

namespace conisim {

enum class RaycastBackend { automatic, analytic, octomap };
inline constexpr EnumLabel<RaycastBackend> kRaycastBackendLabels[] = {
    {RaycastBackend::automatic, "auto"}, {RaycastBackend::analytic, "analytic"}, {RaycastBackend::octomap, "octomap"}};
inline std::span<const EnumLabel<RaycastBackend>> enum_labels(RaycastBackend) { return kRaycastBackendLabels; }

struct RayHit {
  double t = std::numeric_limits<double>::infinity();  // distance along the unit direction (m)
  int obstacle = -1;                                   // -1: none, -2: ground, -3: OctoMap voxel
};

/// Up to kCapacity rays, structure of arrays (what a LiDAR fires in one physics step), so a
/// tracer can do the per-ray set-up of a whole batch in SIMD.
struct RayBatch {
  static constexpr int kCapacity = 256;
  int n = 0;
  alignas(64) double ox[kCapacity], oy[kCapacity], oz[kCapacity];  // origins, W (m)
  alignas(64) double dx[kCapacity], dy[kCapacity], dz[kCapacity];  // unit directions, W
};

class RayTracer {
 public:
  virtual ~RayTracer() = default;
  /// Nearest hit of o + t d, |d| = 1, with 0 < t < t_max.
  virtual RayHit cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max) const = 0;
  /// cast() for every ray of the batch; out[i] answers ray i. Same results as cast().
  virtual void cast_batch(const RayBatch& rays, double t_max, RayHit* out) const;
};

/// Analytic tracing of the world's primitives (plus the ground plane when the world asks for it).
class GridRayTracer final : public RayTracer {
 public:
  GridRayTracer(const World& world, double cell_size_m = 1.0);
  RayHit cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max) const override;
  std::size_t cells() const { return static_cast<std::size_t>(nx_) * ny_; }

 private:
  /// Vertical cylinders (most obstacles) are copied into compact per-cell records and tested
  /// inline; other shapes go through ray_intersect.
  struct CylinderRecord {
    double cx, cy, r2, z_lo, z_hi;
    int obstacle;
  };
  const World& world_;
  double cell_, inv_cell_, x0_ = 0, y0_ = 0;
  int nx_ = 0, ny_ = 0;
  Eigen::Vector3d lo_, hi_;
  std::vector<int> cyl_start_, other_start_;  // CSR offsets per cell
  std::vector<CylinderRecord> cyl_items_;
  std::vector<int> other_items_;  // indices into world.primitives()
  bool empty_ = true;
};

/// The analytic tracer for sensors: rays from one moving origin (a LiDAR) are answered from a
/// polar index of the primitives as seen from a reference point, rebuilt when the origin has moved
/// more than `rebuild_distance_m` from it. Each primitive's x-y bounding circle, grown by that
/// distance, is entered into the azimuth buckets it spans (conservative for any origin within
/// reach), sorted by a lower bound of its horizontal distance, so a ray tests its few candidates
/// nearest first and stops at the first one that cannot beat its best hit. Exact: hits are the
/// primitives' own intersections, and rays too steep for the index go to the grid walk.
/// Why it is exact: if the ray from o (|o - ref| <= reach) enters a circle C(c, r) at t > 0, the
/// ray from ref with the same direction is, at that t, within r + reach of c: it meets the grown
/// circle at positive t, so its direction lies in that circle's tangent cone from ref, unless ref
/// is inside the grown circle, in which case the primitive is on the always-tested near list.
/// Holds a mutable cache: one instance per sensor, not shared between threads.
class PolarRayTracer final : public RayTracer {
 public:
  PolarRayTracer(const World& world, double cell_size_m, double rebuild_distance_m = 0.25, int buckets = 1024);
  RayHit cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max) const override;
  /// The per-ray set-up (slab limit, bucket) of the whole batch runs vectorised; the index is
  /// checked once per batch.
  void cast_batch(const RayBatch& rays, double t_max, RayHit* out) const override;
  std::int64_t rebuilds() const { return rebuilds_; }

 private:
  /// The candidates of one ray after set-up: near list, then its bucket nearest first.
  RayHit trace(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double A, double inv_dz, double limit, int bucket,
               RayHit best) const;
  struct Record {
    double cx, cy, r2, z_lo, z_hi;  // cylinder data (prim < 0)
    int obstacle;
    int prim;  // index of a non-cylinder primitive, or -1
  };
  struct Entry {
    double key;  // lower bound of the horizontal distance from any origin in reach (m)
    int record;
  };
  struct Span {
    double key;
    int record, first, last;  // buckets [first, last], last may exceed buckets_ (wrap)
  };
  void rebuild(const Eigen::Vector3d& o) const;
  const World& world_;
  GridRayTracer grid_;
  double reach_;
  int buckets_;
  double z_lo_ = 0, z_hi_ = 0;
  bool empty_ = true;
  mutable Eigen::Vector3d ref_ = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  mutable std::vector<int> start_;  // CSR per bucket, plus the near list at the end
  mutable std::vector<Entry> entries_;
  mutable std::vector<Record> records_;
  mutable std::vector<int> near_;  // records whose grown circle holds the reference point
  mutable std::vector<Span> spans_;
  mutable std::vector<int> fill_;
  mutable std::int64_t rebuilds_ = 0;
};

/// OctoMap castRay; the hit distance is where the ray enters the hit voxel.
class OctreeRayTracer final : public RayTracer {
 public:
  explicit OctreeRayTracer(const World& world);
  RayHit cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max) const override;

 private:
  const World& world_;
};

/// Ground plane z = 0 helper shared by both tracers.
RayHit ground_hit(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max);

std::unique_ptr<RayTracer> make_ray_tracer(const World& world, RaycastBackend backend, double cell_size_m);

}  // namespace conisim
