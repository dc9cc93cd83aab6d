#include "conisim/sim/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "conisim/math/rotation.hpp"

namespace conisim {

TickPlan TickPlan::from(const SimOptions& sim, const QuadrotorParams& uav, const UgvParams& ugv) {
  auto div = [&](double rate) { return std::max<std::int64_t>(1, std::llround(sim.physics_rate_hz / rate)); };
  TickPlan p;
  p.h = 1.0 / sim.physics_rate_hz;
  p.control = div(sim.control_rate_hz);
  p.ugv_control = div(sim.ugv_control_rate_hz);
  p.rate_loop = div(uav.rate_loop.rate_hz);
  p.imu = div(ugv.imu.rate_hz);
  p.record = div(sim.record_rate_hz);
  p.latency = std::llround(sim.control_latency_s * sim.physics_rate_hz);
  p.total = std::llround(sim.duration_s * sim.physics_rate_hz);
  return p;
}

namespace {
World make_world(const Scenario& sc) {
  Rng map_rng(sc.sim.seed, "map");
  return build_world(sc.world, map_rng);
}
/// The UGV body box in N: below the deck top (N's origin), centred in x-y.
Eigen::Vector3d ugv_box_centre_N(const UgvParams& p) { return {0.0, 0.0, -0.5 * p.body_size_m.z()}; }
}  // namespace

Simulation::Simulation(const Scenario& scenario)
    : scenario_(scenario),
      plan_(TickPlan::from(scenario.sim, scenario.uav, scenario.ugv)),
      world_(make_world(scenario)),
      clearance_(std::make_unique<ClearanceQuery>(world_)),
      assembler_(scenario.perception, scenario.lidar.T_BS(), ugv_box_centre_N(scenario.ugv) - 0.5 * scenario.ugv.body_size_m,
                 ugv_box_centre_N(scenario.ugv) + 0.5 * scenario.ugv.body_size_m),
      T_BS_(scenario.lidar.T_BS()),
      uav_model_(scenario.uav, scenario.sim.gravity_mps2),
      ugv_model_(scenario.ugv),
      imu_(scenario.ugv.imu, Rng(scenario.sim.seed, "imu_noise")),
      faults_(scenario.faults, Rng(scenario.sim.seed, "faults")),
      estimator_(scenario.estimate, Rng(scenario.sim.seed, "estimate_noise")),
      controller_(make_controller(scenario.uav_controller, scenario.sim.gravity_mps2)) {
  // The open-loop controller ignores references; a planner is only worth running for the NMPC.
  if (scenario.planner.type != PlannerType::none && scenario.uav_controller.type == ControllerType::mpc)
    planner_ = make_planner(scenario.planner);
  const InitialState& init = scenario.initial;
  ugv_.x_m = init.ugv_xy_W_m.x();
  ugv_.y_m = init.ugv_xy_W_m.y();
  ugv_.yaw_rad = deg2rad(init.ugv_yaw_deg);
  ugv_.v_mps = init.ugv_speed_mps;
  ugv_.omega_radps = init.ugv_yaw_rate_radps;

  RelativeState rel;
  rel.p_NB_N = init.uav_p_NB_N;
  rel.v_NB_N = init.uav_v_NB_N;
  rel.q_NB = quat_from_rpy(deg2rad(init.uav_rpy_NB_deg.x()), deg2rad(init.uav_rpy_NB_deg.y()),
                           deg2rad(init.uav_rpy_NB_deg.z()));
  const FrameKinematics k = ugv_model_.kinematics(ugv_, ugv_cmd_);
  uav_ = uav_model_.hover_state(Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());
  world_from_relative(rel, k, &uav_.p_WB_W, &uav_.v_WB_W, &uav_.q_WB);
  if (!init.uav_rotors_at_hover) uav_.rotor_speed.setZero();
  rotor_cmd_ = uav_.rotor_speed;
  rate_loop_.reset(uav_.omega_B);
  last_good_imu_(2) = scenario.sim.gravity_mps2;  // at rest: the specific force is +g along z
  if (scenario.lidar.enabled) {
    pattern_ = std::make_shared<const ScanPattern>(ScanPattern::build(scenario.lidar.pattern));
    tracer_ = make_ray_tracer(world_, scenario.lidar.backend, scenario.lidar.grid_cell_m);
    lidar_ = std::make_unique<LidarSensor>(scenario.lidar, pattern_, *tracer_, Rng(scenario.sim.seed, "lidar_noise"));
  }
  update_clearance();
  const std::size_t control_ticks = static_cast<std::size_t>(plan_.total / plan_.control + 1);
  plan_ms_.reserve(control_ticks);
  control_ms_.reserve(control_ticks);
  if (scenario.ugv_driver.type == UgvDriverType::random_goal) {
    driver_ = std::make_unique<RandomGoalDriver>(scenario.ugv_driver.random_goal, scenario.ugv, world_, ugv_,
                                                 Rng(scenario.sim.seed, "ugv_goal"));
    if (driver_->status() == UgvDriverStatus::no_goal) end(TrialOutcome::no_ugv_goal, driver_->message());
  }
}

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

void median_p99(std::vector<double> v, double* median, double* p99) {
  if (v.empty()) return;
  std::sort(v.begin(), v.end());
  *median = v[v.size() / 2];
  *p99 = v[std::min(v.size() - 1, static_cast<std::size_t>(0.99 * static_cast<double>(v.size())))];
}
}  // namespace

TrialMetrics Simulation::metrics() const {
  TrialMetrics m;
  m.min_clearance_m = clearance_min_.distance_m;
  m.min_clearance_time_s = clearance_min_time_;
  m.min_clearance_p_W = clearance_min_p_W_;
  m.min_clearance_obstacle = clearance_min_.obstacle;
  m.min_ugv_clearance_m = ugv_clearance_min_;
  m.control_ticks = static_cast<std::int64_t>(control_ms_.size());
  m.tracking_rmse_m = m.control_ticks ? std::sqrt(track_se_ / static_cast<double>(m.control_ticks)) : 0.0;
  m.uav_path_m = uav_path_;
  m.ugv_path_m = ugv_path_;
  median_p99(plan_ms_, &m.planner_median_ms, &m.planner_p99_ms);
  median_p99(control_ms_, &m.control_median_ms, &m.control_p99_ms);
  m.controller_failures = controller_failures_;
  m.lidar_frames = frames_seen_;
  m.lidar_points_per_frame = frames_seen_ ? points_sum_ / static_cast<double>(frames_seen_) : 0.0;
  m.faults = faults_.counts();
  m.rejected_points = assembler_.nonfinite_points();
  m.rejected_imu = rejected_imu_;
  if (driver_ && driver_->status() != UgvDriverStatus::no_goal) {
    m.ugv_goal_distance_m = (driver_->goal_W() - Eigen::Vector2d(scenario_.initial.ugv_xy_W_m)).norm();
    m.ugv_planned_path_m = driver_->path_length_m();
  }
  return m;
}

Pose Simulation::sensor_pose_W() const {
  Pose s;
  s.p = uav_.p_WB_W + uav_.q_WB * T_BS_.translation();
  s.q = uav_.q_WB * Eigen::Quaterniond(T_BS_.linear());
  return s;
}

MovingBox Simulation::ugv_box_between(const UgvState& a, const UgvState& b) const {
  MovingBox box;
  box.half_extents = 0.5 * scenario_.ugv.body_size_m;
  const Eigen::Vector3d c_N = ugv_box_centre_N(scenario_.ugv);
  for (auto [state, pose] : {std::pair{&a, &box.start}, std::pair{&b, &box.end}}) {
    const FrameKinematics k = ugv_model_.kinematics(*state, ugv_cmd_);
    pose->q = k.q_WN;
    pose->p = k.p_WN_W + k.q_WN * c_N;
  }
  return box;
}

void Simulation::update_clearance() {
  clearance_now_ = clearance_->sphere(uav_.p_WB_W, scenario_.uav.collision_radius_m);
  // The UGV body is a moving obstacle too: exact box distance in N.
  const FrameKinematics k = ugv_kinematics();
  const Primitive body = Primitive::box(ugv_box_centre_N(scenario_.ugv), 0.5 * scenario_.ugv.body_size_m, 0.0, -4);
  ugv_clearance_ = signed_distance(body, k.q_WN.conjugate() * (uav_.p_WB_W - k.p_WN_W)) - scenario_.uav.collision_radius_m;
  if (clearance_now_.distance_m < clearance_min_.distance_m || tick_ == 0) {
    clearance_min_ = clearance_now_;
    clearance_min_time_ = time();
    clearance_min_p_W_ = uav_.p_WB_W;
  }
  ugv_clearance_min_ = std::min(ugv_clearance_min_, ugv_clearance_);
}

Eigen::Matrix<double, 9, 1> Simulation::true_noninertial() const {
  return conisim::true_noninertial(ugv_kinematics(), scenario_.sim.gravity_mps2);
}

Eigen::Vector4d Simulation::achieved_input() const {
  const double T = uav_model_.collective_thrust(uav_.rotor_speed);
  return {T, uav_.omega_B.x(), uav_.omega_B.y(), uav_.omega_B.z()};
}

void Simulation::end(TrialOutcome outcome, const std::string& message) {
  ended_ = true;
  outcome_ = outcome;
  outcome_message_ = message;
  outcome_time_ = time();
}

void Simulation::run_events() {
  if (events_done_ || ended_) return;
  events_done_ = true;
  const double t = time();
  if (tick_ % plan_.ugv_control == 0) {
    if (driver_) {
      ugv_cmd_ = driver_->command(ugv_);
    } else {
      double row[2];
      scenario_.ugv_driver.open_loop.eval(t, row, 2);
      ugv_cmd_ = {row[0], row[1]};
    }
    const FrameKinematics k = ugv_kinematics();
    const Clock::time_point tc = time_components_ ? Clock::now() : Clock::time_point{};
    ugv_in_collision_ = clearance_->box_collides(scenario_.ugv.body_size_m, k.p_WN_W + k.q_WN * ugv_box_centre_N(scenario_.ugv), k.q_WN);
    if (time_components_) times_.clearance_s += seconds_since(tc);
  }
  if (tick_ % plan_.imu == 0) imu_.sample(t, true_noninertial());
  if (tick_ % plan_.control == 0) {
    obs_.t_s = t;
    obs_.x_hat = estimator_.estimate(true_relative());
    obs_.n_hat = imu_.last();
    faults_.imu(&obs_.n_hat);
    // A non-finite sample (a faulty driver) never reaches the planner or the NMPC: the stack
    // keeps the last good one, as a driver watchdog would, and the trial counts it.
    if (obs_.n_hat.allFinite()) last_good_imu_ = obs_.n_hat;
    else obs_.n_hat = last_good_imu_, ++rejected_imu_;
    assembler_.push_estimate(t, obs_.x_hat);
    if (lidar_ && lidar_->frames_completed() != obs_.frame_seq) {
      const Clock::time_point tp = Clock::now();
      assembler_.assemble(faults_.frame(lidar_->last_frame()), &obs_.points_N);
      times_.perception_s += seconds_since(tp);
      obs_.points_time_s = lidar_->last_frame().t_end;
      obs_.frame_seq = lidar_->frames_completed();
      ++frames_seen_;
      points_sum_ += static_cast<double>(obs_.points_N.size());
    }
    const NmpcParams& mpc = scenario_.uav_controller.mpc;
    if (planner_) {
      // LiDAR points, estimate and N in, a reference in N out; the goal is the task's, now.
      PlannerInput in;
      in.observation = &obs_;
      const TaskSample goal = task_sample(scenario_.task, t);
      in.goal_N = goal.p_N;
      in.goal_v_N = goal.v_N;
      const ReferenceParams grid = scenario_.planner.output();
      task_reference(scenario_.task, t, obs_.n_hat, grid.theta_low_deg, grid.horizon, grid.dt_s, &task_ref_);
      in.task_N = task_ref_.points;
      in.gravity_mps2 = scenario_.sim.gravity_mps2;
      in.budget_s = scenario_.uav_controller.budget_s;
      const auto w0 = std::chrono::steady_clock::now();
      plan_summary_ = planner_->plan(in, &ref_);
      plan_time_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
      times_.planner_s += plan_time_s_;
      plan_ms_.push_back(plan_time_s_ * 1e3);
    } else if (scenario_.uav_controller.type != ControllerType::open_loop) {  // open loop ignores references
      task_reference(scenario_.task, t, obs_.n_hat, scenario_.planner.coni_oa.theta_low_deg, mpc.horizon, mpc.dt_s, &ref_);
    }
    ControlInput u;
    if (controller_->compute(obs_, ref_, scenario_.uav_controller.budget_s, &u) != ControlStatus::ok) ++controller_failures_;
    pending_.emplace_back(tick_ + plan_.latency, u);
    control_ms_.push_back(controller_->report().compute_time_s * 1e3);
    times_.control_s += controller_->report().compute_time_s;
    track_se_ += (true_relative().p_NB_N - task_sample(scenario_.task, t).p_N).squaredNorm();
  }
  while (!pending_.empty() && pending_.front().first <= tick_) {  // commands whose latency has passed
    u_cmd_ = pending_.front().second;
    pending_.pop_front();
  }
  if (tick_ % plan_.rate_loop == 0)
    rotor_cmd_ = rate_loop_.update(uav_model_, u_cmd_.thrust_mps2, u_cmd_.omega_B, uav_.omega_B,
                                   static_cast<double>(plan_.rate_loop) * plan_.h);
}

void Simulation::step_physics() {
  if (ended_) return;
  // With component timing on, three clock reads per tick split RK4 steps, LiDAR and clearance;
  // off (the default) the 1 kHz loop reads no clock (kvm-clock's vDSO read costs ~80 ns here).
  const bool timed = time_components_;
  const Clock::time_point c0 = timed ? Clock::now() : Clock::time_point{};
  const double t0 = time();
  const Pose s0 = sensor_pose_W();
  const UgvState ugv0 = ugv_;
  const Eigen::Vector3d uav0 = uav_.p_WB_W;
  uav_model_.step(uav_, rotor_cmd_, plan_.h);
  ugv_model_.step(ugv_, ugv_cmd_, plan_.h);
  ++tick_;
  events_done_ = false;
  uav_path_ += (uav_.p_WB_W - uav0).norm();
  const double ugv_dx = ugv_.x_m - ugv0.x_m, ugv_dy = ugv_.y_m - ugv0.y_m;
  ugv_path_ += std::sqrt(ugv_dx * ugv_dx + ugv_dy * ugv_dy);
  const Clock::time_point c1 = timed ? Clock::now() : c0;
  times_.physics_s += std::chrono::duration<double>(c1 - c0).count();
  if (lidar_) {
    const MovingBox box = ugv_box_between(ugv0, ugv_);
    lidar_->cast(t0, time(), s0, sensor_pose_W(), &box);
  }
  const Clock::time_point c2 = timed ? Clock::now() : c1;
  times_.lidar_s += std::chrono::duration<double>(c2 - c1).count();

  const bool finite = uav_.pack().allFinite() && ugv_.pack().allFinite();
  if (!finite) return end(TrialOutcome::diverged, "non-finite state");
  update_clearance();
  if (timed) times_.clearance_s += seconds_since(c2);
  const RelativeState rel = true_relative();
  const double dist = rel.p_NB_N.norm();
  if (dist > scenario_.sim.max_relative_distance_m)
    return end(TrialOutcome::diverged, "UAV " + format_number(dist) + " m from the UGV (limit " +
                                           format_number(scenario_.sim.max_relative_distance_m) + " m)");
  const SimOptions& so = scenario_.sim;
  auto at = [](const Eigen::Vector3d& p) {
    return "(" + format_number(p.x()) + ", " + format_number(p.y()) + ", " + format_number(p.z()) + ") m in W";
  };
  if (so.end_on_contact && clearance_now_.distance_m < so.collision_clearance_m)
    return end(TrialOutcome::collision, "UAV sphere " + format_number(clearance_now_.distance_m) + " m from obstacle " +
                                            std::to_string(clearance_now_.obstacle) + " at " + at(uav_.p_WB_W) + " (limit " +
                                            format_number(so.collision_clearance_m) + " m)");
  const TaskParams& task = scenario_.task;
  const double radius = scenario_.uav.collision_radius_m;
  // Landing: above the deck's footprint the deck is the target, not an obstacle; the touchdown
  // (the sphere reaching the deck plane) ends the trial either way.
  const Eigen::Vector2d half_deck = 0.5 * scenario_.ugv.body_size_m.head<2>();
  const bool over_deck = task.type == TaskType::directional_landing && std::abs(rel.p_NB_N.x()) <= half_deck.x() &&
                         std::abs(rel.p_NB_N.y()) <= half_deck.y() && rel.p_NB_N.z() > -radius;
  if (so.end_on_contact && !over_deck && ugv_clearance_ < so.collision_clearance_m)
    return end(TrialOutcome::ugv_collision, "UAV sphere " + format_number(ugv_clearance_) + " m from the UGV body at " +
                                                at(uav_.p_WB_W) + " (limit " + format_number(so.collision_clearance_m) + " m)");
  if (so.end_on_contact && uav_.p_WB_W.z() <= radius)
    return end(TrialOutcome::ground_contact, "UAV sphere touched the ground at " + at(uav_.p_WB_W));
  if (over_deck && rel.p_NB_N.z() - radius <= 0.0) {
    const double off = rel.p_NB_N.head<2>().norm(), speed = rel.v_NB_N.norm();
    const double tilt = rad2deg(std::acos(std::clamp((rel.q_NB * Eigen::Vector3d::UnitZ()).z(), -1.0, 1.0)));
    const std::string what = "touchdown " + format_number(off) + " m from the pad centre at " + format_number(speed) +
                             " m/s, tilted " + format_number(tilt) + " deg";
    if (off <= task.pad_tolerance_m && speed <= task.max_touchdown_speed_mps && tilt <= task.max_touchdown_tilt_deg)
      return end(TrialOutcome::success, what);
    return end(TrialOutcome::landing_failed, what + " (limits " + format_number(task.pad_tolerance_m) + " m, " +
                                                 format_number(task.max_touchdown_speed_mps) + " m/s, " +
                                                 format_number(task.max_touchdown_tilt_deg) + " deg)");
  }
  if (task.type == TaskType::navigation && (rel.p_NB_N - task.point_N).norm() < task.goal_tolerance_m)
    return end(TrialOutcome::success, "reached the goal (" + format_number(task.point_N.x()) + ", " +
                                          format_number(task.point_N.y()) + ", " + format_number(task.point_N.z()) + ") m in N");
  const bool task_ends_trial = task.type == TaskType::directional_landing || task.type == TaskType::navigation;
  if (driver_ && !task_ends_trial && driver_->status() == UgvDriverStatus::reached)
    return end(TrialOutcome::success, "the UGV reached its goal (" + format_number(driver_->goal_W().x()) + ", " +
                                          format_number(driver_->goal_W().y()) + ") m");
  if (tick_ >= plan_.total) {
    const bool has_goal = driver_ || task_ends_trial;
    end(has_goal ? TrialOutcome::timeout : TrialOutcome::completed,
        has_goal ? "the task was not completed after " + format_number(so.duration_s) + " s" : "ran the full duration");
  }
}

bool Simulation::advance() {
  if (ended_) return false;
  run_events();
  step_physics();
  return !ended_;
}

}  // namespace conisim
