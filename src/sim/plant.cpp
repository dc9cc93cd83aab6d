#include "conisim/sim/plant.hpp"

#include <chrono>
#include <cmath>

#include "conisim/math/rotation.hpp"

namespace conisim {

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

World make_world(const Scenario& sc) {
  Rng map_rng(sc.sim.seed, "map");
  return build_world(sc.world, map_rng);
}
}  // namespace

Plant::Plant(const Scenario& scenario)
    : ugv_params_(scenario.ugv),
      gravity_mps2_(scenario.sim.gravity_mps2),
      uav_radius_m_(scenario.uav.collision_radius_m),
      ugv_open_loop_(scenario.ugv_driver.open_loop),
      world_(std::make_unique<const World>(make_world(scenario))),
      clearance_query_(std::make_unique<ClearanceQuery>(*world_)),
      T_BS_(scenario.lidar.T_BS()),
      uav_model_(scenario.uav, scenario.sim.gravity_mps2),
      ugv_model_(scenario.ugv),
      imu_(scenario.ugv.imu, Rng(scenario.sim.seed, "imu_noise")),
      odometry_(scenario.ugv.odometry, Rng(scenario.sim.seed, "odometry_noise")),
      faults_(scenario.faults, Rng(scenario.sim.seed, "faults")),
      estimator_(scenario.estimate, Rng(scenario.sim.seed, "estimate_noise")) {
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
  uav0_p_W_ = uav_.p_WB_W;
  ugv0_ = ugv_;
  if (scenario.lidar.enabled) {
    pattern_ = std::make_shared<const ScanPattern>(ScanPattern::build(scenario.lidar.pattern));
    tracer_ = make_ray_tracer(*world_, scenario.lidar.backend, scenario.lidar.grid_cell_m);
    lidar_ = std::make_unique<LidarSensor>(scenario.lidar, pattern_, *tracer_, Rng(scenario.sim.seed, "lidar_noise"));
    moving_.push_back(MovingObstacle::box(0.5 * ugv_params_.body_size_m));
    for (const MovingPrimitive& m : world_->moving())
      moving_.push_back(MovingObstacle::cylinder(m.at_zero.radius, m.at_zero.half_height, m.at_zero.obstacle));
  }
  update_clearance();
  if (scenario.ugv_driver.type == UgvDriverType::random_goal)
    driver_ = std::make_unique<RandomGoalDriver>(scenario.ugv_driver.random_goal, scenario.ugv, *world_, ugv_,
                                                 Rng(scenario.sim.seed, "ugv_goal"));
}

Pose Plant::sensor_pose_W() const {
  Pose s;
  s.p = uav_.p_WB_W + uav_.q_WB * T_BS_.translation();
  s.q = uav_.q_WB * Eigen::Quaterniond(T_BS_.linear());
  return s;
}

void Plant::place_moving(const UgvState& a, const UgvState& b, double t0, double t1) {
  MovingObstacle& box = moving_[0];
  const Eigen::Vector3d c_N = ugv_box_centre_N();
  for (auto [state, pose] : {std::pair{&a, &box.start}, std::pair{&b, &box.end}}) {
    const FrameKinematics k = ugv_model_.kinematics(*state, ugv_cmd_);
    pose->q = k.q_WN;
    pose->p = k.p_WN_W + k.q_WN * c_N;
  }
  const auto moving = world_->moving();
  for (std::size_t i = 0; i < moving.size(); ++i) {
    moving_[i + 1].start.p = moving[i].at(t0).centre;
    moving_[i + 1].end.p = moving[i].at(t1).centre;
  }
}

void Plant::update_clearance() {
  clearance_ = clearance_query_->sphere(uav_.p_WB_W, uav_radius_m_);
  for (const MovingPrimitive& m : world_->moving()) {
    const double d = signed_distance(m.at(t_), uav_.p_WB_W) - uav_radius_m_;
    if (d < clearance_.distance_m) clearance_ = {d, m.at_zero.obstacle};
  }
  // The UGV body is a moving obstacle too: exact box distance in N.
  const FrameKinematics k = ugv_kinematics();
  const Primitive body = Primitive::box(ugv_box_centre_N(), 0.5 * ugv_params_.body_size_m, 0.0, -4);
  ugv_clearance_ = signed_distance(body, k.q_WN.conjugate() * (uav_.p_WB_W - k.p_WN_W)) - uav_radius_m_;
}

Eigen::Matrix<double, 9, 1> Plant::true_noninertial() const {
  return conisim::true_noninertial(ugv_kinematics(), gravity_mps2_);
}

Eigen::Vector4d Plant::achieved_input() const {
  const double T = uav_model_.collective_thrust(uav_.rotor_speed);
  return {T, uav_.omega_B.x(), uav_.omega_B.y(), uav_.omega_B.z()};
}

void Plant::drive_ugv(double t) {
  if (driver_) {
    ugv_cmd_ = driver_->command(ugv_);
  } else {
    double row[2];
    ugv_open_loop_.eval(t, row, 2);
    ugv_cmd_ = {row[0], row[1]};
  }
  const FrameKinematics k = ugv_kinematics();
  const Clock::time_point tc = timed_ ? Clock::now() : Clock::time_point{};
  ugv_in_collision_ =
      clearance_query_->box_collides(ugv_params_.body_size_m, k.p_WN_W + k.q_WN * ugv_box_centre_N(), k.q_WN);
  if (timed_) times_.clearance_s += seconds_since(tc);
}

void Plant::sample_imu(double t) { imu_.sample(t, true_noninertial()); }

void Plant::sample_odometry(double t) { odometry_.sample(t, ugv_.v_mps, ugv_.omega_radps); }

SensorData Plant::sense(double t) {
  SensorData d;
  d.t_s = t;
  d.x_hat = estimator_.estimate(true_relative());
  d.n_hat = imu_.last();
  faults_.imu(&d.n_hat);
  const UgvOdometry& odom = odometry_.delivered(t);
  if (odom.valid && odom.seq != odometry_seen_) {  // a sample not seen before: through the injector once
    odometry_seen_ = odom.seq;
    UgvOdometry o = odom;
    if (faults_.odometry(&o)) odometry_sent_ = o;
  }
  d.odom = odometry_sent_;
  if (lidar_ && lidar_->frames_completed() != scans_delivered_) {
    d.scan = &faults_.frame(lidar_->last_scan());
    scans_delivered_ = lidar_->frames_completed();
  }
  d.scan_seq = scans_delivered_;
  return d;
}

void Plant::update_rate_loop(double dt) {
  rotor_cmd_ = rate_loop_.update(uav_model_, u_cmd_.thrust_mps2, u_cmd_.omega_B, uav_.omega_B, dt);
}

bool Plant::step(double t0, double t1, double h) {
  // With component timing on, three clock reads per tick split RK4 steps, LiDAR and clearance;
  // off (the default) the 1 kHz loop reads no clock (kvm-clock's vDSO read costs ~80 ns here).
  const Clock::time_point c0 = timed_ ? Clock::now() : Clock::time_point{};
  const Pose s0 = sensor_pose_W();
  ugv0_ = ugv_;
  uav0_p_W_ = uav_.p_WB_W;
  uav_model_.step(uav_, rotor_cmd_, h);
  ugv_model_.step(ugv_, ugv_cmd_, h);
  const Clock::time_point c1 = timed_ ? Clock::now() : c0;
  times_.physics_s += std::chrono::duration<double>(c1 - c0).count();
  t_ = t1;
  if (lidar_) {
    place_moving(ugv0_, ugv_, t0, t1);
    lidar_->cast(t0, t1, s0, sensor_pose_W(), moving_);
  }
  const Clock::time_point c2 = timed_ ? Clock::now() : c1;
  times_.lidar_s += std::chrono::duration<double>(c2 - c1).count();
  if (!(uav_.pack().allFinite() && ugv_.pack().allFinite())) return false;
  update_clearance();
  if (timed_) times_.clearance_s += seconds_since(c2);
  return true;
}

}  // namespace conisim
