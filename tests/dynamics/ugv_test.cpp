#include "conisim/dynamics/ugv.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace conisim {
namespace {

TEST(Ugv, RespectsSpeedAndAccelerationLimits) {
  UgvParams p;  // slow class: 0.5 m/s, 0.5 rad/s
  const UgvModel model(p);
  UgvState s;
  double max_a = 0.0;
  for (int k = 0; k < 5000; ++k) {
    const Eigen::Vector2d acc = model.accelerations(s.pack(), {3.0, -3.0});
    max_a = std::max(max_a, std::abs(acc[0]));
    EXPECT_LE(std::abs(acc[1]), p.alpha_max_radps2 + 1e-12);
    model.step(s, {3.0, -3.0}, 1e-3);
    EXPECT_LE(s.v_mps, p.v_max_mps + 1e-9);
    EXPECT_GE(s.omega_radps, -p.omega_max_radps - 1e-9);
  }
  EXPECT_LE(max_a, p.a_max_mps2 + 1e-12);
  EXPECT_NEAR(s.v_mps, p.v_max_mps, 1e-6);
  EXPECT_NEAR(s.omega_radps, -p.omega_max_radps, 1e-6);
}

TEST(Ugv, ConstantTurnIsACircle) {
  UgvParams p;
  const UgvModel model(p);
  UgvState s;
  s.v_mps = 0.4;
  s.omega_radps = 0.4;  // radius 1 m
  const double T = 2.0 * M_PI / 0.4;
  const int n = static_cast<int>(std::round(T / 1e-3));
  for (int k = 0; k < n; ++k) model.step(s, {0.4, 0.4}, 1e-3);
  EXPECT_NEAR(s.x_m, 0.0, 1e-3);
  EXPECT_NEAR(s.y_m, 0.0, 1e-3);
}

TEST(Ugv, ImuAtRestReadsPlusGravity) {
  const UgvModel model(UgvParams{});
  const FrameKinematics k = model.kinematics(UgvState{}, UgvCommand{});
  const Eigen::Matrix<double, 9, 1> n = true_noninertial(k, 9.81);
  EXPECT_LT((n.head<3>() - Eigen::Vector3d(0, 0, 9.81)).norm(), 1e-15);
  EXPECT_LT(n.tail<6>().norm(), 1e-15);
}

TEST(Ugv, ImuSpecificForceInTurnHasCentripetalTerm) {
  // Forward speed v and yaw rate w: the IMU in N reads (a, v w, g).
  const UgvModel model(UgvParams{});
  UgvState s;
  s.yaw_rad = 0.7;
  s.v_mps = 0.5;
  s.omega_radps = 0.4;
  const FrameKinematics k = model.kinematics(s, {0.5, 0.4});
  const Eigen::Matrix<double, 9, 1> n = true_noninertial(k, 9.81);
  EXPECT_NEAR(n[0], 0.0, 1e-12);
  EXPECT_NEAR(n[1], 0.5 * 0.4, 1e-12);
  EXPECT_NEAR(n[2], 9.81, 1e-12);
  EXPECT_NEAR(n[5], 0.4, 1e-12);
}

TEST(Ugv, ImuBetaModes) {
  Eigen::Matrix<double, 9, 1> truth = Eigen::Matrix<double, 9, 1>::Zero();
  ImuParams p;
  p.accel_noise_sigma_mps2 = 0.0;
  p.gyro_noise_sigma_radps = 0.0;
  p.beta_filter_time_constant_s = 0.0;
  ImuSensor zero(p, Rng(1));
  p.beta_mode = BetaMode::finite_difference;
  ImuSensor diff(p, Rng(1));
  // Yaw rate ramping at 2 rad/s^2, sampled at 200 Hz.
  for (int k = 0; k < 20; ++k) {
    truth[5] = 2.0 * k * 0.005;
    zero.sample(k * 0.005, truth);
    diff.sample(k * 0.005, truth);
  }
  EXPECT_EQ(zero.last()[8], 0.0);
  EXPECT_NEAR(diff.last()[8], 2.0, 1e-9);
}

TEST(Ugv, ImuNoiseHasConfiguredSigma) {
  // 20k samples: the sample std of a N(0, 0.05) draw is within 2 % (about 3 standard errors).
  ImuParams p;
  p.accel_noise_sigma_mps2 = 0.05;
  ImuSensor imu(p, Rng(5, "imu_noise"));
  Eigen::Matrix<double, 9, 1> truth = Eigen::Matrix<double, 9, 1>::Zero();
  double s2 = 0.0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) s2 += std::pow(imu.sample(k * 0.005, truth)[0], 2);
  EXPECT_NEAR(std::sqrt(s2 / n), 0.05, 0.001);
}

// Odometry: 20,000 samples, so the sample mean is within 4 sigma / sqrt(n) = 0.9 mm/s of its
// expectation and the sample sigma within 2 % of the configured one (its standard error is
// sigma / sqrt(2n) = 0.5 %).
TEST(UgvOdometry, NoiseScaleAndBiasHaveTheirConfiguredStatistics) {
  OdometryParams p;
  p.speed_scale_error = 0.05, p.speed_bias_mps = -0.02;
  p.yaw_rate_scale_error = -0.1, p.yaw_rate_bias_radps = 0.01;
  p.latency_s = 0.0;
  OdometrySensor odom(p, Rng(7));
  const int n = 20000;
  const double v = 1.2, w = 0.4;
  double sx = 0, sxx = 0, sy = 0, syy = 0, sw = 0, sww = 0;
  for (int i = 0; i < n; ++i) {
    const double t = i / p.rate_hz;
    odom.sample(t, v, w);
    const UgvOdometry& o = odom.delivered(t);
    ASSERT_TRUE(o.valid);
    ASSERT_EQ(o.seq, i + 1);
    sx += o.v_x_mps, sxx += o.v_x_mps * o.v_x_mps;
    sy += o.v_y_mps, syy += o.v_y_mps * o.v_y_mps;
    sw += o.omega_z_radps, sww += o.omega_z_radps * o.omega_z_radps;
  }
  const auto mean = [&](double s1) { return s1 / n; };
  const auto sd = [&](double s1, double s2) { return std::sqrt(s2 / n - (s1 / n) * (s1 / n)); };
  EXPECT_NEAR(mean(sx), 1.05 * v - 0.02, 4 * p.speed_noise_sigma_mps / std::sqrt(n));
  EXPECT_NEAR(mean(sy), 0.0, 4 * p.speed_noise_sigma_mps / std::sqrt(n));  // a unicycle does not slip
  EXPECT_NEAR(mean(sw), 0.9 * w + 0.01, 4 * p.yaw_rate_noise_sigma_radps / std::sqrt(n));
  EXPECT_NEAR(sd(sx, sxx), p.speed_noise_sigma_mps, 0.02 * p.speed_noise_sigma_mps);
  EXPECT_NEAR(sd(sy, syy), p.speed_noise_sigma_mps, 0.02 * p.speed_noise_sigma_mps);
  EXPECT_NEAR(sd(sw, sww), p.yaw_rate_noise_sigma_radps, 0.02 * p.yaw_rate_noise_sigma_radps);
}

TEST(UgvOdometry, ASampleArrivesOnlyAfterItsLatency) {
  OdometryParams p;
  p.speed_noise_sigma_mps = p.yaw_rate_noise_sigma_radps = 0.0;
  p.rate_hz = 50.0, p.latency_s = 0.05;  // 2.5 periods in flight
  OdometrySensor odom(p, Rng(1));
  EXPECT_FALSE(odom.delivered(0.0).valid);
  for (int i = 0; i < 100; ++i) {
    const double t = i * 0.02;
    odom.sample(t, 0.1 * i, 0.0);  // the sample taken at t reads 0.1 i
    const UgvOdometry& o = odom.delivered(t);
    if (t < p.latency_s - 1e-12) {
      EXPECT_FALSE(o.valid) << t;
      continue;
    }
    // The newest sample at least 0.05 s old: taken at step i - 3 (0.06 s ago; i - 2 is 0.04 s old).
    ASSERT_TRUE(o.valid) << t;
    EXPECT_NEAR(o.stamp_s, (i - 3) * 0.02, 1e-12) << t;
    EXPECT_NEAR(o.v_x_mps, 0.1 * (i - 3), 1e-12) << t;
  }
}

}  // namespace
}  // namespace conisim
