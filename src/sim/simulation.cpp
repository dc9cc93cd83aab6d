#include "conisim/sim/simulation.hpp"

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
  if (scenario.lidar.enabled) {
    pattern_ = std::make_shared<const ScanPattern>(ScanPattern::build(scenario.lidar.pattern));
    tracer_ = make_ray_tracer(world_, scenario.lidar.backend, scenario.lidar.grid_cell_m);
    lidar_ = std::make_unique<LidarSensor>(scenario.lidar, pattern_, *tracer_, Rng(scenario.sim.seed, "lidar_noise"));
  }
  update_clearance();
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
  }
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
    double row[2];
    scenario_.ugv_driver.open_loop.eval(t, row, 2);
    ugv_cmd_ = {row[0], row[1]};
    const FrameKinematics k = ugv_kinematics();
    ugv_in_collision_ = clearance_->box_collides(scenario_.ugv.body_size_m, k.p_WN_W + k.q_WN * ugv_box_centre_N(scenario_.ugv), k.q_WN);
  }
  if (tick_ % plan_.imu == 0) imu_.sample(t, true_noninertial());
  if (tick_ % plan_.control == 0) {
    obs_.t_s = t;
    obs_.x_hat = estimator_.estimate(true_relative());
    obs_.n_hat = imu_.last();
    assembler_.push_estimate(t, obs_.x_hat);
    if (lidar_ && lidar_->frames_completed() != obs_.frame_seq) {
      assembler_.assemble(lidar_->last_frame(), &obs_.points_N);
      obs_.points_time_s = lidar_->last_frame().t_end;
      obs_.frame_seq = lidar_->frames_completed();
    }
    const NmpcParams& mpc = scenario_.uav_controller.mpc;
    if (planner_) {
      // LiDAR points, estimate and N in, a reference in N out; the goal is the task's, now.
      PlannerInput in;
      in.observation = &obs_;
      in.goal_N = task_sample(scenario_.task, t).p_N;
      in.gravity_mps2 = scenario_.sim.gravity_mps2;
      in.budget_s = scenario_.uav_controller.budget_s;
      const auto w0 = std::chrono::steady_clock::now();
      plan_summary_ = planner_->plan(in, &ref_);
      plan_time_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    } else {
      task_reference(scenario_.task, t, obs_.n_hat, scenario_.planner.coni_oa.theta_low_deg, mpc.horizon, mpc.dt_s, &ref_);
    }
    if (controller_->compute(obs_, ref_, scenario_.uav_controller.budget_s, &u_cmd_) != ControlStatus::ok) ++controller_failures_;
  }
  if (tick_ % plan_.rate_loop == 0)
    rotor_cmd_ = rate_loop_.update(uav_model_, u_cmd_.thrust_mps2, u_cmd_.omega_B, uav_.omega_B,
                                   static_cast<double>(plan_.rate_loop) * plan_.h);
}

void Simulation::step_physics() {
  if (ended_) return;
  const double t0 = time();
  const Pose s0 = sensor_pose_W();
  const UgvState ugv0 = ugv_;
  uav_model_.step(uav_, rotor_cmd_, plan_.h);
  ugv_model_.step(ugv_, ugv_cmd_, plan_.h);
  ++tick_;
  events_done_ = false;
  if (lidar_) {
    const MovingBox box = ugv_box_between(ugv0, ugv_);
    lidar_->cast(t0, time(), s0, sensor_pose_W(), &box);
  }

  const bool finite = uav_.pack().allFinite() && ugv_.pack().allFinite();
  if (!finite) return end(TrialOutcome::diverged, "non-finite state");
  update_clearance();
  const double dist = true_relative().p_NB_N.norm();
  if (dist > scenario_.sim.max_relative_distance_m)
    return end(TrialOutcome::diverged, "UAV " + format_number(dist) + " m from the UGV (limit " +
                                           format_number(scenario_.sim.max_relative_distance_m) + " m)");
  if (tick_ >= plan_.total) end(TrialOutcome::completed, "ran the full duration");
}

bool Simulation::advance() {
  if (ended_) return false;
  run_events();
  step_physics();
  return !ended_;
}

}  // namespace conisim
