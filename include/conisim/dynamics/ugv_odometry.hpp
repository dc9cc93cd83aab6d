#pragma once
// The UGV's wheel odometry as the UAV stack receives it: N's own twist, measured by the UGV,
// shared like its IMU. Relative quantities only: no pose, no world frame.
#include <cstdint>

namespace conisim {

struct UgvOdometry {
  double stamp_s = 0.0;        // when it was measured (s)
  double v_x_mps = 0.0;        // N's velocity along its x axis (m/s)
  double v_y_mps = 0.0;        // ... along its y axis (m/s): 0 plus noise for a UGV without slip
  double omega_z_radps = 0.0;  // N's yaw rate (rad/s)
  std::int64_t seq = 0;        // samples measured so far when this one was (identifies it)
  bool valid = false;          // false until a first sample has arrived
};

}  // namespace conisim
