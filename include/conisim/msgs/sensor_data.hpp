#pragma once
// What crosses the truth wall into the UAV stack at a control tick: the sensors' outputs, all in
// N or in the UAV's own frames. The plant (sim/plant.hpp) fills it; UavStack::step consumes it.
#include <Eigen/Core>
#include <cstdint>

#include "conisim/dynamics/relative.hpp"
#include "conisim/msgs/lidar_scan.hpp"
#include "conisim/dynamics/ugv_odometry.hpp"

namespace conisim {

struct SensorData {
  double t_s = 0.0;                         // simulated time of the control tick (s)
  RelativeState x_hat;                      // relative-state estimate of B in N (mocap-like)
  Eigen::Matrix<double, 9, 1> n_hat =       // UGV IMU [a_IMU_N; Omega_N; beta_N] as received (m/s^2, rad/s,
      Eigen::Matrix<double, 9, 1>::Zero();  // rad/s^2); may be non-finite when a driver fault is injected
  UgvOdometry odom;                         // the UGV's wheel odometry, latest delivered
  const LidarScan* scan = nullptr;          // a LiDAR frame completed since the last tick, else null
  std::int64_t scan_seq = 0;                // frames completed so far (identifies `scan`)
};

}  // namespace conisim
