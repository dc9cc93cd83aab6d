#include "conisim/sim/simulation.hpp"

#include <gtest/gtest.h>

#include "conisim/config/loader.hpp"
#include "conisim/dynamics/noninertial_model.hpp"

namespace conisim {
namespace {

Scenario aggressive(std::vector<std::string> overrides = {}) {
  LoadOptions o;
  o.overrides = {"uav.rotor_drag_per_mass=[0, 0, 0]"};  // Eq. (1) has no drag term
  o.overrides.insert(o.overrides.end(), overrides.begin(), overrides.end());
  return load_scenario(CONISIM_SOURCE_DIR "/scenarios/open_loop_aggressive.yaml", o).scenario;
}

InputVec<double> as_input(const Eigen::Vector4d& u) { return InputVec<double>(u[0], u[1], u[2], u[3]); }

struct Eq1Check {
  double worst_relative = 0.0;  // max over steps of |fd - f_mean|_inf / max(|f_mean|_inf, 1)
  double worst_time = 0.0;
  int steps = 0;
  double max_speed = 0.0, max_ugv_yaw_rate = 0.0, max_ugv_alpha = 0.0, max_tilt_deg = 0.0;
};

/// Simulates in W and compares the finite-differenced relative state over each physics step,
/// (x_{k+1} - x_k) / h, with the trapezoid mean of f_N at both ends, evaluated on the true
/// relative state, the achieved input and the true N (with true beta) under the step's held UGV
/// command. Both are second-order accurate at the step midpoint, and no input switches inside a
/// step, so they agree to O(h^2) unless Eq. (1) or the simulator is wrong.
Eq1Check check_eq1(const Scenario& sc, NonInertialVec<double> mask = NonInertialVec<double>::Ones()) {
  Simulation sim(sc);
  const double h = sim.plan().h, g = sc.sim.gravity_mps2;
  Eq1Check out;
  sim.run_events();
  while (!sim.ended()) {
    const UgvCommand cmd = sim.plant().ugv_command();
    const StateVec<double> xa = sim.plant().true_relative().pack();
    const InputVec<double> ua = as_input(sim.plant().achieved_input());
    const NonInertialVec<double> na =
        true_noninertial(sim.plant().ugv_model().kinematics(sim.plant().ugv(), cmd), g).cwiseProduct(mask);
    sim.step_physics();
    const StateVec<double> xb = sim.plant().true_relative().pack();
    const InputVec<double> ub = as_input(sim.plant().achieved_input());
    const FrameKinematics kb = sim.plant().ugv_model().kinematics(sim.plant().ugv(), cmd);
    const NonInertialVec<double> nb = true_noninertial(kb, g).cwiseProduct(mask);
    const StateVec<double> f_mean = 0.5 * (f_noninertial<double>(xa, ua, na) + f_noninertial<double>(xb, ub, nb));
    const StateVec<double> fd = (xb - xa) / h;
    const double rel = (fd - f_mean).cwiseAbs().maxCoeff() / std::max(f_mean.cwiseAbs().maxCoeff(), 1.0);
    if (rel > out.worst_relative) out.worst_relative = rel, out.worst_time = sim.time();
    out.max_speed = std::max(out.max_speed, xb.segment<3>(3).norm());
    out.max_ugv_yaw_rate = std::max(out.max_ugv_yaw_rate, std::abs(kb.omega_N.z()));
    out.max_ugv_alpha = std::max(out.max_ugv_alpha, std::abs(kb.beta_N.z()));
    const Eigen::Vector3d z = sim.plant().uav().q_WB * Eigen::Vector3d::UnitZ();
    out.max_tilt_deg = std::max(out.max_tilt_deg, std::acos(std::clamp(z.z(), -1.0, 1.0)) * 180.0 / M_PI);
    ++out.steps;
    sim.run_events();
  }
  return out;
}

TEST(Simulation, Eq1HoldsAlongAggressiveWorldFrameRun) {
  // The comparison's own error is h^2/12 |x'''|. Right after a rotor command step the motor lag
  // makes |v'''| reach ~8000 m/s^4, so at the default 1 kHz the finite difference alone is off by
  // ~7e-4 (measured 5.9e-4). At 8 kHz physics (rate loop, IMU and drivers at their usual rates) it
  // is 64x smaller, leaving the check sensitive to real model errors (see the next test).
  const Eq1Check c = check_eq1(aggressive({"sim.physics_rate_hz=8000"}));
  RecordProperty("worst_relative_error", std::to_string(c.worst_relative));
  RecordProperty("worst_at_s", std::to_string(c.worst_time));
  // The run must really be aggressive, or the check proves little.
  EXPECT_EQ(c.steps, 48000);
  EXPECT_GT(c.max_speed, 3.0);
  EXPECT_GT(c.max_ugv_yaw_rate, 1.0);
  EXPECT_GT(c.max_ugv_alpha, 0.5);
  EXPECT_GT(c.max_tilt_deg, 30.0);
  EXPECT_LT(c.worst_relative, 1e-4) << "at t = " << c.worst_time << " s";
}

TEST(Simulation, Eq1CheckDetectsAMissingNonInertialTerm) {
  // Dropping beta (as the paper's controller does) or Omega from N must break the agreement:
  // the check above is able to fail.
  NonInertialVec<double> no_beta = NonInertialVec<double>::Ones();
  no_beta.segment<3>(NonInertialIdx::beta).setZero();
  EXPECT_GT(check_eq1(aggressive(), no_beta).worst_relative, 1e-2);
  NonInertialVec<double> no_omega = NonInertialVec<double>::Ones();
  no_omega.segment<3>(NonInertialIdx::omega).setZero();
  EXPECT_GT(check_eq1(aggressive(), no_omega).worst_relative, 1e-2);
}

TEST(Simulation, HoverOverStandingUgvHoldsRelativePosition) {
  LoadOptions o;
  o.overrides = {"ugv_driver.open_loop.commands=[[0, 0, 0]]", "sim.duration_s=10"};
  const Scenario sc = load_scenario(CONISIM_SOURCE_DIR "/scenarios/open_loop_hover.yaml", o).scenario;
  Simulation sim(sc);
  const Eigen::Vector3d p0 = sim.plant().true_relative().p_NB_N;
  double worst = 0.0;
  while (sim.advance()) worst = std::max(worst, (sim.plant().true_relative().p_NB_N - p0).norm());
  EXPECT_EQ(sim.outcome(), TrialOutcome::completed);
  EXPECT_LT(worst, 1e-3);
}

TEST(Simulation, SameSeedSameTrajectoryBitForBit) {
  const Scenario sc = aggressive();
  Simulation a(sc), b(sc);
  while (a.advance() && b.advance()) {
    ASSERT_EQ(a.plant().uav().pack(), b.plant().uav().pack());
    ASSERT_EQ(a.stack().observation().x_hat.pack(), b.stack().observation().x_hat.pack());
    ASSERT_EQ(a.stack().observation().n_hat, b.stack().observation().n_hat);
  }
}

TEST(Simulation, DifferentSeedDifferentNoiseSameTruth) {
  Scenario s1 = aggressive(), s2 = aggressive({"sim.seed=2"});
  Simulation a(s1), b(s2);
  for (int k = 0; k < 100; ++k) a.advance(), b.advance();
  EXPECT_EQ(a.plant().uav().pack(), b.plant().uav().pack());  // open loop: noise does not reach the truth
  EXPECT_NE(a.stack().observation().x_hat.pack(), b.stack().observation().x_hat.pack());
}

TEST(Simulation, ObservationCarriesMeasuredNoninertialQuantities) {
  Scenario sc = aggressive({"ugv.imu.accel_noise_sigma_mps2=0", "ugv.imu.gyro_noise_sigma_radps=0"});
  Simulation sim(sc);
  for (int k = 0; k < 500; ++k) sim.advance();
  sim.run_events();  // tick 500 is a control and IMU tick
  const auto truth = sim.plant().true_noninertial();
  EXPECT_LT((sim.stack().observation().n_hat.head<6>() - truth.head<6>()).norm(), 1e-12);
  EXPECT_EQ(sim.stack().observation().n_hat.tail<3>(), Eigen::Vector3d::Zero());  // beta_mode zero
}

TEST(Simulation, DivergenceEndsTheRunAsAnOutcome) {
  LoadOptions o;
  // Full thrust, straight up: (20 - 9.81) m/s^2 carries the UAV past a 2 m limit in about 0.6 s.
  o.overrides = {"uav_controller.open_loop.commands=[[0, 20, 0, 0, 0]]", "sim.max_relative_distance_m=2"};
  const Scenario sc = load_scenario(CONISIM_SOURCE_DIR "/scenarios/open_loop_hover.yaml", o).scenario;
  Simulation sim(sc);
  while (sim.advance()) {
  }
  EXPECT_EQ(sim.outcome(), TrialOutcome::diverged);
  EXPECT_LT(sim.outcome_time(), 2.0);
}

}  // namespace
}  // namespace conisim

namespace conisim {
namespace {

TEST(Simulation, UavStackReceivesLidarFramesInN) {
  // Default scenario (medium forest), perfect estimate and noiseless LiDAR, UGV standing: the
  // points the stack receives are the true hits expressed in N (up to float storage and the
  // voxel grid being off).
  LoadOptions o;
  o.overrides = {"estimate.position_sigma_m=0",
                 "estimate.velocity_sigma_mps=0",
                 "estimate.attitude_sigma_deg=0",
                 "lidar.range_noise_sigma_m=0",
                 "lidar.angular_noise_sigma_deg=0",
                 "perception.voxel_size_m=0",
                 "ugv_driver.open_loop.commands=[[0, 0, 0]]",
                 "sim.duration_s=0.25"};
  const Scenario sc = load_scenario(CONISIM_SOURCE_DIR "/scenarios/open_loop_hover.yaml", o).scenario;
  ASSERT_TRUE(sc.perception.filter_ugv_body);  // the default: the UGV's own box is not among the points
  Simulation sim(sc);
  while (sim.advance()) {
  }
  const Observation& obs = sim.stack().observation();
  EXPECT_EQ(obs.frame_seq, 2);
  EXPECT_DOUBLE_EQ(obs.points_time_s, 0.2);
  ASSERT_GT(obs.points_N.size(), 1000u);
  const FrameKinematics k = sim.plant().ugv_kinematics();
  for (const auto& p : obs.points_N) {
    const Eigen::Vector3d p_W = k.p_WN_W + k.q_WN * p.cast<double>();
    ASSERT_LT(std::abs(sim.plant().world().brute_force_distance(p_W, nullptr)), 1e-4) << p.transpose();
  }
  EXPECT_GT(sim.monitor().min_clearance().distance_m, 1.0);  // keep-out disc of 3 m around the start
}

TEST(Simulation, LidarCanBeSwitchedOff) {
  LoadOptions o;
  o.overrides = {"lidar.enabled=false", "sim.duration_s=0.3"};
  const Scenario sc = load_scenario(CONISIM_SOURCE_DIR "/scenarios/open_loop_hover.yaml", o).scenario;
  Simulation sim(sc);
  while (sim.advance()) {
  }
  EXPECT_EQ(sim.plant().lidar(), nullptr);
  EXPECT_TRUE(sim.stack().observation().points_N.empty());
}

}  // namespace
}  // namespace conisim

namespace conisim {
namespace {

TEST(Simulation, UgvBodyIsAnObstacleForClearance) {
  // UAV 0.5 m above the deck top, centred: 0.5 m to the box minus the 0.2 m sphere.
  LoadOptions o;
  o.overrides = {"initial.uav_p_NB_N=[0, 0, 0.5]", "sim.duration_s=0.05", "lidar.enabled=false"};
  const Scenario sc = load_scenario(CONISIM_SOURCE_DIR "/scenarios/open_loop_hover.yaml", o).scenario;
  Simulation sim(sc);
  EXPECT_NEAR(sim.plant().ugv_clearance(), 0.3, 1e-9);
  sim.advance();
  EXPECT_FALSE(sim.plant().ugv_in_collision());
}

TEST(Simulation, UgvDrivenIntoAPillarIsInCollision) {
  LoadOptions o;
  o.overrides = {"world.source=primitives",
                 "world.primitives.cylinders=[[1.0, 0.0, 0.0, 3.0, 0.3]]",
                 "ugv_driver.open_loop.commands=[[0, 0.5, 0]]",
                 "initial.uav_p_NB_N=[-1, 0, 1]",
                 "sim.duration_s=3",
                 "lidar.enabled=false"};
  const Scenario sc = load_scenario(CONISIM_SOURCE_DIR "/scenarios/open_loop_hover.yaml", o).scenario;
  Simulation sim(sc);
  bool hit = false;
  while (sim.advance()) hit = hit || sim.plant().ugv_in_collision();
  EXPECT_TRUE(hit);  // the box front (0.3 m ahead of N) reaches the pillar (0.7 m ahead) within 3 s
}

}  // namespace
}  // namespace conisim

namespace conisim {
namespace {

TEST(Simulation, PlannerSitsBetweenTheTaskAndTheNmpcOnLidarPoints) {
  // The default scenario (medium forest, UGV driving) with the NMPC: CoNi-OA plans on the
  // LiDAR frames the stack receives, its trajectory is the NMPC's reference, and with
  // planner.type none the task's own reference is passed through instead.
  for (const char* planner : {"coni_oa", "none"}) {
    LoadOptions o;
    o.overrides = {"sim.duration_s=3.0", "uav_controller.type=mpc", std::string("planner.type=") + planner};
    const LoadedScenario l = load_default_scenario(o);
    Simulation sim(l.scenario);
    int modulated = 0;
    while (sim.advance()) {
      if (sim.tick() % sim.plan().control != 1) continue;  // just after a control tick
      if (sim.stack().plan_summary().status == PlanStatus::ok) ++modulated;
      ReferenceTrajectory task;
      task_reference(l.scenario.task, sim.stack().observation().t_s, sim.stack().observation().n_hat,
                     l.scenario.planner.output().theta_low_deg, 20, 0.1, &task);
      const double diff = (sim.stack().reference().points.back().p_NB_N - task.points.back().p_NB_N).norm();
      if (std::string(planner) == "none") {
        ASSERT_EQ(diff, 0.0);
      }
    }
    EXPECT_EQ(sim.outcome(), TrialOutcome::timeout);  // 3 s of a random-goal trial: the UGV is still driving
    EXPECT_EQ(sim.metrics().controller_failures, 0);
    if (std::string(planner) == "coni_oa")
      EXPECT_GT(modulated, 250);  // every tick once the first frame arrived (t > 0.1 s)
    else
      EXPECT_EQ(modulated, 300);  // none reports ok
  }
}

}  // namespace
}  // namespace conisim

namespace conisim {
namespace {

Simulation run_hover(std::vector<std::string> overrides) {
  LoadOptions o;
  o.overrides = {"lidar.enabled=false", "sim.duration_s=3"};
  o.overrides.insert(o.overrides.end(), overrides.begin(), overrides.end());
  Simulation sim(load_scenario(CONISIM_SOURCE_DIR "/scenarios/open_loop_hover.yaml", o).scenario);
  while (sim.advance()) {
  }
  return sim;
}

TEST(SimulationOutcome, APillarWithinTheClearanceIsACollisionAtItsFirstTick) {
  // The UAV starts at (1, 0, 0.8) in W; a pillar surface 0.25 m from its centre leaves 0.05 m of
  // clearance, below the 0.1 m limit.
  const Simulation sim = run_hover({"world.source=primitives", "world.primitives.cylinders=[[1.55, 0, 0, 3, 0.3]]",
                                    "ugv_driver.open_loop.commands=[[0, 0, 0]]"});
  EXPECT_EQ(sim.outcome(), TrialOutcome::collision);
  EXPECT_LT(sim.outcome_time(), 0.01);
  EXPECT_NE(sim.outcome_message().find("from obstacle 0"), std::string::npos) << sim.outcome_message();
}

TEST(SimulationOutcome, FreeFallEndsAsGroundContact) {
  // No thrust, 2 m to the side of the UGV: the sphere meets the ground after about 0.3 s.
  const Simulation sim = run_hover({"uav_controller.open_loop.commands=[[0, 0, 0, 0, 0]]",
                                    "initial.uav_p_NB_N=[2, 0, 0.5]", "ugv_driver.open_loop.commands=[[0, 0, 0]]"});
  EXPECT_EQ(sim.outcome(), TrialOutcome::ground_contact);
  EXPECT_NEAR(sim.outcome_time(), std::sqrt(2.0 * (0.8 - 0.2) / 9.81), 0.05);
}

TEST(SimulationOutcome, FallingOntoTheDeckIsAUgvCollision) {
  const Simulation sim = run_hover({"uav_controller.open_loop.commands=[[0, 0, 0, 0, 0]]",
                                    "initial.uav_p_NB_N=[0, 0, 0.6]", "ugv_driver.open_loop.commands=[[0, 0, 0]]"});
  EXPECT_EQ(sim.outcome(), TrialOutcome::ugv_collision);
  EXPECT_NE(sim.outcome_message().find("UGV body"), std::string::npos) << sim.outcome_message();
}

TEST(SimulationOutcome, ContactChecksCanBeSwitchedOffForDynamicsRuns) {
  const Simulation sim =
      run_hover({"uav_controller.open_loop.commands=[[0, 0, 0, 0, 0]]", "initial.uav_p_NB_N=[2, 0, 0.5]",
                 "ugv_driver.open_loop.commands=[[0, 0, 0]]", "sim.end_on_contact=false", "sim.duration_s=0.5"});
  EXPECT_EQ(sim.outcome(), TrialOutcome::completed);
}

TEST(SimulationOutcome, ControlLatencyDelaysEveryCommandByItsTicks) {
  // A thrust step at t = 1 s reaches the rate loop 30 ms later with sim.control_latency_s = 0.03.
  for (double latency : {0.0, 0.03}) {
    LoadOptions o;
    o.overrides = {"lidar.enabled=false", "sim.duration_s=1.2", "sim.control_latency_s=" + std::to_string(latency),
                   "uav_controller.open_loop.commands=[[0, 9.81, 0, 0, 0], [1, 12, 0, 0, 0]]"};
    Simulation sim(load_scenario(CONISIM_SOURCE_DIR "/scenarios/open_loop_hover.yaml", o).scenario);
    double switched = -1.0;
    while (sim.advance())
      if (switched < 0.0 && sim.plant().command().thrust_mps2 > 11.0) switched = sim.time();
    EXPECT_NEAR(switched, 1.0 + latency + 1e-3, 1.5e-3) << latency;  // seen after the step of the tick it applied
  }
}

TEST(SimulationOutcome, TheDefaultTrialSucceedsWhenTheUgvArrivesUntouched) {
  // scenarios/default.yaml, seed 1: the UGV reaches its goal (measured: 25.7 s), CoNi-OA and
  // CoNi-MPC keep the UAV more than 0.1 m from every pillar (measured minimum 0.36 m).
  LoadOptions o;
  const LoadedScenario l = load_scenario(CONISIM_SOURCE_DIR "/scenarios/default.yaml", o);
  Simulation sim(l.scenario);
  while (sim.advance()) {
  }
  EXPECT_EQ(sim.outcome(), TrialOutcome::success) << sim.outcome_message();
  const TrialMetrics m = sim.metrics();
  EXPECT_GE(m.min_clearance_m, l.scenario.sim.collision_clearance_m);
  EXPECT_GT(m.ugv_path_m, l.scenario.ugv_driver.random_goal.min_goal_distance_m);
  EXPECT_LT(m.tracking_rmse_m, 0.3);
  EXPECT_GT(m.lidar_points_per_frame, 1000.0);
  EXPECT_EQ(m.controller_failures, 0);
}

}  // namespace
}  // namespace conisim

namespace conisim {
namespace {

Simulation run_scenario_file(const std::string& name, std::vector<std::string> overrides = {}) {
  LoadOptions o;
  o.overrides = std::move(overrides);
  Simulation sim(load_scenario(std::string(CONISIM_SOURCE_DIR) + "/scenarios/" + name, o).scenario);
  while (sim.advance()) {
  }
  return sim;
}

TEST(SimulationTask, DirectionalLandingTouchesDownOnThePadOfATurningUgv) {
  // scenarios/directional_landing.yaml: the UGV turns at 0.5 rad/s, then drives a curve.
  const Simulation sim = run_scenario_file("directional_landing.yaml");
  EXPECT_EQ(sim.outcome(), TrialOutcome::success) << sim.outcome_message();
  EXPECT_NE(sim.outcome_message().find("touchdown"), std::string::npos);
  EXPECT_LT(sim.plant().true_relative().p_NB_N.head<2>().norm(), 0.1);
}

TEST(SimulationTask, ATouchdownOutsideItsLimitsIsAFailedLanding) {
  const Simulation sim = run_scenario_file("directional_landing.yaml", {"task.pad_tolerance_m=0.001"});
  EXPECT_EQ(sim.outcome(), TrialOutcome::landing_failed) << sim.outcome_message();
}

TEST(SimulationTask, NavigationWithAStandingUgvIsTheWorldFrameCase) {
  // The UGV at rest: the measured N is the inertial [(0, 0, g); 0; 0] up to IMU noise, and the
  // UAV reaches a goal 22 m away (no obstacles: this checks the task, not the avoidance).
  LoadOptions o;
  o.overrides = {"world.source=none"};
  Simulation sim(load_scenario(CONISIM_SOURCE_DIR "/scenarios/navigation_medium.yaml", o).scenario);
  double worst_n = 0.0;
  while (sim.advance())
    worst_n = std::max(worst_n, (sim.stack().observation().n_hat - inertial_noninertial(9.81)).cwiseAbs().maxCoeff());
  EXPECT_EQ(sim.outcome(), TrialOutcome::success) << sim.outcome_message();
  EXPECT_LT(worst_n, 0.2);  // IMU white noise: 0.02 m/s^2 and 0.002 rad/s per sample
}

}  // namespace
}  // namespace conisim

namespace conisim {
namespace {

TEST(SimulationTask, LeaderFollowingHoldsItsPointBehindTheFastUgvWithoutObstacles) {
  // The fast class (1.5 m/s, 1.5 rad/s) through an empty map, CoNi-OA + CoNi-MPC with the UGV's
  // angular acceleration differenced from its gyro and kept in the model (measured RMSE 0.080 m,
  // seeds 1-3: 0.079-0.080 m; with the paper's beta = 0 it is 0.14-0.15 m: docs/trial.md).
  const Simulation sim = run_scenario_file("leader_following_sparse.yaml",
                                           {"world.source=none", "ugv.v_max_mps=1.5", "ugv.omega_max_radps=1.5",
                                            "ugv.imu.beta_mode=finite_difference", "uav_controller.mpc.use_beta=true"});
  EXPECT_EQ(sim.outcome(), TrialOutcome::success) << sim.outcome_message();
  EXPECT_GT(sim.metrics().ugv_path_m, 8.0);
  EXPECT_LT(sim.metrics().tracking_rmse_m, 0.1);
}

TEST(SimulationTask, OrbitTracksItsCircleAroundADrivingUgv) {
  // Starting on the circle (phase 0); CoNi-OA's goals are the circle's points over the horizon with
  // their velocity fed forward (measured RMSE 0.037 m; 0.177 m without the feed-forward).
  const Simulation sim =
      run_scenario_file("orbit_sparse.yaml", {"world.source=none", "initial.uav_p_NB_N=[2.0, 0.0, 0.5]"});
  EXPECT_EQ(sim.outcome(), TrialOutcome::success) << sim.outcome_message();
  EXPECT_LT(sim.metrics().tracking_rmse_m, 0.1);
  EXPECT_GT(sim.metrics().uav_path_m, sim.metrics().ugv_path_m);  // it circles while it follows
}

TEST(SimulationTask, APillarOnTheTaskPathIsAvoidedOnlyWithAPlanner) {
  // scenarios/pillar_on_path.yaml: the leader-following point sweeps through a pillar. `none`
  // collides; so does CoNi-OA as published (at a goal at rest v_init = 0 and M v_init = 0: the
  // field has nothing to turn); with conisim's escape term it keeps clear (measured min 0.30 m).
  // The pillar is 0.1 m off the point's line: exactly on it, the escape points straight back along
  // the approach (a saddle of the field) and the UAV collides too (docs/trial.md).
  const Simulation none = run_scenario_file("pillar_on_path.yaml", {"planner.type=none"});
  EXPECT_EQ(none.outcome(), TrialOutcome::collision) << none.outcome_message();
  const Simulation published = run_scenario_file("pillar_on_path.yaml", {"planner.coni_oa.escape_speed_mps=0"});
  EXPECT_EQ(published.outcome(), TrialOutcome::collision) << published.outcome_message();
  const Simulation escape = run_scenario_file("pillar_on_path.yaml");
  EXPECT_EQ(escape.outcome(), TrialOutcome::completed) << escape.outcome_message();
  EXPECT_GE(escape.metrics().min_clearance_m, 0.1);
  EXPECT_LT((escape.plant().true_relative().p_NB_N - Eigen::Vector3d(1.0, 0.8, 0.5)).norm(), 0.3);  // back on its point
}

TEST(SimulationTask, APillarSweepingThroughTheHeldPointIsAvoidedOnlyWithTheObstacleVelocity) {
  // scenarios/pillar_sweep.yaml: the fast UGV (1.5 m/s) carries the leader-following point past a
  // pillar 0.1 m off its line, so in N the pillar comes at 1.5 m/s. CoNi-OA, published or with
  // conisim's additions, collides (M v_init with v_init ~ 0). coni_oa_dynamic, with N's velocity
  // from the UGV's odometry (Husky-like noise) and conisim's planar field, keeps clear and returns
  // to its point: measured 0.49 m with the approach part (the default), 0.32 m with the full
  // velocity. Without the cloud's predicted motion it collides. With the published 3D field it
  // collides too, at the rule's edge (docs/coni_oa_dynamic.md).
  for (const char* form : {"planner.coni_oa.paper_form=true", "planner.coni_oa.paper_form=false"}) {
    const Simulation published = run_scenario_file("pillar_sweep.yaml", {"planner.type=coni_oa", form});
    EXPECT_EQ(published.outcome(), TrialOutcome::collision) << form << ": " << published.outcome_message();
  }
  const Simulation dynamic = run_scenario_file("pillar_sweep.yaml");
  EXPECT_EQ(dynamic.outcome(), TrialOutcome::completed) << dynamic.outcome_message();
  EXPECT_GE(dynamic.metrics().min_clearance_m, 0.4);
  EXPECT_LT((dynamic.plant().true_relative().p_NB_N - Eigen::Vector3d(1.0, 0.8, 0.5)).norm(), 0.3);
  const Simulation full = run_scenario_file("pillar_sweep.yaml", {"planner.coni_oa_dynamic.velocity_part=full"});
  EXPECT_EQ(full.outcome(), TrialOutcome::completed) << full.outcome_message();
  EXPECT_GE(full.metrics().min_clearance_m, 0.25);
  const Simulation frozen =
      run_scenario_file("pillar_sweep.yaml", {"planner.coni_oa_dynamic.predict_cloud_motion=false"});
  EXPECT_EQ(frozen.outcome(), TrialOutcome::collision) << frozen.outcome_message();
}

TEST(SimulationTask, APillarMovingInTheWorldIsSeenAndCollidesWhenItsMotionIsUnknown) {
  // scenarios/pillar_moving.yaml: the UGV at rest, a pillar crossing the held point at 1.5 m/s in
  // W. The LiDAR sees it and the clearance counts it: `none` collides when the sphere rule's 0.1 m
  // is reached, at (9 - 1 - sqrt(0.55^2 - 0.1^2)) / 1.5 = 4.97 s. From N's twist every point is
  // static, so coni_oa_dynamic is CoNi-OA at a goal at rest here, and is carried into it too.
  const Simulation none = run_scenario_file("pillar_moving.yaml", {"planner.type=none"});
  ASSERT_EQ(none.outcome(), TrialOutcome::collision) << none.outcome_message();
  EXPECT_NEAR(none.outcome_time(), 4.97, 0.05);
  const Simulation dynamic = run_scenario_file("pillar_moving.yaml");
  EXPECT_EQ(dynamic.outcome(), TrialOutcome::collision) << dynamic.outcome_message();
  EXPECT_GT(dynamic.stack().observation().points_N.size(), 0u);
}

TEST(SimulationTask, WorldFrameNavigationCrossesASparseForest) {
  // scenarios/navigation_sparse.yaml: the UGV at rest, 100 pillars between the UAV and its goal
  // 22 m away; seed 1 (measured: arrives after 22.3 s, minimum clearance 0.19 m). Not every map
  // is crossed: seeds 1-10 give 6 arrivals and 4 stalls (timeouts), no collision (docs/trial.md).
  const Simulation sim = run_scenario_file("navigation_sparse.yaml");
  EXPECT_EQ(sim.outcome(), TrialOutcome::success) << sim.outcome_message();
  EXPECT_GE(sim.metrics().min_clearance_m, 0.1);
  EXPECT_GT(sim.metrics().uav_path_m, 22.0);
}

TEST(SimulationBaselines, EachFliesPastAPillarOnItsStraightPathInTheWorldFrame) {
  // scenarios/navigation_pillar.yaml: UGV at rest, a 0.25 m pillar centred on the straight line
  // from the UAV to its goal 7 m away (measured, seed 1: ego_planner arrives after 5.9 s with
  // 0.65 m minimum clearance, vo 4.4 s / 0.20 m, avo 5.1 s / 0.19 m).
  for (const char* method : {"ego_planner", "vo", "avo"}) {
    const Simulation sim = run_scenario_file("navigation_pillar.yaml", {std::string("planner.type=") + method});
    EXPECT_EQ(sim.outcome(), TrialOutcome::success) << method << ": " << sim.outcome_message();
    EXPECT_GE(sim.metrics().min_clearance_m, 0.1) << method;
  }
}

TEST(SimulationBaselines, EachRunsTheSparseLeaderFollowingLoopWithoutCrashingOrStalling) {
  // scenarios/leader_following_sparse.yaml, seed 1, the whole trial (the UGV reaches its goal
  // after 24.7 s): no collision, and the UAV keeps its point (a stalled planner leaves it behind;
  // measured RMSE: ego_planner 0.024 m, vo 0.026 m, avo 0.032 m).
  for (const char* method : {"ego_planner", "vo", "avo"}) {
    const Simulation sim = run_scenario_file("leader_following_sparse.yaml", {std::string("planner.type=") + method});
    EXPECT_EQ(sim.outcome(), TrialOutcome::success) << method << ": " << sim.outcome_message();
    EXPECT_GE(sim.metrics().min_clearance_m, 0.1) << method;
    EXPECT_LT(sim.metrics().tracking_rmse_m, 0.5) << method;
    EXPECT_NE(sim.stack().plan_summary().status, PlanStatus::invalid_input) << method;
  }
}

TEST(SimulationTask, SameSeedGivesAnIdenticalTrialRecord) {
  // The whole closed loop (random goal, LiDAR noise, CoNi-OA, Ipopt) twice with one seed: every
  // state and every deterministic metric bit for bit; wall times are the only difference allowed.
  auto trial = [] {
    LoadOptions o;
    o.overrides = {"sim.duration_s=4.0"};
    Simulation sim(load_scenario(CONISIM_SOURCE_DIR "/scenarios/default.yaml", o).scenario);
    std::vector<double> states;
    while (sim.advance()) {
      const auto x = sim.plant().uav().pack();
      states.insert(states.end(), x.data(), x.data() + x.size());
    }
    return std::pair{states, sim.metrics()};
  };
  const auto [a, ma] = trial();
  const auto [b, mb] = trial();
  ASSERT_EQ(a.size(), b.size());
  EXPECT_TRUE(a == b);
  for (const auto& [name, va, vb] : {std::tuple{"min_clearance_m", ma.min_clearance_m, mb.min_clearance_m},
                                     {"tracking_rmse_m", ma.tracking_rmse_m, mb.tracking_rmse_m},
                                     {"uav_path_m", ma.uav_path_m, mb.uav_path_m},
                                     {"ugv_path_m", ma.ugv_path_m, mb.ugv_path_m},
                                     {"lidar_points_per_frame", ma.lidar_points_per_frame, mb.lidar_points_per_frame}})
    EXPECT_EQ(va, vb) << name;
}

}  // namespace
}  // namespace conisim
