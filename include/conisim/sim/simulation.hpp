#pragma once
// One trial: the plant (truth side), the UAV stack and the trial monitor, scheduled on integer
// ticks at their rates (physics 1 kHz, UGV driver, IMU, control 100 Hz, body-rate loop; the LiDAR
// fires inside each physics step). Simulated time is tick / physics_rate_hz and never reads the
// wall clock. Recording is the caller's (sim/run.hpp).
#include <cstdint>
#include <deque>
#include <utility>

#include "conisim/config/scenario.hpp"
#include "conisim/sim/plant.hpp"
#include "conisim/sim/tick_plan.hpp"
#include "conisim/sim/trial_metrics.hpp"
#include "conisim/sim/trial_monitor.hpp"
#include "conisim/stack/uav_stack.hpp"

namespace conisim {

/// Wall time spent per component of the loop (s), accumulated over the run (steady clock: three
/// reads per physics tick when Simulation::time_components is on, two per timed event). The rate
/// loop, IMU, estimate and end checks (a few hundred ns per tick) are in none of them.
struct ComponentTimes {
  double physics_s = 0.0;     // both robots' RK4 steps
  double lidar_s = 0.0;       // ray casting
  double clearance_s = 0.0;   // FCL clearance and the UGV body checks
  double perception_s = 0.0;  // frame assembly into points in N
  double planner_s = 0.0;
  double control_s = 0.0;  // the controller (NMPC)
};

/// The UAV stack's configuration from a scenario: its own sections and what a UAV knows of its
/// hardware (the LiDAR mount, the UGV's body box in N), nothing of the world.
UavStackConfig uav_stack_config(const Scenario& scenario);

class Simulation {
 public:
  explicit Simulation(const Scenario& scenario);

  /// Runs the events due at the current tick, then one physics step. Returns false, with the
  /// outcome set, once the trial has ended.
  bool advance();
  /// Events of the current tick without stepping (called by advance; exposed for recording).
  void run_events();
  void step_physics();

  std::int64_t tick() const { return tick_; }
  double time() const { return static_cast<double>(tick_) * plan_.h; }
  const TickPlan& plan() const { return plan_; }
  const Scenario& scenario() const { return scenario_; }
  Plant& plant() { return plant_; }
  const Plant& plant() const { return plant_; }
  const UavStack& stack() const { return stack_; }
  const TrialMonitor& monitor() const { return monitor_; }

  bool ended() const { return monitor_.ended(); }
  TrialOutcome outcome() const { return monitor_.outcome(); }
  const std::string& outcome_message() const { return monitor_.outcome_message(); }
  double outcome_time() const { return monitor_.outcome_time(); }
  TrialMetrics metrics() const { return monitor_.metrics(plant_, stack_); }
  /// Wall time per component; physics, LiDAR and clearance are only timed after
  /// time_components(true) (benchmarks), so a plain run reads no clock at 1 kHz.
  ComponentTimes component_times() const;
  void time_components(bool on) { plant_.time_components(on); }

 private:
  Scenario scenario_;
  TickPlan plan_;
  Plant plant_;
  UavStack stack_;
  TrialMonitor monitor_;
  std::deque<std::pair<std::int64_t, ControlInput>> pending_;  // commands waiting out the latency (apply tick, command)
  std::int64_t tick_ = 0;
  bool events_done_ = false;
};

}  // namespace conisim
