#include "conisim/dynamics/ugv.hpp"

#include <algorithm>
#include <cmath>

#include "conisim/math/integrators.hpp"

namespace conisim {

Eigen::Vector2d UgvModel::accelerations(const UgvState::Packed& x, const UgvCommand& cmd) const {
  const double v_cmd = std::clamp(cmd.v_mps, -params_.v_max_mps, params_.v_max_mps);
  const double w_cmd = std::clamp(cmd.omega_radps, -params_.omega_max_radps, params_.omega_max_radps);
  const double a =
      std::clamp((v_cmd - x[3]) / params_.velocity_time_constant_s, -params_.a_max_mps2, params_.a_max_mps2);
  const double alpha = std::clamp((w_cmd - x[4]) / params_.yaw_rate_time_constant_s, -params_.alpha_max_radps2,
                                  params_.alpha_max_radps2);
  return {a, alpha};
}

UgvState::Packed UgvModel::derivative(const UgvState::Packed& x, const UgvCommand& cmd) const {
  const Eigen::Vector2d acc = accelerations(x, cmd);
  return UgvState::Packed(x[3] * std::cos(x[2]), x[3] * std::sin(x[2]), x[4], acc[0], acc[1]);
}

void UgvModel::step(UgvState& s, const UgvCommand& cmd, double h) const {
  s = UgvState::unpack(rk4_step(s.pack(), h, [&](const UgvState::Packed& y) { return derivative(y, cmd); }));
}

FrameKinematics UgvModel::kinematics(const UgvState& s, const UgvCommand& cmd) const {
  const Eigen::Vector2d acc = accelerations(s.pack(), cmd);
  const double c = std::cos(s.yaw_rad), sn = std::sin(s.yaw_rad);
  FrameKinematics k;
  k.p_WN_W = Eigen::Vector3d(s.x_m, s.y_m, params_.frame_height_m);
  k.v_WN_W = Eigen::Vector3d(s.v_mps * c, s.v_mps * sn, 0.0);
  k.a_WN_W = Eigen::Vector3d(acc[0] * c - s.v_mps * s.omega_radps * sn, acc[0] * sn + s.v_mps * s.omega_radps * c, 0.0);
  k.q_WN = Eigen::Quaterniond(Eigen::AngleAxisd(s.yaw_rad, Eigen::Vector3d::UnitZ()));
  k.omega_N = Eigen::Vector3d(0.0, 0.0, s.omega_radps);
  k.beta_N = Eigen::Vector3d(0.0, 0.0, acc[1]);
  return k;
}

Eigen::Matrix<double, 9, 1> true_noninertial(const FrameKinematics& k, double gravity) {
  Eigen::Matrix<double, 9, 1> n;
  n << k.q_WN.conjugate() * (k.a_WN_W + Eigen::Vector3d(0.0, 0.0, gravity)), k.omega_N, k.beta_N;
  return n;
}

ImuSensor::ImuSensor(const ImuParams& params, Rng rng)
    : params_(params), rng_(rng), accel_bias_(params.accel_bias_mps2), gyro_bias_(params.gyro_bias_radps) {}

const Eigen::Matrix<double, 9, 1>& ImuSensor::sample(double t, const Eigen::Matrix<double, 9, 1>& truth) {
  const double dt = primed_ ? t - prev_t_ : 0.0;
  if (dt > 0.0) {
    accel_bias_ += rng_.normal3(params_.accel_bias_walk * std::sqrt(dt));
    gyro_bias_ += rng_.normal3(params_.gyro_bias_walk * std::sqrt(dt));
  }
  const Eigen::Vector3d a = truth.segment<3>(0) + accel_bias_ + rng_.normal3(params_.accel_noise_sigma_mps2);
  const Eigen::Vector3d w = truth.segment<3>(3) + gyro_bias_ + rng_.normal3(params_.gyro_noise_sigma_radps);
  Eigen::Vector3d beta = Eigen::Vector3d::Zero();
  if (params_.beta_mode == BetaMode::finite_difference && dt > 0.0) {
    const Eigen::Vector3d raw = (w - prev_omega_) / dt;
    const double tau = params_.beta_filter_time_constant_s;
    const double alpha = tau > 0.0 ? dt / (tau + dt) : 1.0;  // first-order low-pass
    beta = measured_.segment<3>(6) + alpha * (raw - measured_.segment<3>(6));
  }
  measured_ << a, w, beta;
  prev_omega_ = w;
  prev_t_ = t;
  primed_ = true;
  return measured_;
}

OdometrySensor::OdometrySensor(const OdometryParams& params, Rng rng) : params_(params), rng_(rng) {
  // Samples in flight at once: the latency in periods, plus the one being measured and a spare.
  line_.resize(static_cast<std::size_t>(std::ceil(params.latency_s * params.rate_hz)) + 2);
}

void OdometrySensor::sample(double t, double v_true_mps, double omega_true_radps) {
  UgvOdometry o;
  o.stamp_s = t;
  o.v_x_mps = (1.0 + params_.speed_scale_error) * v_true_mps + params_.speed_bias_mps +
              params_.speed_noise_sigma_mps * rng_.normal();
  o.v_y_mps = params_.speed_noise_sigma_mps * rng_.normal();
  o.omega_z_radps = (1.0 + params_.yaw_rate_scale_error) * omega_true_radps + params_.yaw_rate_bias_radps +
                    params_.yaw_rate_noise_sigma_radps * rng_.normal();
  o.seq = ++seq_;
  o.valid = true;
  if (size_ == line_.size()) {  // cannot happen with the sizing above; deliver the oldest early rather than lose it
    delivered_ = line_[head_];
    head_ = (head_ + 1) % line_.size(), --size_;
  }
  line_[(head_ + size_) % line_.size()] = o;
  ++size_;
}

const UgvOdometry& OdometrySensor::delivered(double t) {
  // 1 ns of slack: sample and delivery times are both multiples of the physics step.
  while (size_ > 0 && line_[head_].stamp_s + params_.latency_s <= t + 1e-9) {
    delivered_ = line_[head_];
    head_ = (head_ + 1) % line_.size(), --size_;
  }
  return delivered_;
}

}  // namespace conisim
