#include "conisim/sensors/faults.hpp"

#include <cmath>
#include <limits>
#include <string>

namespace conisim {

void FaultParams::validate() const {
  for (std::size_t i = 0; i < lidar_blackouts_s.size(); ++i) {
    const auto& row = lidar_blackouts_s[i];
    const std::string key = "lidar_blackouts_s[" + std::to_string(i) + "]";
    if (row.size() != 2) throw ValidationError(key, "expected [start, duration] (s)");
    if (!std::isfinite(row[0]) || !std::isfinite(row[1]) || row[1] < 0.0)
      throw ValidationError(key, "start must be finite and duration finite and >= 0");
  }
}

namespace {
/// NaN, +Inf or -Inf with equal odds: the three ways a driver hands over garbage.
template <class T> T bad_value(Rng& rng) {
  const double u = rng.uniform();
  if (u < 1.0 / 3.0) return std::numeric_limits<T>::quiet_NaN();
  return u < 2.0 / 3.0 ? std::numeric_limits<T>::infinity() : -std::numeric_limits<T>::infinity();
}
}  // namespace

const LidarScan& FaultInjector::frame(const LidarScan& in) {
  if (!active()) return in;
  bool blackout = false;
  for (const auto& b : params_.lidar_blackouts_s) blackout = blackout || (in.t_end >= b[0] && in.t_end < b[0] + b[1]);
  const bool empty = params_.empty_frame_probability > 0.0 && rng_.uniform() < params_.empty_frame_probability;
  if (blackout || empty) {
    copy_.t_start = in.t_start, copy_.t_end = in.t_end, copy_.rays = in.rays;
    copy_.points_S.clear(), copy_.time_s.clear();
    ++(blackout ? counts_.blackout_frames : counts_.empty_frames);
    return copy_;
  }
  if (params_.point_nonfinite_probability <= 0.0) return in;
  copy_ = in;
  for (auto& p : copy_.points_S) {
    if (rng_.uniform() >= params_.point_nonfinite_probability) continue;
    p[static_cast<int>(rng_.next_u64() % 3)] = bad_value<float>(rng_);
    ++counts_.nonfinite_points;
  }
  return copy_;
}

void FaultInjector::imu(Eigen::Matrix<double, 9, 1>* n_hat) {
  if (!active()) return;
  if (params_.imu_spike_probability > 0.0 && rng_.uniform() < params_.imu_spike_probability) {
    // z, y, x, one draw per statement (a call's argument order is unspecified; GCC's order).
    const double dz = rng_.normal(), dy = rng_.normal(), dx = rng_.normal();
    const Eigen::Vector3d d(dx, dy, dz);
    if (d.norm() > 1e-9) n_hat->head<3>() += params_.imu_spike_mps2 * d.normalized();
    ++counts_.imu_spikes;
  }
  if (params_.imu_nonfinite_probability > 0.0 && rng_.uniform() < params_.imu_nonfinite_probability) {
    (*n_hat)(static_cast<int>(rng_.next_u64() % 9)) = bad_value<double>(rng_);
    ++counts_.nonfinite_imu;
  }
}

bool FaultInjector::odometry(UgvOdometry* odom) {
  if (!active()) return true;
  if (params_.odometry_dropout_probability > 0.0 && rng_.uniform() < params_.odometry_dropout_probability) {
    ++counts_.odometry_dropouts;
    return false;
  }
  if (params_.odometry_spike_probability > 0.0 && rng_.uniform() < params_.odometry_spike_probability) {
    odom->v_x_mps += rng_.uniform() < 0.5 ? -params_.odometry_spike_mps : params_.odometry_spike_mps;
    ++counts_.odometry_spikes;
  }
  return true;
}

}  // namespace conisim
