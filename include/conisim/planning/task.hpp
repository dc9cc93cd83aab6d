#pragma once
// Tasks: what the UAV is asked to do, as a reference in N (the paper's Sec. V). A task knows
// nothing of obstacles; planners modulate its goal, and with the `none` planner the NMPC tracks
// the task's reference itself.
#include <Eigen/Core>
#include <span>

#include "conisim/core/fields.hpp"
#include "conisim/planning/planner.hpp"

namespace conisim {

/// leader_following: hold a fixed point in N. orbit: fly a horizontal circle in N.
/// directional_landing: hold an approach point on a fixed side of the deck, fly over the pad,
/// descend and touch down. navigation: fly to point_N (with the UGV standing still, N is inertial
/// and this is the paper's world-frame case).
enum class TaskType { leader_following, orbit, directional_landing, navigation };
inline constexpr EnumLabel<TaskType> kTaskTypeLabels[] = {{TaskType::leader_following, "leader_following"},
                                                          {TaskType::orbit, "orbit"},
                                                          {TaskType::directional_landing, "directional_landing"},
                                                          {TaskType::navigation, "navigation"}};
inline std::span<const EnumLabel<TaskType>> enum_labels(TaskType) { return kTaskTypeLabels; }

struct TaskParams {
  TaskType type = TaskType::leader_following;
  Eigen::Vector3d point_N{1.0, 0.0, 0.5};   // leader_following: the point (m); paper's simulation
  Eigen::Vector3d centre_N{1.0, 0.0, 0.5};  // orbit: circle centre (m); paper's simulation
  double radius_m = 1.0;                    // orbit radius (m)
  double omega_radps = 0.5;                 // orbit angular velocity, positive counter-clockwise about z (rad/s)
  double phase_deg = 0.0;                   // orbit: angle of the goal at t = 0 from N's x axis (deg)
  double approach_azimuth_deg = 180.0;      // landing: side of the deck the approach comes from, from N's x axis (deg)
  double approach_distance_m = 1.5;         // landing: approach point's horizontal distance from the pad (m)
  double approach_height_m = 1.0;           // landing: approach height above the deck (m)
  double approach_hold_s = 3.0;             // landing: time held at the approach point (s)
  double approach_speed_mps = 0.3;          // landing: horizontal speed onto the pad (m/s)
  double descent_speed_mps = 0.3;           // landing: descent speed (m/s)
  double touchdown_target_z_m =
      -0.1;                      // landing: the descent aims this far below the deck top, so it ends in contact (m)
  double pad_tolerance_m = 0.1;  // landing success: horizontal distance from the pad centre (m)
  double max_touchdown_speed_mps = 0.5;  // landing success: |relative velocity| at contact (m/s)
  double max_touchdown_tilt_deg = 15.0;  // landing success: body z axis from N's z axis at contact (deg)
  double goal_tolerance_m = 0.3;         // navigation success: distance to point_N (m)

  template <class A> void visit(A& a) {
    a("type", type, "", Check::any());
    a("point_N", point_N, "m", Check::any());
    a("centre_N", centre_N, "m", Check::any());
    a("radius_m", radius_m, "m", Check::non_negative());
    a("omega_radps", omega_radps, "rad/s", Check::any());
    a("phase_deg", phase_deg, "deg", Check::any());
    a("approach_azimuth_deg", approach_azimuth_deg, "deg", Check::any());
    a("approach_distance_m", approach_distance_m, "m", Check::non_negative());
    a("approach_height_m", approach_height_m, "m", Check::positive());
    a("approach_hold_s", approach_hold_s, "s", Check::non_negative());
    a("approach_speed_mps", approach_speed_mps, "m/s", Check::positive());
    a("descent_speed_mps", descent_speed_mps, "m/s", Check::positive());
    a("touchdown_target_z_m", touchdown_target_z_m, "m", Check{-1.0, 0.0, false, true});
    a("pad_tolerance_m", pad_tolerance_m, "m", Check::positive());
    a("max_touchdown_speed_mps", max_touchdown_speed_mps, "m/s", Check::positive());
    a("max_touchdown_tilt_deg", max_touchdown_tilt_deg, "deg", Check::positive());
    a("goal_tolerance_m", goal_tolerance_m, "m", Check::positive());
  }
};

/// The task's goal at time t: position, velocity and acceleration in N.
struct TaskSample {
  Eigen::Vector3d p_N, v_N, a_N;
};
TaskSample task_sample(const TaskParams& task, double t_s);

/// The task as a reference: points at t + (i + 1) dt, i < horizon, with the attitude that makes
/// the commanded acceleration under N (Eq. 15: thrust axis along a + fictitious terms + a_IMU,
/// x axis towards N's x axis, at least theta_low above N's x-y plane) and u = [|thrust|, 0, 0, 0].
void task_reference(const TaskParams& task, double t_s, const Eigen::Matrix<double, 9, 1>& n_hat, double theta_low_deg,
                    int horizon, double dt_s, ReferenceTrajectory* out);

}  // namespace conisim
