#include "conisim/math/bunch_kaufman.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstring>
#include <iostream>
#include <stdexcept>
#include <vector>

#include "../support/random_kkt.hpp"
#include "conisim/math/rng.hpp"

namespace conisim {
namespace {

using Matrix = Eigen::MatrixXd;

struct Factored {
  Matrix a;  // the factors (lower triangle), lda = rows
  std::vector<int> pivots;
  BunchKaufmanInertia inertia;
};

Factored factor(const Matrix& m, const BunchKaufmanOptions& o = {}) {
  Factored f{m, std::vector<int>(static_cast<std::size_t>(m.rows())), {}};
  f.inertia =
      bunch_kaufman_factor(f.a.data(), static_cast<int>(m.rows()), static_cast<int>(m.rows()), f.pivots.data(), o);
  return f;
}

Eigen::VectorXd solve(const Factored& f, const Eigen::VectorXd& b) {
  Eigen::VectorXd x = b;
  bunch_kaufman_solve(f.a.data(), static_cast<int>(f.a.rows()), static_cast<int>(f.a.rows()), f.pivots.data(),
                      x.data());
  return x;
}

Matrix random_symmetric(int n, Rng& rng) {
  Matrix m(n, n);
  for (int j = 0; j < n; ++j)
    for (int i = j; i < n; ++i) m(i, j) = m(j, i) = rng.normal();
  return m;
}

int eigen_sign_count(const Matrix& m, int sign) {
  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Matrix>(m).eigenvalues();
  const double tol = 1e-9 * ev.cwiseAbs().maxCoeff();
  int c = 0;
  for (int i = 0; i < ev.size(); ++i) c += sign > 0 ? ev[i] > tol : ev[i] < -tol;
  return c;
}

// Tolerance: backward-stable with bounded growth, so the residual is a small multiple of
// n eps |A| |x|; 1e-10 relative leaves room for n = 150.
TEST(BunchKaufman, SolvesRandomIndefiniteSystemsToRoundoff) {
  Rng rng(11);
  for (int n : {1, 2, 3, 7, 40, 150}) {
    for (int rep = 0; rep < 5; ++rep) {
      const Matrix a = random_symmetric(n, rng);
      const Eigen::VectorXd b = Eigen::VectorXd::NullaryExpr(n, [&] { return rng.normal(); });
      const Factored f = factor(a);
      ASSERT_EQ(f.inertia.zero, 0);
      const Eigen::VectorXd x = solve(f, b);
      EXPECT_LT((a * x - b).norm(), 1e-10 * a.norm() * x.norm()) << "n = " << n;
      EXPECT_EQ(f.inertia.positive, eigen_sign_count(a, 1)) << "n = " << n;
      EXPECT_EQ(f.inertia.negative, eigen_sign_count(a, -1)) << "n = " << n;
    }
  }
}

TEST(BunchKaufman, KktMatricesHaveTheInertiaOfTheirBlocks) {
  Rng rng(5);
  for (const auto& [n, m, delta] :
       std::vector<std::tuple<int, int, double>>{{80, 0, 0.0}, {80, 20, 0.0}, {80, 20, 1e-8}, {10, 10, 0.0}}) {
    const Matrix k = test::random_kkt(n, m, delta, rng);
    const Factored f = factor(k);
    EXPECT_EQ(f.inertia.positive, n);
    EXPECT_EQ(f.inertia.negative, m);
    EXPECT_EQ(f.inertia.zero, 0);
    const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n + m, -1.0, 2.0);
    const Eigen::VectorXd x = solve(f, b);
    EXPECT_LT((k * x - b).norm(), 1e-10 * k.norm() * x.norm());
    // The constraints first: the first pivots meet the zero (or tiny) diagonal block.
    Eigen::PermutationMatrix<Eigen::Dynamic> p(n + m);
    for (int i = 0; i < n + m; ++i) p.indices()[i] = (i + m) % (n + m);
    const Matrix reordered = p.transpose() * k * p;
    const Factored g = factor(reordered);
    EXPECT_EQ(g.inertia.positive, n);
    EXPECT_EQ(g.inertia.negative, m);
    const Eigen::VectorXd y = solve(g, b);
    EXPECT_LT((reordered * y - b).norm(), 1e-10 * k.norm() * y.norm());
  }
}

TEST(BunchKaufman, KnownFactorizations) {
  {  // Positive definite and diagonally dominant: no interchange, D = the pivots of plain LDL^T.
    Matrix a(2, 2);
    a << 4.0, 2.0, 2.0, 3.0;
    const Factored f = factor(a);
    EXPECT_EQ(f.pivots, (std::vector<int>{0, 1}));
    EXPECT_DOUBLE_EQ(f.a(0, 0), 4.0);
    EXPECT_DOUBLE_EQ(f.a(1, 0), 0.5);
    EXPECT_DOUBLE_EQ(f.a(1, 1), 2.0);  // 3 - 2 * 2 / 4
    EXPECT_EQ(f.inertia.positive, 2);
  }
  {  // [0 1; 1 0]: no 1x1 pivot exists, one 2x2 block, eigenvalues +1 and -1.
    Matrix a(2, 2);
    a << 0.0, 1.0, 1.0, 0.0;
    const Factored f = factor(a);
    EXPECT_EQ(f.pivots, (std::vector<int>{-2, -2}));
    EXPECT_EQ(f.inertia.two_by_two, 1);
    EXPECT_EQ(f.inertia.positive, 1);
    EXPECT_EQ(f.inertia.negative, 1);
    const Eigen::VectorXd x = solve(f, Eigen::Vector2d(3.0, 5.0));
    EXPECT_DOUBLE_EQ(x[0], 5.0);
    EXPECT_DOUBLE_EQ(x[1], 3.0);
  }
  {  // A small diagonal beside a large off-diagonal entry: the larger diagonal is swapped in.
    Matrix a(2, 2);
    a << 1e-3, 1.0, 1.0, 2.0;
    const Factored f = factor(a);
    EXPECT_EQ(f.pivots[0], 1);
    EXPECT_DOUBLE_EQ(f.a(0, 0), 2.0);
    EXPECT_EQ(f.inertia.positive, 1);
    EXPECT_EQ(f.inertia.negative, 1);
  }
}

TEST(BunchKaufman, SingularMatricesReportTheirRank) {
  Rng rng(3);
  for (const auto& [n, r] : std::vector<std::pair<int, int>>{{6, 0}, {6, 1}, {30, 12}, {80, 79}}) {
    const Matrix b = Matrix::NullaryExpr(n, r, [&] { return rng.normal(); });
    Eigen::VectorXd d = Eigen::VectorXd::NullaryExpr(r, [&] { return rng.normal(); });
    const Matrix a = b * d.asDiagonal() * b.transpose();  // rank r, indefinite
    const Factored f = factor(a);
    EXPECT_EQ(f.inertia.rank(), r) << n << " x " << n << " of rank " << r;
    EXPECT_EQ(f.inertia.zero, n - r);
    EXPECT_EQ(f.inertia.positive, (d.array() > 0).count());
    // A consistent right-hand side (in the range of A) is still solved.
    const Eigen::VectorXd rhs = a * Eigen::VectorXd::Ones(n);
    const Eigen::VectorXd x = solve(f, rhs);
    EXPECT_TRUE(x.allFinite());
    EXPECT_LT((a * x - rhs).norm(), 1e-8 * std::max(1.0, a.norm() * x.norm()));
  }
  // The tolerance is relative: scaling the matrix does not change what is zero.
  Matrix a = Matrix::Zero(3, 3);
  a(0, 0) = 1e-200, a(1, 1) = 1e-200;
  EXPECT_EQ(factor(a).inertia.rank(), 2);
  BunchKaufmanOptions absolute;
  absolute.absolute_zero_tolerance = 1e-100;
  EXPECT_EQ(factor(a, absolute).inertia.rank(), 0);
}

TEST(BunchKaufman, TouchesOnlyTheLowerTriangleOfItsLeadingDimension) {
  Rng rng(9);
  const int n = 12, lda = 15;
  const Matrix sym = random_symmetric(n, rng);
  Matrix storage = Matrix::Constant(lda, n, 77.0);
  for (int j = 0; j < n; ++j)
    for (int i = j; i < n; ++i) storage(i, j) = sym(i, j);
  std::vector<int> pivots(n);
  bunch_kaufman_factor(storage.data(), n, lda, pivots.data());
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < j; ++i) EXPECT_EQ(storage(i, j), 77.0) << "upper (" << i << ", " << j << ")";
    for (int i = n; i < lda; ++i) EXPECT_EQ(storage(i, j), 77.0) << "padding (" << i << ", " << j << ")";
  }
  Eigen::VectorXd x = Eigen::VectorXd::Ones(n);
  const Eigen::VectorXd b = x;
  bunch_kaufman_solve(storage.data(), n, lda, pivots.data(), x.data());
  EXPECT_LT((sym * x - b).norm(), 1e-10 * sym.norm() * x.norm());
}

// The runs of 1x1 pivots change only the memory traffic: every pivot choice, every operation and
// its order are the column-by-column algorithm's, so the factors agree to the last bit. The
// matrices cover long runs (diagonally dominant), runs broken by interchanges and 2x2 blocks
// (random indefinite, KKT), and zero pivots inside a run (rank deficient); with lda > n.
TEST(BunchKaufman, ThePanelWidthChangesNoBit) {
  Rng rng(17);
  std::vector<Matrix> cases;
  for (int n : {1, 5, 33, 80}) {
    cases.push_back(random_symmetric(n, rng));
    cases.push_back(random_symmetric(n, rng) + 4.0 * n * Matrix::Identity(n, n));
  }
  cases.push_back(test::random_kkt(80, 0, 0.0, rng));
  cases.push_back(test::random_kkt(80, 20, 1e-8, rng));
  const Matrix b = Matrix::NullaryExpr(40, 25, [&] { return rng.normal(); });
  cases.push_back(b * b.transpose());  // rank 25: zero pivots after a run
  for (std::size_t c = 0; c < cases.size(); ++c) {
    const Matrix& m = cases[c];
    const int n = static_cast<int>(m.rows()), lda = n + 3;
    auto run = [&](int panel) {
      Matrix storage = Matrix::Constant(lda, n, 5.0);
      storage.topRows(n) = m;
      std::vector<int> pivots(static_cast<std::size_t>(n));
      BunchKaufmanOptions o;
      o.panel_columns = panel;
      const BunchKaufmanInertia in = bunch_kaufman_factor(storage.data(), n, lda, pivots.data(), o);
      return std::tuple{storage, pivots, in};
    };
    const auto [ref, ref_pivots, ref_inertia] = run(1);
    for (int panel : {2, 3, 4, 7, 16, BunchKaufmanOptions::kMaxPanelColumns}) {
      const auto [f, pivots, inertia] = run(panel);
      EXPECT_EQ(pivots, ref_pivots) << "case " << c << ", panel " << panel;
      EXPECT_EQ(inertia.positive, ref_inertia.positive);
      EXPECT_EQ(inertia.negative, ref_inertia.negative);
      EXPECT_EQ(inertia.zero, ref_inertia.zero);
      EXPECT_EQ(inertia.two_by_two, ref_inertia.two_by_two);
      EXPECT_EQ(std::memcmp(f.data(), ref.data(), sizeof(double) * static_cast<std::size_t>(f.size())), 0)
          << "case " << c << " (n = " << n << "), panel " << panel;
    }
  }
}

// The AVX2 and AVX-512 variants (conisim/core/simd.hpp) against the baseline, bit for bit: the
// factors, pivots, inertia and solutions of SPD, indefinite, KKT and rank-deficient matrices, with
// and without a padded leading dimension. Levels this CPU cannot run are skipped (and said so).
TEST(BunchKaufman, EveryVectorLevelGivesTheBaselinesBits) {
  Rng rng(23);
  std::vector<Matrix> cases;
  for (int n : {1, 2, 3, 7, 16, 33, 80, 121}) {
    cases.push_back(random_symmetric(n, rng));
    cases.push_back(random_symmetric(n, rng) + 4.0 * n * Matrix::Identity(n, n));
  }
  cases.push_back(test::random_kkt(80, 20, 1e-8, rng));
  cases.push_back(test::random_kkt(60, 0, 0.0, rng));
  const Matrix b = Matrix::NullaryExpr(40, 25, [&] { return rng.normal(); });
  cases.push_back(b * b.transpose());
  for (int l = 1; l <= static_cast<int>(SimdLevel::avx512); ++l) {
    const auto level = static_cast<SimdLevel>(l);
    if (l > static_cast<int>(cpu_simd_level())) {
      std::cout << "[ SKIPPED  ] " << to_string(level) << ": this CPU cannot run it\n";
      continue;
    }
    for (std::size_t c = 0; c < cases.size(); ++c) {
      const Matrix& m = cases[c];
      const int n = static_cast<int>(m.rows());
      for (int lda : {n, n + 5}) {
        auto run = [&](SimdLevel at) {
          Matrix storage = Matrix::Constant(lda, n, 7.0);
          storage.topRows(n) = m;
          std::vector<int> pivots(static_cast<std::size_t>(n));
          const BunchKaufmanInertia in =
              bunch_kaufman_factor_kernel(at)(storage.data(), n, lda, pivots.data(), BunchKaufmanOptions{});
          Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0);
          bunch_kaufman_solve_kernel(at)(storage.data(), n, lda, pivots.data(), x.data());
          return std::tuple{storage, pivots, in, x};
        };
        const auto [ref, ref_pivots, ref_inertia, ref_x] = run(SimdLevel::baseline);
        const auto [f, pivots, inertia, x] = run(level);
        const std::string what =
            std::string(to_string(level)) + ", case " + std::to_string(c) + ", lda " + std::to_string(lda);
        EXPECT_EQ(pivots, ref_pivots) << what;
        EXPECT_EQ(inertia.positive, ref_inertia.positive) << what;
        EXPECT_EQ(inertia.negative, ref_inertia.negative) << what;
        EXPECT_EQ(inertia.zero, ref_inertia.zero) << what;
        EXPECT_EQ(std::memcmp(f.data(), ref.data(), sizeof(double) * static_cast<std::size_t>(f.size())), 0) << what;
        EXPECT_EQ(std::memcmp(x.data(), ref_x.data(), sizeof(double) * static_cast<std::size_t>(n)), 0) << what;
      }
    }
  }
}

TEST(BunchKaufman, APanelWidthOutsideItsRangeIsRefused) {
  Matrix a = Matrix::Identity(3, 3);
  std::vector<int> pivots(3);
  for (int panel : {0, -1, BunchKaufmanOptions::kMaxPanelColumns + 1}) {
    BunchKaufmanOptions o;
    o.panel_columns = panel;
    EXPECT_THROW(bunch_kaufman_factor(a.data(), 3, 3, pivots.data(), o), std::invalid_argument) << panel;
  }
}

}  // namespace
}  // namespace conisim
