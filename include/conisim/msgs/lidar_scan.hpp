#pragma once
// One LiDAR frame as a driver delivers it: points in the sensor frame S with per-point times.
// This is all the UAV stack ever receives from the LiDAR; per-return truth (hit points in W,
// obstacle ids) stays on the truth side (sensors/lidar.hpp, LidarTruth).
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace conisim {

struct LidarScan {
  double t_start = 0.0, t_end = 0.0;      // (s)
  std::int64_t rays = 0;                  // rays fired in the frame
  std::vector<Eigen::Vector3f> points_S;  // measured points in S (m)
  std::vector<float> time_s;              // per point, seconds after t_start
  void clear() {
    rays = 0;
    points_S.clear();
    time_s.clear();
  }
};

}  // namespace conisim
