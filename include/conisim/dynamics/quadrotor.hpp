#pragma once
// World-frame quadrotor: rigid body, four rotors with first-order motor lag and thrust limits,
// linear rotor drag, and the inner body-rate loop that turns the command u = [T, Omega_B]
// (the NMPC's input) into rotor speed commands. Truth side only.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "conisim/core/fields.hpp"

namespace conisim {

/// Gains of the body-rate PID, as angular accelerations per rate error (so they scale with J).
struct RateLoopParams {
  double rate_hz = 1000.0;               // loop rate (Hz); >= 500, divides the physics rate
  Eigen::Vector3d kp{70.0, 70.0, 35.0};  // (1/s)
  Eigen::Vector3d ki{0.0, 0.0, 0.0};     // (1/s^2); 0: the simulated airframe has no torque
                                         // bias to reject, and an integrator on this type-1
                                         // plant only adds a slow tail (docs/dynamics.md)
  Eigen::Vector3d kd{1.6, 1.6, 0.8};     // (-), on the measured rate (no derivative kick)
  double integral_limit_rad = 0.5;       // |integral of rate error| cap (rad), anti-windup

  template <class A> void visit(A& a) {
    a("rate_hz", rate_hz, "Hz", Check::at_least(500.0));
    a("kp", kp, "1/s", Check::non_negative());
    a("ki", ki, "1/s^2", Check::non_negative());
    a("kd", kd, "-", Check::non_negative());
    a("integral_limit_rad", integral_limit_rad, "rad", Check::non_negative());
  }
};

/// Physical parameters. Mass and thrust-to-weight are the paper's platform (974.4 g, 2.78 on 6S);
/// the rest are typical of a 0.9-1 kg, 5-inch-class quadrotor and are documented in configs/uav.yaml.
struct QuadrotorParams {
  double mass_kg = 0.974;
  Eigen::Vector3d inertia_kgm2{0.0049, 0.0049, 0.0088};  // principal moments (kg m^2)
  double arm_length_m = 0.125;                           // centre to rotor axis (m), X layout
  double thrust_to_weight = 2.78;                        // all rotors at full thrust / weight (-)
  double rotor_thrust_coeff = 2.0e-6;                    // f = k_f w^2 (N s^2/rad^2)
  double rotor_torque_ratio_m = 0.016;                   // yaw drag torque per rotor thrust (m)
  double motor_time_constant_s = 0.033;                  // first-order rotor speed lag (s)
  double min_rotor_thrust_N = 0.0;                       // idle thrust per rotor (N)
  Eigen::Vector3d rotor_drag_per_mass{0.3, 0.3, 0.0};    // linear rotor drag D (1/s): a_drag = -R D R^T v
  double collision_radius_m = 0.2;                       // sphere enclosing the vehicle (m)
  RateLoopParams rate_loop;

  template <class A> void visit(A& a) {
    a("mass_kg", mass_kg, "kg", Check::positive());
    a("inertia_kgm2", inertia_kgm2, "kg m^2", Check::positive());
    a("arm_length_m", arm_length_m, "m", Check::positive());
    a("thrust_to_weight", thrust_to_weight, "-", Check{1.0, 20.0, true, false});
    a("rotor_thrust_coeff", rotor_thrust_coeff, "N s^2/rad^2", Check::positive());
    a("rotor_torque_ratio_m", rotor_torque_ratio_m, "m", Check::positive());
    a("motor_time_constant_s", motor_time_constant_s, "s", Check::positive());
    a("min_rotor_thrust_N", min_rotor_thrust_N, "N", Check::non_negative());
    a("rotor_drag_per_mass", rotor_drag_per_mass, "1/s", Check::non_negative());
    a("collision_radius_m", collision_radius_m, "m", Check::positive());
    a("rate_loop", rate_loop);
  }
  /// Cross-field checks; throws conisim::ValidationError naming the key.
  void validate(double gravity) const;
};

/// Full world-frame state. Packed layout for the integrator: [p(3) v(3) q(4, wxyz) omega(3) w(4)].
struct QuadrotorState {
  Eigen::Vector3d p_WB_W = Eigen::Vector3d::Zero();  // (m)
  Eigen::Vector3d v_WB_W = Eigen::Vector3d::Zero();  // (m/s)
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();
  Eigen::Vector3d omega_B = Eigen::Vector3d::Zero();      // body rate (rad/s)
  Eigen::Vector4d rotor_speed = Eigen::Vector4d::Zero();  // (rad/s)

  using Packed = Eigen::Matrix<double, 17, 1>;
  Packed pack() const;
  static QuadrotorState unpack(const Packed& x);
};

/// Immutable model: parameters plus derived constants (allocation matrix, limits).
class QuadrotorModel {
 public:
  QuadrotorModel(const QuadrotorParams& params, double gravity);

  const QuadrotorParams& params() const { return params_; }
  double gravity() const { return gravity_; }
  double max_rotor_thrust() const { return f_max_; }  // (N)
  double max_rotor_speed() const { return w_max_; }   // (rad/s)
  double hover_rotor_speed() const;                   // (rad/s)
  /// Rotor positions in B (m) and yaw-torque signs; rotor i at azimuth 45 + 90 i deg.
  const Eigen::Matrix<double, 3, 4>& rotor_positions_B() const { return r_B_; }
  /// [F; tau_B] = A f, with f the four rotor thrusts (N).
  const Eigen::Matrix4d& allocation() const { return A_; }

  /// Time derivative of the packed state for held rotor speed commands (rad/s).
  QuadrotorState::Packed derivative(const QuadrotorState::Packed& x, const Eigen::Vector4d& w_cmd) const;
  /// One RK4 step of length h (s); renormalises the quaternion.
  void step(QuadrotorState& s, const Eigen::Vector4d& w_cmd, double h) const;

  /// Mass-normalised collective thrust (m/s^2) the rotors produce at the given speeds.
  double collective_thrust(const Eigen::Vector4d& rotor_speed) const;
  /// Rotor thrusts (N) realising collective force F (N) and body torque tau_B (N m) within the
  /// thrust limits; attitude has priority over collective thrust when they conflict.
  Eigen::Vector4d mix(double force_N, const Eigen::Vector3d& tau_B) const;
  /// Hover-equilibrium state at a pose.
  QuadrotorState hover_state(const Eigen::Vector3d& p_WB_W, const Eigen::Quaterniond& q_WB) const;

 private:
  QuadrotorParams params_;
  double gravity_;
  Eigen::Matrix3d J_, J_inv_;
  Eigen::Matrix<double, 3, 4> r_B_;
  Eigen::Matrix4d A_, A_inv_;
  double f_max_, w_max_;
};

/// Inner body-rate loop (PID on the rate error, derivative on the measurement, integral clamp).
/// Mutable workspace; the model is passed in.
class RateController {
 public:
  void reset(const Eigen::Vector3d& omega_B);
  /// Rotor speed commands (rad/s) for the command [T (m/s^2), omega_cmd_B (rad/s)] given the
  /// measured body rate; dt is the loop period (s).
  Eigen::Vector4d update(const QuadrotorModel& model, double thrust_mps2, const Eigen::Vector3d& omega_cmd_B,
                         const Eigen::Vector3d& omega_meas_B, double dt);

 private:
  Eigen::Vector3d integral_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d omega_prev_ = Eigen::Vector3d::Zero();
  bool primed_ = false;
};

}  // namespace conisim
