#pragma once
// The truth side of a trial: the world, both robots in the world frame W (RK4, rotors, body-rate
// loop), the UGV's driver, and every sensor (UGV IMU and odometry, relative-state estimate, LiDAR ray casting,
// fault injection), plus the FCL clearance the trial monitor judges by. It is the only owner of
// world-frame state: the UAV stack sees it only through the SensorData that sense() returns.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>

#include "conisim/config/scenario.hpp"
#include "conisim/dynamics/quadrotor.hpp"
#include "conisim/dynamics/relative.hpp"
#include "conisim/dynamics/ugv.hpp"
#include "conisim/msgs/observation.hpp"
#include "conisim/msgs/sensor_data.hpp"
#include "conisim/sensors/faults.hpp"
#include "conisim/sensors/lidar.hpp"
#include "conisim/ugv/driver.hpp"
#include "conisim/world/clearance.hpp"
#include "conisim/world/world.hpp"

namespace conisim {

/// Wall time of the truth side (s): physics, LiDAR and clearance only when timing is on.
struct PlantTimes {
  double physics_s = 0.0;    // both robots' RK4 steps
  double lidar_s = 0.0;      // ray casting
  double clearance_s = 0.0;  // FCL clearance and the UGV body checks
};

class Plant {
 public:
  explicit Plant(const Scenario& scenario);

  // Events, called by the scheduler at their rates (sim/simulation.hpp).
  /// The UGV driver's command for the next ticks and the check of the UGV body against obstacles.
  void drive_ugv(double t);
  void sample_imu(double t);
  void sample_odometry(double t);
  /// What the UAV receives at a control tick: the relative-state estimate, the latest IMU sample,
  /// the latest UGV odometry whose latency has passed and a LiDAR frame completed since the
  /// previous call, each through the fault injector.
  SensorData sense(double t);
  /// The command the body-rate loop tracks from now on.
  void actuate(const ControlInput& u) { u_cmd_ = u; }
  /// One body-rate PID update (period dt, s): new rotor speed commands.
  void update_rate_loop(double dt);
  /// Both robots over [t0, t1] (step h), the LiDAR rays fired in it, then (when the state stayed
  /// finite) the clearances at t1. Returns whether the state is finite.
  bool step(double t0, double t1, double h);

  // Truth, for the trial monitor, recording and tests.
  const World& world() const { return *world_; }
  ClearanceQuery& clearance_query() { return *clearance_query_; }
  const QuadrotorModel& uav_model() const { return uav_model_; }
  const UgvModel& ugv_model() const { return ugv_model_; }
  const QuadrotorState& uav() const { return uav_; }
  const UgvState& ugv() const { return ugv_; }
  const UgvCommand& ugv_command() const { return ugv_cmd_; }
  /// The UAV position and UGV state before the latest step (for path lengths).
  const Eigen::Vector3d& previous_uav_p_W() const { return uav0_p_W_; }
  const UgvState& previous_ugv() const { return ugv0_; }
  /// Clearance of the UAV's collision sphere now (FCL for the static world; exact for the moving
  /// obstacles, whichever is nearer), and the signed distance from it to the UGV's body box (m).
  const Clearance& clearance() const { return clearance_; }
  double ugv_clearance() const { return ugv_clearance_; }
  /// Whether the UGV's body box intersects an obstacle (checked at the UGV driver rate).
  bool ugv_in_collision() const { return ugv_in_collision_; }
  const LidarSensor* lidar() const { return lidar_.get(); }
  /// The UGV's own driver when ugv_driver.type is random_goal, else null.
  const RandomGoalDriver* ugv_driver() const { return driver_.get(); }
  const FaultCounts& fault_counts() const { return faults_.counts(); }
  /// The command the body-rate loop is tracking (after the control latency).
  const ControlInput& command() const { return u_cmd_; }
  /// Pose of the LiDAR frame S in W now.
  Pose sensor_pose_W() const;
  FrameKinematics ugv_kinematics() const { return ugv_model_.kinematics(ugv_, ugv_cmd_); }
  Eigen::Matrix<double, 9, 1> true_noninertial() const;
  RelativeState true_relative() const { return relative_state(uav_, ugv_kinematics()); }
  /// Achieved u = [collective thrust (m/s^2), Omega_B (rad/s)].
  Eigen::Vector4d achieved_input() const;
  /// The UGV body box in N (below the deck top, N's origin), as a primitive.
  Eigen::Vector3d ugv_box_centre_N() const { return {0.0, 0.0, -0.5 * ugv_params_.body_size_m.z()}; }

  const PlantTimes& times() const { return times_; }
  void time_components(bool on) { timed_ = on; }

 private:
  void update_clearance();
  /// moving_[0] (the UGV body) between two UGV states, the moving obstacles between t0 and t1.
  void place_moving(const UgvState& a, const UgvState& b, double t0, double t1);

  UgvParams ugv_params_;
  double gravity_mps2_;
  double uav_radius_m_;
  CommandSchedule ugv_open_loop_;
  // On the heap, as everything that refers to it, so that a Plant (and a Simulation) can move.
  std::unique_ptr<const World> world_;
  std::unique_ptr<ClearanceQuery> clearance_query_;  // FCL broadphase over world_
  Clearance clearance_;
  double ugv_clearance_ = std::numeric_limits<double>::infinity();
  bool ugv_in_collision_ = false;
  std::shared_ptr<const ScanPattern> pattern_;
  std::unique_ptr<RayTracer> tracer_;
  std::unique_ptr<LidarSensor> lidar_;
  std::vector<MovingObstacle> moving_;  // the UGV body, then world.moving_cylinders (sized once)
  double t_ = 0.0;                      // simulated time of the state (s)
  std::int64_t scans_delivered_ = 0;
  Eigen::Isometry3d T_BS_;
  QuadrotorModel uav_model_;
  UgvModel ugv_model_;
  QuadrotorState uav_;
  UgvState ugv_, ugv0_;
  Eigen::Vector3d uav0_p_W_ = Eigen::Vector3d::Zero();
  UgvCommand ugv_cmd_;
  RateController rate_loop_;
  Eigen::Vector4d rotor_cmd_ = Eigen::Vector4d::Zero();
  ControlInput u_cmd_;
  ImuSensor imu_;
  OdometrySensor odometry_;
  UgvOdometry odometry_sent_;  // the odometry the stack holds (a dropped sample leaves it as it was)
  std::int64_t odometry_seen_ = 0;
  FaultInjector faults_;
  RelativeStateEstimator estimator_;
  std::unique_ptr<RandomGoalDriver> driver_;
  PlantTimes times_;
  bool timed_ = false;
};

}  // namespace conisim
