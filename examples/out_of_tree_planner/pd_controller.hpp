#pragma once
// A cascaded PD position + attitude controller in N, as a conisim controller plugin: what a group
// brings when it has its own controller rather than an NMPC. It tracks the reference's first point
// (ref.dt_s ahead) and inverts the non-inertial model of the paper's Eq. 1 for the thrust vector:
//   f_N = a_des + a_IMU_N + 2 Omega_N x v + Omega_N x (Omega_N x p)        (beta taken as 0, as the paper)
//   a_des = a_ref + k_p (p_ref - p) + k_d (v_ref - v)
// T = f_N . z_B (clipped), z_des = f_N / |f_N| with x towards N's x (Eq. 15's convention), and the
// body rate from the attitude error (Lee, Leok, McClamroch, CDC 2010) plus N's own rotation.
#include <conisim/control/plugin_api.hpp>

#include <algorithm>
#include <cmath>

namespace apf {

struct PdParams {
  double k_p = 4.0;              // position gain (1/s^2)
  double k_d = 3.0;              // velocity gain (1/s)
  double k_att = 8.0;            // attitude gain (1/s)
  double thrust_min_mps2 = 2.0;  // collective thrust bounds (m/s^2), CoNi-MPC's
  double thrust_max_mps2 = 20.0;
  double rate_max_radps = 3.14;  // body-rate bound (rad/s), CoNi-MPC's
  double tilt_max_deg = 45.0;    // the thrust axis is kept within this of N's z (deg)

  template <class A> void visit(A& a) {
    a("k_p", k_p, "1/s^2", conisim::Check::non_negative());
    a("k_d", k_d, "1/s", conisim::Check::non_negative());
    a("k_att", k_att, "1/s", conisim::Check::positive());
    a("thrust_min_mps2", thrust_min_mps2, "m/s^2", conisim::Check::non_negative());
    a("thrust_max_mps2", thrust_max_mps2, "m/s^2", conisim::Check::positive());
    a("rate_max_radps", rate_max_radps, "rad/s", conisim::Check::positive());
    a("tilt_max_deg", tilt_max_deg, "deg", conisim::Check{0.0, 90.0, true, true});
  }
  void validate() const {
    if (!(thrust_min_mps2 < thrust_max_mps2))
      throw conisim::ValidationError("thrust_max_mps2", "must exceed thrust_min_mps2");
  }
};

class PdController final : public conisim::UavController {
 public:
  PdController(const PdParams& p, double gravity_mps2) : p_(p), g_(gravity_mps2) {}
  const char* name() const override { return "pd_attitude"; }
  const conisim::ControlReport& report() const override { return report_; }
  bool tracks_reference() const override { return true; }

  conisim::ControlStatus compute(const conisim::Observation& obs, const conisim::ReferenceTrajectory& ref,
                                 double /*budget_s*/, conisim::ControlInput* u) override {
    const Eigen::Vector3d& p = obs.x_hat.p_NB_N;
    const Eigen::Vector3d& v = obs.x_hat.v_NB_N;
    const Eigen::Matrix3d R = obs.x_hat.q_NB.normalized().toRotationMatrix();  // B in N
    const Eigen::Vector3d a_imu = obs.n_hat.head<3>(), omega_N = obs.n_hat.segment<3>(3);
    Eigen::Vector3d p_ref = p, v_ref = Eigen::Vector3d::Zero(), a_ref = Eigen::Vector3d::Zero();
    if (!ref.points.empty()) {
      p_ref = ref.points[0].p_NB_N, v_ref = ref.points[0].v_NB_N;
      if (ref.points.size() > 1) a_ref = (ref.points[1].v_NB_N - ref.points[0].v_NB_N) / ref.dt_s;
    }
    const Eigen::Vector3d a_des = a_ref + p_.k_p * (p_ref - p) + p_.k_d * (v_ref - v);
    Eigen::Vector3d f = a_des + a_imu + 2.0 * omega_N.cross(v) + omega_N.cross(omega_N.cross(p));
    // Keep the thrust axis within tilt_max of N's z: shorten the horizontal part.
    const double max_h = std::max(f.z(), 0.1 * g_) * std::tan(p_.tilt_max_deg * M_PI / 180.0);
    if (f.head<2>().norm() > max_h) f.head<2>() *= max_h / f.head<2>().norm();
    if (f.z() < 0.1 * g_) f.z() = 0.1 * g_;
    const Eigen::Vector3d z_d = f.normalized();
    const Eigen::Vector3d y_d = z_d.cross(Eigen::Vector3d::UnitX()).normalized();
    Eigen::Matrix3d R_d;
    R_d << y_d.cross(z_d), y_d, z_d;
    const Eigen::Matrix3d E = 0.5 * (R_d.transpose() * R - R.transpose() * R_d);
    const Eigen::Vector3d e_R(E(2, 1), E(0, 2), E(1, 0));
    // q_dot = -1/2 Omega_N q + 1/2 q Omega_B: holding the attitude in N needs Omega_B = R^T Omega_N.
    Eigen::Vector3d w = R.transpose() * omega_N - p_.k_att * e_R;
    for (int i = 0; i < 3; ++i) w[i] = std::clamp(w[i], -p_.rate_max_radps, p_.rate_max_radps);
    u->thrust_mps2 = std::clamp(f.dot(R.col(2)), p_.thrust_min_mps2, p_.thrust_max_mps2);
    u->omega_B = w;
    report_ = {};
    return conisim::ControlStatus::ok;
  }

 private:
  PdParams p_;
  double g_;
  conisim::ControlReport report_;
};

}  // namespace apf
