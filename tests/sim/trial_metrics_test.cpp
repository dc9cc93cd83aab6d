#include "conisim/sim/trial_metrics.hpp"

#include <gtest/gtest.h>

#include <set>

namespace conisim {
namespace {

// `conisim run --json` and run files name the metrics so, in this order: scripts and stored run
// files read them by name.
TEST(TrialMetrics, RunMetricsKeepTheirNamesAndOrder) {
  std::vector<std::string> names;
  for (const auto& [name, value] : metric_values(TrialMetrics{})) names.push_back(name);
  EXPECT_EQ(names, (std::vector<std::string>{"min_clearance_m",
                                             "min_clearance_time_s",
                                             "min_clearance_x_m",
                                             "min_clearance_y_m",
                                             "min_clearance_z_m",
                                             "min_clearance_obstacle",
                                             "min_ugv_clearance_m",
                                             "tracking_rmse_m",
                                             "uav_path_m",
                                             "ugv_path_m",
                                             "ugv_goal_distance_m",
                                             "ugv_planned_path_m",
                                             "planner_median_ms",
                                             "planner_p99_ms",
                                             "control_median_ms",
                                             "control_p99_ms",
                                             "control_ticks",
                                             "controller_failures",
                                             "lidar_frames",
                                             "lidar_points_per_frame",
                                             "faults_injected",
                                             "faults_nonfinite_points",
                                             "faults_empty_frames",
                                             "faults_nonfinite_imu",
                                             "faults_imu_spikes",
                                             "faults_odometry_dropouts",
                                             "faults_odometry_spikes",
                                             "rejected_points",
                                             "rejected_imu",
                                             "min_centre_clearance_m",
                                             "collision_threshold_centre_m",
                                             "ugv_at_v_max_frac",
                                             "ugv_at_omega_max_frac",
                                             "min_clearance_closing_speed_mps",
                                             "min_clearance_away_speed_mps",
                                             "min_clearance_planner_status",
                                             "min_clearance_reference_clearance_m",
                                             "min_clearance_reference_offset_m",
                                             "min_clearance_plan_clearance_m",
                                             "min_clearance_saturated_inputs",
                                             "nmpc_saturated_frac",
                                             "reference_in_collision_frac",
                                             "tracking_rmse_after_transient_m",
                                             "planner_calls",
                                             "planner_failed",
                                             "planner_invalid_input",
                                             "planner_late",
                                             "controller_failed"}));
}

TEST(TrialMetrics, TheDeclarationGivesValuesAndDescriptionsOnce) {
  TrialMetrics m;
  m.faults.empty_frames = 2, m.faults.blackout_frames = 3, m.rejected_points = 4, m.rejected_imu = 1;
  m.min_clearance_p_W = {1.0, 2.0, 3.0};
  std::set<std::string> names;
  for (const MetricInfo& info : metric_infos()) {
    EXPECT_TRUE(names.insert(info.name).second) << info.name << " declared twice";
    EXPECT_NE(std::string(info.description), "") << info.name;
    // scripts/compare_outputs.py skips the wall-clock metrics by name: the *_ms times and the
    // late-plan count (a count of plans slower than a wall-clock budget).
    if (info.clock == MetricClock::wall) {
      EXPECT_TRUE(std::string(info.unit) == "ms" || std::string(info.name) == "planner_late") << info.name;
    }
  }
  const auto run = metric_values(m);
  EXPECT_EQ(run[4].second, 3.0);   // min_clearance_z_m
  EXPECT_EQ(run[22].second, 5.0);  // faults_empty_frames: empty + blacked-out
  const auto record = record_metric_values(m);
  ASSERT_EQ(record.size(), record_metric_infos().size());
  m.min_clearance_m = 0.05, m.min_centre_clearance_m = 0.25, m.collision_threshold_centre_m = 0.3;
  const auto with_clearance = record_metric_values(m);
  const auto& infos = record_metric_infos();
  ASSERT_EQ(infos.size(), 31u);
  EXPECT_EQ(std::string(infos[10].name), "inputs_rejected");
  EXPECT_EQ(record[10], 5.0);  // points + IMU samples
  EXPECT_EQ(std::string(infos[11].name), "min_centre_clearance_m");
  EXPECT_EQ(with_clearance[11], 0.25);
  EXPECT_EQ(std::string(infos[12].name), "collision_threshold_centre_m");
  EXPECT_EQ(with_clearance[12], 0.3);
  EXPECT_EQ(std::string(infos[13].name), "diagnosed");  // a record only: 1 since it was declared
  EXPECT_EQ(with_clearance[13], 1.0);
  EXPECT_EQ(std::string(infos[25].name), "tracking_rmse_after_transient_m");
  EXPECT_EQ(std::string(infos.back().name), "controller_failed");
}

}  // namespace
}  // namespace conisim
