#include "conisim/sim/simulation.hpp"

#include <algorithm>
#include <cmath>

namespace conisim {

TickPlan TickPlan::from(const SimOptions& sim, const QuadrotorParams& uav, const UgvParams& ugv) {
  auto div = [&](double rate) { return std::max<std::int64_t>(1, std::llround(sim.physics_rate_hz / rate)); };
  TickPlan p;
  p.h = 1.0 / sim.physics_rate_hz;
  p.control = div(sim.control_rate_hz);
  p.ugv_control = div(sim.ugv_control_rate_hz);
  p.rate_loop = div(uav.rate_loop.rate_hz);
  p.imu = div(ugv.imu.rate_hz);
  p.odometry = div(ugv.odometry.rate_hz);
  p.record = div(sim.record_rate_hz);
  p.latency = std::llround(sim.control_latency_s * sim.physics_rate_hz);
  p.total = std::llround(sim.duration_s * sim.physics_rate_hz);
  return p;
}

UavStackConfig uav_stack_config(const Scenario& sc) {
  UavStackConfig c;
  c.perception = sc.perception;
  c.T_BS = sc.lidar.T_BS();
  const Eigen::Vector3d box_centre_N(0.0, 0.0, -0.5 * sc.ugv.body_size_m.z());  // below the deck top, N's origin
  c.ugv_box_min_N = box_centre_N - 0.5 * sc.ugv.body_size_m;
  c.ugv_box_max_N = box_centre_N + 0.5 * sc.ugv.body_size_m;
  c.planner = sc.planner;
  c.controller = sc.uav_controller;
  c.task = sc.task;
  c.gravity_mps2 = sc.sim.gravity_mps2;
  return c;
}

Simulation::Simulation(const Scenario& scenario)
    : scenario_(scenario),
      plan_(TickPlan::from(scenario.sim, scenario.uav, scenario.ugv)),
      plant_(scenario),
      stack_(uav_stack_config(scenario)),
      monitor_(scenario, plan_, plant_) {}

ComponentTimes Simulation::component_times() const {
  const PlantTimes& p = plant_.times();
  const StackTimes& s = stack_.times();
  return {p.physics_s, p.lidar_s, p.clearance_s, s.perception_s, s.planner_s, s.control_s};
}

void Simulation::run_events() {
  if (events_done_ || monitor_.ended()) return;
  events_done_ = true;
  const double t = time();
  if (tick_ % plan_.ugv_control == 0) plant_.drive_ugv(t);
  if (tick_ % plan_.imu == 0) plant_.sample_imu(t);
  if (tick_ % plan_.odometry == 0) plant_.sample_odometry(t);
  if (tick_ % plan_.control == 0) {
    pending_.emplace_back(tick_ + plan_.latency, stack_.step(plant_.sense(t)));
    monitor_.on_control_tick(t, plant_, stack_);
  }
  while (!pending_.empty() && pending_.front().first <= tick_) {  // commands whose latency has passed
    plant_.actuate(pending_.front().second);
    pending_.pop_front();
  }
  if (tick_ % plan_.rate_loop == 0) plant_.update_rate_loop(static_cast<double>(plan_.rate_loop) * plan_.h);
}

void Simulation::step_physics() {
  if (monitor_.ended()) return;
  const double t0 = time();
  const bool finite = plant_.step(t0, static_cast<double>(tick_ + 1) * plan_.h, plan_.h);
  ++tick_;
  events_done_ = false;
  monitor_.on_physics_step(tick_, time(), finite, plant_);
}

bool Simulation::advance() {
  if (monitor_.ended()) return false;
  run_events();
  step_physics();
  return !monitor_.ended();
}

}  // namespace conisim
