#include "conisim/sensors/lidar.hpp"

#include <gtest/gtest.h>

#include "conisim/math/rotation.hpp"

namespace conisim {
namespace {

struct Rig {
  World world;
  std::unique_ptr<GridRayTracer> tracer;
  std::shared_ptr<const ScanPattern> pattern;
  explicit Rig(int pillars = 150) {
    RandomForestParams p;
    p.pillars = pillars;
    p.keep_out = {{0.0, 0.0, 1.0}};
    Rng rng(31, "map");
    world = generate_random_forest(p, 24, rng);
    tracer = std::make_unique<GridRayTracer>(world, 1.0);
    pattern = std::make_shared<const ScanPattern>(ScanPattern::build(ScanPatternParams{}));
  }
};

LidarParams noiseless() {
  LidarParams p;
  p.range_noise_sigma_m = 0.0;
  p.angular_noise_sigma_deg = 0.0;
  p.record_truth = true;  // the tests compare with the true hits
  return p;
}

/// Flies the sensor along a fast, turning path at 1 kHz for `seconds`.
Pose pose_at(double t) {
  Pose s;
  s.p = Eigen::Vector3d(2.0 * t, 0.5 * std::sin(3.0 * t), 1.2);
  s.q = Eigen::Quaterniond(Eigen::AngleAxisd(2.0 * t, Eigen::Vector3d::UnitZ()) *
                           Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()));
  return s;
}
void fly(LidarSensor& l, double seconds) {
  for (int k = 0; k < static_cast<int>(seconds * 1000); ++k)
    l.cast(k * 1e-3, (k + 1) * 1e-3, pose_at(k * 1e-3), pose_at((k + 1) * 1e-3));
}

TEST(Lidar, FrameStatisticsMatchTheConfiguredSensor) {
  Rig rig;
  LidarSensor l(noiseless(), rig.pattern, *rig.tracer, Rng(1));
  fly(l, 0.35);
  EXPECT_EQ(l.frames_completed(), 3);
  const LidarScan& f = l.last_scan();
  EXPECT_EQ(f.rays, 20000);  // 200 kHz / 10 Hz
  EXPECT_NEAR(f.t_start, 0.2, 1e-12);
  EXPECT_NEAR(f.t_end, 0.3, 1e-12);
  for (std::size_t i = 0; i < f.points_S.size(); ++i) {
    const Eigen::Vector3d p = f.points_S[i].cast<double>();
    const double el = rad2deg(std::asin(p.z() / p.norm()));
    ASSERT_GE(el, -7.01);
    ASSERT_LE(el, 52.01);
    ASSERT_GE(p.norm(), 0.1 - 1e-6);
    ASSERT_LE(p.norm(), 40.0);
    ASSERT_GE(f.time_s[i], 0.0f);
    ASSERT_LT(f.time_s[i], 0.1f);
  }
  EXPECT_GT(f.points_S.size(), 5000u);
}

TEST(Lidar, EachRayIsCastFromThePoseAtItsOwnTime) {
  // Noiseless: every true hit is on a surface, and the sensor-frame point mapped through the
  // sensor pose at that point's timestamp lands on it, while moving at 2 m/s and turning at 2 rad/s.
  Rig rig;
  LidarSensor l(noiseless(), rig.pattern, *rig.tracer, Rng(1));
  fly(l, 0.25);
  const LidarScan& f = l.last_scan();
  const LidarTruth& truth = l.last_truth();
  double worst_pose = 0.0, worst_sdf = 0.0, worst_frame_end = 0.0;
  for (std::size_t i = 0; i < f.points_S.size(); ++i) {
    worst_sdf = std::max(worst_sdf, std::abs(rig.world.brute_force_distance(truth.hit_W[i], nullptr)));
    const double t = f.t_start + f.time_s[i];
    const Pose at = pose_at(t);
    worst_pose = std::max(worst_pose, (at.p + at.q * f.points_S[i].cast<double>() - truth.hit_W[i]).norm());
    const Pose end = pose_at(f.t_end);
    worst_frame_end = std::max(worst_frame_end, (end.p + end.q * f.points_S[i].cast<double>() - truth.hit_W[i]).norm());
  }
  EXPECT_LT(worst_sdf, 1e-6);
  EXPECT_LT(worst_pose, 5e-4);       // float storage of points and time, nlerp within a 1 ms step
  EXPECT_GT(worst_frame_end, 0.05);  // a single pose for the whole frame would be visibly wrong
}

TEST(Lidar, SameSeedSameFrameDifferentSeedDifferentNoise) {
  Rig rig;
  LidarSensor a(LidarParams{}, rig.pattern, *rig.tracer, Rng(5, "lidar_noise"));
  LidarSensor b(LidarParams{}, rig.pattern, *rig.tracer, Rng(5, "lidar_noise"));
  LidarSensor c(LidarParams{}, rig.pattern, *rig.tracer, Rng(6, "lidar_noise"));
  fly(a, 0.15), fly(b, 0.15), fly(c, 0.15);
  ASSERT_EQ(a.last_scan().points_S.size(), b.last_scan().points_S.size());
  for (std::size_t i = 0; i < a.last_scan().points_S.size(); ++i)
    ASSERT_EQ(a.last_scan().points_S[i], b.last_scan().points_S[i]);
  EXPECT_NE(a.last_scan().points_S[0], c.last_scan().points_S[0]);
}

// The per-ray interpolation at the CPU's widest level against the baseline (conisim/core/simd.hpp),
// with noise and truth: every point, time and true hit bit for bit, frame after frame.
TEST(Lidar, EveryVectorLevelGivesTheBaselinesFrames) {
  if (cpu_simd_level() == SimdLevel::baseline) GTEST_SKIP() << "this CPU runs only the baseline";
  Rig rig;
  LidarParams p;
  p.record_truth = true;
  LidarSensor wide(p, rig.pattern, *rig.tracer, Rng(5, "lidar_noise"));
  LidarSensor narrow(p, rig.pattern, *rig.tracer, Rng(5, "lidar_noise"));
  wide.set_simd_level(cpu_simd_level());
  narrow.set_simd_level(SimdLevel::baseline);
  for (int frame = 0; frame < 3; ++frame) {
    for (int k = 100 * frame; k < 100 * (frame + 1); ++k) {
      wide.cast(k * 1e-3, (k + 1) * 1e-3, pose_at(k * 1e-3), pose_at((k + 1) * 1e-3));
      narrow.cast(k * 1e-3, (k + 1) * 1e-3, pose_at(k * 1e-3), pose_at((k + 1) * 1e-3));
    }
    const LidarScan &a = wide.last_scan(), &b = narrow.last_scan();
    ASSERT_EQ(a.points_S.size(), b.points_S.size()) << "frame " << frame;
    ASSERT_GT(a.points_S.size(), 5000u);
    for (std::size_t i = 0; i < a.points_S.size(); ++i) {
      ASSERT_EQ(a.points_S[i], b.points_S[i]) << "frame " << frame << ", point " << i;
      ASSERT_EQ(a.time_s[i], b.time_s[i]);
      ASSERT_EQ(wide.last_truth().hit_W[i], narrow.last_truth().hit_W[i]);
    }
  }
}

TEST(Lidar, RangeNoiseAndDropoutHaveTheConfiguredStatistics) {
  // ~10k returns: the range error's std is within 5 % of 0.02 m; the dropout fraction of 0.2 is
  // within 0.02 (both > 4 standard errors).
  Rig rig;
  LidarParams p = noiseless();
  p.range_noise_sigma_m = 0.02;
  LidarSensor l(p, rig.pattern, *rig.tracer, Rng(8));
  const Pose still = pose_at(0.0);
  l.cast(0.0, 0.1, still, still);
  double s2 = 0.0;
  const LidarScan& f = l.last_scan();
  const LidarTruth& truth = l.last_truth();
  for (std::size_t i = 0; i < f.points_S.size(); ++i)
    s2 += std::pow(f.points_S[i].cast<double>().norm() - (truth.hit_W[i] - still.p).norm(), 2);
  EXPECT_NEAR(std::sqrt(s2 / f.points_S.size()), 0.02, 0.001);
  const std::size_t all = f.points_S.size();
  p.dropout_probability = 0.2;
  LidarSensor d(p, rig.pattern, *rig.tracer, Rng(8));
  d.cast(0.0, 0.1, still, still);
  EXPECT_NEAR(static_cast<double>(d.last_scan().points_S.size()) / all, 0.8, 0.02);
}

TEST(Lidar, InvertedMountLooksDown) {
  LidarParams p = noiseless();
  p.mount_rpy_B_deg = Eigen::Vector3d(180.0, 0.0, 0.0);
  const Eigen::Isometry3d T = p.T_BS();
  const Eigen::Vector3d up_in_S(0.0, 0.0, 1.0);
  EXPECT_NEAR((T.linear() * up_in_S).z(), -1.0, 1e-12);  // the +52 deg edge now points 52 deg down
}

TEST(Lidar, MovingBoxIsSeen) {
  World empty;
  GridRayTracer tracer(empty, 1.0);
  auto pattern = std::make_shared<const ScanPattern>(ScanPattern::build(ScanPatternParams{}));
  LidarSensor l(noiseless(), pattern, tracer, Rng(1));
  MovingObstacle box = MovingObstacle::box({0.3, 0.3, 0.15});
  box.start.p = box.end.p = Eigen::Vector3d(2.0, 0.0, 0.5);
  Pose s;
  s.p = Eigen::Vector3d(0, 0, 0.5);
  l.cast(0.0, 0.1, s, s, {&box, 1});
  ASSERT_FALSE(l.last_truth().obstacle.empty());
  for (int id : l.last_truth().obstacle) EXPECT_EQ(id, -4);
}

TEST(Lidar, AMovingCylinderIsHitWhereItIsWhenEachRayFires) {
  // A pillar (r 0.3 m) crossing 3 m ahead at 10 m/s during one frame (0.1 s): every return from it
  // lies on its surface at the ray's own time (the pose interpolated per ray), within 1e-6 m.
  World empty;
  GridRayTracer tracer(empty, 1.0);
  auto pattern = std::make_shared<const ScanPattern>(ScanPattern::build(ScanPatternParams{}));
  LidarSensor l(noiseless(), pattern, tracer, Rng(1));
  MovingObstacle m = MovingObstacle::cylinder(0.3, 1.5, 7);
  m.start.p = Eigen::Vector3d(3.0, -0.5, 0.5);
  m.end.p = Eigen::Vector3d(3.0, 0.5, 0.5);
  Pose s;
  s.p = Eigen::Vector3d(0, 0, 0.5);
  l.cast(0.0, 0.1, s, s, {&m, 1});
  const LidarScan& scan = l.last_scan();
  const LidarTruth& truth = l.last_truth();
  int on_it = 0;
  for (std::size_t i = 0; i < truth.obstacle.size(); ++i) {
    ASSERT_EQ(truth.obstacle[i], 7);
    const double t = scan.t_start + scan.time_s[i];
    const Eigen::Vector3d c = m.start.p + (t / 0.1) * (m.end.p - m.start.p);
    EXPECT_NEAR((truth.hit_W[i] - c).head<2>().norm(), 0.3, 1e-4) << i;  // time_s is a float (us)
    ++on_it;
  }
  EXPECT_GT(on_it, 100);
}

}  // namespace
}  // namespace conisim
