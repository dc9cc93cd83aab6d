#include "conisim/mpc/nmpc.hpp"

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

namespace conisim {

void NmpcParams::validate() const {
  if (!(thrust_max_mps2 > thrust_min_mps2)) throw ValidationError("thrust_max_mps2", "must exceed thrust_min_mps2");
  if (ipopt.acceptable_tol < ipopt.tol) throw ValidationError("ipopt.acceptable_tol", "must be at least ipopt.tol");
}

template <class S> void rk4_step_jacobian(const StateVec<S>& x, const InputVec<S>& u, const NonInertialVec<S>& n,
                                          double h, StateVec<S>* x_next,
                                          Eigen::Matrix<S, kStateDim, kStateDim + kInputDim>* J) {
  using M = Eigen::Matrix<S, kStateDim, kStateDim + kInputDim>;
  Eigen::Matrix<S, kStateDim, kStateDim> Fx;
  Eigen::Matrix<S, kStateDim, kInputDim> Fu;
  // Stage k = f(x_s(z), u) with dx_s/dz given: dk/dz = F_x dx_s/dz + [0, F_u].
  auto stage = [&](const StateVec<S>& xs, const M& dxs, StateVec<S>* k, M* K) {
    *k = f_noninertial<S>(xs, u, n);
    f_noninertial_jacobians<S>(xs, u, n, &Fx, &Fu, nullptr);
    // F_x's structure (test StepJacobianUsesTheModelsSparsity): p' = v, and q' depends on q alone,
    // so only the v rows are a full product: 644 multiply-adds instead of 1,400. Coefficient-based
    // (lazyProduct): at this size Eigen's default takes its blocked GEMM, whose packing alone was
    // 18 % of a whole NMPC solve (perf, docs/mpc.md).
    K->template middleRows<3>(StateIdx::p) = dxs.template middleRows<3>(StateIdx::v);
    K->template middleRows<3>(StateIdx::v).noalias() = Fx.template middleRows<3>(StateIdx::v).lazyProduct(dxs);
    K->template middleRows<4>(StateIdx::q).noalias() =
        Fx.template block<4, 4>(StateIdx::q, StateIdx::q).lazyProduct(dxs.template middleRows<4>(StateIdx::q));
    K->template rightCols<kInputDim>() += Fu;
  };
  M I0 = M::Zero();
  I0.template leftCols<kStateDim>().setIdentity();
  const S half(0.5 * h), full(h), sixth(h / 6.0), two(2.0);
  StateVec<S> k1, k2, k3, k4;
  M K1, K2, K3, K4;
  stage(x, I0, &k1, &K1);
  stage(StateVec<S>(x + half * k1), M(I0 + half * K1), &k2, &K2);
  stage(StateVec<S>(x + half * k2), M(I0 + half * K2), &k3, &K3);
  stage(StateVec<S>(x + full * k3), M(I0 + full * K3), &k4, &K4);
  *x_next = x + sixth * (k1 + two * k2 + two * k3 + k4);
  *J = I0 + sixth * (K1 + two * K2 + two * K3 + K4);
}

template void rk4_step_jacobian<double>(const StateVec<double>&, const InputVec<double>&, const NonInertialVec<double>&,
                                        double, StateVec<double>*,
                                        Eigen::Matrix<double, kStateDim, kStateDim + kInputDim>*);

namespace {
constexpr int kZ = kStateDim + kInputDim;
using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, kZ, 1>>;
constexpr int kVz = StateIdx::v + 2;

StateVec<double> rk4_step_only(const StateVec<double>& x, const InputVec<double>& u, const NonInertialVec<double>& n,
                               double h) {
  const StateVec<double> k1 = f_noninertial<double>(x, u, n);
  const StateVec<double> k2 = f_noninertial<double>(StateVec<double>(x + 0.5 * h * k1), u, n);
  const StateVec<double> k3 = f_noninertial<double>(StateVec<double>(x + 0.5 * h * k2), u, n);
  const StateVec<double> k4 = f_noninertial<double>(StateVec<double>(x + h * k3), u, n);
  return x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

/// sum_i lambda_i d2 Phi_i / dz2 (14 x 14) at z = (x, u): forward-mode AD of J(z)^T lambda.
Eigen::Matrix<double, kZ, kZ> step_second_order(const StateVec<double>& x, const InputVec<double>& u,
                                                const NonInertialVec<double>& n, double h,
                                                const StateVec<double>& lambda) {
  StateVec<AD> xa;
  InputVec<AD> ua;
  NonInertialVec<AD> na;
  for (int i = 0; i < kStateDim; ++i) xa[i] = AD(x[i], kZ, i);
  for (int i = 0; i < kInputDim; ++i) ua[i] = AD(u[i], kZ, kStateDim + i);
  for (int i = 0; i < kNonInertialDim; ++i) na[i] = AD(n[i], Eigen::Matrix<double, kZ, 1>::Zero());
  StateVec<AD> xn;
  Eigen::Matrix<AD, kStateDim, kZ> Ja;
  rk4_step_jacobian<AD>(xa, ua, na, h, &xn, &Ja);
  Eigen::Matrix<double, kZ, kZ> M;
  for (int j = 0; j < kZ; ++j) {
    Eigen::Matrix<double, kZ, 1> d = Eigen::Matrix<double, kZ, 1>::Zero();
    for (int i = 0; i < kStateDim; ++i) d += lambda[i] * Ja(i, j).derivatives();
    M.row(j) = d.transpose();
  }
  return 0.5 * (M + M.transpose());  // symmetric up to rounding
}
}  // namespace

CondensedProblem::CondensedProblem(const NmpcParams& params, double gravity_mps2)
    : params_(params), horizon_(params.horizon), gravity_(gravity_mps2) {
  w_stage_ << params.Q_p, params.Q_v, params.Q_q;
  w_final_ << params.Q_final_p, params.Q_final_v, params.Q_final_q;
  r_ = params.R;
  x0_.setZero();
  n_.setZero();
  ref_.setZero(kStateDim, horizon_);
  const int nu = num_inputs();
  u_cache_.assign(static_cast<std::size_t>(nu), std::numeric_limits<double>::quiet_NaN());
  x_.assign(static_cast<std::size_t>(horizon_) + 1, StateVec<double>::Zero());
  J_.assign(static_cast<std::size_t>(horizon_), Eigen::Matrix<double, kStateDim, kZ>::Zero());
  S_.assign(static_cast<std::size_t>(horizon_) + 1,
            Eigen::Matrix<double, kStateDim, Eigen::Dynamic>::Zero(kStateDim, nu));
  H_.setZero(nu, nu);
  Sbar_.setZero(kZ, nu);
}

void CondensedProblem::set_data(const StateVec<double>& x0, const NonInertialVec<double>& n,
                                const Eigen::Matrix<double, kStateDim, Eigen::Dynamic>& ref) {
  x0_ = x0;
  n_ = n;
  if (!params_.use_beta) n_.segment<3>(NonInertialIdx::beta).setZero();
  ref_ = ref;
  have_states_ = have_jacobians_ = have_sens_ = false;
}

void CondensedProblem::forward(const double* u, bool with_jacobians) {
  const int nu = num_inputs();
  const bool same = have_states_ && std::equal(u, u + nu, u_cache_.begin());
  if (same && (have_jacobians_ || !with_jacobians)) return;
  if (!same) {
    std::copy(u, u + nu, u_cache_.begin());
    have_jacobians_ = have_sens_ = false;
  }
  x_[0] = x0_;
  for (int k = 0; k < horizon_; ++k) {
    const InputVec<double> uk = Eigen::Map<const InputVec<double>>(u + kInputDim * k);
    if (with_jacobians)
      rk4_step_jacobian<double>(x_[k], uk, n_, params_.dt_s, &x_[k + 1], &J_[k]);
    else
      x_[k + 1] = rk4_step_only(x_[k], uk, n_, params_.dt_s);
  }
  have_states_ = true;
  have_jacobians_ = have_jacobians_ || with_jacobians;
}

double CondensedProblem::vz_excess(int k) const {
  if (params_.vz_bound != VzBound::soft || !(params_.vz_max_mps > 0.0)) return 0.0;
  const double vz = x_[k][kVz], ex = std::abs(vz) - params_.vz_max_mps;
  return ex > 0.0 ? std::copysign(ex, vz) : 0.0;  // signed: d(excess^2)/dvz = 2 excess
}

const std::vector<StateVec<double>>& CondensedProblem::states(const double* u) {
  forward(u, false);
  return x_;
}

double CondensedProblem::objective(const double* u) {
  forward(u, false);
  double J = 0.0;
  for (int k = 1; k <= horizon_; ++k) {
    const StateVec<double> e = x_[k] - ref_.col(k - 1);
    J += (k == horizon_ ? w_final_ : w_stage_).dot(e.cwiseProduct(e));
    const double ex = vz_excess(k);
    J += params_.vz_soft_weight * ex * ex;
  }
  for (int k = 0; k < horizon_; ++k)
    for (int i = 0; i < kInputDim; ++i) {
      const double du = u[kInputDim * k + i] - u_hover(i);
      J += r_[i] * du * du;
    }
  return J;
}

void CondensedProblem::gradient(const double* u, double* grad) {
  forward(u, true);
  // Adjoint: lambda_H = dJ/dx_H, lambda_k = dJ/dx_k + A_k^T lambda_{k+1}; dJ/du_k = 2 R du_k + B_k^T lambda_{k+1}.
  auto dJ_dx = [&](int k) {
    StateVec<double> s = 2.0 * (k == horizon_ ? w_final_ : w_stage_).cwiseProduct(x_[k] - ref_.col(k - 1));
    s[kVz] += 2.0 * params_.vz_soft_weight * vz_excess(k);
    return s;
  };
  StateVec<double> lam = dJ_dx(horizon_);
  for (int k = horizon_ - 1; k >= 0; --k) {
    const auto A = J_[k].leftCols<kStateDim>();
    const auto B = J_[k].rightCols<kInputDim>();
    const InputVec<double> gk = B.transpose() * lam;
    for (int i = 0; i < kInputDim; ++i)
      grad[kInputDim * k + i] = 2.0 * r_[i] * (u[kInputDim * k + i] - u_hover(i)) + gk[i];
    if (k >= 1) lam = dJ_dx(k) + A.transpose() * lam;
  }
}

void CondensedProblem::constraints(const double* u, double* g) {
  forward(u, false);
  for (int k = 0; k < num_constraints(); ++k) g[k] = x_[k + 1][kVz];
}

void CondensedProblem::sensitivities() {
  if (have_sens_) return;
  // S_0 = 0; S_{k+1} = A_k S_k + B_k E_k. Columns beyond 4 (k + 1) stay zero (set once).
  for (int k = 0; k < horizon_; ++k) {
    const int m = kInputDim * k;
    if (m > 0) S_[k + 1].leftCols(m).noalias() = J_[k].leftCols<kStateDim>().lazyProduct(S_[k].leftCols(m));
    S_[k + 1].middleCols<kInputDim>(m) = J_[k].rightCols<kInputDim>();
  }
  have_sens_ = true;
}

void CondensedProblem::jacobian_structure(int* rows, int* cols) const {
  int idx = 0;
  for (int k = 0; k < num_constraints(); ++k)
    for (int j = 0; j < kInputDim * (k + 1); ++j) rows[idx] = k, cols[idx] = j, ++idx;
}

void CondensedProblem::jacobian(const double* u, double* values) {
  forward(u, true);
  sensitivities();
  int idx = 0;
  for (int k = 0; k < num_constraints(); ++k)
    for (int j = 0; j < kInputDim * (k + 1); ++j) values[idx++] = S_[k + 1](kVz, j);
}

void CondensedProblem::hessian_structure(int* rows, int* cols) const {
  int idx = 0;
  for (int i = 0; i < num_inputs(); ++i)
    for (int j = 0; j <= i; ++j) rows[idx] = i, cols[idx] = j, ++idx;
}

void CondensedProblem::hessian(const double* u, double obj_factor, const double* lambda, HessianKind kind,
                               double* values) {
  forward(u, true);
  sensitivities();
  // Gauss-Newton part, 2 sigma sum_k S_k^T W_k S_k + 2 sigma R, by the cost-to-go recursion
  // (the O(H^2) condensing of Andersson, Frasch, Vukov and Diehl, 2013):
  //   P_H = W_H,  P_m = W_m + A_m^T P_{m+1} A_m,  block (i, j <= i) = B_i^T P_{i+1} S_{i+1}[:, j].
  // W_m is diagonal, with the soft v_z residual's weight on v_z where it is active (its Jacobian
  // is row v_z of S_m). About half the multiply-adds of summing S_k^T W_k S_k. Block row i
  // writes columns 0 .. 4i + 3: the whole lower triangle, so H_ needs no zeroing first.
  auto weight = [&](int k) {
    StateVec<double> w = k == horizon_ ? w_final_ : w_stage_;
    if (vz_excess(k) != 0.0) w[kVz] += params_.vz_soft_weight;
    return w;
  };
  P_ = weight(horizon_).asDiagonal();
  for (int i = horizon_ - 1; i >= 0; --i) {
    if (i < horizon_ - 1) {
      const auto A = J_[i + 1].leftCols<kStateDim>();
      AP_.noalias() = A.transpose().lazyProduct(P_);
      P_.noalias() = AP_.lazyProduct(A);
      P_.diagonal() += weight(i + 1);
    }
    BtP_.noalias() = (2.0 * obj_factor) * J_[i].rightCols<kInputDim>().transpose().lazyProduct(P_);
    const int m = kInputDim * (i + 1);
    H_.block(kInputDim * i, 0, kInputDim, m).noalias() = BtP_.lazyProduct(S_[i + 1].leftCols(m));
  }
  for (int k = 0; k < horizon_; ++k)
    for (int i = 0; i < kInputDim; ++i) H_(kInputDim * k + i, kInputDim * k + i) += 2.0 * obj_factor * r_[i];
  if (kind == HessianKind::exact) {
    // Second-order term of the dynamics, with the adjoint of the Lagrangian sigma J + mu^T g:
    // sum_k Sbar_k^T (sum_i lam_{k+1,i} d2 Phi_k,i) Sbar_k, Sbar_k = d(x_k, u_k)/du.
    auto seed = [&](int k) {  // d(sigma J + mu^T g)/dx_k, explicit part
      StateVec<double> s =
          2.0 * obj_factor * (k == horizon_ ? w_final_ : w_stage_).cwiseProduct(x_[k] - ref_.col(k - 1));
      s[kVz] += 2.0 * obj_factor * params_.vz_soft_weight * vz_excess(k);
      if (lambda && num_constraints() > 0) s[kVz] += lambda[k - 1];
      return s;
    };
    StateVec<double> lam = seed(horizon_);
    for (int k = horizon_ - 1; k >= 0; --k) {
      const int m = kInputDim * (k + 1);
      const InputVec<double> uk = Eigen::Map<const InputVec<double>>(u + kInputDim * k);
      const Eigen::Matrix<double, kZ, kZ> M = step_second_order(x_[k], uk, n_, params_.dt_s, lam);
      Sbar_.leftCols(m).setZero();
      Sbar_.topLeftCorner(kStateDim, m) = S_[k].leftCols(m);
      Sbar_.block<kInputDim, kInputDim>(kStateDim, m - kInputDim).setIdentity();
      H_.topLeftCorner(m, m).triangularView<Eigen::Lower>() += Sbar_.leftCols(m).transpose() * M * Sbar_.leftCols(m);
      if (k >= 1) lam = seed(k) + J_[k].leftCols<kStateDim>().transpose() * lam;
    }
  }
  int idx = 0;
  for (int i = 0; i < num_inputs(); ++i)
    for (int j = 0; j <= i; ++j) values[idx++] = H_(i, j);
}

}  // namespace conisim
