#include "conisim/sim/trial_monitor.hpp"

#include <gtest/gtest.h>

#include "conisim/config/loader.hpp"
#include "conisim/sim/simulation.hpp"

namespace conisim {
namespace {

/// The leader-following point behind a UGV driving straight at 1 m/s (its v_max) into a lone
/// pillar, with no avoidance (planner none): the pillar sweeps head-on through the UAV.
Scenario head_on(std::vector<std::string> extra = {}) {
  LoadOptions o;
  o.overrides = {"world.source=primitives",   "world.primitives.cylinders=[[5.0, 0.0, 0.0, 3.0, 0.3]]",
                 "ugv_driver.type=open_loop", "ugv_driver.open_loop.commands=[[0, 1.0, 0]]",
                 "ugv.v_max_mps=1.0",         "planner.type=none",
                 "sim.duration_s=8"};
  o.overrides.insert(o.overrides.end(), extra.begin(), extra.end());
  return load_scenario(CONISIM_SOURCE_DIR "/scenarios/leader_following_sparse.yaml", o).scenario;
}

TEST(TrialMonitor, AHeadOnPillarIsDiagnosedAsApproachingAtTheUgvsSpeed) {
  Simulation sim(head_on());
  while (sim.advance()) {
  }
  ASSERT_EQ(sim.outcome(), TrialOutcome::collision) << sim.outcome_message();
  const TrialMetrics m = sim.metrics();
  EXPECT_EQ(m.diagnosed, 1);
  // The pillar moves through N at -1 m/s along x, straight at the UAV: all of its speed closes
  // (10 % for the UGV's drive lag and the gradient's 1 mm difference); the UAV holding its point
  // moves little along the gradient.
  EXPECT_NEAR(m.min_clearance_closing_speed_mps, 1.0, 0.1);
  EXPECT_LT(std::abs(m.min_clearance_away_speed_mps), 0.3);
  // The UGV drove at its limit from ~1 s on (its 1 m/s^2 ramp and 0.2 s lag), and never turned.
  EXPECT_GT(m.ugv_at_v_max_frac, 0.6);
  EXPECT_EQ(m.ugv_at_omega_max_frac, 0.0);
  // `none` returns the task's own trajectory, status ok.
  EXPECT_EQ(m.min_clearance_planner_status, static_cast<std::int64_t>(PlanStatus::ok));
  // The reference is the task point the UAV holds: its next point is where the UAV is, within the
  // tracking error, and so is the plan, all of it at that point.
  EXPECT_LT(m.min_clearance_reference_offset_m, 0.3);
  EXPECT_NEAR(m.min_clearance_reference_clearance_m, m.min_clearance_plan_clearance_m, 1e-12);
  EXPECT_LT(std::abs(m.min_clearance_reference_clearance_m - m.min_clearance_m), 0.3);
  EXPECT_GE(m.nmpc_saturated_frac, 0.0);
  EXPECT_LE(m.nmpc_saturated_frac, 1.0);
  EXPECT_GE(m.min_clearance_saturated_inputs, 0);
  EXPECT_LE(m.min_clearance_saturated_inputs, 4);
}

TEST(TrialMonitor, TheTrackingRmseAfterTheTransientLeavesOutTheStart) {
  // Starting 1 m off the leader-following point in an empty world: the whole-run RMSE carries the
  // approach, the one after the transient does not; a transient of 0 s gives the whole run's.
  const std::vector<std::string> start = {"initial.uav_p_NB_N=[0, 0, 0.5]", "world.primitives.cylinders=[]",
                                          "ugv_driver.open_loop.commands=[[0, 0, 0]]"};
  auto run = [&](const std::string& transient) {
    std::vector<std::string> o = start;
    o.push_back("sim.tracking_transient_s=" + transient);
    Simulation sim(head_on(o));
    while (sim.advance()) {
    }
    return sim.metrics();
  };
  const TrialMetrics a = run("5"), b = run("0");
  EXPECT_GT(a.tracking_rmse_m, 0.1);
  EXPECT_LT(a.tracking_rmse_after_transient_m, 0.05);
  EXPECT_NEAR(b.tracking_rmse_after_transient_m, b.tracking_rmse_m, 1e-12);
  EXPECT_EQ(a.reference_in_collision_frac, 0.0);  // nothing to collide with
  EXPECT_TRUE(std::isnan(a.min_clearance_closing_speed_mps));
}

}  // namespace
}  // namespace conisim
