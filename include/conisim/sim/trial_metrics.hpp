#pragma once
// How a trial ended and what it measured. The metrics are declared once, in TrialMetrics::visit:
// name (with its unit suffix), unit, description, where it goes and how it is measured. Everything
// that lists metrics is generated from that list: metric_values() (`conisim run --json`, run files'
// /metrics/values), the campaign records (campaign.h5 /trials/NAME, the journal's fields, merge,
// `conisim table` and `regress`). Adding a metric: a field here, its computation in
// TrialMonitor (sim/trial_monitor.hpp), and one line in visit() (docs/architecture.md).
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "conisim/core/fields.hpp"
#include "conisim/sensors/faults.hpp"

namespace conisim {

/// How a run ended. success: the UGV reached its goal (random_goal driver) with the UAV never
/// nearer than sim.collision_clearance_m to anything; completed: the full duration ran and there
/// was no goal to reach; timeout: the goal was not reached in time; collision / ugv_collision: the
/// UAV sphere came within the clearance of an obstacle / the UGV body; ground_contact: the sphere
/// touched z = 0; diverged: non-finite state or the UAV too far from the UGV; no_ugv_goal: the
/// map had no free, reachable goal for the UGV; landing_failed: touched the deck off the pad, too
/// fast or tilted; tracking_failed: a success but for the tracking RMSE, when
/// sim.success_tracking_rmse_below_m asks for one; crashed: the trial's process died of a signal
/// (a plugin's segfault, say), recorded by the campaign that watched it (docs/extending.md);
/// planner_failed: a plan failed (PlanStatus::failed) and planner.on_failure is end_trial. The landing and navigation
/// tasks succeed by completing (touchdown on the pad, the goal reached) rather than by the UGV's arrival.
enum class TrialOutcome {
  completed,
  diverged,
  success,
  timeout,
  collision,
  ugv_collision,
  ground_contact,
  no_ugv_goal,
  landing_failed,
  tracking_failed,
  crashed,
  planner_failed
};
inline constexpr EnumLabel<TrialOutcome> kTrialOutcomeLabels[] = {{TrialOutcome::completed, "completed"},
                                                                  {TrialOutcome::diverged, "diverged"},
                                                                  {TrialOutcome::success, "success"},
                                                                  {TrialOutcome::timeout, "timeout"},
                                                                  {TrialOutcome::collision, "collision"},
                                                                  {TrialOutcome::ugv_collision, "ugv_collision"},
                                                                  {TrialOutcome::ground_contact, "ground_contact"},
                                                                  {TrialOutcome::no_ugv_goal, "no_ugv_goal"},
                                                                  {TrialOutcome::landing_failed, "landing_failed"},
                                                                  {TrialOutcome::tracking_failed, "tracking_failed"},
                                                                  {TrialOutcome::crashed, "crashed"},
                                                                  {TrialOutcome::planner_failed, "planner_failed"}};
inline std::span<const EnumLabel<TrialOutcome>> enum_labels(TrialOutcome) { return kTrialOutcomeLabels; }

/// How a trial's end reads for an agent (python/conisim/env.py, Gymnasium's terminated and
/// truncated): success and failure end the task by its own rules (terminated); truncated stops
/// it for time, or for want of a task (no UGV goal). Declared once, here: the Python module
/// exports it (conisim._conisim.OUTCOME_CLASSES).
enum class OutcomeClass { success, failure, truncated };
inline constexpr EnumLabel<OutcomeClass> kOutcomeClassLabels[] = {
    {OutcomeClass::success, "success"}, {OutcomeClass::failure, "failure"}, {OutcomeClass::truncated, "truncated"}};
inline std::span<const EnumLabel<OutcomeClass>> enum_labels(OutcomeClass) { return kOutcomeClassLabels; }
constexpr OutcomeClass outcome_class(TrialOutcome o) {
  switch (o) {
    case TrialOutcome::success:
      return OutcomeClass::success;
    case TrialOutcome::completed:
    case TrialOutcome::timeout:
    case TrialOutcome::no_ugv_goal:
      return OutcomeClass::truncated;
    case TrialOutcome::diverged:
    case TrialOutcome::collision:
    case TrialOutcome::ugv_collision:
    case TrialOutcome::ground_contact:
    case TrialOutcome::landing_failed:
    case TrialOutcome::tracking_failed:
    case TrialOutcome::crashed:
    case TrialOutcome::planner_failed:
      return OutcomeClass::failure;
  }
  return OutcomeClass::failure;
}

/// Where a declared metric goes. run: metric_values() only (`conisim run --json`, run files);
/// record: campaign records only (campaign.h5 /trials/NAME and the journal); both: both.
enum class MetricUse { run, record, both };
/// How a metric is measured: deterministic for a seed, or a wall-clock time (the only values
/// that differ between two runs of one trial, with the record's wall_time_s).
enum class MetricClock { simulated, wall };
/// A count (an integer; the journal reads it strictly as one) or a real number.
enum class MetricType { real, count };

/// One declared metric.
struct MetricInfo {
  const char* name;         // with its unit suffix, as files and JSON name it: min_clearance_m
  const char* unit;         // "m", "s", "ms", "-"
  const char* description;  // campaign.h5 stores it with the column
  MetricUse use = MetricUse::both;
  MetricType type = MetricType::real;
  MetricClock clock = MetricClock::simulated;
  bool in_run() const { return use != MetricUse::record; }
  bool in_record() const { return use != MetricUse::run; }
};

/// Per-trial metrics. Times are wall clock, everything else is deterministic for a seed.
struct TrialMetrics {
  double min_clearance_m = std::numeric_limits<double>::infinity();  // UAV sphere to obstacles (m)
  double min_clearance_time_s = 0.0;
  Eigen::Vector3d min_clearance_p_W = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());  // where (m)
  int min_clearance_obstacle = -1;
  double min_ugv_clearance_m = std::numeric_limits<double>::infinity();  // UAV sphere to the UGV body (m)
  double tracking_rmse_m = 0.0;               // true relative position vs the task's goal, at control ticks (m)
  double uav_path_m = 0.0, ugv_path_m = 0.0;  // distance travelled in W (m)
  double planner_median_ms = 0.0, planner_p99_ms = 0.0;  // planner wall time per control tick (0: none ran)
  double control_median_ms = 0.0, control_p99_ms = 0.0;  // controller wall time per control tick
  std::int64_t control_ticks = 0;
  std::int64_t controller_failures = 0;  // control ticks answered by a fallback
  double lidar_points_per_frame = 0.0;   // mean points the stack received per frame (after its filters)
  std::int64_t lidar_frames = 0;
  double ugv_goal_distance_m = std::numeric_limits<double>::quiet_NaN();  // start to goal (random_goal)
  double ugv_planned_path_m = std::numeric_limits<double>::quiet_NaN();   // A* path length (random_goal)
  FaultCounts faults;                                                     // what the `faults` section injected
  std::int64_t rejected_points = 0;  // non-finite LiDAR points the perception dropped
  std::int64_t rejected_imu = 0;     // non-finite IMU samples replaced by the last good one
  double min_centre_clearance_m = std::numeric_limits<double>::infinity();  // UAV centre to obstacles (m)
  /// The run's collision rule as a distance of the UAV's centre: a collision when the centre came
  /// nearer (sim.collision_clearance_m, plus the sphere's radius with the sphere reference) (m).
  double collision_threshold_centre_m = 0.0;
  // Diagnostics: why a trial failed (docs/campaign.md, "Failure causes").
  std::int64_t diagnosed = 1;          // 1: the diagnostics below were recorded (0 in older files)
  double ugv_at_v_max_frac = 0.0;      // physics steps with the UGV's |v| >= 90 % of v_max (-)
  double ugv_at_omega_max_frac = 0.0;  // physics steps with the UGV's |omega| >= 90 % of omega_max (-)
  // At the minimum clearance, along the clearance's gradient n at the UAV's centre (away from the
  // obstacle): the obstacle's velocity in N toward the UAV, and the UAV's velocity in N away from
  // it; the clearance's rate in W is their difference (away - closing). NaN: no obstacle.
  double min_clearance_closing_speed_mps = std::numeric_limits<double>::quiet_NaN();
  double min_clearance_away_speed_mps = std::numeric_limits<double>::quiet_NaN();
  std::int64_t min_clearance_planner_status = -1;  // PlanStatus of the latest plan then (-1: none)
  /// The UAV's sphere placed at the planner's next reference point (its first point, 0.1 s ahead,
  /// placed with N's pose then): its clearance (m), and the UAV's distance from that point (m).
  double min_clearance_reference_clearance_m = std::numeric_limits<double>::quiet_NaN();
  double min_clearance_reference_offset_m = std::numeric_limits<double>::quiet_NaN();
  /// The latest plan's whole horizon against the obstacles where they were then (N's pose frozen
  /// at the minimum: a single-frame planner's own view): the UAV sphere's least clearance (m).
  double min_clearance_plan_clearance_m = std::numeric_limits<double>::quiet_NaN();
  std::int64_t min_clearance_saturated_inputs = 0;  // applied inputs at a bound at the latest control tick
  double nmpc_saturated_frac = 0.0;                 // control ticks with an applied input at a bound (-)
  double reference_in_collision_frac = 0.0;      // control ticks whose next reference point breaks the collision rule
  double tracking_rmse_after_transient_m = 0.0;  // tracking RMSE after sim.tracking_transient_s (m)
  // Every plan and control failure, by kind (docs/extending.md, "A method that fails").
  std::int64_t planner_calls = 0;          // control ticks the planner ran
  std::int64_t planner_failed = 0;         // plans with PlanStatus::failed (threw, unusable output)
  std::int64_t planner_invalid_input = 0;  // plans with PlanStatus::invalid_input (non-finite state or goal)
  std::int64_t planner_late = 0;           // plans slower than uav_controller.budget_s (0: no budget)
  std::int64_t controller_failed = 0;      // control ticks with ControlStatus::failed (no command: hover)

  /// The declaration: a(info, value) for every metric, in a fixed order. metric_values() keeps the
  /// order of the run metrics, campaign records the order of the record metrics. A new metric is
  /// appended at the end: run files keep their order, and old journals and campaign files read a
  /// new record metric as zero.
  template <class A> void visit(A&& a) const {
    using U = MetricUse;
    constexpr auto count = MetricType::count, real = MetricType::real;
    constexpr auto wall = MetricClock::wall;
    const auto n = [](std::int64_t v) { return static_cast<double>(v); };
    a({"min_clearance_m", "m", "minimum clearance of the UAV sphere"}, min_clearance_m);
    a({"min_clearance_time_s", "s", "when the minimum clearance was reached", U::run}, min_clearance_time_s);
    a({"min_clearance_x_m", "m", "where the minimum clearance was reached (W, x)", U::run}, min_clearance_p_W.x());
    a({"min_clearance_y_m", "m", "where the minimum clearance was reached (W, y)", U::run}, min_clearance_p_W.y());
    a({"min_clearance_z_m", "m", "where the minimum clearance was reached (W, z)", U::run}, min_clearance_p_W.z());
    a({"min_clearance_obstacle", "-", "obstacle of the minimum clearance (-1: none)", U::run, count},
      static_cast<double>(min_clearance_obstacle));
    a({"min_ugv_clearance_m", "m", "minimum clearance of the UAV sphere to the UGV body", U::run}, min_ugv_clearance_m);
    a({"tracking_rmse_m", "m", "RMSE to the task goal"}, tracking_rmse_m);
    a({"uav_path_m", "m", "UAV path length in W"}, uav_path_m);
    a({"ugv_path_m", "m", "UGV path length in W"}, ugv_path_m);
    a({"ugv_goal_distance_m", "m", "UGV start to goal (random_goal; NaN: none)", U::run}, ugv_goal_distance_m);
    a({"ugv_planned_path_m", "m", "UGV A* path length (random_goal; NaN: none)", U::run}, ugv_planned_path_m);
    a({"planner_median_ms", "ms", "planner wall time per tick, median", U::both, real, wall}, planner_median_ms);
    a({"planner_p99_ms", "ms", "planner wall time per tick, p99", U::both, real, wall}, planner_p99_ms);
    a({"control_median_ms", "ms", "NMPC wall time per tick, median", U::both, real, wall}, control_median_ms);
    a({"control_p99_ms", "ms", "NMPC wall time per tick, p99", U::both, real, wall}, control_p99_ms);
    a({"control_ticks", "-", "control ticks", U::run, count}, n(control_ticks));
    a({"controller_failures", "-", "ticks answered by a fallback", U::both, count}, n(controller_failures));
    a({"lidar_frames", "-", "LiDAR frames the stack received", U::run, count}, n(lidar_frames));
    a({"lidar_points_per_frame", "-", "mean points per frame the stack received", U::run}, lidar_points_per_frame);
    a({"faults_injected", "-", "faults injected by the scenario's `faults` section", U::both, count},
      n(faults.total()));
    a({"faults_nonfinite_points", "-", "non-finite LiDAR points injected", U::run, count}, n(faults.nonfinite_points));
    a({"faults_empty_frames", "-", "empty or blacked-out LiDAR frames injected", U::run, count},
      n(faults.empty_frames + faults.blackout_frames));
    a({"faults_nonfinite_imu", "-", "non-finite IMU samples injected", U::run, count}, n(faults.nonfinite_imu));
    a({"faults_imu_spikes", "-", "IMU spikes injected", U::run, count}, n(faults.imu_spikes));
    a({"faults_odometry_dropouts", "-", "UGV odometry samples dropped", U::run, count}, n(faults.odometry_dropouts));
    a({"faults_odometry_spikes", "-", "UGV odometry spikes injected", U::run, count}, n(faults.odometry_spikes));
    a({"rejected_points", "-", "non-finite LiDAR points the perception dropped", U::run, count}, n(rejected_points));
    a({"rejected_imu", "-", "non-finite IMU samples replaced by the last good one", U::run, count}, n(rejected_imu));
    a({"inputs_rejected", "-", "non-finite LiDAR points and IMU samples the stack's guards caught", U::record, count},
      n(rejected_points + rejected_imu));
    a({"min_centre_clearance_m", "m", "minimum distance of the UAV's centre to an obstacle"}, min_centre_clearance_m);
    a({"collision_threshold_centre_m", "m",
       "the run's collision rule: the UAV's centre nearer than this to an obstacle (sim.collision_reference)"},
      collision_threshold_centre_m);
    a({"diagnosed", "-", "1: the failure diagnostics below were recorded (0: a file older than them)", U::record,
       count},
      n(diagnosed));
    a({"ugv_at_v_max_frac", "-", "fraction of the time the UGV drove at >= 90 % of v_max"}, ugv_at_v_max_frac);
    a({"ugv_at_omega_max_frac", "-", "fraction of the time the UGV turned at >= 90 % of omega_max"},
      ugv_at_omega_max_frac);
    a({"min_clearance_closing_speed_mps", "m/s",
       "at the minimum clearance: the obstacle's velocity in N toward the UAV (NaN: none)"},
      min_clearance_closing_speed_mps);
    a({"min_clearance_away_speed_mps", "m/s",
       "at the minimum clearance: the UAV's velocity in N away from the obstacle (NaN: none)"},
      min_clearance_away_speed_mps);
    a({"min_clearance_planner_status", "-",
       "at the minimum clearance: the latest plan's PlanStatus (0 ok, 1 unmodulated, 2 invalid_input, 3 "
       "emergency_stop; -1 none)",
       U::both, count},
      n(min_clearance_planner_status));
    a({"min_clearance_reference_clearance_m", "m",
       "at the minimum clearance: the UAV sphere's clearance at the planner's next reference point"},
      min_clearance_reference_clearance_m);
    a({"min_clearance_reference_offset_m", "m",
       "at the minimum clearance: the UAV's distance from the planner's next reference point"},
      min_clearance_reference_offset_m);
    a({"min_clearance_plan_clearance_m", "m",
       "at the minimum clearance: the UAV sphere's least clearance along the latest plan, obstacles frozen in N"},
      min_clearance_plan_clearance_m);
    a({"min_clearance_saturated_inputs", "-", "at the minimum clearance: applied inputs at a bound (0-4)", U::both,
       count},
      n(min_clearance_saturated_inputs));
    a({"nmpc_saturated_frac", "-", "fraction of control ticks with an applied input at a bound"}, nmpc_saturated_frac);
    a({"reference_in_collision_frac", "-",
       "fraction of control ticks whose next reference point breaks the run's collision rule"},
      reference_in_collision_frac);
    a({"tracking_rmse_after_transient_m", "m", "RMSE to the task goal after sim.tracking_transient_s"},
      tracking_rmse_after_transient_m);
    a({"planner_calls", "-", "control ticks the planner ran", U::both, count}, n(planner_calls));
    a({"planner_failed", "-", "plans that failed (PlanStatus failed: threw, or an unusable plan)", U::both, count},
      n(planner_failed));
    a({"planner_invalid_input", "-", "plans refused for a non-finite state or goal (PlanStatus invalid_input)", U::both,
       count},
      n(planner_invalid_input));
    a({"planner_late", "-", "plans slower than uav_controller.budget_s (0 without a budget)", U::both, count, wall},
      n(planner_late));
    a({"controller_failed", "-", "control ticks without a command (ControlStatus failed: hover sent)", U::both, count},
      n(controller_failed));
  }
};

/// Every declared metric, in declaration order (TrialMetrics::visit).
const std::vector<MetricInfo>& metric_infos();
/// The record metrics (use record or both), in declaration order: campaign records keep these.
const std::vector<MetricInfo>& record_metric_infos();
/// The record metrics' values of `m`, in record_metric_infos() order.
std::vector<double> record_metric_values(const TrialMetrics& m);

/// The run metrics as (name with unit suffix, value) pairs, in a fixed order: what `conisim run
/// --json` prints and run files store (/metrics/values).
std::vector<std::pair<std::string, double>> metric_values(const TrialMetrics& m);

}  // namespace conisim
