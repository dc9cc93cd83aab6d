#include "conisim/sim/trial_monitor.hpp"

#include <algorithm>
#include <cmath>

#include "conisim/math/rotation.hpp"
#include "conisim/math/stats.hpp"

namespace conisim {

namespace {
constexpr std::size_t kMaxPlanPoints = 256;  // reference points kept for the diagnostics
/// Nearest-rank median and p99 (math/stats.hpp); both stay 0 when nothing ran.
void median_p99(const std::vector<double>& v, double* median, double* p99) {
  if (v.empty()) return;
  *median = percentile(v, 0.5);
  *p99 = percentile(v, 0.99);
}
}  // namespace

TrialMonitor::TrialMonitor(const Scenario& scenario, const TickPlan& plan, const Plant& plant)
    : sim_(scenario.sim),
      task_(scenario.task),
      ugv_(scenario.ugv),
      uav_radius_m_(scenario.uav.collision_radius_m),
      ugv_start_xy_W_(scenario.initial.ugv_xy_W_m),
      total_ticks_(plan.total),
      tracking_transient_s_(scenario.sim.tracking_transient_s),
      budget_s_(scenario.uav_controller.budget_s),
      reference_query_(std::make_unique<ClearanceQuery>(plant.world())),
      world_(&plant.world()) {
  // Room for any planner's horizon: the copies below then never allocate.
  tick_view_.plan_p_N.reserve(kMaxPlanPoints);
  at_min_.plan_p_N.reserve(kMaxPlanPoints);
  update_minima(0, 0.0, plant);
  const std::size_t control_ticks = static_cast<std::size_t>(plan.total / plan.control + 1);
  plan_ms_.reserve(control_ticks);
  control_ms_.reserve(control_ticks);
  const RandomGoalDriver* driver = plant.ugv_driver();
  if (driver && driver->status() == UgvDriverStatus::no_goal) end(TrialOutcome::no_ugv_goal, driver->message(), 0.0);
}

void TrialMonitor::end(TrialOutcome outcome, const std::string& message, double t) {
  ended_ = true;
  outcome_ = outcome;
  outcome_message_ = message;
  outcome_time_ = t;
  const double rmse_limit = sim_.success_tracking_rmse_below_m;
  if (outcome == TrialOutcome::success && rmse_limit > 0.0) {
    const double rmse = tracking_rmse();
    if (!(rmse < rmse_limit)) {
      outcome_ = TrialOutcome::tracking_failed;
      outcome_message_ = message + ", but the tracking RMSE was " + format_number(rmse) + " m (limit " +
                         format_number(rmse_limit) + " m, sim.success_tracking_rmse_below_m)";
    }
  }
}

double TrialMonitor::tracking_rmse() const {
  return control_ms_.empty() ? 0.0 : std::sqrt(track_se_ / static_cast<double>(control_ms_.size()));
}

double TrialMonitor::collision_threshold_centre_m() const {
  return sim_.collision_clearance_m + (sim_.collision_reference == CollisionReference::sphere ? uav_radius_m_ : 0.0);
}

void TrialMonitor::update_minima(std::int64_t tick, double t, const Plant& plant) {
  if (plant.clearance().distance_m < clearance_min_.distance_m || tick == 0) {
    clearance_min_ = plant.clearance();
    clearance_min_time_ = t;
    clearance_min_p_W_ = plant.uav().p_WB_W;
    at_min_.p_WB_W = plant.uav().p_WB_W;
    at_min_.v_WB_W = plant.uav().v_WB_W;
    at_min_.ugv = plant.ugv_kinematics();
    at_min_.plan_status = tick_view_.plan_status;
    at_min_.saturated_inputs = tick_view_.saturated_inputs;
    // Copied only (no allocation, no query): the clearances are computed once, in metrics().
    at_min_.plan_p_N.assign(tick_view_.plan_p_N.begin(), tick_view_.plan_p_N.end());
  }
  ++physics_steps_;
  ugv_at_v_max_ += std::abs(plant.ugv().v_mps) >= 0.9 * ugv_.v_max_mps;
  ugv_at_omega_max_ += std::abs(plant.ugv().omega_radps) >= 0.9 * ugv_.omega_max_radps;
  ugv_clearance_min_ = std::min(ugv_clearance_min_, plant.ugv_clearance());
}

void TrialMonitor::on_control_tick(double t, const Plant& plant, const UavStack& stack) {
  const StackTick& k = stack.last_tick();
  if (k.new_frame) {
    ++frames_seen_;
    points_sum_ += static_cast<double>(stack.observation().points_N.size());
  }
  if (k.planned) {
    plan_ms_.push_back(k.plan_time_s * 1e3);
    ++planner_calls_;
    planner_failed_ += k.plan_status == PlanStatus::failed;
    planner_invalid_input_ += k.plan_status == PlanStatus::invalid_input;
    planner_late_ += budget_s_ > 0.0 && k.plan_time_s > budget_s_;
  }
  if (k.control != ControlStatus::ok) ++controller_failures_;
  controller_failed_ += k.control == ControlStatus::failed;
  if (k.planned && k.plan_status == PlanStatus::failed && stack.on_failure() == PlanFailurePolicy::end_trial && !ended_)
    end(TrialOutcome::planner_failed,
        "the planner failed (planner.on_failure end_trial): " + stack.plan_summary().message, t);
  const ControlReport& report = stack.controller().report();
  control_ms_.push_back(report.compute_time_s * 1e3);
  const double se = (plant.true_relative().p_NB_N - task_sample(task_, t).p_N).squaredNorm();
  track_se_ += se;
  if (t >= tracking_transient_s_) track_se_after_transient_ += se, ++ticks_after_transient_;
  // What the stack asks for now, for the failure diagnostics.
  if (k.planned) tick_view_.plan_status = static_cast<int>(stack.plan_summary().status);
  tick_view_.saturated_inputs = report.saturated_inputs;
  saturated_ticks_ += report.saturated_inputs > 0;
  const ReferenceTrajectory& ref = stack.reference();
  tick_view_.plan_p_N.clear();
  for (std::size_t i = 0; i < std::min(ref.points.size(), kMaxPlanPoints); ++i)
    tick_view_.plan_p_N.push_back(ref.points[i].p_NB_N);
  if (!tick_view_.plan_p_N.empty()) {
    const FrameKinematics n = plant.ugv_kinematics();
    const Eigen::Vector3d p_ref_W = n.p_WN_W + n.q_WN * tick_view_.plan_p_N.front();
    const double centre = reference_query_->sphere(p_ref_W, uav_radius_m_).distance_m + uav_radius_m_;
    ++reference_ticks_;
    reference_in_collision_ticks_ += centre < collision_threshold_centre_m();
  }
}

void TrialMonitor::diagnose_minimum(TrialMetrics* m) const {
  const auto frac = [](std::int64_t k, std::int64_t n) {
    return n ? static_cast<double>(k) / static_cast<double>(n) : 0.0;
  };
  m->ugv_at_v_max_frac = frac(ugv_at_v_max_, physics_steps_);
  m->ugv_at_omega_max_frac = frac(ugv_at_omega_max_, physics_steps_);
  m->nmpc_saturated_frac = frac(saturated_ticks_, static_cast<std::int64_t>(control_ms_.size()));
  m->reference_in_collision_frac = frac(reference_in_collision_ticks_, reference_ticks_);
  m->tracking_rmse_after_transient_m =
      ticks_after_transient_ ? std::sqrt(track_se_after_transient_ / static_cast<double>(ticks_after_transient_)) : 0.0;
  m->min_clearance_planner_status = at_min_.plan_status;
  m->min_clearance_saturated_inputs = at_min_.saturated_inputs;
  // The plan against the obstacles where they were then (N's pose frozen): what a single-frame
  // planner sees. Its first point is the next reference point; its minimum over the horizon says
  // whether the plan itself led into collision.
  if (!at_min_.plan_p_N.empty()) {
    const FrameKinematics& n = at_min_.ugv;
    double plan_min = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < at_min_.plan_p_N.size(); ++i) {
      const Eigen::Vector3d p_W = n.p_WN_W + n.q_WN * at_min_.plan_p_N[i];
      const double d = reference_query_->sphere(p_W, uav_radius_m_).distance_m;
      if (i == 0) {
        m->min_clearance_reference_clearance_m = d;
        m->min_clearance_reference_offset_m = (p_W - at_min_.p_WB_W).norm();
      }
      plan_min = std::min(plan_min, d);
    }
    m->min_clearance_plan_clearance_m = plan_min;
  }
  if (!std::isfinite(clearance_min_.distance_m) || !at_min_.p_WB_W.allFinite()) return;
  // The gradient below is the static world's: a minimum at a moving obstacle keeps NaN speeds.
  if (world_->is_moving(clearance_min_.obstacle)) return;
  // The clearance's gradient at the UAV's centre, by central differences (h = 1 mm; the world is
  // static in W, so the stored position gives the same field as at the time).
  const double h = 1e-3;
  Eigen::Vector3d g;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d e = Eigen::Vector3d::Unit(i) * h;
    g[i] = (reference_query_->sphere(at_min_.p_WB_W + e, uav_radius_m_).distance_m -
            reference_query_->sphere(at_min_.p_WB_W - e, uav_radius_m_).distance_m) /
           (2.0 * h);
  }
  if (!(g.norm() > 0.0)) return;
  const Eigen::Vector3d n_W = g.normalized();
  const FrameKinematics& n = at_min_.ugv;
  const Eigen::Vector3d omega_W = n.q_WN * n.omega_N;
  // The obstacle's nearest point and the UAV, each moving relative to N (expressed in W).
  const Eigen::Vector3d p_obstacle_W = at_min_.p_WB_W - (clearance_min_.distance_m + uav_radius_m_) * n_W;
  const Eigen::Vector3d v_obstacle_in_N_W = -(n.v_WN_W + omega_W.cross(p_obstacle_W - n.p_WN_W));
  const Eigen::Vector3d v_uav_in_N_W = at_min_.v_WB_W - n.v_WN_W - omega_W.cross(at_min_.p_WB_W - n.p_WN_W);
  m->min_clearance_closing_speed_mps = v_obstacle_in_N_W.dot(n_W);
  m->min_clearance_away_speed_mps = v_uav_in_N_W.dot(n_W);
}

void TrialMonitor::on_physics_step(std::int64_t tick, double t, bool finite, const Plant& plant) {
  const QuadrotorState& uav = plant.uav();
  uav_path_ += (uav.p_WB_W - plant.previous_uav_p_W()).norm();
  const double ugv_dx = plant.ugv().x_m - plant.previous_ugv().x_m, ugv_dy = plant.ugv().y_m - plant.previous_ugv().y_m;
  ugv_path_ += std::sqrt(ugv_dx * ugv_dx + ugv_dy * ugv_dy);
  if (!finite) return end(TrialOutcome::diverged, "non-finite state", t);
  update_minima(tick, t, plant);
  const RelativeState rel = plant.true_relative();
  const double dist = rel.p_NB_N.norm();
  if (dist > sim_.max_relative_distance_m)
    return end(
        TrialOutcome::diverged,
        "UAV " + format_number(dist) + " m from the UGV (limit " + format_number(sim_.max_relative_distance_m) + " m)",
        t);
  const SimOptions& so = sim_;
  auto at = [](const Eigen::Vector3d& p) {
    return "(" + format_number(p.x()) + ", " + format_number(p.y()) + ", " + format_number(p.z()) + ") m in W";
  };
  const Clearance& clearance = plant.clearance();
  // The clearance is the sphere's (signed), so the centre's is it plus the radius, exactly.
  const bool from_centre = so.collision_reference == CollisionReference::centre;
  const double reference_clearance = clearance.distance_m + (from_centre ? uav_radius_m_ : 0.0);
  if (so.end_on_contact && reference_clearance < so.collision_clearance_m)
    return end(TrialOutcome::collision,
               std::string(from_centre ? "UAV centre " : "UAV sphere ") + format_number(reference_clearance) +
                   " m from obstacle " + std::to_string(clearance.obstacle) + " at " + at(uav.p_WB_W) + " (limit " +
                   format_number(so.collision_clearance_m) + " m)",
               t);
  const TaskParams& task = task_;
  const double radius = uav_radius_m_;
  // Landing: above the deck's footprint the deck is the target, not an obstacle; the touchdown
  // (the sphere reaching the deck plane) ends the trial either way.
  const Eigen::Vector2d half_deck = 0.5 * ugv_.body_size_m.head<2>();
  const bool over_deck = task.type == TaskType::directional_landing && std::abs(rel.p_NB_N.x()) <= half_deck.x() &&
                         std::abs(rel.p_NB_N.y()) <= half_deck.y() && rel.p_NB_N.z() > -radius;
  const double ugv_clearance = plant.ugv_clearance();
  if (so.end_on_contact && !over_deck && ugv_clearance < so.collision_clearance_m)
    return end(TrialOutcome::ugv_collision,
               "UAV sphere " + format_number(ugv_clearance) + " m from the UGV body at " + at(uav.p_WB_W) + " (limit " +
                   format_number(so.collision_clearance_m) + " m)",
               t);
  if (so.end_on_contact && uav.p_WB_W.z() <= radius)
    return end(TrialOutcome::ground_contact, "UAV sphere touched the ground at " + at(uav.p_WB_W), t);
  if (over_deck && rel.p_NB_N.z() - radius <= 0.0) {
    const double off = rel.p_NB_N.head<2>().norm(), speed = rel.v_NB_N.norm();
    const double tilt = rad2deg(std::acos(std::clamp((rel.q_NB * Eigen::Vector3d::UnitZ()).z(), -1.0, 1.0)));
    const std::string what = "touchdown " + format_number(off) + " m from the pad centre at " + format_number(speed) +
                             " m/s, tilted " + format_number(tilt) + " deg";
    if (off <= task.pad_tolerance_m && speed <= task.max_touchdown_speed_mps && tilt <= task.max_touchdown_tilt_deg)
      return end(TrialOutcome::success, what, t);
    return end(TrialOutcome::landing_failed,
               what + " (limits " + format_number(task.pad_tolerance_m) + " m, " +
                   format_number(task.max_touchdown_speed_mps) + " m/s, " + format_number(task.max_touchdown_tilt_deg) +
                   " deg)",
               t);
  }
  if (task.type == TaskType::navigation && (rel.p_NB_N - task.point_N).norm() < task.goal_tolerance_m)
    return end(TrialOutcome::success,
               "reached the goal (" + format_number(task.point_N.x()) + ", " + format_number(task.point_N.y()) + ", " +
                   format_number(task.point_N.z()) + ") m in N",
               t);
  const bool task_ends_trial = task.type == TaskType::directional_landing || task.type == TaskType::navigation;
  const RandomGoalDriver* driver = plant.ugv_driver();
  if (driver && !task_ends_trial && driver->status() == UgvDriverStatus::reached)
    return end(TrialOutcome::success,
               "the UGV reached its goal (" + format_number(driver->goal_W().x()) + ", " +
                   format_number(driver->goal_W().y()) + ") m",
               t);
  if (tick >= total_ticks_) {
    const bool has_goal = driver || task_ends_trial;
    end(has_goal ? TrialOutcome::timeout : TrialOutcome::completed,
        has_goal ? "the task was not completed after " + format_number(so.duration_s) + " s" : "ran the full duration",
        t);
  }
}

TrialMetrics TrialMonitor::metrics(const Plant& plant, const UavStack& stack) const {
  TrialMetrics m;
  m.min_clearance_m = clearance_min_.distance_m;
  m.min_clearance_time_s = clearance_min_time_;
  m.min_clearance_p_W = clearance_min_p_W_;
  m.min_clearance_obstacle = clearance_min_.obstacle;
  m.min_ugv_clearance_m = ugv_clearance_min_;
  m.control_ticks = static_cast<std::int64_t>(control_ms_.size());
  m.tracking_rmse_m = tracking_rmse();
  m.min_centre_clearance_m = clearance_min_.distance_m + uav_radius_m_;
  m.collision_threshold_centre_m = collision_threshold_centre_m();
  diagnose_minimum(&m);
  m.uav_path_m = uav_path_;
  m.ugv_path_m = ugv_path_;
  median_p99(plan_ms_, &m.planner_median_ms, &m.planner_p99_ms);
  median_p99(control_ms_, &m.control_median_ms, &m.control_p99_ms);
  m.controller_failures = controller_failures_;
  m.planner_calls = planner_calls_;
  m.planner_failed = planner_failed_;
  m.planner_invalid_input = planner_invalid_input_;
  m.planner_late = planner_late_;
  m.controller_failed = controller_failed_;
  m.lidar_frames = frames_seen_;
  m.lidar_points_per_frame = frames_seen_ ? points_sum_ / static_cast<double>(frames_seen_) : 0.0;
  m.faults = plant.fault_counts();
  m.rejected_points = stack.rejected_points();
  m.rejected_imu = stack.rejected_imu();
  const RandomGoalDriver* driver = plant.ugv_driver();
  if (driver && driver->status() != UgvDriverStatus::no_goal) {
    m.ugv_goal_distance_m = (driver->goal_W() - ugv_start_xy_W_).norm();
    m.ugv_planned_path_m = driver->path_length_m();
  }
  return m;
}

}  // namespace conisim
