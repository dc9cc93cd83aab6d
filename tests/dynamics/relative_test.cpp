#include "conisim/dynamics/relative.hpp"

#include <gtest/gtest.h>

#include "conisim/math/rotation.hpp"

namespace conisim {
namespace {

FrameKinematics moving_frame() {
  FrameKinematics k;
  k.p_WN_W = Eigen::Vector3d(3.0, -1.0, 0.3);
  k.v_WN_W = Eigen::Vector3d(0.4, 0.2, 0.0);
  k.a_WN_W = Eigen::Vector3d::Zero();
  k.q_WN = Eigen::Quaterniond(Eigen::AngleAxisd(0.8, Eigen::Vector3d::UnitZ()));
  k.omega_N = Eigen::Vector3d(0.0, 0.0, 0.6);
  k.beta_N = Eigen::Vector3d::Zero();
  return k;
}

TEST(Relative, WorldFromRelativeInvertsRelativeState) {
  const FrameKinematics k = moving_frame();
  RelativeState rel;
  rel.p_NB_N = Eigen::Vector3d(1.0, -0.5, 0.7);
  rel.v_NB_N = Eigen::Vector3d(-0.3, 0.8, 0.1);
  rel.q_NB = quat_from_rpy(0.1, -0.2, 0.4);
  QuadrotorState uav;
  world_from_relative(rel, k, &uav.p_WB_W, &uav.v_WB_W, &uav.q_WB);
  const RelativeState back = relative_state(uav, k);
  EXPECT_LT((back.p_NB_N - rel.p_NB_N).norm(), 1e-14);
  EXPECT_LT((back.v_NB_N - rel.v_NB_N).norm(), 1e-14);
  EXPECT_LT(back.q_NB.angularDistance(rel.q_NB), 1e-14);
}

TEST(Relative, BodyAtRestInWorldMovesInRotatingFrame) {
  // A UAV at rest in W above a UGV spinning in place appears to move with v = -Omega x p in N.
  FrameKinematics k = moving_frame();
  k.v_WN_W.setZero();
  QuadrotorState uav;
  uav.p_WB_W = k.p_WN_W + k.q_WN * Eigen::Vector3d(1.0, 0.0, 0.5);
  const RelativeState rel = relative_state(uav, k);
  EXPECT_LT((rel.v_NB_N - (-k.omega_N.cross(rel.p_NB_N))).norm(), 1e-14);
}

TEST(Relative, EstimateNoiseIsZeroWhenSigmasAreZero) {
  EstimateNoiseParams p{0.0, 0.0, 0.0};
  RelativeStateEstimator est(p, Rng(3));
  RelativeState truth;
  truth.p_NB_N = Eigen::Vector3d(1, 2, 3);
  truth.q_NB = quat_from_rpy(0.3, 0.2, 0.1);
  const RelativeState e = est.estimate(truth);
  EXPECT_EQ(e.p_NB_N, truth.p_NB_N);
  EXPECT_LT(e.q_NB.angularDistance(truth.q_NB), 1e-15);
}

TEST(Relative, EstimateNoiseHasConfiguredSigma) {
  // 20k draws of N(0, 0.01) per axis: sample std within 2 %.
  EstimateNoiseParams p{0.01, 0.0, 0.0};
  RelativeStateEstimator est(p, Rng(11, "estimate_noise"));
  double s2 = 0.0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) s2 += est.estimate(RelativeState{}).p_NB_N.squaredNorm();
  EXPECT_NEAR(std::sqrt(s2 / (3 * n)), 0.01, 0.0002);
}

}  // namespace
}  // namespace conisim
