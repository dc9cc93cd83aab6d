#pragma once
// The output grid every baseline shares and the flatness step that turns a planned (p, v, a) in N
// into a reference point for the NMPC: the same Eq. 15 attitude CoNi-OA and the task use.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "conisim/core/fields.hpp"
#include "conisim/planning/planner.hpp"

namespace conisim {

struct ReferenceParams {
  int horizon = 20;             // reference points per plan (the NMPC's horizon)
  double dt_s = 0.1;            // their spacing (s); must equal uav_controller.mpc.dt_s
  double theta_low_deg = 30.0;  // lowest elevation of the thrust axis above N's x-y plane (deg)

  template <class A> void visit(A& a) {
    a("horizon", horizon, "", Check{1.0, 1000.0, false, false});
    a("dt_s", dt_s, "s", Check::positive());
    a("theta_low_deg", theta_low_deg, "deg", Check{0.0, 90.0, true, true});
  }
};

/// The reference point for a planned position, velocity and acceleration in N (m, m/s, m/s^2):
/// Eq. 15's attitude (thrust axis along a + fictitious terms + a_IMU from n_hat, x towards N's x,
/// at least theta_low above N's x-y plane), its sign continued from q_prev, u = [|thrust|, 0, 0, 0].
ReferencePoint flat_reference_point(double theta_low_deg, double t_s, const Eigen::Vector3d& p_N,
                                    const Eigen::Vector3d& v_N, const Eigen::Vector3d& a_N,
                                    const Eigen::Matrix<double, 9, 1>& n_hat, const Eigen::Quaterniond& q_prev);

}  // namespace conisim
