#include "conisim/planning/reference.hpp"

#include "conisim/planning/coni_oa.hpp"

namespace conisim {

ReferencePoint flat_reference_point(double theta_low_deg, double t_s, const Eigen::Vector3d& p_N,
                                    const Eigen::Vector3d& v_N, const Eigen::Vector3d& a_N,
                                    const Eigen::Matrix<double, 9, 1>& n_hat, const Eigen::Quaterniond& q_prev) {
  ConiOaParams attitude;
  attitude.theta_low_deg = theta_low_deg;
  const Eigen::Vector3d a_imu = n_hat.segment<3>(0), omega = n_hat.segment<3>(3), beta = n_hat.segment<3>(6);
  ReferencePoint rp;
  rp.t_s = t_s;
  rp.p_NB_N = p_N;
  rp.v_NB_N = v_N;
  rp.q_NB = reference_attitude(attitude, a_N, p_N, v_N, n_hat);
  if (rp.q_NB.dot(q_prev) < 0.0) rp.q_NB.coeffs() = -rp.q_NB.coeffs();
  const Eigen::Vector3d thrust = a_N + beta.cross(p_N) + 2.0 * omega.cross(v_N) + omega.cross(omega.cross(p_N)) + a_imu;
  rp.u = Eigen::Vector4d(thrust.norm(), 0.0, 0.0, 0.0);
  return rp;
}

}  // namespace conisim
