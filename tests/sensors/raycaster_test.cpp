#include "conisim/sensors/raycaster.hpp"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include "conisim/sensors/scan_pattern.hpp"

namespace conisim {
namespace {

World mixed_world(int pillars = 200) {
  RandomForestParams p;
  p.pillars = pillars;
  p.rings = 4;
  p.keep_out = {{0.0, 0.0, 1.0}};
  Rng rng(21, "map");
  World w = generate_random_forest(p, 24, rng);
  w.add(Primitive::box({3.0, 3.0, 1.0}, {0.5, 0.3, 1.0}, 0.4, w.add_obstacle(ShapeType::box, false)));
  w.add(Primitive::sphere({-2.0, 1.0, 2.5}, 0.4, w.add_obstacle(ShapeType::sphere, false)));
  return w;
}

/// The nearest hit over every primitive, no acceleration structure.
RayHit brute_force(const World& w, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max) {
  RayHit best;
  best.t = t_max;
  for (const Primitive& s : w.primitives()) {
    double t;
    if (ray_intersect(s, o, d, best.t, &t)) best = {t, s.obstacle};
  }
  if (best.obstacle < 0) best.t = std::numeric_limits<double>::infinity();
  return best;
}

TEST(Raycaster, GridEqualsBruteForceSoRaysNeverCrossObstacles) {
  // The grid walk returns the nearest hit over all primitives (so no ray passes through an
  // obstacle to a farther one), and every hit lies on a surface. 20k Mid-360 rays from three
  // sensor positions, one of them above the pillars (cap hits).
  const World w = mixed_world();
  const GridRayTracer tracer(w, 1.0);
  const ScanPattern pattern = ScanPattern::build(ScanPatternParams{});
  int hits = 0;
  for (const Eigen::Vector3d& o :
       {Eigen::Vector3d(0.0, 0.0, 1.2), Eigen::Vector3d(6.3, -2.1, 0.4), Eigen::Vector3d(1.0, 1.0, 4.0)}) {
    for (int i = 0; i < 20000; ++i) {
      Eigen::Vector3d d = pattern.direction(i * 7);
      if (o.z() > 3.5) d.z() = -std::abs(d.z()) - 0.3, d.normalize();  // look down from above
      const RayHit g = tracer.cast(o, d, 40.0), b = brute_force(w, o, d, 40.0);
      ASSERT_EQ(std::isinf(g.t), std::isinf(b.t)) << i;
      if (std::isinf(g.t)) continue;
      ++hits;
      ASSERT_NEAR(g.t, b.t, 1e-9) << i;
      EXPECT_LT(std::abs(w.brute_force_distance(o + g.t * d, nullptr)), 1e-6);
    }
  }
  EXPECT_GT(hits, 20000);
}

TEST(Raycaster, BatchCastEqualsSingleRayCast) {
  // cast_batch (vectorised set-up, one index check per batch) answers exactly what cast() does,
  // with and without the ground plane, including near-vertical rays, rays above the pillars and
  // batches whose origins are too far apart for one index (the per-ray fallback).
  // The batch's set-up runs at simd_level() (AVX-512 or AVX2 where the CPU has them), cast()'s
  // scalar code at none: this is also the check that the vector variants change no bit.
  World w = mixed_world();
  const ScanPattern pattern = ScanPattern::build(ScanPatternParams{});
  for (bool ground : {false, true}) {
    w.set_ground_in_lidar(ground);
    const PolarRayTracer batched(w, 1.0), single(w, 1.0);
    RayBatch batch;
    std::vector<RayHit> out(RayBatch::kCapacity);
    int k = 0, compared = 0;
    for (int step = 0; step < 120; ++step) {
      // 200 rays per 1 ms step along a climbing path; every 10th step spreads its origins 1 m apart.
      batch.n = step % 10 == 9 ? RayBatch::kCapacity : 200;
      for (int i = 0; i < batch.n; ++i, ++k) {
        const double s = step / 120.0, spread = step % 10 == 9 ? i / static_cast<double>(batch.n) : 1e-3 * i / batch.n;
        const Eigen::Vector3d o(-6.0 + 12.0 * s + spread, 2.0 * std::sin(6.0 * s), 0.6 + 3.0 * s);
        Eigen::Vector3d d = pattern.direction(k * 5);
        if (k % 11 == 0) d = Eigen::Vector3d(1e-5, 0.0, k % 2 ? 1.0 : -1.0).normalized();
        batch.ox[i] = o.x(), batch.oy[i] = o.y(), batch.oz[i] = o.z(), batch.dx[i] = d.x(), batch.dy[i] = d.y(),
        batch.dz[i] = d.z();
      }
      batched.cast_batch(batch, 40.0, out.data());
      for (int i = 0; i < batch.n; ++i) {
        const RayHit h =
            single.cast({batch.ox[i], batch.oy[i], batch.oz[i]}, {batch.dx[i], batch.dy[i], batch.dz[i]}, 40.0);
        ASSERT_EQ(out[i].obstacle, h.obstacle) << "step " << step << " ray " << i;
        ASSERT_EQ(out[i].t, h.t) << "step " << step << " ray " << i;  // bit for bit
        ++compared;
      }
    }
    EXPECT_EQ(compared, 108 * 200 + 12 * RayBatch::kCapacity);
  }
}

TEST(Raycaster, PolarIndexEqualsBruteForceForAMovingSensor) {
  // The sensor tracer's polar index is rebuilt as the origin moves; along a 12 m path through the
  // forest (with rings, a box and a sphere, and stretches above the pillars) every ray's hit must
  // equal the brute-force nearest hit.
  const World w = mixed_world();
  const PolarRayTracer tracer(w, 1.0);
  const ScanPattern pattern = ScanPattern::build(ScanPatternParams{});
  int hits = 0;
  for (int k = 0; k < 60000; ++k) {
    const double s = k / 60000.0;
    const Eigen::Vector3d o(-6.0 + 12.0 * s, 2.0 * std::sin(6.0 * s), 0.6 + 3.0 * s);  // climbs above 3 m
    Eigen::Vector3d d = pattern.direction(k * 3);
    if (k % 7 == 0) d = Eigen::Vector3d(1e-5, 0.0, k % 2 ? 1.0 : -1.0).normalized();  // near-vertical rays
    const RayHit g = tracer.cast(o, d, 40.0), b = brute_force(w, o, d, 40.0);
    ASSERT_EQ(std::isinf(g.t), std::isinf(b.t)) << k << " at " << o.transpose();
    if (std::isinf(g.t)) continue;
    ++hits;
    ASSERT_NEAR(g.t, b.t, 1e-9) << k;
  }
  EXPECT_GT(hits, 20000);
  EXPECT_GT(tracer.rebuilds(), 40);  // 12 m at one rebuild per 0.25 m
}

TEST(Raycaster, GroundPlaneOnlyWhenEnabled) {
  World w = mixed_world(10);
  const GridRayTracer off(w, 1.0);
  const Eigen::Vector3d o(30.0, 0.0, 1.0), d = Eigen::Vector3d(1.0, 0.0, -1.0).normalized();
  EXPECT_TRUE(std::isinf(off.cast(o, d, 40.0).t));
  w.set_ground_in_lidar(true);
  const GridRayTracer on(w, 1.0);
  const RayHit h = on.cast(o, d, 40.0);
  EXPECT_NEAR(h.t, std::sqrt(2.0), 1e-12);
  EXPECT_EQ(h.obstacle, -2);
}

TEST(Raycaster, AnalyticAndOctomapAgreeOnMostRaysWithinOneVoxel) {
  // The medium forest voxelised at 0.05 m (voxel centres inside an obstacle are occupied), 4000
  // Mid-360 rays from inside the forest. "Within one voxel": the analytic hit point lies in the
  // OctoMap hit voxel or one of its 26 neighbours (both missing also agrees). Measured: 96.3 %
  // at 0.05 m; at 0.1 m 94.7 %, because the voxel staircase sticks out of curved pillars by up to
  // a half diagonal and rays grazing a silhouette then disagree (see docs/lidar.md).
  const World prim = mixed_world(150);
  const double res = 0.05;
  World oct;
  auto tree = std::shared_ptr<const octomap::OcTree>(voxelize(prim, res).release());
  oct.set_octree(tree);
  const GridRayTracer a(prim, 1.0);
  const OctreeRayTracer b(oct);
  const ScanPattern pattern = ScanPattern::build(ScanPatternParams{});
  int agree = 0, range_agree = 0, n = 0;
  const Eigen::Vector3d o(0.0, 0.0, 1.2);
  for (int i = 0; i < 4000; ++i) {
    const Eigen::Vector3d d = pattern.direction(i * 5);
    const RayHit ha = a.cast(o, d, 40.0), hb = b.cast(o, d, 40.0);
    ++n;
    if (std::isinf(ha.t) && std::isinf(hb.t)) {
      ++agree, ++range_agree;
      continue;
    }
    if (std::isinf(ha.t) || std::isinf(hb.t)) continue;
    range_agree += std::abs(ha.t - hb.t) <= res;
    const Eigen::Vector3d pa = o + ha.t * d, pb = o + (hb.t + 1e-9) * d;
    const octomap::OcTreeKey ka = tree->coordToKey(pa.x(), pa.y(), pa.z()),
                             kb = tree->coordToKey(pb.x(), pb.y(), pb.z());
    bool near = true;
    for (int k = 0; k < 3; ++k) near = near && std::abs(static_cast<int>(ka[k]) - static_cast<int>(kb[k])) <= 1;
    agree += near;
  }
  RecordProperty("agreement_neighbour_voxel", std::to_string(static_cast<double>(agree) / n));
  RecordProperty("agreement_range_within_voxel", std::to_string(static_cast<double>(range_agree) / n));
  EXPECT_GE(agree, 0.95 * n);
}

}  // namespace
}  // namespace conisim
