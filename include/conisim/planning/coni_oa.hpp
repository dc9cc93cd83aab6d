#pragma once
// CoNi-OA (Zhang, Chen et al.): sample-based modulation of a proportional velocity field by the
// raw LiDAR points in N (Eqs. 5-12, after Huber et al.'s FOA), rolled out as a trajectory that
// obeys the non-inertial quadrotor model (Eqs. 13-15, Algorithms 1-2). This file holds the
// double-precision reference implementation of every step.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <span>

#include "conisim/core/simd.hpp"
#include "conisim/planning/planner.hpp"

namespace conisim {

struct ConiOaParams {
  double d_scal_m = 0.1122;      // D_scal of Eq. 7 (m); calibrated, docs/coni_oa.md
  double power_s = 2.0;          // s of Eq. 7 (-)
  double robot_radius_m = 0.2;   // R of Eq. 7: the UAV's collision sphere (m)
  double w_max = 3.0;            // w_max of Eq. 6 (-); tuned (results/tuning/), calibrated 6.39 (docs/coni_oa.md)
  double min_distance_m = 1e-3;  // D_o floor: all D_o are shifted so the least is this (FOA's rule) (m)
  double k_p = 5.0;              // proportional gain of Eq. 13 (1/s); tuned (results/tuning/)
  double tail_power_c = 2.0;     // c of Eq. 12 (the paper: 2)
  double theta_low_deg = 30.0;   // lowest elevation of the thrust axis above N's x-y plane (deg)
  int horizon = 20;              // h of Algorithm 2 (matches the NMPC horizon)
  double dt_s = 0.1;             // dt of Algorithm 2 (s)
  // conisim's additions (docs/coni_oa.md, "Beyond the paper"); 0 / false gives Eq. 13 as printed.
  bool task_feedforward = true;   // v_init adds the task trajectory's velocity (no lag on moving goals)
  double escape_speed_mps = 0.0;  // v_init adds an escape along r: M v = 0 when v_init = 0 (m/s)
  double escape_onset = 1.0;      // raw weight sum (Eq. 7) where the escape starts; full at w_max (-)
  bool planar = true;             // r from horizontal offsets only (FOA's 2D field); false: the paper's 3D
  /// bound() of Eq. 13 clips v_init to this norm (m/s). The paper prints the clip at 1.0, which
  /// also caps the UAV's speed in N below the fast UGV's 1.5 m/s (docs/fidelity.md).
  double speed_cap_mps = 1.0;
  /// The published form in one switch: task_feedforward false, escape_speed_mps 0, planar false
  /// and speed_cap_mps 1.0, whatever those keys say (the unpublished D_scal, w_max and k_p keep
  /// their values: the paper gives none to return to).
  bool paper_form = false;

  template <class A> void visit(A& a) {
    a("d_scal_m", d_scal_m, "m", Check::positive());
    a("power_s", power_s, "-", Check::positive());
    a("robot_radius_m", robot_radius_m, "m", Check::non_negative());
    a("w_max", w_max, "-", Check::positive());
    a("min_distance_m", min_distance_m, "m", Check::positive());
    a("k_p", k_p, "1/s", Check::positive());
    a("tail_power_c", tail_power_c, "-", Check::positive());
    a("theta_low_deg", theta_low_deg, "deg", Check{0.0, 90.0, true, true});
    a("horizon", horizon, "", Check{1.0, 1000.0, false, false});
    a("dt_s", dt_s, "s", Check::positive());
    a("task_feedforward", task_feedforward, "", Check::any());
    a("escape_speed_mps", escape_speed_mps, "m/s", Check::non_negative());
    a("escape_onset", escape_onset, "-", Check::non_negative());
    a("planar", planar, "", Check::any());
    a("speed_cap_mps", speed_cap_mps, "m/s", Check::positive());
    a("paper_form", paper_form, "", Check::any());
  }
};

/// Where coni_oa_dynamic takes N's angular velocity Omega from.
enum class OmegaSource { imu, odometry };
inline constexpr EnumLabel<OmegaSource> kOmegaSourceLabels[] = {{OmegaSource::imu, "imu"},
                                                                {OmegaSource::odometry, "odometry"}};
inline std::span<const EnumLabel<OmegaSource>> enum_labels(OmegaSource) { return kOmegaSourceLabels; }

/// Which part of the obstacles' velocity v_obs coni_oa_dynamic modulates against: all of it (the
/// moving-obstacle form as written), or only its component towards the UAV along r, max(0, n.v_obs) n
/// with n = r/|r| (docs/coni_oa_dynamic.md, "Which velocity": the tangential part makes no
/// collision, yet the tangential gain lambda_t up to 2 turns it into a reference velocity of up to
/// |v_obs| against it).
enum class VelocityPart { full, approach };
inline constexpr EnumLabel<VelocityPart> kVelocityPartLabels[] = {{VelocityPart::full, "full"},
                                                                  {VelocityPart::approach, "approach"}};
inline std::span<const EnumLabel<VelocityPart>> enum_labels(VelocityPart) { return kVelocityPartLabels; }

/// coni_oa_dynamic's own options (docs/coni_oa_dynamic.md); the field's gains are coni_oa's. Not
/// the paper's method: the modulation acts on the velocity relative to the obstacles, whose
/// velocity in N follows from N's twist, v_o = -(v_N + Omega x xi_o), for points fixed in the world.
struct DynamicFieldParams {
  OmegaSource omega_source = OmegaSource::imu;  // the IMU's gyro (3D, 200 Hz) or the odometry's yaw rate
  /// Over the horizon, and from the LiDAR frame's time to now, the cloud moves rigidly with N's
  /// twist (held constant); false: the cloud stays where the frame saw it, as in CoNi-OA.
  bool predict_cloud_motion = true;
  double speed_cap_mps = 0.0;                           // bound() of v_init (Eq. 13) (m/s); 0: coni_oa's speed_cap_mps
  double max_speed_mps = 0.0;                           // clip of the modulated velocity (m/s); 0: none
  VelocityPart velocity_part = VelocityPart::approach;  // measured in Table I (docs/coni_oa_dynamic.md)

  template <class A> void visit(A& a) {
    a("omega_source", omega_source, "", Check::any());
    a("velocity_part", velocity_part, "", Check::any());
    a("predict_cloud_motion", predict_cloud_motion, "", Check::any());
    a("speed_cap_mps", speed_cap_mps, "m/s", Check::non_negative());
    a("max_speed_mps", max_speed_mps, "m/s", Check::non_negative());
  }
};

/// The parameters a planner built from `p` runs with: `p`, or with paper_form its published form.
ConiOaParams effective_params(const ConiOaParams& p);

/// Weighted reference direction r(xi) of Eqs. 5-7 over the points (m, in N). `raw_weight_sum`,
/// when given, receives the sum of the w_hat_o of Eq. 7 before Eq. 6's normalisation; `centroid`
/// the points' mean under those weights, sum w_o xi_o / sum w_o (m; xi itself without points).
Eigen::Vector3d reference_direction(const ConiOaParams& p, const Eigen::Vector3d& xi,
                                    std::span<const Eigen::Vector3f> points, double* raw_weight_sum = nullptr,
                                    Eigen::Vector3d* centroid = nullptr);
/// Points as structure-of-arrays floats, the layout the vectorised kernel reads. Reused storage.
struct PointsSoA {
  static constexpr std::size_t kLanes = 16;          // the kernel's fixed number of float partial sums
  static constexpr std::size_t kBlock = 512;         // points per block; block sums are added in double
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // floats hold point - origin (keeps them small)
  std::vector<float> x, y, z;                        // padded with zeros to whole kLanes chunks
  std::size_t count = 0;                             // the points (x.size() is the padded length)
  std::span<const Eigen::Vector3f> source;           // the points themselves, for the exact near terms
  std::vector<int> near_blocks;                      // workspace: first indices of blocks holding near points
  std::vector<float> block_dist_min;                 // workspace: the least float |xi - xi_o| per block (m)
  /// The kernel's vector instructions (default simd_level()); no level changes a bit.
  SimdLevel simd = simd_level();
  void assign(std::span<const Eigen::Vector3f> points, const Eigen::Vector3d& origin);
  std::size_t size() const { return count; }
};

/// The same r(xi) as reference_direction, in float SIMD. Points within 5 cm of the robot sphere,
/// where float rounding of D_o would show in w = (D_scal / D_o)^2, are summed in double; the
/// floor shift reruns the pass. Needs power_s == 2 (the paper's setting); within 1e-5 relative of
/// the double path (test ConiOa.SimdPathMatchesTheDoubleReference).
Eigen::Vector3d reference_direction_simd(const ConiOaParams& p, const Eigen::Vector3d& xi, PointsSoA& points,
                                         double* raw_weight_sum = nullptr, Eigen::Vector3d* centroid = nullptr);
/// conisim's escape velocity (not in the paper): escape_speed along r / max(1, |r|), faded in as
/// the raw weight sum rises from escape_onset to w_max (where Eq. 6 saturates).
Eigen::Vector3d escape_velocity(const ConiOaParams& p, const Eigen::Vector3d& r, double raw_weight_sum);

/// Basis E(xi) of Algorithm 1: symmetric, orthonormal, E e1 parallel to r with r^T E e1 >= 0.
Eigen::Matrix3d basis_matrix(const Eigen::Vector3d& r);
/// lambda_r (Eqs. 8-9) and lambda_t (Eq. 10) before the tail blend.
double lambda_r(double r_norm, bool flip);
double lambda_t(double r_norm);
/// M(xi, v) = E D E^T with the tail-effect blend of Eqs. 11-12; identity when r = 0.
Eigen::Matrix3d modulation_matrix(const ConiOaParams& p, const Eigen::Vector3d& r, const Eigen::Vector3d& v);
/// coni_oa_dynamic's `approach` velocity: the part of v_obs (m/s) along n = r/|r| that moves the
/// points towards the UAV, max(0, n.v_obs) n; zero when r = 0.
Eigen::Vector3d approach_velocity(const Eigen::Vector3d& r, const Eigen::Vector3d& v_obs);
/// bound() of Eq. 13: the vector clipped to norm `cap` (the paper: 1).
Eigen::Vector3d bound_norm(const Eigen::Vector3d& x, double cap = 1.0);
/// Pose of N(t) in N(0) under N's body twist held constant: v (m/s) and Omega (rad/s), both in N,
/// over t (s): the SE(3) exponential. A point fixed in the world at x0 in N(0) is at
/// R^T (x0 - p) in N(t).
struct FramePrediction {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
};
FramePrediction predict_frame(const Eigen::Vector3d& v_N, const Eigen::Vector3d& omega_N, double t);
/// Velocity in N of a point fixed in the world at xi_o in N (m/s): -(v_N + Omega x xi_o).
inline Eigen::Vector3d static_point_velocity(const Eigen::Vector3d& v_N, const Eigen::Vector3d& omega_N,
                                             const Eigen::Vector3d& xi_o) {
  return -(v_N + omega_N.cross(xi_o));
}

/// Reference attitude from the modulated acceleration (Eq. 15, cone limit, x_C = N's x axis).
Eigen::Quaterniond reference_attitude(const ConiOaParams& p, const Eigen::Vector3d& a_ref, const Eigen::Vector3d& p_ref,
                                      const Eigen::Vector3d& v_ref, const Eigen::Matrix<double, 9, 1>& n);

class ConiOaPlanner final : public LocalPlanner {
 public:
  /// `dynamics_aware` false gives the foa_pointmass ablation: same field, level attitude. With
  /// `dynamic`, coni_oa_dynamic: the moving-obstacle form xi_dot = M (v_init - v_obs) + v_obs.
  explicit ConiOaPlanner(const ConiOaParams& params, bool dynamics_aware = true,
                         std::optional<DynamicFieldParams> dynamic = std::nullopt)
      : params_(effective_params(params)), dynamics_aware_(dynamics_aware), dynamic_(dynamic) {}
  const char* name() const override {
    return dynamic_ ? "coni_oa_dynamic" : (dynamics_aware_ ? "coni_oa" : "foa_pointmass");
  }
  PlanSummary plan(const PlannerInput& in, ReferenceTrajectory* out) override;
  /// The vector instructions of the Eq. 5-7 kernel (default simd_level()); no level changes a bit.
  void set_simd_level(SimdLevel level) { soa_.simd = level; }

 private:
  ConiOaParams params_;
  bool dynamics_aware_;
  std::optional<DynamicFieldParams> dynamic_;
  PointsSoA soa_;  // workspace
};

}  // namespace conisim
