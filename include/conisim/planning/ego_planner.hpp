#pragma once
// Ego-Planner (Zhou, Gao, Wang, Xu, Gao: "EGO-Planner: An ESDF-free Gradient-based Local Planner
// for Quadrotors", RA-L 2021), written from the paper for the paper's Table I comparison. A
// uniform cubic B-spline; control points that fall into obstacles get {p, v} anchor pairs from an
// A* path around them; L-BFGS (liblbfgs) minimises smoothness + collision + feasibility; rebound
// re-checks and adds anchors for new collisions; time re-allocation stretches an infeasible
// trajectory. Planned in N as if it were inertial, on the local grid map of each LiDAR frame.
#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "conisim/planning/grid_map.hpp"
#include "conisim/planning/planner.hpp"
#include "conisim/planning/reference.hpp"

namespace conisim {

struct EgoPlannerParams {
  // Defaults: the public ego-planner's launch/advanced_param.xml (manager, optimization, fsm).
  double max_vel_mps = 2.0;             // manager/max_vel (m/s)
  double max_acc_mps2 = 3.0;            // manager/max_acc (m/s^2)
  double planning_horizon_m = 7.5;      // fsm/planning_horizon: the local goal at most this far (m)
  double ctrl_pt_dist_m = 0.4;          // manager/control_points_distance (m)
  double clearance_m = 0.5;             // optimization/dist0: s_f of the collision penalty (m)
  double lambda_smooth = 1.0;           // optimization/lambda_smooth
  double lambda_collision = 0.5;        // optimization/lambda_collision
  double lambda_feasibility = 0.1;      // optimization/lambda_feasibility
  double feasibility_tolerance = 0.05;  // manager/feasibility_tolerance: stretch when limits are exceeded by more (-)
  double replan_period_s = 1.0;         // fsm/thresh_replan_time: replan at least this often (s)
  double no_replan_distance_m = 1.0;    // fsm/thresh_no_replan_meter: no timed replan this close to the goal (m)
  double emergency_time_s =
      1.0;  // fsm/emergency_time: stop when a collision is nearer than this and replanning fails (s)
  // conisim's choices where the paper and the public defaults are silent (docs/baselines.md).
  double goal_replan_distance_m = 0.3;  // replan when the task goal left the plan's end by this much (m)
  double deviation_replan_m = 0.5;      // replan from the measured state when the UAV is this far off the plan (m)
  int max_rebounds = 20;                // rebound rounds per plan
  int max_iterations = 200;             // L-BFGS iterations per round
  int astar_max_expansions = 100000;    // A* node expansions per search

  template <class A> void visit(A& a) {
    a("max_vel_mps", max_vel_mps, "m/s", Check::positive());
    a("max_acc_mps2", max_acc_mps2, "m/s^2", Check::positive());
    a("planning_horizon_m", planning_horizon_m, "m", Check::positive());
    a("ctrl_pt_dist_m", ctrl_pt_dist_m, "m", Check::positive());
    a("clearance_m", clearance_m, "m", Check::positive());
    a("lambda_smooth", lambda_smooth, "-", Check::non_negative());
    a("lambda_collision", lambda_collision, "-", Check::non_negative());
    a("lambda_feasibility", lambda_feasibility, "-", Check::non_negative());
    a("feasibility_tolerance", feasibility_tolerance, "-", Check::non_negative());
    a("replan_period_s", replan_period_s, "s", Check::non_negative());
    a("no_replan_distance_m", no_replan_distance_m, "m", Check::non_negative());
    a("emergency_time_s", emergency_time_s, "s", Check::non_negative());
    a("goal_replan_distance_m", goal_replan_distance_m, "m", Check::positive());
    a("deviation_replan_m", deviation_replan_m, "m", Check::positive());
    a("max_rebounds", max_rebounds, "", Check{0.0, 1000.0, false, false});
    a("max_iterations", max_iterations, "", Check{1.0, 100000.0, false, false});
    a("astar_max_expansions", astar_max_expansions, "", Check{1.0, 1e8, false, false});
  }
};

/// Uniform cubic B-spline: n >= 4 control points (columns, m) at knot interval dt (s); defined
/// on [0, (n - 3) dt].
struct UniformBspline {
  Eigen::Matrix3Xd ctrl;
  double dt_s = 0.1;
  double duration() const { return static_cast<double>(ctrl.cols() - 3) * dt_s; }
  /// Position, velocity and acceleration at t (clamped to the domain).
  void evaluate(double t_s, Eigen::Vector3d* p, Eigen::Vector3d* v = nullptr, Eigen::Vector3d* a = nullptr) const;
  /// The spline through K + 1 samples at spacing ts with the start and end velocity and
  /// acceleration (least squares over the K + 5 conditions; K + 3 control points).
  static UniformBspline fit(std::span<const Eigen::Vector3d> samples, double ts, const Eigen::Vector3d& v0,
                            const Eigen::Vector3d& a0, const Eigen::Vector3d& v1, const Eigen::Vector3d& a1);
};

/// The piecewise cubic/quadratic penalty of Ego-Planner's collision term on c = s_f - d:
/// 0 (c <= 0), c^3 (0 < c <= s_f), 3 s_f c^2 - 3 s_f^2 c + s_f^3 (c > s_f); C1 at the joints.
double ego_penalty(double c, double s_f, double* derivative);

/// A {p, v} pair: obstacle surface point p and unit direction v out of the obstacle, for one
/// control point; d = (Q - p) . v is that point's distance estimate.
struct EgoAnchor {
  int index = 0;
  Eigen::Vector3d p = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::UnitX();
};

enum class EgoOutcome { ok, no_path, still_colliding, optimizer_failed };
inline constexpr EnumLabel<EgoOutcome> kEgoOutcomeLabels[] = {{EgoOutcome::ok, "ok"},
                                                              {EgoOutcome::no_path, "no_path"},
                                                              {EgoOutcome::still_colliding, "still_colliding"},
                                                              {EgoOutcome::optimizer_failed, "optimizer_failed"}};
inline std::span<const EnumLabel<EgoOutcome>> enum_labels(EgoOutcome) { return kEgoOutcomeLabels; }

struct EgoReport {
  EgoOutcome outcome = EgoOutcome::ok;
  std::string message;
  double cost_initial = 0.0, cost_final = 0.0;  // total cost with the final anchors
  int rounds = 0;                               // optimisation rounds (1 + rebounds)
  int rebounds = 0;                             // rounds that found new collisions after an optimisation
  int anchors = 0;                              // {p, v} pairs at the end
  int astar_searches = 0;
  int reallocations = 0;  // time re-allocations
  int lbfgs_status = 0;   // liblbfgs' last return code
};

/// Planner-level counters over a run.
struct EgoStats {
  std::int64_t replans = 0, replans_on_collision = 0, replan_failures = 0, emergency_stops = 0;
};

/// A* on the grid map's inflated layer, 26-connected, from the cell of `from` to the cell of `to`;
/// the path is cell centres from start to goal (m). Reused workspace.
class GridAstar {
 public:
  bool search(const LocalGridMap& map, const Eigen::Vector3d& from, const Eigen::Vector3d& to, int max_expansions,
              std::vector<Eigen::Vector3d>* path);

 private:
  std::vector<std::uint32_t> stamp_;
  std::vector<float> g_;
  std::vector<std::int64_t> parent_;
  std::vector<std::pair<float, std::int64_t>> open_;
  std::uint32_t generation_ = 0;
};

class EgoPlanner final : public LocalPlanner {
 public:
  EgoPlanner(const EgoPlannerParams& params, const GridMapParams& map, const ReferenceParams& ref);
  const char* name() const override { return "ego_planner"; }
  PlanSummary plan(const PlannerInput& in, ReferenceTrajectory* out) override;

  /// The straight-line start: a quintic from (p0, v0, a0) to (goal, v1, 0) sampled at about
  /// ctrl_pt_dist and fitted as a B-spline whose start state is exactly (p0, v0, a0).
  UniformBspline initial_trajectory(const Eigen::Vector3d& p0, const Eigen::Vector3d& v0, const Eigen::Vector3d& a0,
                                    const Eigen::Vector3d& goal, const Eigen::Vector3d& v1) const;
  /// Cost (smoothness + collision + feasibility, weighted) of control points at dt with the anchors;
  /// `grad` (same shape), when given, receives its gradient.
  double cost(const Eigen::Matrix3Xd& ctrl, double dt, std::span<const EgoAnchor> anchors,
              Eigen::Matrix3Xd* grad) const;
  /// Rebound optimisation of traj on the map (its first and last three control points fixed),
  /// then time re-allocation when infeasible.
  EgoReport optimize(const LocalGridMap& map, UniformBspline* traj);
  /// First time at or after t0 (s, trajectory time) where the spline enters an occupied cell; < 0: none.
  double first_collision(const LocalGridMap& map, const UniformBspline& traj, double t0) const;

  const LocalGridMap& map() const { return map_; }
  const UniformBspline& trajectory() const { return traj_; }
  bool has_trajectory() const { return has_traj_; }
  const EgoReport& last_report() const { return report_; }
  const EgoStats& stats() const { return stats_; }
  std::span<const EgoAnchor> anchors() const { return anchors_; }

 private:
  double initial_duration(double dist_m) const;
  bool add_anchors(const LocalGridMap& map, const Eigen::Matrix3Xd& ctrl, int first, int last);
  bool replan(const Observation& obs, const PlannerInput& in);
  void fix_start(Eigen::Matrix3Xd* ctrl, double dt, const Eigen::Vector3d& p0, const Eigen::Vector3d& v0,
                 const Eigen::Vector3d& a0) const;

  EgoPlannerParams params_;
  ReferenceParams ref_;
  LocalGridMap map_;
  GridAstar astar_;
  std::vector<Eigen::Vector3d> path_;
  std::vector<EgoAnchor> anchors_;
  UniformBspline traj_;   // the executing trajectory, in N
  double traj_t0_ = 0.0;  // its start time (s, simulated)
  Eigen::Vector3d traj_goal_ = Eigen::Vector3d::Zero(), traj_goal_v_ = Eigen::Vector3d::Zero();
  bool has_traj_ = false;
  bool traj_on_task_ = false;  // it ends on the task trajectory: past its end, follow the task
  bool stopped_ = false;       // emergency stop: hold stop_p_
  Eigen::Vector3d stop_p_ = Eigen::Vector3d::Zero();
  std::int64_t frame_seq_ = -1;
  EgoReport report_;
  EgoStats stats_;
};

}  // namespace conisim
