#include "conisim/mpc/mpc_controller.hpp"

#include <gtest/gtest.h>

#include "conisim/config/loader.hpp"
#include "conisim/sim/simulation.hpp"

namespace conisim {
namespace {

struct LoopStats {
  double rmse_m = 0.0, max_err_m = 0.0;  // after t_from
  double max_thrust = -1e9, min_thrust = 1e9, max_rate_rp = 0.0, max_rate_yaw = 0.0;
  std::int64_t solves = 0, failures = 0;
  const MpcCounters* counters = nullptr;
  MpcCounters counters_copy;
  TrialOutcome outcome = TrialOutcome::completed;
};

/// Runs a scenario with the real controller through the simulator (rate loop and motor lag
/// between NMPC and rigid body) and measures the true relative position against the task goal.
LoopStats run_loop(const std::string& scenario, const std::vector<std::string>& overrides, double t_from) {
  LoadOptions o;
  o.overrides = overrides;
  const LoadedScenario l = load_scenario(std::string(CONISIM_SOURCE_DIR) + "/scenarios/" + scenario, o);
  Simulation sim(l.scenario);
  const auto& mpc = dynamic_cast<const MpcController&>(sim.stack().controller());
  LoopStats s;
  double se = 0.0;
  std::int64_t n = 0;
  while (!sim.ended()) {
    const bool control = sim.tick() % sim.plan().control == 0;
    sim.run_events();
    if (control) {
      const ControlInput& u = sim.plant().command();
      s.max_thrust = std::max(s.max_thrust, u.thrust_mps2);
      s.min_thrust = std::min(s.min_thrust, u.thrust_mps2);
      s.max_rate_rp = std::max({s.max_rate_rp, std::abs(u.omega_B.x()), std::abs(u.omega_B.y())});
      s.max_rate_yaw = std::max(s.max_rate_yaw, std::abs(u.omega_B.z()));
      if (sim.time() >= t_from) {
        const double e = (sim.plant().true_relative().p_NB_N - task_sample(l.scenario.task, sim.time()).p_N).norm();
        se += e * e;
        s.max_err_m = std::max(s.max_err_m, e);
        ++n;
      }
    }
    sim.step_physics();
  }
  s.rmse_m = std::sqrt(se / std::max<std::int64_t>(n, 1));
  s.counters_copy = mpc.counters();
  s.solves = mpc.counters().solves;
  s.failures = sim.metrics().controller_failures;
  s.outcome = sim.outcome();
  return s;
}

TEST(MpcClosedLoop, HoldsAPointInAFrameRotatingAtHalfARadianPerSecondAndAcceleratingWithin5cm) {
  // scenarios/mpc_hover.yaml: start 1.6 m off (1, 0, 0.5); the UGV spins up to 0.5 rad/s by
  // t = 2 s, then accelerates to 0.5 m/s while turning. Bound: 5 cm (issue), from t = 5 s.
  const LoopStats s = run_loop("mpc_hover.yaml", {"sim.duration_s=12.0"}, 5.0);
  EXPECT_EQ(s.outcome, TrialOutcome::completed);
  EXPECT_LT(s.max_err_m, 0.05);
  EXPECT_EQ(s.failures, 0);
}

TEST(MpcClosedLoop, TracksACircleAboutAMovingUgvWithRmseBelow10cm) {
  // scenarios/mpc_orbit.yaml: r = 1 m at 0.5 rad/s about a UGV that accelerates, turns at
  // 0.5 rad/s and brakes; RMSE after the 5 s transient. Bound: 10 cm (issue).
  const LoopStats s = run_loop("mpc_orbit.yaml", {}, 5.0);
  EXPECT_EQ(s.outcome, TrialOutcome::completed);
  EXPECT_LT(s.rmse_m, 0.10);
  EXPECT_EQ(s.failures, 0);
}

TEST(MpcClosedLoop, WorldFrameDegenerateCaseHoldsAPoint) {
  // The UGV stands still: N = [(0, 0, g); 0; 0] up to IMU noise, f_N is the world-frame model.
  const LoopStats s =
      run_loop("mpc_hover.yaml", {"sim.duration_s=8.0", "ugv_driver.open_loop.commands=[[0.0, 0.0, 0.0]]"}, 4.0);
  EXPECT_EQ(s.outcome, TrialOutcome::completed);
  EXPECT_LT(s.max_err_m, 0.05);
}

TEST(MpcClosedLoop, InputsNeverLeaveTheirBoundsFromAFarStart) {
  // 5.1 m from the reference, 3 m up: the transient saturates thrust and rates.
  const LoopStats s = run_loop("mpc_orbit.yaml", {"sim.duration_s=10.0", "initial.uav_p_NB_N=[-2.0, -3.0, 3.0]"}, 6.0);
  const NmpcParams p;
  EXPECT_GE(s.min_thrust, p.thrust_min_mps2);
  EXPECT_LE(s.max_thrust, p.thrust_max_mps2);
  EXPECT_LE(s.max_rate_rp, p.rate_rp_max_radps);
  EXPECT_LE(s.max_rate_yaw, p.rate_yaw_max_radps);
  EXPECT_GT(s.max_thrust, 0.9 * p.thrust_max_mps2);  // the bounds were actually reached
  EXPECT_LT(s.rmse_m, 0.10);                         // and it arrived
}

TEST(MpcClosedLoop, InjectedSolverFailuresFallBackAndTheRunContinues) {
  // Every 4th solve fails by injection: the shifted previous solution is applied instead,
  // counted, and tracking survives.
  const LoopStats s =
      run_loop("mpc_orbit.yaml", {"sim.duration_s=10.0", "uav_controller.mpc.inject_failure_every=4"}, 5.0);
  EXPECT_EQ(s.outcome, TrialOutcome::completed);
  EXPECT_EQ(s.solves, 1000);
  EXPECT_EQ(s.counters_copy.by_status[static_cast<int>(NmpcStatus::injected_failure)], 250);
  EXPECT_EQ(s.failures, 250);
  EXPECT_EQ(s.counters_copy.fallback_shifted, 250);
  EXPECT_EQ(s.counters_copy.fallback_hover, 0);
  EXPECT_LT(s.rmse_m, 0.10);
}

TEST(MpcClosedLoop, EveryFailedSolveWithoutAPreviousSolutionFallsBackToHover) {
  // inject_failure_every = 1: no solve ever succeeds, so there is no solution to shift; the
  // controller sends hover and the run still ends normally.
  const LoopStats s =
      run_loop("mpc_hover.yaml", {"sim.duration_s=1.0", "uav_controller.mpc.inject_failure_every=1"}, 0.0);
  EXPECT_EQ(s.outcome, TrialOutcome::completed);
  EXPECT_EQ(s.counters_copy.fallback_hover, s.solves);
  EXPECT_EQ(s.failures, s.solves);
}

}  // namespace
}  // namespace conisim
