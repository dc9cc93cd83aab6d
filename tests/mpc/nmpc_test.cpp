#include "conisim/mpc/nmpc.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <new>
#include <fstream>
#include <thread>

#include "conisim/math/rng.hpp"

// Counts heap allocations while `counting` is set: the NMPC's callbacks run inside every Ipopt
// iteration and must not allocate (their buffers are sized once, at construction).
namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};
}  // namespace
void* operator new(std::size_t n) {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
// GCC sees the replaced new beside free and warns; the pair is this file's own, and consistent.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

namespace conisim {
namespace {

/// Non-inertial quantities the derivative contract is checked under: an inertial frame (the
/// paper's degenerate case), a UGV turning and accelerating, and one with angular acceleration.
std::vector<NonInertialVec<double>> frames() {
  std::vector<NonInertialVec<double>> out;
  out.push_back(inertial_noninertial(9.81));
  NonInertialVec<double> n;
  n << 0.4, -0.3, 9.81, 0.0, 0.0, 0.5, 0.0, 0.0, 0.0;
  out.push_back(n);
  n << -0.2, 0.6, 9.7, 0.05, -0.08, 1.2, 0.1, -0.2, 0.7;
  out.push_back(n);
  return out;
}

struct Case {
  NmpcParams params;
  StateVec<double> x0;
  NonInertialVec<double> n;
  Eigen::Matrix<double, kStateDim, Eigen::Dynamic> ref;
  std::vector<double> u;
};

Case make_case(const NonInertialVec<double>& n, Rng& rng, bool use_beta, VzBound vz) {
  Case c;
  c.params.horizon = 8;  // short horizons keep finite differences quick; the code is the same
  c.params.use_beta = use_beta;
  c.params.vz_bound = vz;
  c.params.vz_max_mps = 0.3;  // low, so the soft bound's penalty is active at some nodes
  c.n = n;
  const Eigen::Quaterniond q(
      Eigen::AngleAxisd(rng.uniform(-0.5, 0.5), Eigen::Vector3d(rng.normal(), rng.normal(), 1.0).normalized()));
  c.x0 << rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(0, 2), rng.uniform(-1, 1), rng.uniform(-1, 1),
      rng.uniform(-0.5, 0.5), q.w(), q.x(), q.y(), q.z();
  c.ref.setZero(kStateDim, c.params.horizon);
  for (int k = 0; k < c.params.horizon; ++k) c.ref.col(k) << 1.0 + 0.1 * k, 0.2, 0.5, 0.3, 0.0, 0.1, 1.0, 0.0, 0.0, 0.0;
  for (int k = 0; k < c.params.horizon; ++k) {
    c.u.push_back(rng.uniform(5.0, 15.0));
    for (int i = 0; i < 3; ++i) c.u.push_back(rng.uniform(-2.0, 2.0));
  }
  return c;
}

TEST(Rk4StepJacobian, MatchesFiniteDifferences) {
  Rng rng(3, "rk4_jacobian");
  for (const NonInertialVec<double>& n : frames()) {
    StateVec<double> x;
    x << 0.3, -0.2, 1.0, 0.5, -0.4, 0.2, 0.9, 0.1, -0.3, 0.2;
    x.segment<4>(6).normalize();
    const InputVec<double> u(11.0, 0.7, -1.1, 0.4);
    StateVec<double> xn;
    Eigen::Matrix<double, kStateDim, 14> J;
    rk4_step_jacobian<double>(x, u, n, 0.1, &xn, &J);
    for (int j = 0; j < 14; ++j) {
      const double h = 1e-6;
      StateVec<double> xp = x, xm = x;
      InputVec<double> up = u, um = u;
      if (j < 10)
        xp[j] += h, xm[j] -= h;
      else
        up[j - 10] += h, um[j - 10] -= h;
      StateVec<double> a, b;
      Eigen::Matrix<double, kStateDim, 14> unused;
      rk4_step_jacobian<double>(xp, up, n, 0.1, &a, &unused);
      rk4_step_jacobian<double>(xm, um, n, 0.1, &b, &unused);
      const StateVec<double> fd = (a - b) / (2 * h);
      EXPECT_LT((fd - J.col(j)).cwiseAbs().maxCoeff(), 1e-7 * (1.0 + fd.cwiseAbs().maxCoeff())) << "column " << j;
    }
  }
}

// rk4_step_jacobian multiplies only the nonzero blocks of f_N's state Jacobian: p' = v, and q'
// depends on q alone (and the inputs). This pins that structure, at random states, inputs and
// frames with angular acceleration and beta kept, so a model change that breaks it fails here.
TEST(Rk4StepJacobian, UsesTheModelsSparsity) {
  Rng rng(5, "rk4_sparsity");
  for (int rep = 0; rep < 50; ++rep) {
    StateVec<double> x;
    for (int i = 0; i < kStateDim; ++i) x[i] = rng.normal();
    x.segment<4>(StateIdx::q).normalize();
    InputVec<double> u;
    for (int i = 0; i < kInputDim; ++i) u[i] = rng.normal();
    NonInertialVec<double> n;
    for (int i = 0; i < kNonInertialDim; ++i) n[i] = rng.normal();
    Eigen::Matrix<double, kStateDim, kStateDim> Fx;
    Eigen::Matrix<double, kStateDim, kInputDim> Fu;
    f_noninertial_jacobians<double>(x, u, n, &Fx, &Fu, nullptr);
    Eigen::Matrix<double, 3, kStateDim> p_rows = Eigen::Matrix<double, 3, kStateDim>::Zero();
    p_rows.middleCols<3>(StateIdx::v).setIdentity();
    EXPECT_EQ(Fx.middleRows<3>(StateIdx::p), p_rows);
    EXPECT_TRUE((Fx.block<4, 6>(StateIdx::q, 0).isZero(0.0)));
  }
}

TEST(CondensedProblem, DerivativesMatchFiniteDifferences) {
  // Gradient, constraint Jacobian, Gauss-Newton and exact Hessians against central differences,
  // in every frame, with and without beta in the model. Tolerances: 1e-6 relative for first
  // derivatives (of the exact functions), 1e-5 for Hessians (differences of exact gradients).
  Rng rng(5, "condensed_fd");
  for (const NonInertialVec<double>& n : frames())
    for (bool use_beta : {false, true})
      for (VzBound vz : {VzBound::hard, VzBound::soft}) {
        Case c = make_case(n, rng, use_beta, vz);
        CondensedProblem prob(c.params, 9.81);
        prob.set_data(c.x0, c.n, c.ref);
        const int nu = prob.num_inputs(), m = prob.num_constraints();
        std::vector<double> grad(nu), g(m), jac(prob.jacobian_nonzeros());
        std::vector<int> jr(jac.size()), jc(jac.size());
        prob.gradient(c.u.data(), grad.data());
        prob.jacobian_structure(jr.data(), jc.data());
        prob.jacobian(c.u.data(), jac.data());
        Eigen::MatrixXd J_dense = Eigen::MatrixXd::Zero(m, nu);
        for (std::size_t k = 0; k < jac.size(); ++k) J_dense(jr[k], jc[k]) = jac[k];
        const double h = 1e-6;
        // The soft bound's penalty is C1 with a jump in curvature where |v_z| = vz_max: a central
        // difference across it is off by O(h w_vz), so coordinates whose +-h straddle it are skipped.
        auto straddles = [&](const std::vector<double>& a, const std::vector<double>& b) {
          if (vz != VzBound::soft) return false;
          const std::vector<StateVec<double>> xa = prob.states(a.data());
          const std::vector<StateVec<double>> xb = prob.states(b.data());
          for (int k = 1; k <= c.params.horizon; ++k)
            if ((std::abs(xa[k][5]) > c.params.vz_max_mps) != (std::abs(xb[k][5]) > c.params.vz_max_mps)) return true;
          return false;
        };
        int skipped = 0;
        const double f0 = std::abs(prob.objective(c.u.data()));
        for (int j = 0; j < nu; ++j) {
          std::vector<double> up = c.u, um = c.u;
          up[j] += h, um[j] -= h;
          if (straddles(up, um)) {
            ++skipped;
            continue;
          }
          const double fd = (prob.objective(up.data()) - prob.objective(um.data())) / (2 * h);
          // Truncation (1e-6 relative) plus the difference's rounding error, eps |f| / h.
          EXPECT_NEAR(grad[j], fd, 1e-6 * (1.0 + std::abs(fd)) + 1e-15 * f0 / h) << "gradient " << j;
          std::vector<double> gp(m), gm(m);
          prob.constraints(up.data(), gp.data());
          prob.constraints(um.data(), gm.data());
          for (int i = 0; i < m; ++i)
            EXPECT_NEAR(J_dense(i, j), (gp[i] - gm[i]) / (2 * h), 1e-6) << "jacobian " << i << "," << j;
        }
        EXPECT_LE(skipped, 2);
        // Hessian of the Lagrangian sigma J + lambda^T g from differences of its exact gradient.
        const double sigma = 0.7;
        std::vector<double> lambda(m);
        for (double& l : lambda) l = rng.uniform(-50.0, 50.0);
        auto lag_grad = [&](const std::vector<double>& u) {
          std::vector<double> gr(nu), jv(jac.size());
          prob.gradient(u.data(), gr.data());
          prob.jacobian(u.data(), jv.data());
          Eigen::VectorXd out = sigma * Eigen::Map<Eigen::VectorXd>(gr.data(), nu);
          for (std::size_t k = 0; k < jv.size(); ++k) out[jc[k]] += lambda[jr[k]] * jv[k];
          return out;
        };
        Eigen::MatrixXd H_fd(nu, nu);
        for (int j = 0; j < nu; ++j) {
          std::vector<double> up = c.u, um = c.u;
          const double hh = 1e-5;
          up[j] += hh, um[j] -= hh;
          H_fd.col(j) = straddles(up, um) ? Eigen::VectorXd::Constant(nu, std::nan(""))
                                          : Eigen::VectorXd((lag_grad(up) - lag_grad(um)) / (2 * hh));
        }
        std::vector<double> hv(prob.hessian_nonzeros());
        std::vector<int> hr(hv.size()), hc(hv.size());
        prob.hessian_structure(hr.data(), hc.data());
        prob.hessian(c.u.data(), sigma, lambda.data(), HessianKind::exact, hv.data());
        const double scale = H_fd.array().isNaN().select(0.0, H_fd.cwiseAbs()).maxCoeff();
        for (std::size_t k = 0; k < hv.size(); ++k) {
          // Each entry is checked from whichever of its column or row was differenced cleanly.
          const double fd = std::isnan(H_fd(hr[k], hc[k])) ? H_fd(hc[k], hr[k]) : H_fd(hr[k], hc[k]);
          if (std::isnan(fd)) continue;
          ASSERT_NEAR(hv[k], fd, 1e-5 * scale) << "exact Hessian " << hr[k] << "," << hc[k];
        }
        // Gauss-Newton: 2 sigma (sum S^T W S + R), S from differences of the predicted states.
        std::vector<Eigen::MatrixXd> S(c.params.horizon + 1, Eigen::MatrixXd::Zero(kStateDim, nu));
        for (int j = 0; j < nu; ++j) {
          std::vector<double> up = c.u, um = c.u;
          up[j] += h, um[j] -= h;
          const std::vector<StateVec<double>> xp = prob.states(up.data());
          const std::vector<StateVec<double>> xm = prob.states(um.data());
          for (int k = 0; k <= c.params.horizon; ++k) S[k].col(j) = (xp[k] - xm[k]) / (2 * h);
        }
        Eigen::MatrixXd H_gn = Eigen::MatrixXd::Zero(nu, nu);
        StateVec<double> w_stage, w_final;
        w_stage << c.params.Q_p, c.params.Q_v, c.params.Q_q;
        w_final << c.params.Q_final_p, c.params.Q_final_v, c.params.Q_final_q;
        for (int k = 1; k <= c.params.horizon; ++k)
          H_gn += 2.0 * sigma * S[k].transpose() * (k == c.params.horizon ? w_final : w_stage).asDiagonal() * S[k];
        for (int j = 0; j < nu; ++j) H_gn(j, j) += 2.0 * sigma * c.params.R[j % 4];
        for (int k = 1; k <= c.params.horizon && vz == VzBound::soft; ++k) {
          const double vzk = prob.states(c.u.data())[k][5];
          if (std::abs(vzk) > c.params.vz_max_mps)
            H_gn += 2.0 * sigma * c.params.vz_soft_weight * S[k].row(5).transpose() * S[k].row(5);
        }
        prob.hessian(c.u.data(), sigma, lambda.data(), HessianKind::gauss_newton, hv.data());
        const double gscale = H_gn.cwiseAbs().maxCoeff();
        for (std::size_t k = 0; k < hv.size(); ++k)
          ASSERT_NEAR(hv[k], H_gn(hr[k], hc[k]), 1e-6 * gscale) << "Gauss-Newton Hessian " << hr[k] << "," << hc[k];
      }
}

TEST(CondensedProblem, CallbacksDoNotAllocate) {
  Rng rng(8, "condensed_alloc");
  for (VzBound vz : {VzBound::hard, VzBound::soft})
    for (HessianKind kind : {HessianKind::gauss_newton, HessianKind::exact}) {
      Case c = make_case(frames()[1], rng, false, vz);
      CondensedProblem prob(c.params, 9.81);
      prob.set_data(c.x0, c.n, c.ref);
      const int nu = prob.num_inputs(), m = prob.num_constraints();
      std::vector<double> grad(nu), g(m), jac(prob.jacobian_nonzeros()), hv(prob.hessian_nonzeros()), lambda(m, 0.5);
      std::vector<double> u2 = c.u;
      for (double& v : u2) v += 0.01;
      allocations = 0;
      counting = true;
      for (const std::vector<double>* u : {&c.u, &u2}) {
        const double f = prob.objective(u->data());
        prob.gradient(u->data(), grad.data());
        prob.constraints(u->data(), g.data());
        prob.jacobian(u->data(), jac.data());
        prob.hessian(u->data(), 1.0, lambda.data(), kind, hv.data());
        EXPECT_TRUE(std::isfinite(f));
      }
      counting = false;
      EXPECT_EQ(allocations.load(), 0) << to_string(vz) << " " << to_string(kind);
    }
}

TEST(NmpcSolver, OutcomesAreTyped) {
  NmpcParams p;
  p.horizon = 6;
  StateVec<double> x0;
  x0 << 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0;
  ReferenceTrajectory ref;
  ref.points.resize(6);
  for (auto& rp : ref.points) rp.p_NB_N = Eigen::Vector3d(0.3, 0.0, 1.0);
  {
    NmpcSolver solver(p, 9.81);
    NmpcSummary s = solver.solve(0.0, x0, inertial_noninertial(9.81), ref, 1.0);
    EXPECT_TRUE(s.usable()) << s.message;
    EXPECT_GT(s.iterations, 0);
    StateVec<double> bad = x0;
    bad[2] = std::nan("");
    s = solver.solve(0.01, bad, inertial_noninertial(9.81), ref, 1.0);
    EXPECT_EQ(s.status, NmpcStatus::invalid_input);
    EXPECT_FALSE(s.usable());
    ReferenceTrajectory empty;
    EXPECT_EQ(solver.solve(0.02, x0, inertial_noninertial(9.81), empty, 1.0).status, NmpcStatus::invalid_input);
    // The solution kept is the last usable one, within the bounds.
    for (const auto& u : solver.inputs()) {
      EXPECT_GE(u[0], p.thrust_min_mps2);
      EXPECT_LE(u[0], p.thrust_max_mps2);
      EXPECT_LE(u.tail<3>().cwiseAbs().maxCoeff(), p.rate_rp_max_radps);
    }
  }
  p.inject_failure_every = 2;
  NmpcSolver solver(p, 9.81);
  EXPECT_TRUE(solver.solve(0.0, x0, inertial_noninertial(9.81), ref, 1.0).usable());
  const NmpcSummary s = solver.solve(0.01, x0, inertial_noninertial(9.81), ref, 1.0);
  EXPECT_EQ(s.status, NmpcStatus::injected_failure);
  EXPECT_NE(s.message.find("inject_failure_every"), std::string::npos);
}

TEST(NmpcSolver, ConvergesToTheReferenceHoverInputAtTheReference) {
  // At the reference with zero velocity in an inertial frame, the optimum is hover: u = [g, 0, 0, 0].
  NmpcParams p;
  StateVec<double> x0;
  x0 << 1.0, 0.0, 0.5, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0;
  ReferenceTrajectory ref;
  ref.points.resize(20);
  for (auto& rp : ref.points) rp.p_NB_N = Eigen::Vector3d(1.0, 0.0, 0.5);
  p.ipopt.max_iter = 50;
  NmpcSolver solver(p, 9.81);
  for (int i = 0; i < 3; ++i) {
    const NmpcSummary s = solver.solve(0.01 * i, x0, inertial_noninertial(9.81), ref, 10.0);
    ASSERT_TRUE(s.status == NmpcStatus::converged || s.status == NmpcStatus::acceptable) << s.message;
  }
  EXPECT_NEAR(solver.inputs().front()[0], 9.81, 1e-3);
  EXPECT_LT(solver.inputs().front().tail<3>().norm(), 1e-3);
}

/// A sequence of solves as in closed loop: the state walks towards a reference circle, so the
/// warm start, the iteration cap and the inertia correction all take part.
struct SolveRecord {
  std::vector<NmpcStatus> status;
  std::vector<int> iterations;
  std::vector<double> u;  // every solve's first input, concatenated
};

SolveRecord solve_sequence(LinearSolver linear_solver, int solves, VzBound vz = VzBound::soft) {
  NmpcParams p;
  p.linear_solver = linear_solver;
  p.vz_bound = vz;
  NmpcSolver solver(p, 9.81);
  SolveRecord r;
  StateVec<double> x0;
  x0 << 2.0, -1.0, 0.5, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0;
  ReferenceTrajectory ref;
  ref.points.resize(20);
  for (int i = 0; i < solves; ++i) {
    const double t = 0.1 * i;
    for (int k = 0; k < 20; ++k) {
      const double tk = t + 0.1 * k;
      ref.points[static_cast<std::size_t>(k)].p_NB_N = Eigen::Vector3d(std::cos(0.5 * tk), std::sin(0.5 * tk), 1.0);
    }
    const NmpcSummary s = solver.solve(t, x0, inertial_noninertial(9.81), ref, 10.0);
    r.status.push_back(s.status);
    r.iterations.push_back(s.iterations);
    const InputVec<double> u = solver.inputs().front();
    r.u.insert(r.u.end(), u.data(), u.data() + 4);
    // Move the state a step towards the reference (a stand-in for the plant).
    x0.head<3>() += 0.3 * (ref.points[1].p_NB_N - x0.head<3>());
  }
  return r;
}

TEST(NmpcSolver, DenseAndMumpsTakeTheSameStepsOnTheSameProblems) {
  for (const VzBound vz : {VzBound::soft, VzBound::hard}) {
    const SolveRecord dense = solve_sequence(LinearSolver::dense, 25, vz);
    const SolveRecord mumps = solve_sequence(LinearSolver::mumps, 25, vz);
    EXPECT_EQ(dense.status, mumps.status) << to_string(vz);
    EXPECT_EQ(dense.iterations, mumps.iterations) << to_string(vz);
    ASSERT_EQ(dense.u.size(), mumps.u.size());
    // Different rounding (pivot order, summation) in the Newton steps only.
    for (std::size_t i = 0; i < dense.u.size(); ++i)
      EXPECT_NEAR(dense.u[i], mumps.u[i], 1e-6) << to_string(vz) << " " << i;
  }
}

TEST(NmpcSolver, TwoThreadsSolvingAtOnceMatchOneThreadBitForBit) {
  const SolveRecord alone = solve_sequence(LinearSolver::dense, 15, VzBound::hard);
  SolveRecord a, b;
  std::thread ta([&] { a = solve_sequence(LinearSolver::dense, 15, VzBound::hard); });
  std::thread tb([&] { b = solve_sequence(LinearSolver::dense, 15, VzBound::hard); });
  ta.join();
  tb.join();
  for (const SolveRecord* r : {&a, &b}) {
    EXPECT_EQ(r->status, alone.status);
    EXPECT_EQ(r->iterations, alone.iterations);
    EXPECT_EQ(r->u, alone.u);  // bit for bit
  }
}

TEST(NmpcSolver, AnIpoptOptFileInTheWorkingDirectoryChangesNothing) {
  const SolveRecord clean = solve_sequence(LinearSolver::dense, 5);
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("conisim_ipopt_opt_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  // Each line would change every solve if read: one iteration, another solver, loud output.
  std::ofstream(dir / "ipopt.opt") << "max_iter 1\ntol 1e-1\nlinear_solver mumps\nprint_level 12\n";
  const std::filesystem::path before = std::filesystem::current_path();
  std::filesystem::current_path(dir);
  testing::internal::CaptureStdout();
  const SolveRecord hostile = solve_sequence(LinearSolver::dense, 5);
  const std::string printed = testing::internal::GetCapturedStdout();
  std::filesystem::current_path(before);
  std::filesystem::remove_all(dir);
  EXPECT_EQ(printed, "");
  EXPECT_EQ(hostile.status, clean.status);
  EXPECT_EQ(hostile.iterations, clean.iterations);
  EXPECT_EQ(hostile.u, clean.u);
}

}  // namespace
}  // namespace conisim
