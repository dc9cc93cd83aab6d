#pragma once
// Judges a trial from the truth side: each task's end rules (collision, UGV collision, ground
// contact, touchdown, goal, the UGV's arrival, timeout, divergence) and the metric accumulators.
// It reads the plant and the stack; it changes neither.
#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "conisim/config/scenario.hpp"
#include "conisim/sim/plant.hpp"
#include "conisim/sim/tick_plan.hpp"
#include "conisim/sim/trial_metrics.hpp"
#include "conisim/stack/uav_stack.hpp"
#include "conisim/world/clearance.hpp"

namespace conisim {

class TrialMonitor {
 public:
  /// `plan.total`: physics ticks in the run (the timeout). Starts from the plant's initial state;
  /// a map without a goal for the UGV ends the trial at once (no_ugv_goal).
  TrialMonitor(const Scenario& scenario, const TickPlan& plan, const Plant& plant);

  /// After each control tick, at time t (s): compute times, controller failures, LiDAR frames and
  /// the tracking error of the true relative position against the task's goal.
  void on_control_tick(double t, const Plant& plant, const UavStack& stack);
  /// After each physics step, at tick `tick` and time t (s): path lengths, clearances, end rules.
  /// `finite`: what Plant::step returned.
  void on_physics_step(std::int64_t tick, double t, bool finite, const Plant& plant);

  bool ended() const { return ended_; }
  TrialOutcome outcome() const { return outcome_; }
  const std::string& outcome_message() const { return outcome_message_; }
  double outcome_time() const { return outcome_time_; }
  /// The minimum clearance of the UAV's collision sphere so far, and when it occurred (s).
  const Clearance& min_clearance() const { return clearance_min_; }
  double min_clearance_time() const { return clearance_min_time_; }
  /// Metrics so far (medians and percentiles computed on the call).
  TrialMetrics metrics(const Plant& plant, const UavStack& stack) const;

 private:
  void end(TrialOutcome outcome, const std::string& message, double t);
  double tracking_rmse() const;  // so far (m)
  double collision_threshold_centre_m() const;
  void update_minima(std::int64_t tick, double t, const Plant& plant);
  void diagnose_minimum(TrialMetrics* m) const;

  /// What the truth side and the stack were doing when the minimum clearance was reached: the
  /// failure diagnostics of the record (TrialMetrics, "at the minimum clearance").
  struct MinimumSnapshot {
    Eigen::Vector3d p_WB_W = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());  // (m)
    Eigen::Vector3d v_WB_W = Eigen::Vector3d::Zero();                                              // (m/s)
    FrameKinematics ugv{};
    int plan_status = -1;                   // PlanStatus of the latest plan (-1: none yet)
    int saturated_inputs = 0;               // of the latest control tick
    std::vector<Eigen::Vector3d> plan_p_N;  // the latest plan's points, in N (m); the first: the next reference point
  };
  /// The latest control tick's view, copied into the snapshot when a new minimum is reached.
  struct ControlTickView {
    int plan_status = -1;
    int saturated_inputs = 0;
    std::vector<Eigen::Vector3d> plan_p_N;  // the reference's points, in N (m); empty: none
  };

  SimOptions sim_;
  TaskParams task_;
  UgvParams ugv_;
  double uav_radius_m_;
  Eigen::Vector2d ugv_start_xy_W_;
  std::int64_t total_ticks_;
  // Accumulators.
  Clearance clearance_min_;
  double clearance_min_time_ = 0.0;
  Eigen::Vector3d clearance_min_p_W_ = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  double ugv_clearance_min_ = std::numeric_limits<double>::infinity();
  double track_se_ = 0.0, uav_path_ = 0.0, ugv_path_ = 0.0, points_sum_ = 0.0;
  std::int64_t frames_seen_ = 0, controller_failures_ = 0;
  std::int64_t planner_calls_ = 0, planner_failed_ = 0, planner_invalid_input_ = 0, planner_late_ = 0;
  std::int64_t controller_failed_ = 0;
  std::vector<double> plan_ms_, control_ms_;
  double tracking_transient_s_;
  double budget_s_ = 0.0;  // uav_controller.budget_s: a plan slower than this is late (0: none)
  double track_se_after_transient_ = 0.0;
  std::int64_t ticks_after_transient_ = 0;
  std::int64_t physics_steps_ = 0, ugv_at_v_max_ = 0, ugv_at_omega_max_ = 0;
  std::int64_t saturated_ticks_ = 0, reference_ticks_ = 0, reference_in_collision_ticks_ = 0;
  ControlTickView tick_view_;
  MinimumSnapshot at_min_;
  /// Its own query over the plant's world, for the reference's clearance and the gradient at the
  /// minimum: the plant's query is left alone. Mutable: a query object only keeps FCL's scratch.
  mutable std::unique_ptr<ClearanceQuery> reference_query_;
  const World* world_;  // the plant's, to tell moving obstacles (which the static query leaves out)
  // The end.
  bool ended_ = false;
  TrialOutcome outcome_ = TrialOutcome::completed;
  std::string outcome_message_;
  double outcome_time_ = 0.0;
};

}  // namespace conisim
