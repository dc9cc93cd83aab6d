#pragma once
// Random KKT matrices for the linear-solver tests (tests/math/bunch_kaufman_test.cpp,
// tests/mpc/dense_ma27_test.cpp).
#include <Eigen/Core>

#include "conisim/math/rng.hpp"

namespace conisim::test {

/// The KKT matrix of an equality-constrained QP, [H J^T; J -delta I]: H positive definite
/// (n x n), J (m x n) of full row rank. Inertia (n, m, 0) for delta >= 0 (Gould 1985).
inline Eigen::MatrixXd random_kkt(int n, int m, double delta, Rng& rng) {
  const Eigen::MatrixXd b = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return rng.normal(); });
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(n + m, n + m);
  k.topLeftCorner(n, n) = b * b.transpose() + Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd j = Eigen::MatrixXd::NullaryExpr(m, n, [&] { return rng.normal(); });
  k.bottomLeftCorner(m, n) = j;
  k.topRightCorner(n, m) = j.transpose();
  k.bottomRightCorner(m, m) = -delta * Eigen::MatrixXd::Identity(m, m);
  return k;
}

}  // namespace conisim::test
