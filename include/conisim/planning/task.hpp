#pragma once
// Tasks: what the UAV is asked to do, as a reference in N (the paper's Sec. V). A task knows
// nothing of obstacles; planners modulate its goal, and with the `none` planner the NMPC tracks
// the task's reference itself.
#include <Eigen/Core>
#include <span>

#include "conisim/config/fields.hpp"
#include "conisim/planning/planner.hpp"

namespace conisim {

/// leader_following: hold a fixed point in N. orbit: fly a horizontal circle in N.
enum class TaskType { leader_following, orbit };
inline constexpr EnumLabel<TaskType> kTaskTypeLabels[] = {{TaskType::leader_following, "leader_following"},
                                                          {TaskType::orbit, "orbit"}};
inline std::span<const EnumLabel<TaskType>> enum_labels(TaskType) { return kTaskTypeLabels; }

struct TaskParams {
  TaskType type = TaskType::leader_following;
  Eigen::Vector3d point_N{1.0, 0.0, 0.5};   // leader_following: the point (m); paper's simulation
  Eigen::Vector3d centre_N{1.0, 0.0, 0.5};  // orbit: circle centre (m); paper's simulation
  double radius_m = 1.0;                    // orbit radius (m)
  double omega_radps = 0.5;                 // orbit angular velocity, positive counter-clockwise about z (rad/s)
  double phase_deg = 0.0;                   // orbit: angle of the goal at t = 0 from N's x axis (deg)

  template <class A> void visit(A& a) {
    a("type", type, "", Check::any());
    a("point_N", point_N, "m", Check::any());
    a("centre_N", centre_N, "m", Check::any());
    a("radius_m", radius_m, "m", Check::non_negative());
    a("omega_radps", omega_radps, "rad/s", Check::any());
    a("phase_deg", phase_deg, "deg", Check::any());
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
