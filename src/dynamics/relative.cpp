#include "conisim/dynamics/relative.hpp"

#include "conisim/math/rotation.hpp"

namespace conisim {

StateVec<double> RelativeState::pack() const {
  StateVec<double> x;
  x << p_NB_N, v_NB_N, q_NB.w(), q_NB.x(), q_NB.y(), q_NB.z();
  return x;
}

RelativeState RelativeState::unpack(const StateVec<double>& x) {
  RelativeState r;
  r.p_NB_N = x.segment<3>(StateIdx::p);
  r.v_NB_N = x.segment<3>(StateIdx::v);
  r.q_NB = Eigen::Quaterniond(x[StateIdx::q], x[StateIdx::q + 1], x[StateIdx::q + 2], x[StateIdx::q + 3]);
  return r;
}

RelativeState relative_state(const QuadrotorState& uav, const FrameKinematics& ugv) {
  RelativeState r;
  const Eigen::Quaterniond q_NW = ugv.q_WN.conjugate();
  r.p_NB_N = q_NW * (uav.p_WB_W - ugv.p_WN_W);
  r.v_NB_N = q_NW * (uav.v_WB_W - ugv.v_WN_W) - ugv.omega_N.cross(r.p_NB_N);
  r.q_NB = q_NW * uav.q_WB;
  return r;
}

void world_from_relative(const RelativeState& rel, const FrameKinematics& ugv, Eigen::Vector3d* p_WB_W,
                         Eigen::Vector3d* v_WB_W, Eigen::Quaterniond* q_WB) {
  *p_WB_W = ugv.p_WN_W + ugv.q_WN * rel.p_NB_N;
  *v_WB_W = ugv.v_WN_W + ugv.q_WN * (rel.v_NB_N + ugv.omega_N.cross(rel.p_NB_N));
  *q_WB = (ugv.q_WN * rel.q_NB).normalized();
}

RelativeState RelativeStateEstimator::estimate(const RelativeState& truth) {
  RelativeState e;
  e.p_NB_N = truth.p_NB_N + rng_.normal3(params_.position_sigma_m);
  e.v_NB_N = truth.v_NB_N + rng_.normal3(params_.velocity_sigma_mps);
  e.q_NB = (truth.q_NB * quat_exp(rng_.normal3(deg2rad(params_.attitude_sigma_deg)))).normalized();
  return e;
}

}  // namespace conisim
