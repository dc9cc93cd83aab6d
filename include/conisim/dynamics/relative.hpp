#pragma once
// The relative state x = [p_NB_N; v_NB_N; q_NB] of Eq. (1), computed from the two world-frame
// states, and the mocap-like estimate of it that the UAV stack receives.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "conisim/core/fields.hpp"
#include "conisim/dynamics/noninertial_model.hpp"
#include "conisim/dynamics/quadrotor.hpp"
#include "conisim/dynamics/ugv.hpp"
#include "conisim/math/rng.hpp"

namespace conisim {

struct RelativeState {
  Eigen::Vector3d p_NB_N = Eigen::Vector3d::Zero();  // (m)
  Eigen::Vector3d v_NB_N = Eigen::Vector3d::Zero();  // d/dt p_NB_N as seen in N (m/s)
  Eigen::Quaterniond q_NB = Eigen::Quaterniond::Identity();

  StateVec<double> pack() const;
  static RelativeState unpack(const StateVec<double>& x);
};

/// p = R_WN^T (p_WB - p_WN);  v = R_WN^T (v_WB - v_WN) - Omega_N x p;  q_NB = q_WN^-1 q_WB.
RelativeState relative_state(const QuadrotorState& uav, const FrameKinematics& ugv);

/// World-frame UAV pose and velocity that produce a given relative state (inverse of the above).
void world_from_relative(const RelativeState& rel, const FrameKinematics& ugv, Eigen::Vector3d* p_WB_W,
                         Eigen::Vector3d* v_WB_W, Eigen::Quaterniond* q_WB);

/// White Gaussian noise on the relative state, like a motion-capture system's output.
struct EstimateNoiseParams {
  double position_sigma_m = 0.001;   // (m)
  double velocity_sigma_mps = 0.01;  // (m/s)
  double attitude_sigma_deg = 0.1;   // per axis, small rotation applied on the right (deg)

  template <class A> void visit(A& a) {
    a("position_sigma_m", position_sigma_m, "m", Check::non_negative());
    a("velocity_sigma_mps", velocity_sigma_mps, "m/s", Check::non_negative());
    a("attitude_sigma_deg", attitude_sigma_deg, "deg", Check::closed(0.0, 90.0));
  }
};

class RelativeStateEstimator {
 public:
  RelativeStateEstimator(const EstimateNoiseParams& params, Rng rng) : params_(params), rng_(rng) {}
  RelativeState estimate(const RelativeState& truth);

 private:
  EstimateNoiseParams params_;
  Rng rng_;
};

}  // namespace conisim
