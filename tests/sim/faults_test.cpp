// Faults inside a trial are data: each injected fault is survived (an outcome, never a crash),
// counted, and caught by the stack's guards; faults draw from their own stream.
#include "conisim/sensors/faults.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "conisim/config/loader.hpp"
#include "conisim/sim/simulation.hpp"

namespace conisim {
namespace {

LidarScan frame_with(int n, double t_end) {
  LidarScan f;
  f.t_end = t_end;
  f.t_start = t_end - 0.1;
  for (int i = 0; i < n; ++i)
    f.points_S.emplace_back(1.0f + 0.01f * static_cast<float>(i), 0.0f, 0.0f), f.time_s.push_back(0.0f);
  return f;
}

TEST(Faults, OffTheInjectorHandsOverTheFrameAndSampleUntouched) {
  FaultInjector off(FaultParams{}, Rng(1, "faults"));
  const LidarScan f = frame_with(10, 1.0);
  EXPECT_EQ(&off.frame(f), &f);
  Eigen::Matrix<double, 9, 1> n = Eigen::Matrix<double, 9, 1>::Constant(0.5);
  off.imu(&n);
  EXPECT_TRUE(n.isApprox(Eigen::Matrix<double, 9, 1>::Constant(0.5)));
  EXPECT_EQ(off.counts().total(), 0);
}

TEST(Faults, InjectedPointsFramesAndSamplesAreCorruptedAtTheirRates) {
  FaultParams p;
  p.point_nonfinite_probability = 0.1;
  FaultInjector points(p, Rng(2, "faults"));
  const LidarScan& out = points.frame(frame_with(10000, 1.0));
  int bad = 0;
  for (const auto& q : out.points_S) bad += q.allFinite() ? 0 : 1;
  EXPECT_EQ(bad, points.counts().nonfinite_points);
  EXPECT_NEAR(bad, 1000, 120);  // binomial(10000, 0.1): sd 30, 4 sd

  FaultParams e;
  e.empty_frame_probability = 0.25;
  e.lidar_blackouts_s = {{5.0, 1.0}};
  FaultInjector frames(e, Rng(3, "faults"));
  int empty = 0;
  for (int k = 0; k < 400; ++k) empty += frames.frame(frame_with(5, 0.1 * (k + 1))).points_S.empty() ? 1 : 0;
  EXPECT_EQ(frames.counts().blackout_frames, 10);  // frames ending in [5, 6) s: t_end 5.0 .. 5.9
  EXPECT_EQ(empty, frames.counts().blackout_frames + frames.counts().empty_frames);
  EXPECT_NEAR(frames.counts().empty_frames, 0.25 * 390, 40);

  FaultParams i;
  i.imu_nonfinite_probability = 0.2;
  i.imu_spike_probability = 0.2;
  i.imu_spike_mps2 = 30.0;
  FaultInjector imu(i, Rng(4, "faults"));
  int nonfinite = 0, spikes = 0;
  for (int k = 0; k < 2000; ++k) {
    Eigen::Matrix<double, 9, 1> n = Eigen::Matrix<double, 9, 1>::Zero();
    n(2) = 9.81;
    imu.imu(&n);
    if (!n.allFinite())
      ++nonfinite;
    else if ((n.head<3>() - Eigen::Vector3d(0, 0, 9.81)).norm() > 29.0)
      ++spikes;
  }
  EXPECT_EQ(nonfinite, imu.counts().nonfinite_imu);
  EXPECT_NEAR(nonfinite, 400, 80);
  EXPECT_NEAR(imu.counts().imu_spikes, 400, 80);
  EXPECT_LE(spikes, imu.counts().imu_spikes);
}

TEST(Faults, BadBlackoutRowsFailAtLoadWithTheirKey) {
  LoadOptions o;
  o.overrides = {"faults.lidar_blackouts_s=[[1.0]]"};
  try {
    load_scenario(CONISIM_SOURCE_DIR "/scenarios/leader_following_sparse.yaml", o);
    FAIL() << "accepted a blackout row without a duration";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("faults.lidar_blackouts_s[0]"), std::string::npos) << e.what();
  }
}

/// A short closed-loop leader-following trial (sparse forest, CoNi-OA + CoNi-MPC) with overrides.
Simulation run_with(const std::vector<std::string>& overrides) {
  LoadOptions o;
  o.overrides = {"sim.duration_s=6", "sim.seed=5"};
  o.overrides.insert(o.overrides.end(), overrides.begin(), overrides.end());
  Simulation sim(load_scenario(CONISIM_SOURCE_DIR "/scenarios/leader_following_sparse.yaml", o).scenario);
  while (sim.advance()) {
  }
  return sim;
}

TEST(Faults, EachFaultIsSurvivedCountedAndCaught) {
  const Simulation clean = run_with({});
  struct Case {
    const char* what;
    std::vector<std::string> set;
  };
  const Case cases[] = {
      {"NaN/Inf points", {"faults.point_nonfinite_probability=0.05"}},
      {"empty frames", {"faults.empty_frame_probability=0.5"}},
      {"a 2 s blackout", {"faults.lidar_blackouts_s=[[2.0, 2.0]]"}},
      {"NaN/Inf IMU", {"faults.imu_nonfinite_probability=0.1"}},
      {"IMU spikes", {"faults.imu_spike_probability=0.05"}},
      {"solver failures", {"uav_controller.mpc.inject_failure_every=7"}},
  };
  for (const Case& c : cases) {
    const Simulation sim = run_with(c.set);
    const TrialMetrics m = sim.metrics();
    // An outcome, never a crash; the record says what was injected and what the guards caught.
    EXPECT_TRUE(sim.ended()) << c.what;
    EXPECT_NE(sim.outcome(), TrialOutcome::diverged) << c.what << ": " << sim.outcome_message();
    EXPECT_TRUE(std::isfinite(m.tracking_rmse_m)) << c.what;
    EXPECT_EQ(m.rejected_points, m.faults.nonfinite_points) << c.what;
    EXPECT_EQ(m.rejected_imu, m.faults.nonfinite_imu) << c.what;
    if (std::string(c.what) == "solver failures") {
      EXPECT_GT(m.controller_failures, 0) << c.what;
    } else {
      EXPECT_GT(m.faults.total(), 0) << c.what;
    }
    // Faults draw from their own stream: the map and the UGV's drive are the clean trial's.
    EXPECT_EQ(sim.plant().world().obstacles().size(), clean.plant().world().obstacles().size()) << c.what;
    EXPECT_DOUBLE_EQ(sim.metrics().ugv_goal_distance_m, clean.metrics().ugv_goal_distance_m) << c.what;
  }
  EXPECT_EQ(clean.metrics().faults.total(), 0);
  EXPECT_EQ(clean.metrics().rejected_points + clean.metrics().rejected_imu, 0);
}

}  // namespace
}  // namespace conisim
