#pragma once
// CoNi-MPC (Zhang et al. 2023; Eq. 16 of the CoNi-OA paper): nonlinear MPC on the non-inertial
// model f_N of Eq. (1), N held constant over the horizon, solved with Ipopt.
//
// Formulation (docs/mpc.md): condensed single shooting. Only the inputs u_0..u_{H-1} are
// variables (4 H = 80); the states x_1..x_H follow by one RK4 step of f_N per interval from the
// measured x_0. Cost
//   J(u) = sum_{k=1}^{H-1} |x_k - r_k|_Q^2 + |x_H - r_H|_{Q_f}^2 + sum_{k=0}^{H-1} |u_k - u_h|_R^2
// with u_h = [g, 0, 0, 0]; simple bounds on u; optional |v_z(x_k)| <= v_z,max as H nonlinear
// constraints. Exact first derivatives by adjoint (gradient) and forward sensitivities
// (constraint Jacobian); Hessian Gauss-Newton (2 sum S_k^T W_k S_k + 2 R) or exact (the same plus
// the dynamics' second-order term, by forward-mode automatic differentiation of the step
// Jacobian, contracted with the Lagrangian's adjoint).
#include <Eigen/Core>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "conisim/core/fields.hpp"
#include "conisim/dynamics/noninertial_model.hpp"
#include "conisim/msgs/reference.hpp"

namespace conisim {

enum class HessianKind { gauss_newton, exact };
inline constexpr EnumLabel<HessianKind> kHessianKindLabels[] = {{HessianKind::gauss_newton, "gauss_newton"},
                                                                {HessianKind::exact, "exact"}};
inline std::span<const EnumLabel<HessianKind>> enum_labels(HessianKind) { return kHessianKindLabels; }

/// How |v_z| <= vz_max_mps enters: hard, as H inequality constraints (the public CoNi-MPC); soft,
/// as the penalty w_vz max(0, |v_z| - vz_max)^2 per node, a least-squares residual the
/// Gauss-Newton Hessian covers (docs/mpc.md: what each costs and gives).
enum class VzBound { hard, soft };
inline constexpr EnumLabel<VzBound> kVzBoundLabels[] = {{VzBound::hard, "hard"}, {VzBound::soft, "soft"}};
inline std::span<const EnumLabel<VzBound>> enum_labels(VzBound) { return kVzBoundLabels; }

enum class MuStrategy { monotone, adaptive };
inline constexpr EnumLabel<MuStrategy> kMuStrategyLabels[] = {{MuStrategy::monotone, "monotone"},
                                                              {MuStrategy::adaptive, "adaptive"}};
inline std::span<const EnumLabel<MuStrategy>> enum_labels(MuStrategy) { return kMuStrategyLabels; }

/// The linear solver of Ipopt's Newton steps. dense: Bunch-Kaufman LDL^T behind MA27's calling
/// convention (conisim/mpc/dense_ma27.hpp), registered in-process, without global state;
/// mumps: Debian's MUMPS 5.5 (sequential), Ipopt's only built-in solver there, which aborts
/// when two threads solve at once. The KKT matrix is dense (order 80, 120 with the hard v_z
/// bound): a sparse analysis buys nothing (docs/mpc.md, the profile).
enum class LinearSolver { dense, mumps };
inline constexpr EnumLabel<LinearSolver> kLinearSolverLabels[] = {{LinearSolver::dense, "dense"},
                                                                  {LinearSolver::mumps, "mumps"}};
inline std::span<const EnumLabel<LinearSolver>> enum_labels(LinearSolver) { return kLinearSolverLabels; }

/// Ipopt options, by Ipopt's own names (Ipopt 3.11 documentation). Defaults measured for this
/// problem (docs/mpc.md).
struct IpoptOptions {
  double tol = 1e-4;                              // tol
  double acceptable_tol = 1e-3;                   // acceptable_tol
  int acceptable_iter = 1;                        // acceptable_iter
  int max_iter = 3;                               // max_iter of warm-started solves: the real-time cap
  int cold_max_iter = 100;                        // max_iter of a cold start (the first solve, after a reset)
  MuStrategy mu_strategy = MuStrategy::monotone;  // mu_strategy
  double mu_init = 1e-6;                          // mu_init (a warm start is near the central path)
  bool warm_start_init_point = true;              // warm_start_init_point
  double warm_start_push = 1e-9;                  // every warm_start_*_push and warm_start_*_frac
  int mumps_scaling = 0;                          // mumps_scaling (0: none; 77, MUMPS' default, costs ~30 % here)
  int mumps_permuting_scaling = 0;                // mumps_permuting_scaling
  double mumps_pivtol = 0.0;                      // mumps_pivtol
  int min_refinement_steps = 0;                   // min_refinement_steps
  int mumps_mem_percent = 1000;                   // mumps_mem_percent (workspace headroom, %)
  int print_level = 0;                            // print_level (0 silent .. 12)

  template <class A> void visit(A& a) {
    a("tol", tol, "", Check::positive());
    a("acceptable_tol", acceptable_tol, "", Check::positive());
    a("acceptable_iter", acceptable_iter, "", Check::non_negative());
    a("max_iter", max_iter, "", Check::non_negative());
    a("cold_max_iter", cold_max_iter, "", Check::non_negative());
    a("mu_strategy", mu_strategy, "", Check::any());
    a("mu_init", mu_init, "", Check::positive());
    a("warm_start_init_point", warm_start_init_point, "", Check::any());
    a("warm_start_push", warm_start_push, "", Check{0.0, 0.5, true, true});
    a("mumps_scaling", mumps_scaling, "", Check::closed(-2, 77));
    a("mumps_permuting_scaling", mumps_permuting_scaling, "", Check::closed(0, 7));
    a("mumps_pivtol", mumps_pivtol, "", Check::closed(0.0, 1.0));
    a("min_refinement_steps", min_refinement_steps, "", Check::non_negative());
    a("mumps_mem_percent", mumps_mem_percent, "%", Check::non_negative());
    a("print_level", print_level, "", Check::closed(0, 12));
  }
};

struct NmpcParams {
  int horizon = 20;                                // H (-)
  double dt_s = 0.1;                               // shooting interval (s)
  Eigen::Vector3d Q_p{500.0, 500.0, 500.0};        // position weight (1/m^2)
  Eigen::Vector3d Q_v{10.0, 10.0, 10.0};           // velocity weight (s^2/m^2)
  Eigen::Vector4d Q_q{50.0, 50.0, 50.0, 50.0};     // quaternion weight, all four components (-)
  Eigen::Vector4d R{1.0, 10.0, 10.0, 10.0};        // input weight [T, Omega_B]
  Eigen::Vector3d Q_final_p{500.0, 500.0, 500.0};  // terminal weights (the state block of Q)
  Eigen::Vector3d Q_final_v{10.0, 10.0, 10.0};
  Eigen::Vector4d Q_final_q{50.0, 50.0, 50.0, 50.0};
  double thrust_min_mps2 = 2.0;      // (m/s^2)
  double thrust_max_mps2 = 20.0;     // (m/s^2)
  double rate_rp_max_radps = 3.14;   // |Omega_x|, |Omega_y| (rad/s)
  double rate_yaw_max_radps = 3.14;  // |Omega_z| (rad/s)
  double vz_max_mps = 1.0;           // |v_z| bound on x_1..x_H (m/s); 0 = none
  VzBound vz_bound = VzBound::soft;
  double vz_soft_weight = 1e5;  // w_vz of the soft bound (s^2/m^2)
  bool use_beta = false;        // the paper sets beta = 0 in the model
  HessianKind hessian = HessianKind::gauss_newton;
  bool shift_warm_start = false;  // shift the previous solution by the elapsed time
  bool fast_ipopt_clock = true;   // Ipopt's CPU clock without a system call (docs/mpc.md)
  bool keep_freed_memory = true;  // malloc keeps MUMPS' freed blocks (docs/mpc.md)
  int inject_failure_every = 0;   // fault injection: every k-th solve fails (0: never)
  LinearSolver linear_solver = LinearSolver::dense;
  IpoptOptions ipopt;

  template <class A> void visit(A& a) {
    a("horizon", horizon, "", Check::closed(1, 200));
    a("dt_s", dt_s, "s", Check::positive());
    a("Q_p", Q_p, "1/m^2", Check::non_negative());
    a("Q_v", Q_v, "s^2/m^2", Check::non_negative());
    a("Q_q", Q_q, "-", Check::non_negative());
    a("R", R, "-", Check::positive());
    a("Q_final_p", Q_final_p, "1/m^2", Check::non_negative());
    a("Q_final_v", Q_final_v, "s^2/m^2", Check::non_negative());
    a("Q_final_q", Q_final_q, "-", Check::non_negative());
    a("thrust_min_mps2", thrust_min_mps2, "m/s^2", Check::non_negative());
    a("thrust_max_mps2", thrust_max_mps2, "m/s^2", Check::positive());
    a("rate_rp_max_radps", rate_rp_max_radps, "rad/s", Check::positive());
    a("rate_yaw_max_radps", rate_yaw_max_radps, "rad/s", Check::positive());
    a("vz_max_mps", vz_max_mps, "m/s", Check::non_negative());
    a("vz_bound", vz_bound, "", Check::any());
    a("vz_soft_weight", vz_soft_weight, "s^2/m^2", Check::positive());
    a("use_beta", use_beta, "", Check::any());
    a("hessian", hessian, "", Check::any());
    a("shift_warm_start", shift_warm_start, "", Check::any());
    a("fast_ipopt_clock", fast_ipopt_clock, "", Check::any());
    a("keep_freed_memory", keep_freed_memory, "", Check::any());
    a("inject_failure_every", inject_failure_every, "", Check::non_negative());
    a("linear_solver", linear_solver, "", Check::any());
    a("ipopt", ipopt);
  }
  /// Cross-field checks (thrust range, tolerances); throws ValidationError naming the key.
  void validate() const;
};

/// Outcome of one solve. usable(): the inputs can be applied (within bounds by construction).
enum class NmpcStatus {
  converged,           // Solve_Succeeded
  acceptable,          // Solved_To_Acceptable_Level
  max_iterations,      // Maximum_Iterations_Exceeded (the real-time cap): the iterate is applied
  time_limit,          // Maximum_CpuTime_Exceeded: the iterate is applied
  infeasible,          // Infeasible_Problem_Detected
  restoration_failed,  // Restoration_Failed, Error_In_Step_Computation
  numerical_error,     // Invalid_Number_Detected and other Ipopt errors
  invalid_input,       // non-finite state, N or reference
  injected_failure     // NmpcParams::inject_failure_every
};
inline constexpr EnumLabel<NmpcStatus> kNmpcStatusLabels[] = {{NmpcStatus::converged, "converged"},
                                                              {NmpcStatus::acceptable, "acceptable"},
                                                              {NmpcStatus::max_iterations, "max_iterations"},
                                                              {NmpcStatus::time_limit, "time_limit"},
                                                              {NmpcStatus::infeasible, "infeasible"},
                                                              {NmpcStatus::restoration_failed, "restoration_failed"},
                                                              {NmpcStatus::numerical_error, "numerical_error"},
                                                              {NmpcStatus::invalid_input, "invalid_input"},
                                                              {NmpcStatus::injected_failure, "injected_failure"}};
inline std::span<const EnumLabel<NmpcStatus>> enum_labels(NmpcStatus) { return kNmpcStatusLabels; }

struct NmpcSummary {
  NmpcStatus status = NmpcStatus::converged;
  std::string message;
  int iterations = 0;
  double cost = 0.0;
  double solve_time_s = 0.0;  // wall time of the solve (s)
  bool usable() const {
    return status == NmpcStatus::converged || status == NmpcStatus::acceptable ||
           status == NmpcStatus::max_iterations || status == NmpcStatus::time_limit;
  }
};

/// The condensed problem: objective, constraints and their derivatives as functions of the
/// stacked inputs. Immutable parameters, mutable workspace sized once (no allocation per call).
/// Exposed for the derivative tests and for solvers other than Ipopt.
class CondensedProblem {
 public:
  CondensedProblem(const NmpcParams& params, double gravity_mps2);
  int num_inputs() const { return kInputDim * horizon_; }
  int num_constraints() const { return params_.vz_max_mps > 0.0 && params_.vz_bound == VzBound::hard ? horizon_ : 0; }
  /// Constraint Jacobian nonzeros: row k (v_z of x_{k+1}) depends on u_0..u_k.
  int jacobian_nonzeros() const { return num_constraints() == 0 ? 0 : 2 * horizon_ * (horizon_ + 1); }
  /// Hessian nonzeros: the dense lower triangle.
  int hessian_nonzeros() const { return num_inputs() * (num_inputs() + 1) / 2; }

  /// x0, N (beta zeroed unless use_beta) and the reference states r_1..r_H (10 x H).
  void set_data(const StateVec<double>& x0, const NonInertialVec<double>& n,
                const Eigen::Matrix<double, kStateDim, Eigen::Dynamic>& ref);
  const Eigen::Matrix<double, kStateDim, Eigen::Dynamic>& reference() const { return ref_; }

  double objective(const double* u);
  void gradient(const double* u, double* grad);
  void constraints(const double* u, double* g);
  void jacobian_structure(int* rows, int* cols) const;
  void jacobian(const double* u, double* values);
  void hessian_structure(int* rows, int* cols) const;
  /// Lower triangle, row by row, of obj_factor * d2J + sum_k lambda_k d2g_k (lambda may be null
  /// when there are no constraints).
  void hessian(const double* u, double obj_factor, const double* lambda, HessianKind kind, double* values);
  /// The predicted states x_0..x_H for inputs u.
  const std::vector<StateVec<double>>& states(const double* u);

  double u_hover(int i) const { return i == 0 ? gravity_ : 0.0; }

 private:
  void forward(const double* u, bool with_jacobians);
  void sensitivities();  // S_k = dx_k/du from the stored step Jacobians
  /// The soft v_z bound's excess at node k (0 when within the bound or when the bound is hard).
  double vz_excess(int k) const;
  NmpcParams params_;
  int horizon_;
  double gravity_;
  Eigen::Matrix<double, kStateDim, 1> w_stage_, w_final_;
  Eigen::Vector4d r_;
  StateVec<double> x0_;
  NonInertialVec<double> n_;
  Eigen::Matrix<double, kStateDim, Eigen::Dynamic> ref_;
  // Workspace.
  std::vector<double> u_cache_;
  bool have_states_ = false, have_jacobians_ = false, have_sens_ = false;
  std::vector<StateVec<double>> x_;                                         // x_0..x_H
  std::vector<Eigen::Matrix<double, kStateDim, kStateDim + kInputDim>> J_;  // [A_k, B_k]
  std::vector<Eigen::Matrix<double, kStateDim, Eigen::Dynamic>> S_;         // S_k (10 x 4H), k = 0..H
  Eigen::MatrixXd H_;
  Eigen::Matrix<double, kStateDim, kStateDim> P_, AP_;                 // cost-to-go of the Gauss-Newton Hessian, A^T P
  Eigen::Matrix<double, kInputDim, kStateDim> BtP_;                    // 2 sigma B_i^T P_{i+1}
  Eigen::Matrix<double, kStateDim + kInputDim, Eigen::Dynamic> Sbar_;  // d(x_k, u_k)/du
};

/// The RK4 step of f_N over h and its Jacobian [d/dx, d/du] (10 x 14), templated on the scalar.
template <class S> void rk4_step_jacobian(const StateVec<S>& x, const InputVec<S>& u, const NonInertialVec<S>& n,
                                          double h, StateVec<S>* x_next,
                                          Eigen::Matrix<S, kStateDim, kStateDim + kInputDim>* J);

/// Warm-started Ipopt on the condensed problem. One instance per controller (not thread-safe);
/// instances in different threads are independent.
class NmpcSolver {
 public:
  NmpcSolver(const NmpcParams& params, double gravity_mps2);
  ~NmpcSolver();
  NmpcSolver(const NmpcSolver&) = delete;
  NmpcSolver& operator=(const NmpcSolver&) = delete;

  /// Solves from state x0 under N for the reference (its first H points; the last is repeated
  /// when shorter) at time t_s (used for the warm-start shift), within budget_s of wall time.
  const NmpcSummary& solve(double t_s, const StateVec<double>& x0, const NonInertialVec<double>& n,
                           const ReferenceTrajectory& ref, double budget_s);
  /// The latest solve's summary (what solve() returned).
  const NmpcSummary& last_summary() const;
  /// The latest usable solution, u_0..u_{H-1} (hover before the first).
  std::span<const InputVec<double>> inputs() const;
  /// Time of the latest usable solution (s); NaN before the first.
  double solution_time() const;
  /// Forget the warm start (the next solve starts from hover).
  void reset();
  const NmpcParams& params() const;
  std::int64_t solves() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace conisim
