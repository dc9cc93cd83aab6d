#pragma once
// A reference trajectory in N: what a planner hands the controller, at a fixed dt.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace conisim {

struct ReferencePoint {
  double t_s = 0.0;                                  // time after the plan's start (s)
  Eigen::Vector3d p_NB_N = Eigen::Vector3d::Zero();  // (m)
  Eigen::Vector3d v_NB_N = Eigen::Vector3d::Zero();  // (m/s)
  Eigen::Quaterniond q_NB = Eigen::Quaterniond::Identity();
  Eigen::Vector4d u = Eigen::Vector4d::Zero();  // [T (m/s^2), Omega_B (rad/s)]
};

struct ReferenceTrajectory {
  double dt_s = 0.1;
  std::vector<ReferencePoint> points;
};

}  // namespace conisim
