#include "conisim/planning/task.hpp"

#include <cmath>

#include "conisim/math/rotation.hpp"
#include "conisim/planning/reference.hpp"

namespace conisim {

TaskSample task_sample(const TaskParams& task, double t_s) {
  switch (task.type) {
    case TaskType::leader_following:
      return {task.point_N, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
    case TaskType::orbit: {
      const double w = task.omega_radps, r = task.radius_m, th = deg2rad(task.phase_deg) + w * t_s;
      const Eigen::Vector3d e(std::cos(th), std::sin(th), 0.0), e_t(-std::sin(th), std::cos(th), 0.0);
      return {task.centre_N + r * e, r * w * e_t, -r * w * w * e};
    }
    case TaskType::directional_landing: {
      // Hold A, fly A -> B (over the pad) at approach speed, descend B -> C, hold C.
      const double az = deg2rad(task.approach_azimuth_deg);
      const Eigen::Vector3d A(task.approach_distance_m * std::cos(az), task.approach_distance_m * std::sin(az),
                              task.approach_height_m);
      const Eigen::Vector3d B(0.0, 0.0, task.approach_height_m), C(0.0, 0.0, task.touchdown_target_z_m);
      const double t1 = task.approach_hold_s, t2 = t1 + (B - A).norm() / task.approach_speed_mps;
      const double t3 = t2 + (B - C).norm() / task.descent_speed_mps;
      const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
      if (t_s < t1) return {A, zero, zero};
      if (t_s < t2) {
        const Eigen::Vector3d v = (B - A).normalized() * task.approach_speed_mps;
        return {A + (t_s - t1) * v, v, zero};
      }
      if (t_s < t3) {
        const Eigen::Vector3d v = (C - B).normalized() * task.descent_speed_mps;
        return {B + (t_s - t2) * v, v, zero};
      }
      return {C, zero, zero};
    }
    case TaskType::navigation:
      return {task.point_N, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  }
  return {task.point_N, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
}

void task_reference(const TaskParams& task, double t_s, const Eigen::Matrix<double, 9, 1>& n_hat, double theta_low_deg,
                    int horizon, double dt_s, ReferenceTrajectory* out) {
  out->dt_s = dt_s;
  out->points.resize(static_cast<std::size_t>(horizon));
  Eigen::Quaterniond q_prev = Eigen::Quaterniond::Identity();
  for (int i = 0; i < horizon; ++i) {
    const double t = (i + 1) * dt_s;
    const TaskSample s = task_sample(task, t_s + t);
    ReferencePoint& rp = out->points[static_cast<std::size_t>(i)];
    rp = flat_reference_point(theta_low_deg, t, s.p_N, s.v_N, s.a_N, n_hat, q_prev);
    q_prev = rp.q_NB;
  }
}

}  // namespace conisim
