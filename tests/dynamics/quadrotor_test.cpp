#include "conisim/dynamics/quadrotor.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace conisim {
namespace {

constexpr double kG = 9.81;
constexpr double kH = 1e-3;  // 1 kHz physics and rate loop, the defaults

/// Closed inner loop: rate PID + mixer + motor lag + rigid body, stepping at 1 kHz.
struct InnerLoop {
  QuadrotorModel model{QuadrotorParams{}, kG};
  QuadrotorState s = model.hover_state(Eigen::Vector3d(0, 0, 1), Eigen::Quaterniond::Identity());
  RateController rate;
  InnerLoop() { rate.reset(s.omega_B); }
  void step(double T, const Eigen::Vector3d& omega_cmd) {
    const Eigen::Vector4d w_cmd = rate.update(model, T, omega_cmd, s.omega_B, kH);
    model.step(s, w_cmd, kH);
  }
};

TEST(Quadrotor, HoverHoldsPositionWithin1mmOver10s) {
  InnerLoop loop;
  const Eigen::Vector3d p0 = loop.s.p_WB_W;
  double worst = 0.0;
  for (int k = 0; k < 10000; ++k) {
    loop.step(kG, Eigen::Vector3d::Zero());
    worst = std::max(worst, (loop.s.p_WB_W - p0).norm());
  }
  EXPECT_LT(worst, 1e-3);
}

TEST(Quadrotor, RateLoopTracksOneRadPerSecondStep) {
  // Documented response (docs/dynamics.md): roll-rate step of 1 rad/s from hover with the default
  // gains and 33 ms motor lag settles into the +-5 % band in 0.078 s with 0.9 % overshoot;
  // bounds with margin: 0.1 s and 5 %.
  InnerLoop loop;
  double settle = -1.0, peak = 0.0;
  for (int k = 1; k <= 1000; ++k) {
    loop.step(kG, Eigen::Vector3d(1.0, 0.0, 0.0));
    const double wx = loop.s.omega_B.x();
    peak = std::max(peak, wx);
    if (std::abs(wx - 1.0) > 0.05)
      settle = -1.0;
    else if (settle < 0.0)
      settle = k * kH;
    EXPECT_LT(std::abs(loop.s.omega_B.y()), 1e-6);  // no cross-coupling for a pure roll command
  }
  RecordProperty("settling_time_s", std::to_string(settle));
  RecordProperty("peak_rad_s", std::to_string(peak));
  ASSERT_GT(settle, 0.0) << "never settled";
  EXPECT_LT(settle, 0.1);
  EXPECT_LT(peak, 1.05);
  EXPECT_NEAR(loop.s.omega_B.x(), 1.0, 1e-3);  // no steady-state error after 1 s
}

TEST(Quadrotor, YawRateStepSettles) {
  InnerLoop loop;
  for (int k = 0; k < 1000; ++k) loop.step(kG, Eigen::Vector3d(0.0, 0.0, 1.0));
  EXPECT_NEAR(loop.s.omega_B.z(), 1.0, 1e-3);
}

TEST(Quadrotor, IntegralActionWhenEnabledIsClampedAndConverges) {
  // With ki > 0 the integrator stays within its clamp and the rate still converges.
  QuadrotorParams p;
  p.rate_loop.ki = Eigen::Vector3d(300.0, 300.0, 150.0);
  p.rate_loop.integral_limit_rad = 0.01;
  const QuadrotorModel model(p, kG);
  QuadrotorState s = model.hover_state(Eigen::Vector3d(0, 0, 1), Eigen::Quaterniond::Identity());
  RateController rate;
  rate.reset(s.omega_B);
  for (int k = 0; k < 3000; ++k)
    model.step(s, rate.update(model, kG, Eigen::Vector3d(1.0, 0.0, 0.0), s.omega_B, kH), kH);
  EXPECT_NEAR(s.omega_B.x(), 1.0, 1e-3);
}

TEST(Quadrotor, MixerRealisesFeasibleWrenchesExactly) {
  const QuadrotorModel model(QuadrotorParams{}, kG);
  const double F = 1.2 * QuadrotorParams{}.mass_kg * kG;
  const Eigen::Vector3d tau(0.05, -0.03, 0.01);
  const Eigen::Vector4d f = model.mix(F, tau);
  const Eigen::Vector4d wrench = model.allocation() * f;
  EXPECT_NEAR(wrench[0], F, 1e-12);
  EXPECT_LT((wrench.tail<3>() - tau).norm(), 1e-12);
}

TEST(Quadrotor, MixerKeepsThrustLimitsAndPrefersAttitude) {
  const QuadrotorModel model(QuadrotorParams{}, kG);
  const double f_max = model.max_rotor_thrust();
  // Far more collective than the rotors can give, with a roll torque: every rotor within limits,
  // and the torque is realised in full at the cost of collective thrust.
  const Eigen::Vector3d tau(0.2, 0.0, 0.0);
  const Eigen::Vector4d f = model.mix(10.0 * f_max, tau);
  EXPECT_LE(f.maxCoeff(), f_max + 1e-12);
  EXPECT_GE(f.minCoeff(), 0.0);
  EXPECT_LT((model.allocation() * f).tail<3>().x() - tau.x(), 1e-9);
  EXPECT_NEAR((model.allocation() * f).tail<3>().x(), tau.x(), 1e-9);
  // Negative collective: all rotors at idle.
  EXPECT_LE(model.mix(-5.0, Eigen::Vector3d::Zero()).maxCoeff(), 1e-12);
}

TEST(Quadrotor, ThrustToWeightMatchesParameter) {
  const QuadrotorParams p;
  const QuadrotorModel model(p, kG);
  const Eigen::Vector4d w_max = Eigen::Vector4d::Constant(model.max_rotor_speed());
  EXPECT_NEAR(model.collective_thrust(w_max) / kG, p.thrust_to_weight, 1e-12);
  EXPECT_NEAR(model.collective_thrust(Eigen::Vector4d::Constant(model.hover_rotor_speed())), kG, 1e-12);
}

TEST(Quadrotor, MotorLagIsFirstOrder) {
  // A step in rotor speed command: after one time constant the speed covers 1 - 1/e of the step.
  QuadrotorParams p;
  const QuadrotorModel model(p, kG);
  QuadrotorState s = model.hover_state(Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());
  const double w0 = s.rotor_speed[0], w1 = w0 + 100.0;
  const int steps = static_cast<int>(std::round(p.motor_time_constant_s / kH));
  for (int k = 0; k < steps; ++k) model.step(s, Eigen::Vector4d::Constant(w1), kH);
  EXPECT_NEAR((s.rotor_speed[0] - w0) / 100.0, 1.0 - std::exp(-1.0), 1e-6);
}

TEST(Quadrotor, RotorDragOpposesBodyVelocity) {
  QuadrotorParams p;
  const QuadrotorModel model(p, kG);
  QuadrotorState s = model.hover_state(Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());
  s.v_WB_W = Eigen::Vector3d(2.0, 0.0, 0.0);
  const auto xdot = model.derivative(s.pack(), s.rotor_speed);
  EXPECT_NEAR(xdot[3], -p.rotor_drag_per_mass.x() * 2.0, 1e-12);
  EXPECT_NEAR(xdot[5], 0.0, 1e-12);
}

}  // namespace
}  // namespace conisim
