#include "conisim/dynamics/quadrotor.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "conisim/math/integrators.hpp"
#include "conisim/math/rotation.hpp"

namespace conisim {

void QuadrotorParams::validate(double gravity) const {
  const double f_max = thrust_to_weight * mass_kg * gravity / 4.0;
  if (min_rotor_thrust_N * 4.0 >= mass_kg * gravity)
    throw ValidationError("min_rotor_thrust_N", "idle thrust of four rotors (" + format_number(4 * min_rotor_thrust_N) +
                                                    " N) must stay below the weight (" +
                                                    format_number(mass_kg * gravity) + " N)");
  if (min_rotor_thrust_N >= f_max)
    throw ValidationError("min_rotor_thrust_N", "must be below the maximum rotor thrust");
}

QuadrotorState::Packed QuadrotorState::pack() const {
  Packed x;
  x << p_WB_W, v_WB_W, q_WB.w(), q_WB.x(), q_WB.y(), q_WB.z(), omega_B, rotor_speed;
  return x;
}

QuadrotorState QuadrotorState::unpack(const Packed& x) {
  QuadrotorState s;
  s.p_WB_W = x.segment<3>(0);
  s.v_WB_W = x.segment<3>(3);
  s.q_WB = Eigen::Quaterniond(x[6], x[7], x[8], x[9]);
  s.omega_B = x.segment<3>(10);
  s.rotor_speed = x.segment<4>(13);
  return s;
}

QuadrotorModel::QuadrotorModel(const QuadrotorParams& params, double gravity) : params_(params), gravity_(gravity) {
  J_ = params.inertia_kgm2.asDiagonal();
  J_inv_ = params.inertia_kgm2.cwiseInverse().asDiagonal();
  // X layout; rotors 0 and 2 spin one way, 1 and 3 the other, so their drag torques alternate.
  const double yaw_sign[4] = {-1.0, 1.0, -1.0, 1.0};
  for (int i = 0; i < 4; ++i) {
    const double az = deg2rad(45.0 + 90.0 * i);
    r_B_.col(i) = Eigen::Vector3d(params.arm_length_m * std::cos(az), params.arm_length_m * std::sin(az), 0.0);
    A_(0, i) = 1.0;
    A_(1, i) = r_B_(1, i);   // tau_x = y f
    A_(2, i) = -r_B_(0, i);  // tau_y = -x f
    A_(3, i) = yaw_sign[i] * params.rotor_torque_ratio_m;
  }
  A_inv_ = A_.inverse();
  f_max_ = params.thrust_to_weight * params.mass_kg * gravity / 4.0;
  w_max_ = std::sqrt(f_max_ / params.rotor_thrust_coeff);
}

double QuadrotorModel::hover_rotor_speed() const {
  return std::sqrt(params_.mass_kg * gravity_ / 4.0 / params_.rotor_thrust_coeff);
}

double QuadrotorModel::collective_thrust(const Eigen::Vector4d& w) const {
  return params_.rotor_thrust_coeff * w.squaredNorm() / params_.mass_kg;
}

QuadrotorState::Packed QuadrotorModel::derivative(const QuadrotorState::Packed& x, const Eigen::Vector4d& w_cmd) const {
  const Eigen::Vector3d v = x.segment<3>(3);
  const Vec4<double> q = x.segment<4>(6);
  const Eigen::Vector3d omega = x.segment<3>(10);
  const Eigen::Vector4d w = x.segment<4>(13);

  const Eigen::Vector4d f = params_.rotor_thrust_coeff * w.cwiseProduct(w);  // rotor thrusts (N)
  const Eigen::Vector4d wrench = A_ * f;                                     // [F, tau_B]
  const Eigen::Matrix3d R_WB = quat_to_matrix(q);
  const Eigen::Vector3d drag_W = -R_WB * params_.rotor_drag_per_mass.cwiseProduct(R_WB.transpose() * v);

  QuadrotorState::Packed xdot;
  xdot.segment<3>(0) = v;
  xdot.segment<3>(3) = R_WB.col(2) * (wrench[0] / params_.mass_kg) + drag_W - Eigen::Vector3d(0.0, 0.0, gravity_);
  xdot.segment<4>(6) = 0.5 * quat_mul<double>(q, quat_pure<double>(omega));
  xdot.segment<3>(10) = J_inv_ * (wrench.tail<3>() - omega.cross(J_ * omega));
  xdot.segment<4>(13) = (w_cmd - w) / params_.motor_time_constant_s;
  return xdot;
}

void QuadrotorModel::step(QuadrotorState& s, const Eigen::Vector4d& w_cmd, double h) const {
  QuadrotorState::Packed x =
      rk4_step(s.pack(), h, [&](const QuadrotorState::Packed& y) { return derivative(y, w_cmd); });
  x.segment<4>(6).normalize();
  s = QuadrotorState::unpack(x);
}

Eigen::Vector4d QuadrotorModel::mix(double force_N, const Eigen::Vector3d& tau_B) const {
  const double f_lo = params_.min_rotor_thrust_N, f_hi = f_max_;
  Eigen::Vector4d f = A_inv_ * Eigen::Vector4d(force_N, tau_B.x(), tau_B.y(), tau_B.z());
  // If the torque demand alone spans more than the thrust range, scale it down.
  const double mean = f.mean();
  const double spread = f.maxCoeff() - f.minCoeff();
  if (spread > f_hi - f_lo)
    f = Eigen::Vector4d::Constant(mean) + (f.array() - mean).matrix() * ((f_hi - f_lo) / spread);
  // Then shift all rotors together (changing only the collective) to fit the range.
  if (f.maxCoeff() > f_hi) f.array() -= f.maxCoeff() - f_hi;
  if (f.minCoeff() < f_lo) f.array() += f_lo - f.minCoeff();
  return f.cwiseMax(f_lo).cwiseMin(f_hi);
}

QuadrotorState QuadrotorModel::hover_state(const Eigen::Vector3d& p_WB_W, const Eigen::Quaterniond& q_WB) const {
  QuadrotorState s;
  s.p_WB_W = p_WB_W;
  s.q_WB = q_WB.normalized();
  s.rotor_speed.setConstant(hover_rotor_speed());
  return s;
}

void RateController::reset(const Eigen::Vector3d& omega_B) {
  integral_.setZero();
  omega_prev_ = omega_B;
  primed_ = true;
}

Eigen::Vector4d RateController::update(const QuadrotorModel& model, double thrust_mps2,
                                       const Eigen::Vector3d& omega_cmd_B, const Eigen::Vector3d& omega_meas_B,
                                       double dt) {
  const RateLoopParams& g = model.params().rate_loop;
  if (!primed_) reset(omega_meas_B);
  const Eigen::Vector3d err = omega_cmd_B - omega_meas_B;
  integral_ = (integral_ + err * dt).cwiseMax(-g.integral_limit_rad).cwiseMin(g.integral_limit_rad);
  const Eigen::Vector3d omega_dot_meas = (omega_meas_B - omega_prev_) / dt;
  omega_prev_ = omega_meas_B;
  const Eigen::Vector3d alpha_des =
      g.kp.cwiseProduct(err) + g.ki.cwiseProduct(integral_) - g.kd.cwiseProduct(omega_dot_meas);  // (rad/s^2)
  const Eigen::Vector3d J = model.params().inertia_kgm2;
  const Eigen::Vector3d tau_B = J.cwiseProduct(alpha_des) + omega_meas_B.cross(J.cwiseProduct(omega_meas_B));
  const Eigen::Vector4d f = model.mix(model.params().mass_kg * thrust_mps2, tau_B);
  return (f / model.params().rotor_thrust_coeff).cwiseSqrt();
}

}  // namespace conisim
