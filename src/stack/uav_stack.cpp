#include "conisim/stack/uav_stack.hpp"

#include <chrono>

#include "conisim/mpc/mpc_controller.hpp"

namespace conisim {

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// The grid the task's trajectory is sampled on: the planner's output grid; for `none`, whose
/// reference is that trajectory itself, the controller's horizon.
ReferenceParams task_grid(const UavStackConfig& c) {
  const ReferenceParams out = c.planner.output();
  if (!c.planner.entry().traits.task_passthrough) return out;
  return {c.controller.mpc.horizon, c.controller.mpc.dt_s, out.theta_low_deg};
}
}  // namespace

UavStack::UavStack(const UavStackConfig& config)
    : config_(config),
      assembler_(config.perception, config.T_BS, config.ugv_box_min_N, config.ugv_box_max_N),
      planner_(make_planner(config.planner)),
      controller_(make_controller(config.controller, config.gravity_mps2)),
      task_grid_(task_grid(config)) {
  last_good_imu_(2) = config.gravity_mps2;  // at rest: the specific force is +g along z
}

ControlInput UavStack::step(const SensorData& in) {
  const double t = in.t_s;
  tick_ = {};
  obs_.t_s = t;
  obs_.x_hat = in.x_hat;
  // A non-finite sample (a faulty driver) never reaches the planner or the NMPC: the stack keeps
  // the last good one, as a driver watchdog would, and the trial counts it.
  obs_.n_hat = in.n_hat;
  if (obs_.n_hat.allFinite())
    last_good_imu_ = obs_.n_hat;
  else
    obs_.n_hat = last_good_imu_, ++rejected_imu_;
  obs_.odom = in.odom;
  assembler_.push_estimate(t, obs_.x_hat);
  if (in.scan) {
    const Clock::time_point tp = Clock::now();
    assembler_.assemble(*in.scan, &obs_.points_N);
    times_.perception_s += seconds_since(tp);
    obs_.points_time_s = in.scan->t_end;
    obs_.frame_seq = in.scan_seq;
    tick_.new_frame = true;
  }
  // A controller that ignores references (open loop) gets none, and no planner runs for it.
  if (controller_->tracks_reference()) {
    // LiDAR points, estimate and N in, a reference in N out; the goal is the task's, now.
    PlannerInput pin;
    pin.observation = &obs_;
    const TaskSample goal = task_sample(config_.task, t);
    pin.goal_N = goal.p_N;
    pin.goal_v_N = goal.v_N;
    task_reference(config_.task, t, obs_.n_hat, task_grid_.theta_low_deg, task_grid_.horizon, task_grid_.dt_s,
                   &task_ref_);
    pin.task_N = task_ref_.points;
    pin.task_dt_s = task_grid_.dt_s;
    pin.gravity_mps2 = config_.gravity_mps2;
    pin.budget_s = config_.controller.budget_s;
    const Clock::time_point w0 = Clock::now();
    plan_summary_ = planner_->plan(pin, &ref_);
    tick_.plan_time_s = seconds_since(w0);
    tick_.planned = true;
    tick_.plan_status = plan_summary_.status;
    // A failed plan is never flown as if it were one (planner.on_failure; the monitor counts it
    // and, for end_trial, ends the trial after this tick's command).
    if (plan_summary_.status == PlanStatus::failed) {
      if (config_.planner.on_failure == PlanFailurePolicy::last_plan && have_last_good_) {
        ref_.dt_s = last_good_.dt_s;
        ref_.points.assign(last_good_.points.begin(), last_good_.points.end());
      } else {
        ref_.dt_s = task_grid_.dt_s;
        ref_.points.assign(task_ref_.points.begin(), task_ref_.points.end());
      }
    } else if (config_.planner.on_failure == PlanFailurePolicy::last_plan) {
      last_good_.dt_s = ref_.dt_s;
      last_good_.points.assign(ref_.points.begin(), ref_.points.end());  // storage reused after the first
      have_last_good_ = true;
    }
    times_.planner_s += tick_.plan_time_s;
  }
  ControlInput u;
  tick_.control = controller_->compute(obs_, ref_, config_.controller.budget_s, &u);
  times_.control_s += controller_->report().compute_time_s;
  return u;
}

}  // namespace conisim
