#pragma once
// What the planners and the controller see each control tick: relative quantities only, built
// by the UAV stack from its SensorData (the LiDAR frame assembled into points in N). No type on
// the UAV side can hold a world-frame pose; the task goal comes separately (PlannerInput).
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "conisim/dynamics/relative.hpp"
#include "conisim/dynamics/ugv_odometry.hpp"

namespace conisim {

struct Observation {
  double t_s = 0.0;                    // simulated time (s)
  RelativeState x_hat;                 // estimate of B relative to N (mocap-like)
  Eigen::Matrix<double, 9, 1> n_hat =  // measured [a_IMU_N; Omega_N; beta_N] (m/s^2, rad/s, rad/s^2)
      Eigen::Matrix<double, 9, 1>::Zero();
  UgvOdometry odom;                       // N's own twist from the UGV's wheels (valid false: none yet)
  std::vector<Eigen::Vector3f> points_N;  // the latest LiDAR frame in N (self-filtered, downsampled) (m)
  double points_time_s = 0.0;             // end time of that frame (s)
  std::int64_t frame_seq = 0;             // frames delivered so far (0: none yet)
};

/// The command u = [T, Omega_B] sent to the body-rate loop.
struct ControlInput {
  double thrust_mps2 = 0.0;                           // mass-normalised collective thrust (m/s^2)
  Eigen::Vector3d omega_B = Eigen::Vector3d::Zero();  // body rate (rad/s)
};

}  // namespace conisim
