#include "conisim/perception/frame_assembly.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "conisim/math/rotation.hpp"

namespace conisim {
namespace {

TEST(FrameAssembly, VoxelGridKeepsOneCentroidPerVoxel) {
  std::vector<Eigen::Vector3f> pts = {
      {0.01f, 0.01f, 0.01f}, {0.03f, 0.05f, 0.07f}, {0.15f, 0.0f, 0.0f}, {-0.05f, 0.0f, 0.0f}};
  VoxelGrid g;
  g.filter(pts, 0.1);
  ASSERT_EQ(pts.size(), 3u);
  EXPECT_NEAR(pts[0].x(), 0.02f, 1e-6);
  EXPECT_NEAR(pts[0].z(), 0.04f, 1e-6);
  EXPECT_NEAR(pts[1].x(), 0.15f, 1e-6);
  EXPECT_NEAR(pts[2].x(), -0.05f, 1e-6);
  // Many points: at most one per voxel, reused table, no voxel lost.
  std::vector<Eigen::Vector3f> cloud;
  for (int i = 0; i < 20000; ++i) cloud.emplace_back((i % 100) * 0.1f + 0.05f, (i / 100) * 0.1f + 0.05f, 0.05f);
  g.filter(cloud, 0.1);
  EXPECT_EQ(cloud.size(), 20000u);
}

LidarScan frame_of(const std::vector<Eigen::Vector3f>& pts_S) {
  LidarScan f;
  f.t_start = 0.0;
  f.t_end = 0.1;
  f.points_S = pts_S;
  f.time_s.assign(pts_S.size(), 0.05f);
  return f;
}

TEST(FrameAssembly, PointsGoToNWithTheEstimateAndFiltersApply) {
  PerceptionParams p;
  p.voxel_size_m = 0.0;
  p.filter_ugv_body = true;
  const Eigen::Isometry3d T_BS = Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.0, 0.1));
  FrameAssembler a(p, T_BS, {-0.3, -0.2, -0.3}, {0.3, 0.2, 0.0});
  RelativeState x;
  x.p_NB_N = Eigen::Vector3d(1.0, 0.0, 1.0);
  x.q_NB = Eigen::Quaterniond(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ()));
  a.push_estimate(0.1, x);
  std::vector<Eigen::Vector3f> out;
  // (2, 0, 0) in S -> (2, 0, 0.1) in B -> rotated 90 deg -> (0, 2, 0.1) + (1, 0, 1) in N.
  // (0.1, 0, 0) is within the self-filter radius; the third lands inside the UGV body box.
  a.assemble(frame_of({{2.0f, 0.0f, 0.0f}, {0.1f, 0.0f, 0.0f}, {0.0f, 1.0f, -1.2f}}), &out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR(out[0].x(), 1.0f, 1e-6);
  EXPECT_NEAR(out[0].y(), 2.0f, 1e-6);
  EXPECT_NEAR(out[0].z(), 1.1f, 1e-6);
}

TEST(FrameAssembly, NonFinitePointsAreDroppedAndCounted) {
  // A driver's NaN or Inf never reaches the voxel filter (a NaN's cell index is undefined).
  PerceptionParams p;
  p.voxel_size_m = 0.1;
  FrameAssembler a(p, Eigen::Isometry3d::Identity(), {-0.3, -0.2, -0.3}, {0.3, 0.2, 0.0});
  RelativeState x;
  x.p_NB_N = Eigen::Vector3d(0.0, 0.0, 1.0);
  a.push_estimate(0.1, x);
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  std::vector<Eigen::Vector3f> out;
  a.assemble(
      frame_of({{2.0f, 0.0f, 0.0f}, {nan, 1.0f, 0.0f}, {0.0f, -inf, 0.0f}, {0.0f, 0.0f, inf}, {3.0f, 0.0f, 0.0f}}),
      &out);
  ASSERT_EQ(out.size(), 2u);
  for (const auto& q : out) EXPECT_TRUE(q.allFinite());
  EXPECT_EQ(a.nonfinite_points(), 3);
}

TEST(FrameAssembly, DeskewUsesThePoseAtEachPointsTime) {
  PerceptionParams p;
  p.voxel_size_m = 0.0;
  p.self_filter_radius_m = 0.0;
  FrameAssembler plain(p, Eigen::Isometry3d::Identity(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  p.deskew = true;
  FrameAssembler deskew(p, Eigen::Isometry3d::Identity(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  for (int k = 0; k <= 10; ++k) {  // the UAV moves along x at 2 m/s; estimates at 100 Hz
    RelativeState x;
    x.p_NB_N = Eigen::Vector3d(0.02 * k, 0.0, 1.0);
    plain.push_estimate(0.01 * k, x);
    deskew.push_estimate(0.01 * k, x);
  }
  LidarScan f = frame_of({{1.0f, 0.0f, 0.0f}});
  f.time_s = {0.025f};  // seen at t = 0.025 s, when the UAV was at x = 0.05
  std::vector<Eigen::Vector3f> a, b;
  plain.assemble(f, &a);
  deskew.assemble(f, &b);
  EXPECT_NEAR(a[0].x(), 1.2f, 1e-5);   // frame-end pose: distorted by 0.15 m
  EXPECT_NEAR(b[0].x(), 1.05f, 1e-5);  // deskewed: where the point really was in N
}

TEST(FrameAssembly, NoEstimateYetGivesNoPoints) {
  FrameAssembler a(PerceptionParams{}, Eigen::Isometry3d::Identity(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  std::vector<Eigen::Vector3f> out{{1, 2, 3}};
  a.assemble(frame_of({{2.0f, 0.0f, 0.0f}}), &out);
  EXPECT_TRUE(out.empty());
}

}  // namespace
}  // namespace conisim
