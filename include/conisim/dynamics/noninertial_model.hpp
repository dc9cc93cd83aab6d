#pragma once
// The quadrotor's dynamics in the UGV's non-inertial frame N, Eq. (1) of the CoNi-OA paper
// (after CoNi-MPC, Zhang et al. 2023):
//   p' = v
//   v' = -[beta]x p - 2 [Omega]x v - [Omega]x^2 p + q (x) [0, 0, T] (x) q^-1 - a_IMU
//   q' = -1/2 Omega (x) q + 1/2 q (x) Omega_B
// with state x = [p_NB_N; v_NB_N; q_NB] (10), input u = [T; Omega_B] (4, mass-normalised collective
// thrust in m/s^2 and body rate in rad/s) and non-inertial quantities N = [a_IMU_N; Omega_N; beta_N]
// (9, the UGV's IMU specific force in m/s^2 -- +g along z at rest --, its body rate in rad/s and its
// angular acceleration in rad/s^2, all expressed in N, IMU at N's origin).
// Written once, templated on the scalar, so solvers can differentiate it; the analytic Jacobians
// below are checked against finite differences and automatic differentiation in the tests.
#include "conisim/math/rotation.hpp"

namespace conisim {

constexpr int kStateDim = 10;  // [p(3), v(3), q(4)]
constexpr int kInputDim = 4;   // [T, Omega_B(3)]
constexpr int kNonInertialDim = 9;

template <class S> using StateVec = Eigen::Matrix<S, kStateDim, 1>;
template <class S> using InputVec = Eigen::Matrix<S, kInputDim, 1>;
template <class S> using NonInertialVec = Eigen::Matrix<S, kNonInertialDim, 1>;

/// Index helpers for the packed vectors.
struct StateIdx {
  static constexpr int p = 0, v = 3, q = 6;
};
struct NonInertialIdx {
  static constexpr int a_imu = 0, omega = 3, beta = 6;
};

/// f_N(x, u, N): time derivative of the relative state (Eq. 1).
/// The packed vectors split into named parts.
template <class S> struct NonInertialArgs {
  Vec3<S> p, v;
  Vec4<S> q;
  S T;
  Vec3<S> omega_b, a_imu, omega, beta;
  NonInertialArgs(const StateVec<S>& x, const InputVec<S>& u, const NonInertialVec<S>& n)
      : p(x.template segment<3>(StateIdx::p)),
        v(x.template segment<3>(StateIdx::v)),
        q(x.template segment<4>(StateIdx::q)),
        T(u[0]),
        omega_b(u.template segment<3>(1)),
        a_imu(n.template segment<3>(NonInertialIdx::a_imu)),
        omega(n.template segment<3>(NonInertialIdx::omega)),
        beta(n.template segment<3>(NonInertialIdx::beta)) {}
};

template <class S> StateVec<S> f_noninertial(const StateVec<S>& x, const InputVec<S>& u, const NonInertialVec<S>& n) {
  const NonInertialArgs<S> a(x, u, n);
  const Vec3<S>&p = a.p, &v = a.v, &a_imu = a.a_imu, &omega = a.omega, &beta = a.beta, &omega_b = a.omega_b;
  const Vec4<S>& q = a.q;

  StateVec<S> xdot;
  xdot.template segment<3>(StateIdx::p) = v;
  xdot.template segment<3>(StateIdx::v) =
      -beta.cross(p) - S(2) * omega.cross(v) - omega.cross(omega.cross(p)) + a.T * quat_z_axis(q) - a_imu;
  xdot.template segment<4>(StateIdx::q) =
      S(0.5) * (quat_mul<S>(q, quat_pure<S>(omega_b)) - quat_mul<S>(quat_pure<S>(omega), q));
  return xdot;
}

/// Analytic Jacobians of f_noninertial with respect to x, u and N (any pointer may be null).
template <class S> void f_noninertial_jacobians(const StateVec<S>& x, const InputVec<S>& u, const NonInertialVec<S>& n,
                                                Eigen::Matrix<S, kStateDim, kStateDim>* dx,
                                                Eigen::Matrix<S, kStateDim, kInputDim>* du,
                                                Eigen::Matrix<S, kStateDim, kNonInertialDim>* dn) {
  const NonInertialArgs<S> a(x, u, n);
  const Vec3<S>&p = a.p, &v = a.v, &omega = a.omega, &beta = a.beta, &omega_b = a.omega_b;
  const Vec4<S>& q = a.q;
  const S T = a.T;
  const S w = q[0], qx = q[1], qy = q[2], qz = q[3];

  // d(R(q) e3)/dq, columns w, x, y, z.
  Eigen::Matrix<S, 3, 4> dz_dq;
  dz_dq << S(2) * qy, S(2) * qz, S(2) * w, S(2) * qx,  //
      S(-2) * qx, S(-2) * w, S(2) * qz, S(2) * qy,     //
      S(2) * w, S(-2) * qx, S(-2) * qy, S(2) * qz;

  if (dx) {
    dx->setZero();
    dx->template block<3, 3>(StateIdx::p, StateIdx::v).setIdentity();
    const Mat3<S> som = skew<S>(omega);
    dx->template block<3, 3>(StateIdx::v, StateIdx::p) = -skew<S>(beta) - som * som;
    dx->template block<3, 3>(StateIdx::v, StateIdx::v) = S(-2) * som;
    dx->template block<3, 4>(StateIdx::v, StateIdx::q) = T * dz_dq;
    dx->template block<4, 4>(StateIdx::q, StateIdx::q) =
        S(0.5) * (quat_right<S>(quat_pure<S>(omega_b)) - quat_left<S>(quat_pure<S>(omega)));
  }
  if (du) {
    du->setZero();
    du->template block<3, 1>(StateIdx::v, 0) = quat_z_axis<S>(q);
    du->template block<4, 3>(StateIdx::q, 1) = S(0.5) * quat_left<S>(q).template rightCols<3>();
  }
  if (dn) {
    dn->setZero();
    dn->template block<3, 3>(StateIdx::v, NonInertialIdx::a_imu) = -Mat3<S>::Identity();
    // d/dOmega of (-2 Omega x v - Omega x (Omega x p)); Omega x (Omega x p) = Omega (Omega.p) - p |Omega|^2.
    dn->template block<3, 3>(StateIdx::v, NonInertialIdx::omega) =
        S(2) * skew<S>(v) - (omega.dot(p) * Mat3<S>::Identity() + omega * p.transpose() - S(2) * p * omega.transpose());
    dn->template block<3, 3>(StateIdx::v, NonInertialIdx::beta) = skew<S>(p);  // -beta x p = p x beta
    dn->template block<4, 3>(StateIdx::q, NonInertialIdx::omega) = S(-0.5) * quat_right<S>(q).template rightCols<3>();
  }
}

/// N of an inertial frame with gravity g along -z: [(0, 0, g); 0; 0]. With it f_N is the
/// world-frame quadrotor model f_W (the paper's degenerate case).
inline NonInertialVec<double> inertial_noninertial(double gravity) {
  NonInertialVec<double> n = NonInertialVec<double>::Zero();
  n[NonInertialIdx::a_imu + 2] = gravity;
  return n;
}

}  // namespace conisim
