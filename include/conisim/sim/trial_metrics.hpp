#pragma once
// How a trial ended and what it measured: the outcome enum and the per-trial metrics.
#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "conisim/config/fields.hpp"
#include "conisim/sensors/faults.hpp"

namespace conisim {

/// How a run ended. success: the UGV reached its goal (random_goal driver) with the UAV never
/// nearer than sim.collision_clearance_m to anything; completed: the full duration ran and there
/// was no goal to reach; timeout: the goal was not reached in time; collision / ugv_collision: the
/// UAV sphere came within the clearance of an obstacle / the UGV body; ground_contact: the sphere
/// touched z = 0; diverged: non-finite state or the UAV too far from the UGV; no_ugv_goal: the
/// map had no free, reachable goal for the UGV; landing_failed: touched the deck off the pad, too
/// fast or tilted. The landing and navigation tasks succeed by completing (touchdown on the pad,
/// the goal reached) rather than by the UGV's arrival.
enum class TrialOutcome { completed, diverged, success, timeout, collision, ugv_collision, ground_contact, no_ugv_goal,
                          landing_failed };
inline constexpr EnumLabel<TrialOutcome> kTrialOutcomeLabels[] = {
    {TrialOutcome::completed, "completed"},        {TrialOutcome::diverged, "diverged"},
    {TrialOutcome::success, "success"},            {TrialOutcome::timeout, "timeout"},
    {TrialOutcome::collision, "collision"},        {TrialOutcome::ugv_collision, "ugv_collision"},
    {TrialOutcome::ground_contact, "ground_contact"}, {TrialOutcome::no_ugv_goal, "no_ugv_goal"},
    {TrialOutcome::landing_failed, "landing_failed"}};
inline std::span<const EnumLabel<TrialOutcome>> enum_labels(TrialOutcome) { return kTrialOutcomeLabels; }

/// Per-trial metrics (what campaigns store per trial). Times are wall clock, everything else
/// is deterministic for a seed.
struct TrialMetrics {
  double min_clearance_m = std::numeric_limits<double>::infinity();  // UAV sphere to obstacles (m)
  double min_clearance_time_s = 0.0;
  Eigen::Vector3d min_clearance_p_W = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());  // where (m)
  int min_clearance_obstacle = -1;
  double min_ugv_clearance_m = std::numeric_limits<double>::infinity();  // UAV sphere to the UGV body (m)
  double tracking_rmse_m = 0.0;        // true relative position vs the task's goal, at control ticks (m)
  double uav_path_m = 0.0, ugv_path_m = 0.0;  // distance travelled in W (m)
  double planner_median_ms = 0.0, planner_p99_ms = 0.0;  // planner wall time per control tick (0: none ran)
  double control_median_ms = 0.0, control_p99_ms = 0.0;  // controller wall time per control tick
  std::int64_t control_ticks = 0;
  std::int64_t controller_failures = 0;  // control ticks answered by a fallback
  double lidar_points_per_frame = 0.0;   // mean points the stack received per frame (after its filters)
  std::int64_t lidar_frames = 0;
  double ugv_goal_distance_m = std::numeric_limits<double>::quiet_NaN();  // start to goal (random_goal)
  double ugv_planned_path_m = std::numeric_limits<double>::quiet_NaN();   // A* path length (random_goal)
  FaultCounts faults;                    // what the `faults` section injected
  std::int64_t rejected_points = 0;      // non-finite LiDAR points the perception dropped
  std::int64_t rejected_imu = 0;         // non-finite IMU samples replaced by the last good one
};

/// The metrics as (name with unit suffix, value) pairs, in a fixed order: what `conisim run
/// --json` prints and run files store (/metrics/values).
std::vector<std::pair<std::string, double>> metric_values(const TrialMetrics& m);

}  // namespace conisim
