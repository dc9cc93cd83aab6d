#include "conisim/campaign/records.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace conisim {
namespace {

// The schema is generated from the metric declaration: these names, in this order, are what every
// campaign.h5 written so far holds; the newest (from faults_injected on) may be absent from
// older files.
TEST(CampaignRecords, ColumnsAreTheDeclaredRecordMetricsInTheirFirstOrder) {
  std::vector<std::string> names;
  std::vector<std::string> optional;
  for (const RecordColumn& c : record_columns()) {
    names.push_back(c.name);
    if (!c.required) optional.push_back(c.name);
  }
  EXPECT_EQ(names, (std::vector<std::string>{"index",
                                             "ran",
                                             "outcome",
                                             "outcome_time_s",
                                             "min_clearance_m",
                                             "tracking_rmse_m",
                                             "uav_path_m",
                                             "ugv_path_m",
                                             "planner_median_ms",
                                             "planner_p99_ms",
                                             "control_median_ms",
                                             "control_p99_ms",
                                             "controller_failures",
                                             "faults_injected",
                                             "inputs_rejected",
                                             "min_centre_clearance_m",
                                             "collision_threshold_centre_m",
                                             "diagnosed",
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
                                             "controller_failed",
                                             "wall_time_s"}));
  EXPECT_EQ(optional, (std::vector<std::string>{"faults_injected",
                                                "inputs_rejected",
                                                "min_centre_clearance_m",
                                                "collision_threshold_centre_m",
                                                "diagnosed",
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

TEST(CampaignRecords, ColumnsReadBackIntoTheRecordAndOnlyWallClockFieldsAreDropped) {
  TrialRecord r;
  r.index = 7, r.ran = false, r.outcome = TrialOutcome::timeout, r.outcome_time_s = 9.5, r.wall_time_s = 1.5;
  for (std::size_t m = 0; m < r.metrics.size(); ++m) r.metrics[m] = 10.0 + static_cast<double>(m);
  TrialRecord back;
  for (std::size_t c = 0; c < record_columns().size(); ++c) set_record_column(back, c, record_column_value(r, c));
  EXPECT_EQ(back.index, 7);
  EXPECT_FALSE(back.ran);
  EXPECT_EQ(back.outcome, TrialOutcome::timeout);
  EXPECT_EQ(back.outcome_time_s, 9.5);
  EXPECT_EQ(back.metrics, r.metrics);
  EXPECT_EQ(back.wall_time_s, 1.5);
  const TrialRecord d = without_wall_clock(r);
  EXPECT_EQ(d.wall_time_s, 0.0);
  EXPECT_EQ(d.metric("planner_median_ms"), 0.0);
  EXPECT_EQ(d.metric("control_p99_ms"), 0.0);
  EXPECT_EQ(d.metric("min_clearance_m"), r.metric("min_clearance_m"));
  EXPECT_EQ(d.metric("inputs_rejected"), r.metric("inputs_rejected"));
  EXPECT_THROW(r.metric("min_clearance_x_m"), std::out_of_range);  // a run metric, not recorded
}

}  // namespace
}  // namespace conisim
