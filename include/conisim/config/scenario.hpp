#pragma once
// Everything one simulation run is configured by, as plain structs with documented defaults.
// Filled only by the config component (load_scenario); every other component takes these structs.
#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <string>

#include "conisim/core/fields.hpp"
#include "conisim/control/command_schedule.hpp"
#include "conisim/dynamics/quadrotor.hpp"
#include "conisim/dynamics/relative.hpp"
#include "conisim/dynamics/ugv.hpp"
#include "conisim/mpc/controller_config.hpp"
#include "conisim/perception/frame_assembly.hpp"
#include "conisim/planning/factory.hpp"
#include "conisim/planning/task.hpp"
#include "conisim/sensors/lidar.hpp"
#include "conisim/sensors/faults.hpp"
#include "conisim/ugv/driver.hpp"
#include "conisim/world/world.hpp"

namespace conisim {

/// What "the UAV came within 0.1 m of any obstacle" (the paper, Sec. V-A) measures from. sphere:
/// the surface of the UAV's collision sphere (uav.collision_radius_m), so the centre is within
/// radius + margin; centre: the UAV's centre, within the margin. Either way the margin is
/// sim.collision_clearance_m. The UGV body is not an obstacle of the paper: its contact always
/// uses the sphere.
enum class CollisionReference { sphere, centre };
inline constexpr EnumLabel<CollisionReference> kCollisionReferenceLabels[] = {{CollisionReference::sphere, "sphere"},
                                                                              {CollisionReference::centre, "centre"}};
inline std::span<const EnumLabel<CollisionReference>> enum_labels(CollisionReference) {
  return kCollisionReferenceLabels;
}

/// Scheduler rates and global constants. Every rate must divide physics_rate_hz.
struct SimOptions {
  double duration_s = 10.0;           // simulated time (s)
  double physics_rate_hz = 1000.0;    // RK4 step rate (Hz)
  double control_rate_hz = 100.0;     // UAV stack (planner + controller) rate (Hz)
  double ugv_control_rate_hz = 50.0;  // UGV driver rate (Hz)
  double record_rate_hz = 100.0;      // time-series sample rate in the output (Hz)
  int record_lidar_every = 10;        // store every k-th LiDAR frame the UAV stack received (points in N); 0 = none
  std::uint64_t seed = 1;             // run seed; named noise streams derive from it
  double gravity_mps2 = 9.81;         // (m/s^2)
  double max_relative_distance_m = 100.0;  // |p_NB_N| beyond this ends the run as diverged (m)
  double collision_clearance_m = 0.1;  // the UAV sphere nearer than this to an obstacle or the UGV is a collision (m)
  double control_latency_s = 0.0;      // commands reach the body-rate loop this long after their control tick (s)
  bool end_on_contact = true;          // collision, UGV collision and ground contact end the run (off: dynamics checks)
  CollisionReference collision_reference = CollisionReference::sphere;  // what the clearance is measured from
  /// A success also needs the tracking RMSE below this (m); 0: off (the paper counts collisions only).
  double success_tracking_rmse_below_m = 0.0;
  /// The tracking RMSE after the start transient skips the first this many seconds (s): the
  /// orbit starts 1 m off its circle and needs about 2.6 s to reach 10 cm of it (docs/mpc.md).
  double tracking_transient_s = 5.0;

  template <class A> void visit(A& a) {
    a("duration_s", duration_s, "s", Check{0.0, 86400.0, true, false});  // a simulated day
    a("physics_rate_hz", physics_rate_hz, "Hz", Check{100.0, 1.0e6, false, false});
    a("control_rate_hz", control_rate_hz, "Hz", Check{0.0, 1.0e4, true, false});
    a("ugv_control_rate_hz", ugv_control_rate_hz, "Hz", Check{0.0, 1.0e4, true, false});
    a("record_rate_hz", record_rate_hz, "Hz", Check{0.0, 1.0e4, true, false});
    a("record_lidar_every", record_lidar_every, "", Check::non_negative());
    a("seed", seed, "", Check::any());
    a("gravity_mps2", gravity_mps2, "m/s^2", Check::positive());
    a("max_relative_distance_m", max_relative_distance_m, "m", Check::positive());
    a("collision_clearance_m", collision_clearance_m, "m", Check::any());
    a("control_latency_s", control_latency_s, "s", Check::non_negative());
    a("end_on_contact", end_on_contact, "", Check::any());
    a("collision_reference", collision_reference, "", Check::any());
    a("success_tracking_rmse_below_m", success_tracking_rmse_below_m, "m", Check::non_negative());
    a("tracking_transient_s", tracking_transient_s, "s", Check::non_negative());
  }
};

/// Initial conditions. The UAV starts relative to the UGV (the stack's own coordinates).
struct InitialState {
  Eigen::Vector3d uav_p_NB_N{1.0, 0.0, 0.5};      // (m)
  Eigen::Vector3d uav_v_NB_N{0.0, 0.0, 0.0};      // (m/s)
  Eigen::Vector3d uav_rpy_NB_deg{0.0, 0.0, 0.0};  // roll, pitch, yaw of B in N, Z-Y-X (deg)
  bool uav_rotors_at_hover = true;                // rotors spinning at hover speed, else at rest
  Eigen::Vector2d ugv_xy_W_m{0.0, 0.0};           // (m)
  double ugv_yaw_deg = 0.0;                       // (deg)
  double ugv_speed_mps = 0.0;                     // (m/s)
  double ugv_yaw_rate_radps = 0.0;                // (rad/s)

  template <class A> void visit(A& a) {
    a("uav_p_NB_N", uav_p_NB_N, "m", Check::any());
    a("uav_v_NB_N", uav_v_NB_N, "m/s", Check::any());
    a("uav_rpy_NB_deg", uav_rpy_NB_deg, "deg", Check::closed(-180.0, 180.0));
    a("uav_rotors_at_hover", uav_rotors_at_hover, "", Check::any());
    a("ugv_xy_W_m", ugv_xy_W_m, "m", Check::any());
    a("ugv_yaw_deg", ugv_yaw_deg, "deg", Check::closed(-360.0, 360.0));
    a("ugv_speed_mps", ugv_speed_mps, "m/s", Check::any());
    a("ugv_yaw_rate_radps", ugv_yaw_rate_radps, "rad/s", Check::any());
  }
};

/// Limits on what one trial holds in memory: recorded samples (duration_s x record_rate_hz) and
/// control ticks (duration_s x control_rate_hz, two compute times each).
inline constexpr double kMaxRecordSamples = 1.0e7;
inline constexpr double kMaxControlTicks = 1.0e8;

struct Scenario {
  std::string name = "unnamed";
  SimOptions sim;
  QuadrotorParams uav;
  UgvParams ugv;
  EstimateNoiseParams estimate;
  WorldParams world;
  LidarParams lidar;
  PerceptionParams perception;
  PlannerConfig planner;
  InitialState initial;
  TaskParams task;
  ControllerConfig uav_controller;
  UgvDriverConfig ugv_driver;
  FaultParams faults;

  template <class A> void visit(A& a) {
    a("name", name, "", Check::any());
    a("sim", sim);
    a("uav", uav);
    a("ugv", ugv);
    a("estimate", estimate);
    a("world", world);
    a("lidar", lidar);
    a("perception", perception);
    a("planner", planner);
    a("initial", initial);
    a("task", task);
    a("uav_controller", uav_controller);
    a("ugv_driver", ugv_driver);
    a("faults", faults);
  }
  /// Cross-section checks (rates divide the physics rate, schedules well formed, ...);
  /// throws ValidationError with the full key path.
  void validate() const;
};

}  // namespace conisim
