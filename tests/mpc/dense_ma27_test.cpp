#include "conisim/mpc/dense_ma27.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <vector>

#include "../support/random_kkt.hpp"
#include "conisim/math/rng.hpp"

namespace conisim {
namespace {

/// A symmetric matrix as MA27 takes it: 1-based triplets, some in the upper and some in the
/// lower triangle, with a few entries split in two (MA27 sums duplicates).
struct Triplets {
  int n = 0;
  std::vector<ipfint> irn, icn;
  std::vector<double> values;
};

Triplets triplets_of(const Eigen::MatrixXd& a) {
  Triplets t;
  t.n = static_cast<int>(a.rows());
  for (int j = 0; j < t.n; ++j)
    for (int i = j; i < t.n; ++i) {
      if (a(i, j) == 0.0) continue;
      const bool upper = (i + j) % 2 == 1, split = (i * 7 + j) % 5 == 0;
      const ipfint r = upper ? j + 1 : i + 1, c = upper ? i + 1 : j + 1;
      if (split) {
        t.irn.push_back(c), t.icn.push_back(r), t.values.push_back(0.25 * a(i, j));
        t.irn.push_back(r), t.icn.push_back(c), t.values.push_back(0.75 * a(i, j));
      } else {
        t.irn.push_back(r), t.icn.push_back(c), t.values.push_back(a(i, j));
      }
    }
  return t;
}

/// The calls Ipopt's Ma27TSolverInterface makes, with its workspace sizes.
struct Ma27Run {
  ipfint icntl[30];
  double cntl[5];
  ipfint info[20];
  ipfint n, nz, la = 0, liw = 0, nsteps = 0, maxfrt = 0, iflag = 0;
  std::vector<ipfint> ikeep, iw1, iw;
  std::vector<double> a;

  explicit Ma27Run(const Triplets& t) : n(t.n), nz(static_cast<ipfint>(t.values.size())) {
    conisim_ma27id(icntl, cntl);
    ikeep.resize(3 * static_cast<std::size_t>(n));
    iw1.resize(2 * static_cast<std::size_t>(n));
    std::vector<ipfint> iw_analysis(static_cast<std::size_t>(2 * (2 * nz + 3 * n + 1)));
    ipfint liw_analysis = static_cast<ipfint>(iw_analysis.size());
    double ops = 0.0;
    conisim_ma27ad(&n, &nz, t.irn.data(), t.icn.data(), iw_analysis.data(), &liw_analysis, ikeep.data(), iw1.data(),
                   &nsteps, &iflag, icntl, cntl, info, &ops);
  }
  void size(ipfint la_size, ipfint liw_size) {
    la = la_size, liw = liw_size;
    a.assign(static_cast<std::size_t>(la), 0.0);
    iw.assign(static_cast<std::size_t>(liw), 0);
  }
  void factor(const Triplets& t) {
    std::copy(t.values.begin(), t.values.end(), a.begin());
    conisim_ma27bd(&n, &nz, t.irn.data(), t.icn.data(), a.data(), &la, iw.data(), &liw, ikeep.data(), &nsteps, &maxfrt,
                   iw1.data(), icntl, cntl, info);
  }
  Eigen::VectorXd solve(Eigen::VectorXd rhs) {
    std::vector<double> w(static_cast<std::size_t>(maxfrt));
    std::vector<ipfint> iw1_solve(static_cast<std::size_t>(nsteps));
    conisim_ma27cd(&n, a.data(), &la, iw.data(), &liw, w.data(), &maxfrt, rhs.data(), iw1_solve.data(), &nsteps, icntl,
                   cntl);
    return rhs;
  }
};

// Residual tolerance: 1e-10 relative, as for the factorization itself (tests/math/bunch_kaufman_test.cpp).
TEST(DenseMa27, SolvesThroughMa27sCallingConventionAsIpoptCallsIt) {
  Rng rng(21);
  const Eigen::MatrixXd k = test::random_kkt(30, 8, 0.0, rng);
  const Triplets t = triplets_of(k);
  Ma27Run run(t);
  ASSERT_EQ(run.info[0], 0);
  EXPECT_EQ(run.info[4], dense_ma27::required_la(t.n, run.nz));
  EXPECT_EQ(run.info[5], dense_ma27::required_liw(t.n));
  run.size(run.info[4], run.info[5]);
  run.factor(t);
  ASSERT_EQ(run.info[0], 0);
  EXPECT_EQ(run.info[14], 8) << "INFO(15): negative eigenvalues, one per constraint";
  EXPECT_EQ(run.maxfrt, t.n);
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(t.n, 1.0, -3.0);
  const Eigen::VectorXd x = run.solve(b);
  EXPECT_LT((k * x - b).norm(), 1e-10 * k.norm() * x.norm());
  // The factors serve any number of right-hand sides.
  const Eigen::VectorXd b2 = Eigen::VectorXd::Ones(t.n);
  const Eigen::VectorXd x2 = run.solve(b2);
  EXPECT_LT((k * x2 - b2).norm(), 1e-10 * k.norm() * x2.norm());
}

TEST(DenseMa27, AWorkspaceTooSmallIsReportedWithTheSizeItNeeds) {
  Rng rng(2);
  const Eigen::MatrixXd k = test::random_kkt(12, 3, 0.0, rng);
  const Triplets t = triplets_of(k);
  Ma27Run run(t);
  const ipfint la = run.info[4], liw = run.info[5];
  run.size(la - 1, liw);
  run.factor(t);
  EXPECT_EQ(run.info[0], -4);
  EXPECT_EQ(run.info[1], la);
  run.size(la, liw - 1);
  run.factor(t);
  EXPECT_EQ(run.info[0], -3);
  EXPECT_EQ(run.info[1], liw);
  // Resized (as Ipopt does, by its factor), the same values factor; a larger A is fine.
  run.size(2 * la, 2 * liw);
  run.factor(t);
  ASSERT_EQ(run.info[0], 0);
  const Eigen::VectorXd b = Eigen::VectorXd::Ones(t.n);
  const Eigen::VectorXd x = run.solve(b);
  EXPECT_LT((k * x - b).norm(), 1e-10 * k.norm() * x.norm());
}

TEST(DenseMa27, RankDeficiencyIsAWarningWithTheRank) {
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(4, 4);
  a(0, 0) = 2.0, a(1, 1) = -1.0, a(0, 1) = a(1, 0) = 0.5;  // rank 2 of 4
  const Triplets t = triplets_of(a);
  Ma27Run run(t);
  run.size(run.info[4], run.info[5]);
  run.factor(t);
  EXPECT_EQ(run.info[0], 3);
  EXPECT_EQ(run.info[1], 2);
  EXPECT_EQ(run.info[14], 1);
}

TEST(DenseMa27, OutOfRangeEntriesAreAWarningAndIgnored) {
  Triplets t;
  t.n = 2;
  t.irn = {1, 2, 3, 2};
  t.icn = {1, 2, 1, 0};
  t.values = {4.0, 5.0, 100.0, 100.0};
  Ma27Run run(t);
  EXPECT_EQ(run.info[0], 1);
  EXPECT_EQ(run.info[1], 2);
  run.size(run.info[4], run.info[5]);
  run.factor(t);
  ASSERT_EQ(run.info[0], 0);
  const Eigen::VectorXd x = run.solve(Eigen::Vector2d(8.0, 10.0));
  EXPECT_DOUBLE_EQ(x[0], 2.0);
  EXPECT_DOUBLE_EQ(x[1], 2.0);
}

TEST(DenseMa27, ASolveWithoutMatchingFactorsGivesNaNNotAStrayRead) {
  ipfint n = 3, la = 4, liw = 2, maxfrt = 3, nsteps = 1, icntl[30];
  double cntl[5], a[4] = {}, w[3], rhs[3] = {1.0, 2.0, 3.0};
  ipfint iw[2] = {3, 0}, iw1[1];
  conisim_ma27id(icntl, cntl);
  conisim_ma27cd(&n, a, &la, iw, &liw, w, &maxfrt, rhs, iw1, &nsteps, icntl, cntl);
  for (double v : rhs) EXPECT_TRUE(std::isnan(v));
}

}  // namespace
}  // namespace conisim
