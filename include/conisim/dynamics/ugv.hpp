#pragma once
// Ground robot: planar differential-drive (unicycle) body with velocity and acceleration limits,
// a box body, and the IMU that yields the non-inertial quantities N = [a_IMU; Omega_N; beta].
// Truth side only; the UAV stack sees nothing of this but the IMU output.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <span>

#include "conisim/core/fields.hpp"
#include "conisim/math/rng.hpp"

namespace conisim {

/// How the UAV stack's estimate of the UGV's angular acceleration beta is formed.
enum class BetaMode { zero, finite_difference };
inline constexpr EnumLabel<BetaMode> kBetaModeLabels[] = {{BetaMode::zero, "zero"},
                                                          {BetaMode::finite_difference, "finite_difference"}};
inline std::span<const EnumLabel<BetaMode>> enum_labels(BetaMode) { return kBetaModeLabels; }

/// The UGV's IMU, mounted at the origin of N with N's axes.
struct ImuParams {
  double rate_hz = 200.0;                                     // sample rate (Hz); divides the physics rate
  double accel_noise_sigma_mps2 = 0.02;                       // white noise per sample (m/s^2)
  double gyro_noise_sigma_radps = 0.002;                      // white noise per sample (rad/s)
  Eigen::Vector3d accel_bias_mps2 = Eigen::Vector3d::Zero();  // initial bias (m/s^2)
  Eigen::Vector3d gyro_bias_radps = Eigen::Vector3d::Zero();  // initial bias (rad/s)
  double accel_bias_walk = 0.0;                               // bias random walk (m/s^2/sqrt(s))
  double gyro_bias_walk = 0.0;                                // bias random walk (rad/s/sqrt(s))
  BetaMode beta_mode = BetaMode::zero;                        // the paper sets beta = 0
  double beta_filter_time_constant_s = 0.05;                  // low-pass on the differenced rate (s); 0 = raw

  template <class A> void visit(A& a) {
    a("rate_hz", rate_hz, "Hz", Check::positive());
    a("accel_noise_sigma_mps2", accel_noise_sigma_mps2, "m/s^2", Check::non_negative());
    a("gyro_noise_sigma_radps", gyro_noise_sigma_radps, "rad/s", Check::non_negative());
    a("accel_bias_mps2", accel_bias_mps2, "m/s^2", Check::any());
    a("gyro_bias_radps", gyro_bias_radps, "rad/s", Check::any());
    a("accel_bias_walk", accel_bias_walk, "m/s^2/sqrt(s)", Check::non_negative());
    a("gyro_bias_walk", gyro_bias_walk, "rad/s/sqrt(s)", Check::non_negative());
    a("beta_mode", beta_mode, "", Check::any());
    a("beta_filter_time_constant_s", beta_filter_time_constant_s, "s", Check::non_negative());
  }
};

struct UgvParams {
  Eigen::Vector3d body_size_m{0.60, 0.45, 0.30};  // box length, width, height (m)
  double frame_height_m = 0.30;                   // N's origin (deck top centre) above ground (m)
  double v_max_mps = 0.5;                         // |forward speed| limit (m/s); slow class
  double omega_max_radps = 0.5;                   // |yaw rate| limit (rad/s); slow class
  double a_max_mps2 = 1.0;                        // |forward acceleration| limit (m/s^2)
  double alpha_max_radps2 = 2.0;                  // |yaw acceleration| limit (rad/s^2)
  double velocity_time_constant_s = 0.2;          // speed tracking lag (s)
  double yaw_rate_time_constant_s = 0.1;          // yaw-rate tracking lag (s)
  ImuParams imu;

  template <class A> void visit(A& a) {
    a("body_size_m", body_size_m, "m", Check::positive());
    a("frame_height_m", frame_height_m, "m", Check::positive());
    a("v_max_mps", v_max_mps, "m/s", Check::positive());
    a("omega_max_radps", omega_max_radps, "rad/s", Check::positive());
    a("a_max_mps2", a_max_mps2, "m/s^2", Check::positive());
    a("alpha_max_radps2", alpha_max_radps2, "rad/s^2", Check::positive());
    a("velocity_time_constant_s", velocity_time_constant_s, "s", Check::positive());
    a("yaw_rate_time_constant_s", yaw_rate_time_constant_s, "s", Check::positive());
    a("imu", imu);
  }
};

/// Planar state. Packed layout: [x, y, yaw, v, omega].
struct UgvState {
  double x_m = 0.0, y_m = 0.0, yaw_rad = 0.0;
  double v_mps = 0.0;        // forward speed (m/s)
  double omega_radps = 0.0;  // yaw rate (rad/s)

  using Packed = Eigen::Matrix<double, 5, 1>;
  Packed pack() const { return Packed(x_m, y_m, yaw_rad, v_mps, omega_radps); }
  static UgvState unpack(const Packed& p) { return {p[0], p[1], p[2], p[3], p[4]}; }
};

/// Commanded forward speed and yaw rate.
struct UgvCommand {
  double v_mps = 0.0;
  double omega_radps = 0.0;
};

/// 3D kinematics of frame N in W at one instant (what relative states and the IMU are made of).
struct FrameKinematics {
  Eigen::Vector3d p_WN_W, v_WN_W, a_WN_W;  // (m), (m/s), (m/s^2)
  Eigen::Quaterniond q_WN;
  Eigen::Vector3d omega_N, beta_N;  // body rate (rad/s) and angular acceleration (rad/s^2), in N
};

class UgvModel {
 public:
  explicit UgvModel(const UgvParams& params) : params_(params) {}
  const UgvParams& params() const { return params_; }

  /// Forward and yaw accelerations the drive produces for a command (limits applied).
  Eigen::Vector2d accelerations(const UgvState::Packed& x, const UgvCommand& cmd) const;
  UgvState::Packed derivative(const UgvState::Packed& x, const UgvCommand& cmd) const;
  void step(UgvState& s, const UgvCommand& cmd, double h) const;
  /// Kinematics of N for state s under held command cmd (its accelerations enter a and beta).
  FrameKinematics kinematics(const UgvState& s, const UgvCommand& cmd) const;

 private:
  UgvParams params_;
};

/// True non-inertial quantities [a_IMU; Omega_N; beta] of a frame: a_IMU = R_WN^T (a_WN + g e_z).
Eigen::Matrix<double, 9, 1> true_noninertial(const FrameKinematics& k, double gravity);

/// IMU sampling with white noise, random-walk bias and the configured beta estimate.
/// Mutable workspace with its own random stream.
class ImuSensor {
 public:
  ImuSensor(const ImuParams& params, Rng rng);
  /// Sample at simulated time t from the true quantities; returns the measured N.
  const Eigen::Matrix<double, 9, 1>& sample(double t, const Eigen::Matrix<double, 9, 1>& truth);
  const Eigen::Matrix<double, 9, 1>& last() const { return measured_; }

 private:
  ImuParams params_;
  Rng rng_;
  Eigen::Vector3d accel_bias_, gyro_bias_;
  Eigen::Matrix<double, 9, 1> measured_ = Eigen::Matrix<double, 9, 1>::Zero();
  Eigen::Vector3d prev_omega_ = Eigen::Vector3d::Zero();
  double prev_t_ = 0.0;
  bool primed_ = false;
};

}  // namespace conisim
