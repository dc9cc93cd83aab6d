#pragma once
// The UAV side of a trial: perception -> planner -> controller, one call per control tick. It is
// built only from its own configuration and sees only SensorData (relative quantities, the UGV's
// IMU, LiDAR frames in the sensor frame): the build keeps it from including or linking anything
// of the truth side (world, sensors, sim, the UGV's driver, the YAML loader; tests/wall).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>

#include "conisim/control/controller.hpp"
#include "conisim/mpc/controller_config.hpp"
#include "conisim/msgs/observation.hpp"
#include "conisim/msgs/reference.hpp"
#include "conisim/msgs/sensor_data.hpp"
#include "conisim/perception/frame_assembly.hpp"
#include "conisim/planning/factory.hpp"
#include "conisim/planning/planner.hpp"
#include "conisim/planning/task.hpp"

namespace conisim {

/// Everything the stack is configured by: what a UAV's own software would be given.
struct UavStackConfig {
  PerceptionParams perception;
  Eigen::Isometry3d T_BS = Eigen::Isometry3d::Identity();   // the LiDAR's mounting in B
  Eigen::Vector3d ugv_box_min_N = Eigen::Vector3d::Zero();  // the UGV's body box in N, corners (m): known, for the
  Eigen::Vector3d ugv_box_max_N = Eigen::Vector3d::Zero();  // self-filter
  PlannerConfig planner;
  ControllerConfig controller;
  TaskParams task;
  double gravity_mps2 = 9.81;  // (m/s^2)
};

/// What the latest step() did, for the trial monitor and recording.
struct StackTick {
  bool new_frame = false;                   // a LiDAR frame was assembled into points in N
  bool planned = false;                     // the planner ran (it runs when the controller tracks references)
  double plan_time_s = 0.0;                 // its wall time (s)
  PlanStatus plan_status = PlanStatus::ok;  // its status (when planned)
  ControlStatus control = ControlStatus::ok;
};

/// Wall time of the UAV side (s), accumulated.
struct StackTimes {
  double perception_s = 0.0;  // frame assembly into points in N
  double planner_s = 0.0;
  double control_s = 0.0;  // the controller (NMPC)
};

class UavStack {
 public:
  explicit UavStack(const UavStackConfig& config);

  /// One control tick: the observation from `in` (non-finite IMU samples replaced by the last good
  /// one, a new LiDAR frame assembled in N), the planner's reference for the task goal, and the
  /// controller's command.
  ControlInput step(const SensorData& in);

  const Observation& observation() const { return obs_; }
  /// The reference the controller tracked at the latest tick, in N (empty for a controller that
  /// ignores references, e.g. open_loop).
  const ReferenceTrajectory& reference() const { return ref_; }
  const PlanSummary& plan_summary() const { return plan_summary_; }
  const StackTick& last_tick() const { return tick_; }
  const UavController& controller() const { return *controller_; }
  /// Non-finite IMU samples replaced, and non-finite LiDAR points dropped, so far.
  std::int64_t rejected_imu() const { return rejected_imu_; }
  std::int64_t rejected_points() const { return assembler_.nonfinite_points(); }
  const StackTimes& times() const { return times_; }
  /// What a failed plan leads to (planner.on_failure).
  PlanFailurePolicy on_failure() const { return config_.planner.on_failure; }

 private:
  UavStackConfig config_;
  FrameAssembler assembler_;
  std::unique_ptr<LocalPlanner> planner_;
  std::unique_ptr<UavController> controller_;
  ReferenceParams task_grid_;  // the grid the task's trajectory is sampled on for the planner
  Observation obs_;
  Eigen::Matrix<double, 9, 1> last_good_imu_ = Eigen::Matrix<double, 9, 1>::Zero();
  std::int64_t rejected_imu_ = 0;
  ReferenceTrajectory ref_;
  ReferenceTrajectory task_ref_;   // the task's own trajectory over the planner's horizon
  ReferenceTrajectory last_good_;  // planner.on_failure last_plan: the latest plan that did not fail
  bool have_last_good_ = false;
  PlanSummary plan_summary_;
  StackTick tick_;
  StackTimes times_;
};

}  // namespace conisim
