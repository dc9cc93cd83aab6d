#pragma once
// One run of the two robots: the truth side (world-frame UAV and UGV, IMU, relative-state
// estimate) and the UAV stack wired together by an integer-tick scheduler. Simulated time is
// tick / physics_rate_hz and never reads the wall clock.
#include <cstdint>
#include <deque>
#include <memory>
#include <span>
#include <string>

#include "conisim/config/scenario.hpp"
#include "conisim/control/command_schedule.hpp"
#include "conisim/control/controller.hpp"
#include "conisim/dynamics/quadrotor.hpp"
#include "conisim/dynamics/relative.hpp"
#include "conisim/dynamics/ugv.hpp"
#include "conisim/mpc/mpc_controller.hpp"
#include "conisim/perception/frame_assembly.hpp"
#include "conisim/sensors/faults.hpp"
#include "conisim/sensors/lidar.hpp"
#include "conisim/sim/trial_metrics.hpp"
#include "conisim/sim/ugv_driver.hpp"
#include "conisim/world/clearance.hpp"
#include "conisim/world/world.hpp"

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
  double control_s = 0.0;     // the controller (NMPC)
};

/// Tick divisors of the scheduler (physics ticks per event).
struct TickPlan {
  std::int64_t control = 1, ugv_control = 1, rate_loop = 1, imu = 1, record = 1;
  std::int64_t latency = 0;  // physics ticks between a control tick and its command's use
  std::int64_t total = 0;  // physics ticks in the run
  double h = 1e-3;         // physics step (s)
  static TickPlan from(const SimOptions& sim, const QuadrotorParams& uav, const UgvParams& ugv);
};

class Simulation {
 public:
  explicit Simulation(const Scenario& scenario);

  /// Runs the events due at the current tick (UGV driver, IMU, UAV stack, rate loop), then one
  /// physics step. Returns false, with outcome() set, once the run has ended.
  bool advance();
  /// Events of the current tick without stepping (called by advance; exposed for recording).
  void run_events();
  void step_physics();

  std::int64_t tick() const { return tick_; }
  double time() const { return static_cast<double>(tick_) * plan_.h; }
  const TickPlan& plan() const { return plan_; }
  const Scenario& scenario() const { return scenario_; }

  // Truth side.
  const QuadrotorModel& uav_model() const { return uav_model_; }
  const UgvModel& ugv_model() const { return ugv_model_; }
  const QuadrotorState& uav() const { return uav_; }
  const UgvState& ugv() const { return ugv_; }
  const UgvCommand& ugv_command() const { return ugv_cmd_; }
  const World& world() const { return world_; }
  ClearanceQuery& clearance_query() { return *clearance_; }
  /// Clearance of the UAV's collision sphere at the current tick, and the minimum so far.
  const Clearance& clearance() const { return clearance_now_; }
  const Clearance& min_clearance() const { return clearance_min_; }
  /// Signed distance from the UAV's collision sphere to the UGV's body box (m), now.
  double ugv_clearance() const { return ugv_clearance_; }
  /// Whether the UGV's body box intersects an obstacle (checked at the UGV driver rate).
  bool ugv_in_collision() const { return ugv_in_collision_; }
  double min_clearance_time() const { return clearance_min_time_; }
  /// Metrics so far (medians and percentiles computed on the call).
  TrialMetrics metrics() const;
  /// Wall time per component; physics, LiDAR and clearance are only timed after
  /// time_components(true) (benchmarks), so a plain run reads no clock at 1 kHz.
  const ComponentTimes& component_times() const { return times_; }
  void time_components(bool on) { time_components_ = on; }
  const LidarSensor* lidar() const { return lidar_.get(); }
  /// Pose of the LiDAR frame S in W now.
  Pose sensor_pose_W() const;
  FrameKinematics ugv_kinematics() const { return ugv_model_.kinematics(ugv_, ugv_cmd_); }
  Eigen::Matrix<double, 9, 1> true_noninertial() const;
  RelativeState true_relative() const { return relative_state(uav_, ugv_kinematics()); }
  /// Achieved u = [collective thrust (m/s^2), Omega_B (rad/s)].
  Eigen::Vector4d achieved_input() const;

  // UAV-stack side (what it was given and what it sent).
  const Observation& last_observation() const { return obs_; }
  /// The UGV's own driver when ugv_driver.type is random_goal (truth side), else null.
  const RandomGoalDriver* ugv_driver() const { return driver_.get(); }
  const ControlInput& command() const { return u_cmd_; }
  /// The reference the controller tracked at the latest control tick, in N: the planner's
  /// (planner.type coni_oa | foa_pointmass) or the task's own (planner.type none).
  const ReferenceTrajectory& reference() const { return ref_; }
  /// The latest planner call (status ok for planner.type none) and its wall time (s).
  const PlanSummary& plan_summary() const { return plan_summary_; }
  double plan_time_s() const { return plan_time_s_; }
  const UavController& controller() const { return *controller_; }
  /// Control ticks whose command was not the controller's own answer (fallback or failed).
  std::int64_t controller_failures() const { return controller_failures_; }

  TrialOutcome outcome() const { return outcome_; }
  const std::string& outcome_message() const { return outcome_message_; }
  double outcome_time() const { return outcome_time_; }
  bool ended() const { return ended_; }

 private:
  void end(TrialOutcome outcome, const std::string& message);

  void update_clearance();
  MovingBox ugv_box_between(const UgvState& a, const UgvState& b) const;

  Scenario scenario_;
  TickPlan plan_;
  World world_;
  std::unique_ptr<ClearanceQuery> clearance_;
  Clearance clearance_now_, clearance_min_;
  double clearance_min_time_ = 0.0;
  double ugv_clearance_ = std::numeric_limits<double>::infinity();
  bool ugv_in_collision_ = false;
  std::shared_ptr<const ScanPattern> pattern_;
  std::unique_ptr<RayTracer> tracer_;
  std::unique_ptr<LidarSensor> lidar_;
  FrameAssembler assembler_;
  Eigen::Isometry3d T_BS_;
  QuadrotorModel uav_model_;
  UgvModel ugv_model_;
  QuadrotorState uav_;
  UgvState ugv_;
  UgvCommand ugv_cmd_;
  RateController rate_loop_;
  Eigen::Vector4d rotor_cmd_ = Eigen::Vector4d::Zero();
  ImuSensor imu_;
  FaultInjector faults_;
  Eigen::Matrix<double, 9, 1> last_good_imu_ = Eigen::Matrix<double, 9, 1>::Zero();
  std::int64_t rejected_imu_ = 0;
  RelativeStateEstimator estimator_;
  std::unique_ptr<UavController> controller_;
  Observation obs_;
  std::unique_ptr<RandomGoalDriver> driver_;
  std::deque<std::pair<std::int64_t, ControlInput>> pending_;  // commands waiting out the latency (apply tick, command)
  std::unique_ptr<LocalPlanner> planner_;  // null: the task's reference goes to the controller as is
  ReferenceTrajectory ref_;
  ReferenceTrajectory task_ref_;  // the task's own trajectory over the planner's horizon
  PlanSummary plan_summary_;
  double plan_time_s_ = 0.0;
  // Metric accumulators.
  Eigen::Vector3d clearance_min_p_W_ = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  double ugv_clearance_min_ = std::numeric_limits<double>::infinity();
  double track_se_ = 0.0, uav_path_ = 0.0, ugv_path_ = 0.0, points_sum_ = 0.0;
  std::int64_t frames_seen_ = 0;
  std::vector<double> plan_ms_, control_ms_;
  ComponentTimes times_;
  bool time_components_ = false;
  ControlInput u_cmd_;
  std::int64_t controller_failures_ = 0;
  std::int64_t tick_ = 0;
  bool events_done_ = false;
  bool ended_ = false;
  TrialOutcome outcome_ = TrialOutcome::completed;
  std::string outcome_message_;
  double outcome_time_ = 0.0;
};

}  // namespace conisim
