#pragma once
// Ground robot: planar differential-drive (unicycle) body with velocity and acceleration limits,
// a box body, and the IMU that yields the non-inertial quantities N = [a_IMU; Omega_N; beta].
// Truth side only; the UAV stack sees nothing of this but the IMU output.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <span>
#include <vector>

#include "conisim/core/fields.hpp"
#include "conisim/dynamics/ugv_odometry.hpp"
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

/// The UGV's wheel odometry: its body twist in N, as a differential-drive controller publishes it
/// (ros_controllers' diff_drive_controller). Defaults from a commodity UGV's published
/// configuration, Clearpath's Husky (husky/husky, husky_control/config/control.yaml): publish_rate
/// 50 Hz and twist_covariance_diagonal 0.001 (m/s)^2 on v_x and 0.03 (rad/s)^2 on omega_z, i.e. the
/// sigmas below; its velocity_rolling_window_size of 2 samples at that rate sets the latency (one
/// period). Systematic errors (scale, bias) default to a calibrated base (Borenstein and Feng, IEEE
/// Trans. Robot. Autom. 12(6), 1996: unequal wheel diameters and an uncertain effective wheelbase
/// are the dominant ones, and they are calibrated out); docs/coni_oa_dynamic.md measures how much
/// they matter. The unicycle has no slip, so the lateral speed is zero plus its noise.
struct OdometryParams {
  double rate_hz = 50.0;                      // publication rate (Hz); divides the physics rate
  double speed_noise_sigma_mps = 0.0316;      // white noise on v_x and v_y per sample (m/s)
  double yaw_rate_noise_sigma_radps = 0.173;  // white noise on omega_z per sample (rad/s)
  double speed_bias_mps = 0.0;                // constant offset on v_x (m/s)
  double yaw_rate_bias_radps = 0.0;           // constant offset on omega_z (rad/s)
  double speed_scale_error = 0.0;             // v_x measured = (1 + e) v_x: wheel radius error (-)
  double yaw_rate_scale_error = 0.0;          // omega_z measured = (1 + e) omega_z: wheelbase error (-)
  double latency_s = 0.02;                    // from measurement to the UAV stack (s)

  template <class A> void visit(A& a) {
    a("rate_hz", rate_hz, "Hz", Check::positive());
    a("speed_noise_sigma_mps", speed_noise_sigma_mps, "m/s", Check::non_negative());
    a("yaw_rate_noise_sigma_radps", yaw_rate_noise_sigma_radps, "rad/s", Check::non_negative());
    a("speed_bias_mps", speed_bias_mps, "m/s", Check::any());
    a("yaw_rate_bias_radps", yaw_rate_bias_radps, "rad/s", Check::any());
    a("speed_scale_error", speed_scale_error, "-", Check{-1.0, 10.0, true, true});
    a("yaw_rate_scale_error", yaw_rate_scale_error, "-", Check{-1.0, 10.0, true, true});
    a("latency_s", latency_s, "s", Check{0.0, 10.0, true, true});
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
  OdometryParams odometry;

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
    a("odometry", odometry);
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

/// Wheel odometry sampled at its rate, delivered after its latency. Mutable workspace with its
/// own random stream; the delay line is sized at construction (no allocation per sample).
class OdometrySensor {
 public:
  OdometrySensor(const OdometryParams& params, Rng rng);
  /// Measures the true forward speed (m/s) and yaw rate (rad/s) at simulated time t.
  void sample(double t, double v_true_mps, double omega_true_radps);
  /// The newest sample whose latency has passed at time t; `valid` false before the first.
  const UgvOdometry& delivered(double t);

 private:
  OdometryParams params_;
  Rng rng_;
  std::vector<UgvOdometry> line_;  // ring of the samples still in flight, oldest at head_
  std::size_t head_ = 0, size_ = 0;
  std::int64_t seq_ = 0;
  UgvOdometry delivered_;
};

}  // namespace conisim
