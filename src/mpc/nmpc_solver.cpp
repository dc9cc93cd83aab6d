#include <coin/IpIpoptApplication.hpp>
#include <coin/IpSolveStatistics.hpp>
#include <coin/IpTNLP.hpp>

#include <chrono>
#include <cmath>
#include <optional>
#include <sstream>

#include "conisim/mpc/dense_ma27.hpp"
#include "conisim/mpc/ipopt_process.hpp"
#include "conisim/mpc/nmpc.hpp"

namespace conisim {

namespace {

using Ipopt::Index;
using Ipopt::Number;

/// The Ipopt view of CondensedProblem, plus the warm-start storage (primal and dual).
class CondensedTnlp final : public Ipopt::TNLP {
 public:
  CondensedTnlp(const NmpcParams& p, double gravity) : params_(p), problem_(p, gravity) {
    const int n = problem_.num_inputs(), m = problem_.num_constraints();
    u_.resize(n);
    z_l_.assign(n, 0.0);
    z_u_.assign(n, 0.0);
    lambda_.assign(m, 0.0);
    lo_.resize(n);
    hi_.resize(n);
    for (int k = 0; k < p.horizon; ++k) {
      const double lo[4] = {p.thrust_min_mps2, -p.rate_rp_max_radps, -p.rate_rp_max_radps, -p.rate_yaw_max_radps};
      const double hi[4] = {p.thrust_max_mps2, p.rate_rp_max_radps, p.rate_rp_max_radps, p.rate_yaw_max_radps};
      for (int i = 0; i < 4; ++i) lo_[4 * k + i] = lo[i], hi_[4 * k + i] = hi[i];
    }
    hover();
  }

  CondensedProblem& problem() { return problem_; }
  std::vector<double>& u() { return u_; }
  const std::vector<double>& lower() const { return lo_; }
  const std::vector<double>& upper() const { return hi_; }
  void hover() {
    for (int k = 0; k < params_.horizon; ++k)
      for (int i = 0; i < 4; ++i) u_[4 * k + i] = std::clamp(problem_.u_hover(i), lo_[4 * k + i], hi_[4 * k + i]);
    std::fill(z_l_.begin(), z_l_.end(), 0.0);
    std::fill(z_u_.begin(), z_u_.end(), 0.0);
    std::fill(lambda_.begin(), lambda_.end(), 0.0);
  }
  /// Moves the warm start s intervals (fractional) ahead: u_k <- u(t_k + s dt), the last held.
  void shift(double s) {
    if (!(s > 0.0)) return;
    const int H = params_.horizon;
    // In place: step k reads intervals a, b >= k, which no earlier step has written.
    for (int k = 0; k < H; ++k) {
      const double pos = std::min(k + s, static_cast<double>(H - 1));
      const int a = static_cast<int>(pos), b = std::min(a + 1, H - 1);
      const double f = pos - a;
      for (int i = 0; i < 4; ++i) u_[4 * k + i] = (1.0 - f) * u_[4 * a + i] + f * u_[4 * b + i];
    }
  }
  Ipopt::SolverReturn last_status() const { return status_; }
  double last_cost() const { return cost_; }
  bool finalized() const { return finalized_; }
  void begin_solve() { finalized_ = false; }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag, IndexStyleEnum& index_style) override {
    n = problem_.num_inputs();
    m = problem_.num_constraints();
    nnz_jac_g = problem_.jacobian_nonzeros();
    nnz_h_lag = problem_.hessian_nonzeros();
    index_style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l, Number* g_u) override {
    std::copy(lo_.begin(), lo_.end(), x_l);
    std::copy(hi_.begin(), hi_.end(), x_u);
    for (Index k = 0; k < m; ++k) g_l[k] = -params_.vz_max_mps, g_u[k] = params_.vz_max_mps;
    return true;
  }
  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* z_L, Number* z_U, Index m,
                          bool init_lambda, Number* lambda) override {
    if (init_x) std::copy(u_.begin(), u_.end(), x);
    if (init_z) std::copy(z_l_.begin(), z_l_.end(), z_L), std::copy(z_u_.begin(), z_u_.end(), z_U);
    if (init_lambda) std::copy(lambda_.begin(), lambda_.end(), lambda);
    return true;
  }
  bool eval_f(Index, const Number* x, bool, Number& obj) override {
    obj = problem_.objective(x);
    return std::isfinite(obj);
  }
  bool eval_grad_f(Index, const Number* x, bool, Number* grad) override {
    problem_.gradient(x, grad);
    return true;
  }
  bool eval_g(Index, const Number* x, bool, Index, Number* g) override {
    problem_.constraints(x, g);
    return true;
  }
  bool eval_jac_g(Index, const Number* x, bool, Index, Index, Index* rows, Index* cols, Number* values) override {
    if (values == nullptr)
      problem_.jacobian_structure(rows, cols);
    else
      problem_.jacobian(x, values);
    return true;
  }
  bool eval_h(Index, const Number* x, bool, Number obj_factor, Index, const Number* lambda, bool, Index, Index* rows,
              Index* cols, Number* values) override {
    if (values == nullptr)
      problem_.hessian_structure(rows, cols);
    else
      problem_.hessian(x, obj_factor, lambda, params_.hessian, values);
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x, const Number* z_L, const Number* z_U,
                         Index m, const Number*, const Number* lambda, Number obj, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    status_ = status;
    cost_ = obj;
    finalized_ = true;
    const bool usable = status == Ipopt::SUCCESS || status == Ipopt::STOP_AT_ACCEPTABLE_POINT ||
                        status == Ipopt::MAXITER_EXCEEDED || status == Ipopt::CPUTIME_EXCEEDED;
    bool finite = true;
    for (Index i = 0; i < n; ++i) finite = finite && std::isfinite(x[i]);
    if (!usable || !finite) return;  // keep the previous warm start
    for (Index i = 0; i < n; ++i) u_[i] = std::clamp(x[i], lo_[i], hi_[i]);
    std::copy(z_L, z_L + n, z_l_.begin());
    std::copy(z_U, z_U + n, z_u_.begin());
    std::copy(lambda, lambda + m, lambda_.begin());
  }

 private:
  NmpcParams params_;
  CondensedProblem problem_;
  std::vector<double> u_, z_l_, z_u_, lambda_, lo_, hi_;
  Ipopt::SolverReturn status_ = Ipopt::SUCCESS;
  double cost_ = 0.0;
  bool finalized_ = false;
};

NmpcStatus map_status(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
      return NmpcStatus::converged;
    case Ipopt::Solved_To_Acceptable_Level:
      return NmpcStatus::acceptable;
    case Ipopt::Maximum_Iterations_Exceeded:
      return NmpcStatus::max_iterations;
    case Ipopt::Maximum_CpuTime_Exceeded:
      return NmpcStatus::time_limit;
    case Ipopt::Infeasible_Problem_Detected:
      return NmpcStatus::infeasible;
    case Ipopt::Restoration_Failed:
    case Ipopt::Error_In_Step_Computation:
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return NmpcStatus::restoration_failed;
    default:
      return NmpcStatus::numerical_error;
  }
}

const char* ipopt_status_name(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
      return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level:
      return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected:
      return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates:
      return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop:
      return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found:
      return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed:
      return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation:
      return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded:
      return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition:
      return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option:
      return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected:
      return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception:
      return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown:
      return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory:
      return "Insufficient_Memory";
    case Ipopt::Internal_Error:
      return "Internal_Error";
  }
  return "unknown";
}

}  // namespace

struct NmpcSolver::Impl {
  NmpcParams params;
  double gravity;
  std::optional<ipopt_process::FastClockScope> fast_clock;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  Ipopt::SmartPtr<CondensedTnlp> tnlp;
  Eigen::Matrix<double, kStateDim, Eigen::Dynamic> ref;
  std::vector<InputVec<double>> inputs;
  double solution_time = std::numeric_limits<double>::quiet_NaN();
  NmpcSummary summary;  // the latest solve's; reused so its message keeps its storage
  std::string injected_message;
  bool initialised = false;  // OptimizeTNLP has run once (later solves re-optimise)
  bool warm = false;         // the stored solution is a valid warm start
  int options_mode = -1;     // set_options' argument last applied (options are set only on a change)
  std::int64_t solves = 0;

  void set_options(bool warm_start) {
    if (options_mode == static_cast<int>(warm_start)) return;  // setting options costs ~2 % of a solve
    options_mode = static_cast<int>(warm_start);
    const IpoptOptions& o = params.ipopt;
    Ipopt::OptionsList& opt = *app->Options();
    opt.SetNumericValue("tol", o.tol);
    opt.SetNumericValue("acceptable_tol", o.acceptable_tol);
    opt.SetIntegerValue("acceptable_iter", o.acceptable_iter);
    opt.SetIntegerValue("max_iter", warm_start ? o.max_iter : o.cold_max_iter);
    opt.SetStringValue("mu_strategy", to_string(o.mu_strategy));
    opt.SetIntegerValue("print_level", o.print_level);
    opt.SetStringValue("sb", "yes");  // no banner
    if (params.linear_solver == LinearSolver::dense) {
      opt.SetStringValue("linear_solver", "ma27");  // conisim's dense solver, registered in the constructor
      // Bunch-Kaufman has no threshold to raise: a higher pivtol would refactor the same matrix.
      opt.SetNumericValue("ma27_pivtol", 1e-8);
      opt.SetNumericValue("ma27_pivtolmax", 1e-8);
      // Its sizes are exact (MA27AD's INFO(5), INFO(6)): no headroom, no growth.
      opt.SetNumericValue("ma27_la_init_factor", 1.0);
      opt.SetNumericValue("ma27_liw_init_factor", 1.0);
      opt.SetStringValue("linear_system_scaling", "none");  // as with MUMPS; MC19 is not there
    } else {
      opt.SetStringValue("linear_solver", "mumps");
      opt.SetIntegerValue("mumps_scaling", o.mumps_scaling);
      opt.SetIntegerValue("mumps_permuting_scaling", o.mumps_permuting_scaling);
      opt.SetNumericValue("mumps_pivtol", o.mumps_pivtol);
      opt.SetIntegerValue("mumps_mem_percent", o.mumps_mem_percent);
    }
    opt.SetIntegerValue("min_refinement_steps", o.min_refinement_steps);
    opt.SetStringValue("hessian_constant", "no");
    // A second-order correction re-solves the step for the constraints' violation; with none (the
    // soft v_z bound) it re-solves the same system and re-tries the rejected point. Off then:
    // trajectories bit-identical, 0.48 back-solves and trial evaluations fewer per solve (docs/mpc.md).
    if (tnlp->problem().num_constraints() == 0) opt.SetIntegerValue("max_soc", 0);
    // A warm start sits near the central path of the previous problem: start mu there.
    opt.SetStringValue("warm_start_init_point", warm_start && o.warm_start_init_point ? "yes" : "no");
    opt.SetNumericValue("mu_init", warm_start ? o.mu_init : 0.1);
    for (const char* key : {"warm_start_bound_push", "warm_start_bound_frac", "warm_start_slack_bound_push",
                            "warm_start_slack_bound_frac", "warm_start_mult_bound_push"})
      opt.SetNumericValue(key, o.warm_start_push);
  }
};

NmpcSolver::NmpcSolver(const NmpcParams& params, double gravity_mps2) : impl_(std::make_unique<Impl>()) {
  params.validate();
  Impl& s = *impl_;
  s.params = params;
  s.gravity = gravity_mps2;
  if (params.fast_ipopt_clock) s.fast_clock.emplace();
  if (params.keep_freed_memory) ipopt_process::keep_freed_memory();
  if (params.linear_solver == LinearSolver::dense) dense_ma27::register_with_ipopt();
  s.app = IpoptApplicationFactory();
  s.app->Options()->SetStringValue("sb", "yes");
  s.app->Options()->SetIntegerValue("print_level", 0);
  // Initialize() without a stream reads ./ipopt.opt, whose options then win over every later
  // Set*Value: a stray file in the working directory would change every solve. An empty stream
  // reads nothing.
  std::istringstream no_options_file;
  if (s.app->Initialize(no_options_file) != Ipopt::Solve_Succeeded)
    throw std::runtime_error("Ipopt failed to initialise");
  s.tnlp = new CondensedTnlp(params, gravity_mps2);
  s.injected_message =
      "failure injected (mpc.inject_failure_every = " + std::to_string(params.inject_failure_every) + ")";
  s.ref.setZero(kStateDim, params.horizon);
  s.inputs.assign(static_cast<std::size_t>(params.horizon), InputVec<double>(gravity_mps2, 0.0, 0.0, 0.0));
}

NmpcSolver::~NmpcSolver() = default;

const NmpcParams& NmpcSolver::params() const { return impl_->params; }
std::int64_t NmpcSolver::solves() const { return impl_->solves; }
std::span<const InputVec<double>> NmpcSolver::inputs() const { return impl_->inputs; }
double NmpcSolver::solution_time() const { return impl_->solution_time; }

void NmpcSolver::reset() {
  impl_->tnlp->hover();
  impl_->warm = false;
  impl_->solution_time = std::numeric_limits<double>::quiet_NaN();
}

const NmpcSummary& NmpcSolver::last_summary() const { return impl_->summary; }

const NmpcSummary& NmpcSolver::solve(double t_s, const StateVec<double>& x0, const NonInertialVec<double>& n,
                                     const ReferenceTrajectory& ref, double budget_s) {
  Impl& s = *impl_;
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  ++s.solves;
  NmpcSummary& sum = s.summary;
  sum.status = NmpcStatus::converged;
  sum.message.clear();
  sum.iterations = 0;
  sum.cost = 0.0;
  const int H = s.params.horizon;
  if (s.params.inject_failure_every > 0 && s.solves % s.params.inject_failure_every == 0) {
    sum.status = NmpcStatus::injected_failure;
    sum.message = s.injected_message;
    sum.solve_time_s = elapsed();
    return sum;
  }
  bool finite = x0.allFinite() && n.allFinite() && !ref.points.empty();
  for (int k = 0; k < H && finite; ++k) {
    const ReferencePoint& rp = ref.points[std::min<std::size_t>(static_cast<std::size_t>(k), ref.points.size() - 1)];
    Eigen::Vector4d q = to_wxyz(rp.q_NB);
    // The quaternion's sign: the one nearer the current attitude (the cost compares components).
    if (q.dot(x0.segment<4>(StateIdx::q)) < 0.0) q = -q;
    s.ref.col(k) << rp.p_NB_N, rp.v_NB_N, q;
    finite = s.ref.col(k).allFinite();
  }
  if (!finite) {
    sum.status = NmpcStatus::invalid_input;
    sum.message = "non-finite state, non-inertial quantities or reference, or an empty reference";
    sum.solve_time_s = elapsed();
    return sum;
  }
  CondensedTnlp& nlp = *s.tnlp;
  nlp.problem().set_data(x0, n, s.ref);
  if (s.warm && s.params.shift_warm_start && std::isfinite(s.solution_time))
    nlp.shift((t_s - s.solution_time) / s.params.dt_s);
  s.set_options(s.warm);
  s.app->Options()->SetNumericValue("max_cpu_time", std::max(budget_s - elapsed(), 1e-4));
  nlp.begin_solve();
  Ipopt::ApplicationReturnStatus st;
  try {
    st = s.initialised ? s.app->ReOptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(s.tnlp))
                       : s.app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(s.tnlp));
    s.initialised = true;
  } catch (const std::exception& e) {
    st = Ipopt::NonIpopt_Exception_Thrown;
    sum.message = e.what();
  }
  sum.status = map_status(st);
  if (sum.message.empty()) sum.message = ipopt_status_name(st);
  Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = s.app->Statistics();
  sum.iterations = Ipopt::IsValid(stats) ? stats->IterationCount() : 0;
  sum.cost = nlp.last_cost();
  if (sum.usable() && nlp.finalized()) {
    const std::vector<double>& u = nlp.u();
    for (int k = 0; k < H; ++k)
      s.inputs[static_cast<std::size_t>(k)] = Eigen::Map<const InputVec<double>>(u.data() + 4 * k);
    s.solution_time = t_s;
    s.warm = true;
  } else if (sum.usable()) {
    sum.status = NmpcStatus::numerical_error;
    sum.message += " (no solution reported)";
  }
  sum.solve_time_s = elapsed();
  return sum;
}

}  // namespace conisim
