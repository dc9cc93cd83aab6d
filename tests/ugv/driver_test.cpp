#include "conisim/ugv/driver.hpp"

#include <gtest/gtest.h>

#include "conisim/config/loader.hpp"
#include "conisim/sim/simulation.hpp"

namespace conisim {
namespace {

World forest(std::uint64_t seed, int pillars = 150) {
  RandomForestParams p;
  p.pillars = pillars;
  p.keep_out = {{0.0, 0.0, 3.0}};
  Rng rng(seed, "map");
  return generate_random_forest(p, 24, rng);
}

TEST(UgvDriver, PathsKeepTheInflatedClearanceFromEveryPillar) {
  // Every A* path point is at least the inflation radius (less half a cell diagonal, the grid's
  // own resolution) from every primitive at the UGV's heights.
  const RandomGoalParams rp;
  const UgvParams ugv;
  const double inflation = 0.5 * ugv.body_size_m.head<2>().norm() + rp.inflation_margin_m;
  for (std::uint64_t seed : {1, 2, 3, 4}) {
    const World w = forest(seed, 200);
    RandomGoalDriver d(rp, ugv, w, UgvState{}, Rng(seed, "ugv_goal"));
    ASSERT_EQ(d.status(), UgvDriverStatus::driving) << d.message();
    for (std::size_t i = 1; i < d.path_W().size(); ++i) {
      const Eigen::Vector2d& q = d.path_W()[i];
      for (const Primitive& p : w.primitives())
        ASSERT_GE(signed_distance(p, {q.x(), q.y(), 0.15}), inflation - 0.75 * rp.grid_resolution_m) << "seed " << seed;
    }
  }
}

TEST(UgvDriver, GoalsAreFreeFarEnoughAndDifferPerSeed) {
  const RandomGoalParams rp;
  std::vector<Eigen::Vector2d> goals;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const World w = forest(seed);
    RandomGoalDriver d(rp, UgvParams{}, w, UgvState{}, Rng(seed, "ugv_goal"));
    ASSERT_EQ(d.status(), UgvDriverStatus::driving) << d.message();
    EXPECT_GE(d.goal_W().norm(), rp.min_goal_distance_m);
    EXPECT_GE(d.goal_W().x(), rp.area_xy_m[0]);
    EXPECT_LE(d.goal_W().x(), rp.area_xy_m[1]);
    EXPECT_GE(d.path_length_m(), d.goal_W().norm() - 1e-9);  // no shorter than the straight line
    for (const auto& g : goals) EXPECT_GT((g - d.goal_W()).norm(), 1e-6);
    goals.push_back(d.goal_W());
    // Same seed, same goal.
    RandomGoalDriver again(rp, UgvParams{}, w, UgvState{}, Rng(seed, "ugv_goal"));
    EXPECT_EQ(again.goal_W(), d.goal_W());
  }
}

TEST(UgvDriver, AWalledInStartHasNoGoalAndTheTrialSaysSo) {
  LoadOptions o;
  // Four walls around the start: nothing is reachable.
  o.overrides = {"world.source=primitives",
                 "world.primitives.boxes=[[0, 2, 0.5, 4.4, 0.2, 1, 0], [0, -2, 0.5, 4.4, 0.2, 1, 0], [2, 0, 0.5, 0.2, "
                 "4.4, 1, 0], [-2, 0, 0.5, 0.2, 4.4, 1, 0]]"};
  const LoadedScenario l = load_scenario(CONISIM_SOURCE_DIR "/scenarios/default.yaml", o);
  Simulation sim(l.scenario);
  EXPECT_TRUE(sim.ended());
  EXPECT_EQ(sim.outcome(), TrialOutcome::no_ugv_goal);
  EXPECT_NE(sim.outcome_message().find("unreachable"), std::string::npos) << sim.outcome_message();
}

TEST(UgvDriver, DrivesToItsGoalWithinItsLimitsWithoutTouchingAPillar) {
  // The UGV alone (open-loop UAV hovering, contacts not ending the run): it reaches the goal,
  // its commands stay within v_max and omega_max, and its body never meets an obstacle.
  for (const char* speed : {"ugv_slow", "ugv_fast"}) {
    LoadOptions o;
    o.overrides = {"uav_controller.type=open_loop", "sim.end_on_contact=false", "lidar.enabled=false"};
    if (std::string(speed) == "ugv_fast")
      o.overrides.insert(o.overrides.end(), {"ugv.v_max_mps=1.5", "ugv.omega_max_radps=1.5"});
    const LoadedScenario l = load_scenario(CONISIM_SOURCE_DIR "/scenarios/default.yaml", o);
    Simulation sim(l.scenario);
    double v_max = 0.0, w_max = 0.0;
    bool touched = false;
    while (sim.advance()) {
      v_max = std::max(v_max, std::abs(sim.plant().ugv().v_mps));
      w_max = std::max(w_max, std::abs(sim.plant().ugv().omega_radps));
      touched = touched || sim.plant().ugv_in_collision();
    }
    EXPECT_EQ(sim.outcome(), TrialOutcome::success) << speed << ": " << sim.outcome_message();
    EXPECT_LE(v_max, l.scenario.ugv.v_max_mps + 1e-9) << speed;
    EXPECT_LE(w_max, l.scenario.ugv.omega_max_radps + 1e-9) << speed;
    EXPECT_GT(v_max, 0.9 * l.scenario.ugv.v_max_mps) << speed;  // it really drove
    EXPECT_FALSE(touched) << speed;
    const TrialMetrics m = sim.metrics();
    EXPECT_GT(m.ugv_path_m, 0.95 * m.ugv_planned_path_m) << speed;
    EXPECT_LT(m.ugv_path_m, 1.2 * m.ugv_planned_path_m) << speed;
  }
}

TEST(UgvDriver, TheCurvatureProfileSlowsForCurvesAndCanAlwaysBrakeInTime) {
  // On forest paths: the constant profile is v_max everywhere; the curvature profile is at most
  // v_max, below it somewhere (every such path has a corner), and each limit is reachable from
  // the one before at a_max (v_i^2 <= v_{i+1}^2 + 2 a_max ds).
  UgvParams ugv;
  ugv.v_max_mps = 1.5;
  for (std::uint64_t seed : {1, 2, 3}) {
    const World w = forest(seed, 200);
    RandomGoalParams constant, curvature;
    curvature.speed_profile = UgvSpeedProfile::curvature;
    const RandomGoalDriver a(constant, ugv, w, UgvState{}, Rng(seed, "ugv_goal"));
    const RandomGoalDriver b(curvature, ugv, w, UgvState{}, Rng(seed, "ugv_goal"));
    ASSERT_EQ(a.path_W(), b.path_W()) << "the profile changes the speed, not the path";
    for (double v : a.speed_limit_mps()) ASSERT_EQ(v, ugv.v_max_mps);
    const std::vector<double>& v = b.speed_limit_mps();
    ASSERT_EQ(v.size(), b.path_W().size());
    double least = ugv.v_max_mps;
    for (std::size_t i = 0; i + 1 < v.size(); ++i) {
      ASSERT_LE(v[i], ugv.v_max_mps);
      const double ds = (b.path_W()[i + 1] - b.path_W()[i]).norm();
      ASSERT_LE(v[i] * v[i], v[i + 1] * v[i + 1] + 2.0 * ugv.a_max_mps2 * ds + 1e-9) << "seed " << seed << " at " << i;
      least = std::min(least, v[i]);
    }
    EXPECT_LT(least, 0.9 * ugv.v_max_mps) << "seed " << seed;
  }
}

TEST(UgvDriver, AStraightPathKeepsFullSpeedUnderTheCurvatureProfile) {
  // An empty world: the path to the goal is one straight segment, curvature 0 everywhere.
  RandomGoalParams rp;
  rp.speed_profile = UgvSpeedProfile::curvature;
  const World empty;
  const RandomGoalDriver d(rp, UgvParams{}, empty, UgvState{}, Rng(5, "ugv_goal"));
  ASSERT_EQ(d.status(), UgvDriverStatus::driving) << d.message();
  for (double v : d.speed_limit_mps()) EXPECT_NEAR(v, UgvParams{}.v_max_mps, 1e-9);
}

}  // namespace
}  // namespace conisim
