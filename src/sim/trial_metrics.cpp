#include "conisim/sim/trial_metrics.hpp"

namespace conisim {

std::vector<std::pair<std::string, double>> metric_values(const TrialMetrics& m) {
  return {{"min_clearance_m", m.min_clearance_m},
          {"min_clearance_time_s", m.min_clearance_time_s},
          {"min_clearance_x_m", m.min_clearance_p_W.x()},
          {"min_clearance_y_m", m.min_clearance_p_W.y()},
          {"min_clearance_z_m", m.min_clearance_p_W.z()},
          {"min_clearance_obstacle", static_cast<double>(m.min_clearance_obstacle)},
          {"min_ugv_clearance_m", m.min_ugv_clearance_m},
          {"tracking_rmse_m", m.tracking_rmse_m},
          {"uav_path_m", m.uav_path_m},
          {"ugv_path_m", m.ugv_path_m},
          {"ugv_goal_distance_m", m.ugv_goal_distance_m},
          {"ugv_planned_path_m", m.ugv_planned_path_m},
          {"planner_median_ms", m.planner_median_ms},
          {"planner_p99_ms", m.planner_p99_ms},
          {"control_median_ms", m.control_median_ms},
          {"control_p99_ms", m.control_p99_ms},
          {"control_ticks", static_cast<double>(m.control_ticks)},
          {"controller_failures", static_cast<double>(m.controller_failures)},
          {"lidar_frames", static_cast<double>(m.lidar_frames)},
          {"lidar_points_per_frame", m.lidar_points_per_frame},
          {"faults_injected", static_cast<double>(m.faults.total())},
          {"faults_nonfinite_points", static_cast<double>(m.faults.nonfinite_points)},
          {"faults_empty_frames", static_cast<double>(m.faults.empty_frames + m.faults.blackout_frames)},
          {"faults_nonfinite_imu", static_cast<double>(m.faults.nonfinite_imu)},
          {"faults_imu_spikes", static_cast<double>(m.faults.imu_spikes)},
          {"rejected_points", static_cast<double>(m.rejected_points)},
          {"rejected_imu", static_cast<double>(m.rejected_imu)}};
}

}  // namespace conisim
