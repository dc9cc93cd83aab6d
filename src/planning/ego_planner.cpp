#include "conisim/planning/ego_planner.hpp"
#include "conisim/planning/factory.hpp"
// Eigen's AVX-512 GEMM kernels (inside the QR fit) trip a GCC 12 false -Wmaybe-uninitialized.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include <lbfgs.h>

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>

namespace conisim {

// ---- B-spline ----

void UniformBspline::evaluate(double t_s, Eigen::Vector3d* p, Eigen::Vector3d* v, Eigen::Vector3d* a) const {
  const int n = static_cast<int>(ctrl.cols());
  const double s = std::clamp(t_s / dt_s, 0.0, static_cast<double>(n - 3));
  const int j = std::min(static_cast<int>(std::floor(s)), n - 4);
  const double u = s - j, u2 = u * u, u3 = u2 * u, w = 1.0 - u;
  const auto Q = [&](int k) { return ctrl.col(j + k); };
  *p = (w * w * w * Q(0) + (3 * u3 - 6 * u2 + 4) * Q(1) + (-3 * u3 + 3 * u2 + 3 * u + 1) * Q(2) + u3 * Q(3)) / 6.0;
  if (v) *v = (-w * w * Q(0) + (3 * u2 - 4 * u) * Q(1) + (-3 * u2 + 2 * u + 1) * Q(2) + u2 * Q(3)) / (2.0 * dt_s);
  if (a) *a = (w * Q(0) + (3 * u - 2) * Q(1) + (1 - 3 * u) * Q(2) + u * Q(3)) / (dt_s * dt_s);
}

UniformBspline UniformBspline::fit(std::span<const Eigen::Vector3d> samples, double ts, const Eigen::Vector3d& v0,
                                   const Eigen::Vector3d& a0, const Eigen::Vector3d& v1, const Eigen::Vector3d& a1) {
  const int K = static_cast<int>(samples.size()) - 1;
  const int n = K + 3;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(K + 5, n);
  Eigen::MatrixXd b(K + 5, 3);
  for (int k = 0; k <= K; ++k) {
    A(k, k) = 1.0 / 6.0, A(k, k + 1) = 4.0 / 6.0, A(k, k + 2) = 1.0 / 6.0;
    b.row(k) = samples[static_cast<std::size_t>(k)].transpose();
  }
  // Derivative rows scaled by ts (ts^2) so every row is in metres.
  A(K + 1, 0) = -0.5, A(K + 1, 2) = 0.5, b.row(K + 1) = (v0 * ts).transpose();
  A(K + 2, K) = -0.5, A(K + 2, K + 2) = 0.5, b.row(K + 2) = (v1 * ts).transpose();
  A(K + 3, 0) = 1.0, A(K + 3, 1) = -2.0, A(K + 3, 2) = 1.0, b.row(K + 3) = (a0 * ts * ts).transpose();
  A(K + 4, K) = 1.0, A(K + 4, K + 1) = -2.0, A(K + 4, K + 2) = 1.0, b.row(K + 4) = (a1 * ts * ts).transpose();
  UniformBspline s;
  s.dt_s = ts;
  s.ctrl = A.colPivHouseholderQr().solve(b).transpose();
  return s;
}

double ego_penalty(double c, double s_f, double* derivative) {
  if (c <= 0.0) {
    *derivative = 0.0;
    return 0.0;
  }
  if (c <= s_f) {
    *derivative = 3.0 * c * c;
    return c * c * c;
  }
  *derivative = 6.0 * s_f * c - 3.0 * s_f * s_f;
  return 3.0 * s_f * c * c - 3.0 * s_f * s_f * c + s_f * s_f * s_f;
}

// ---- A* ----

bool GridAstar::search(const LocalGridMap& map, const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                       int max_expansions, std::vector<Eigen::Vector3d>* path) {
  path->clear();
  const std::size_t cells = static_cast<std::size_t>(map.cell_count());
  if (stamp_.size() != cells)
    stamp_.assign(cells, 0), g_.assign(cells, 0.0f), parent_.assign(cells, -1), generation_ = 0;
  if (++generation_ == 0) std::fill(stamp_.begin(), stamp_.end(), 0), generation_ = 1;
  // A planar map is the same at every height: search in the start's layer, then let the height
  // change linearly along the path (no detours in z that the map cannot justify).
  const bool planar = map.params().planar;
  // Ends inside an inflated obstacle (the UAV closer than the inflation radius) move along the
  // line towards the other end until free, as the public planner's A* does; the path keeps the
  // real ends, joined straight to the moved ones.
  auto free_along = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    const double len = (b - a).norm(), step = 0.5 * map.params().resolution_m;
    for (double d = 0.0; d < len; d += step) {
      const Eigen::Vector3d x = a + (b - a) * (d / len);
      if (!map.occupied(x)) return x;
    }
    return a;
  };
  const Eigen::Vector3d from_free = free_along(from, to), to_free = free_along(to, from_free);
  const Eigen::Vector3i s = map.cell_of(from_free);
  Eigen::Vector3i goal = map.cell_of(to_free);
  if (planar) goal.z() = s.z();
  if (!map.in_box(s) || !map.in_box(goal)) return false;
  const Eigen::Vector3i dims = map.dims();
  auto cell_at = [&](std::int64_t i) {
    return Eigen::Vector3i(static_cast<int>(i % dims.x()), static_cast<int>((i / dims.x()) % dims.y()),
                           static_cast<int>(i / (static_cast<std::int64_t>(dims.x()) * dims.y())));
  };
  auto h = [&](const Eigen::Vector3i& c) { return 1.001f * static_cast<float>((c - goal).cast<double>().norm()); };
  const std::int64_t si = map.index(s), gi = map.index(goal);
  open_.clear();
  stamp_[static_cast<std::size_t>(si)] = generation_, g_[static_cast<std::size_t>(si)] = 0.0f,
  parent_[static_cast<std::size_t>(si)] = -1;
  open_.emplace_back(h(s), si);
  const auto greater = [](const auto& a, const auto& b) { return a.first > b.first; };
  int expansions = 0;
  bool found = false;
  while (!open_.empty() && expansions < max_expansions) {
    std::pop_heap(open_.begin(), open_.end(), greater);
    const auto [f, ci] = open_.back();
    open_.pop_back();
    const Eigen::Vector3i c = cell_at(ci);
    const float gc = g_[static_cast<std::size_t>(ci)];
    if (f > gc + h(c) + 1e-4f) continue;  // a stale entry
    if (ci == gi) {
      found = true;
      break;
    }
    ++expansions;
    const int kz = planar ? 0 : 1;
    for (int dz = -kz; dz <= kz; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if (!dx && !dy && !dz) continue;
          const Eigen::Vector3i nb = c + Eigen::Vector3i(dx, dy, dz);
          if (!map.in_box(nb)) continue;
          const std::int64_t ni = map.index(nb);
          if (ni != gi && map.occupied(nb)) continue;
          const float gn = gc + std::sqrt(static_cast<float>(dx * dx + dy * dy + dz * dz));
          const std::size_t nu = static_cast<std::size_t>(ni);
          if (stamp_[nu] == generation_ && g_[nu] <= gn) continue;
          stamp_[nu] = generation_, g_[nu] = gn, parent_[nu] = ci;
          open_.emplace_back(gn + h(nb), ni);
          std::push_heap(open_.begin(), open_.end(), greater);
        }
  }
  if (!found) return false;
  for (std::int64_t i = gi; i != -1; i = parent_[static_cast<std::size_t>(i)])
    path->push_back(map.centre_of(cell_at(i)));
  std::reverse(path->begin(), path->end());
  path->front() = from_free, path->back() = to_free;
  if (from_free != from) path->insert(path->begin(), from);
  if (to_free != to) path->push_back(to);
  if (planar) {
    double total = 0.0;
    for (std::size_t k = 1; k < path->size(); ++k) total += ((*path)[k] - (*path)[k - 1]).head<2>().norm();
    double along = 0.0;
    for (std::size_t k = 1; k + 1 < path->size(); ++k) {
      along += ((*path)[k] - (*path)[k - 1]).head<2>().norm();
      (*path)[k].z() = from.z() + (to.z() - from.z()) * (total > 0.0 ? along / total : 0.0);
    }
  }
  return true;
}

// ---- optimisation ----

EgoPlanner::EgoPlanner(const EgoPlannerParams& params, const GridMapParams& map, const ReferenceParams& ref)
    : params_(params), ref_(ref), map_(map) {}

double EgoPlanner::initial_duration(double dist) const {
  // A rest-to-rest quintic peaks at 1.875 d / T (speed) and 5.77 d / T^2 (acceleration).
  return std::max({1.875 * dist / params_.max_vel_mps, std::sqrt(5.77 * dist / params_.max_acc_mps2), 1.0});
}

UniformBspline EgoPlanner::initial_trajectory(const Eigen::Vector3d& p0, const Eigen::Vector3d& v0,
                                              const Eigen::Vector3d& a0, const Eigen::Vector3d& goal,
                                              const Eigen::Vector3d& v1) const {
  const EgoPlannerParams& c = params_;
  const double dist = (goal - p0).norm();
  const double T = initial_duration(dist);
  // Knots at most ctrl_pt_dist / max_vel apart: at the quintic's peak speed (<= max_vel) the
  // control points are then at most ctrl_pt_dist apart, so none skips a thin obstacle.
  const int K = std::max(7, static_cast<int>(std::ceil(T / (c.ctrl_pt_dist_m / c.max_vel_mps))));
  const double ts = T / K;
  // Quintic per axis with p, v, a at both ends.
  const Eigen::Vector3d d = goal - p0 - v0 * T - 0.5 * a0 * T * T;
  const Eigen::Vector3d dv = v1 - v0 - a0 * T, da = -a0;
  const double T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
  const Eigen::Vector3d c3 = (10.0 * d - 4.0 * dv * T + 0.5 * da * T2) / T3;
  const Eigen::Vector3d c4 = (-15.0 * d + 7.0 * dv * T - da * T2) / T4;
  const Eigen::Vector3d c5 = (6.0 * d - 3.0 * dv * T + 0.5 * da * T2) / T5;
  std::vector<Eigen::Vector3d> samples(static_cast<std::size_t>(K + 1));
  for (int k = 0; k <= K; ++k) {
    const double t = k * ts;
    samples[static_cast<std::size_t>(k)] =
        p0 + v0 * t + 0.5 * a0 * t * t + c3 * t * t * t + c4 * t * t * t * t + c5 * t * t * t * t * t;
  }
  // The fit is least squares; the start state is then imposed exactly (no jump at a replan).
  UniformBspline spline = UniformBspline::fit(samples, ts, v0, a0, v1, Eigen::Vector3d::Zero());
  fix_start(&spline.ctrl, ts, p0, v0, a0);
  return spline;
}

double EgoPlanner::cost(const Eigen::Matrix3Xd& Q, double dt, std::span<const EgoAnchor> anchors,
                        Eigen::Matrix3Xd* grad) const {
  const EgoPlannerParams& c = params_;
  const int n = static_cast<int>(Q.cols());
  if (grad) grad->setZero(3, n);
  double js = 0.0, jc = 0.0, jf = 0.0;
  // Smoothness: squared jerk of the control polygon (third differences).
  for (int i = 0; i + 3 < n; ++i) {
    const Eigen::Vector3d j = Q.col(i + 3) - 3.0 * Q.col(i + 2) + 3.0 * Q.col(i + 1) - Q.col(i);
    js += j.squaredNorm();
    if (grad) {
      const Eigen::Vector3d g = 2.0 * c.lambda_smooth * j;
      grad->col(i + 3) += g, grad->col(i + 2) -= 3.0 * g, grad->col(i + 1) += 3.0 * g, grad->col(i) -= g;
    }
  }
  // Collision: the penalty on s_f - d, d = (Q_i - p) . v, for every anchor.
  for (const EgoAnchor& a : anchors) {
    double dpen = 0.0;
    jc += ego_penalty(c.clearance_m - (Q.col(a.index) - a.p).dot(a.v), c.clearance_m, &dpen);
    if (grad) grad->col(a.index) -= c.lambda_collision * dpen * a.v;
  }
  // Feasibility: squared excess of each axis' control-point velocity and acceleration over the limits.
  for (int i = 0; i + 1 < n; ++i) {
    const Eigen::Vector3d V = (Q.col(i + 1) - Q.col(i)) / dt;
    for (int k = 0; k < 3; ++k) {
      const double e = std::abs(V(k)) - c.max_vel_mps;
      if (e <= 0.0) continue;
      jf += e * e;
      if (grad) {
        const double g = c.lambda_feasibility * 2.0 * e * (V(k) > 0 ? 1.0 : -1.0) / dt;
        (*grad)(k, i + 1) += g, (*grad)(k, i) -= g;
      }
    }
  }
  for (int i = 0; i + 2 < n; ++i) {
    const Eigen::Vector3d A = (Q.col(i + 2) - 2.0 * Q.col(i + 1) + Q.col(i)) / (dt * dt);
    for (int k = 0; k < 3; ++k) {
      const double e = std::abs(A(k)) - c.max_acc_mps2;
      if (e <= 0.0) continue;
      jf += e * e;
      if (grad) {
        const double g = c.lambda_feasibility * 2.0 * e * (A(k) > 0 ? 1.0 : -1.0) / (dt * dt);
        (*grad)(k, i + 2) += g, (*grad)(k, i + 1) -= 2.0 * g, (*grad)(k, i) += g;
      }
    }
  }
  return c.lambda_smooth * js + c.lambda_collision * jc + c.lambda_feasibility * jf;
}

namespace {
struct LbfgsProblem {
  const EgoPlanner* planner;
  Eigen::Matrix3Xd* Q;
  double dt;
  std::span<const EgoAnchor> anchors;
  Eigen::Matrix3Xd grad;
};

lbfgsfloatval_t lbfgs_evaluate(void* instance, const lbfgsfloatval_t* x, lbfgsfloatval_t* g, const int n,
                               const lbfgsfloatval_t) {
  auto* pr = static_cast<LbfgsProblem*>(instance);
  Eigen::Matrix3Xd& Q = *pr->Q;
  const int m = n / 3;
  Q.middleCols(3, m) = Eigen::Map<const Eigen::Matrix3Xd>(x, 3, m);
  const double f = pr->planner->cost(Q, pr->dt, pr->anchors, &pr->grad);
  Eigen::Map<Eigen::Matrix3Xd>(g, 3, m) = pr->grad.middleCols(3, m);
  return f;
}
}  // namespace

bool EgoPlanner::add_anchors(const LocalGridMap& map, const Eigen::Matrix3Xd& Q, int first, int last) {
  const int n = static_cast<int>(Q.cols());
  const int from = std::max(0, first - 1), to = std::min(n - 1, last + 1);
  if (!astar_.search(map, Q.col(from), Q.col(to), params_.astar_max_expansions, &path_)) return false;
  ++report_.astar_searches;
  const double step = 0.5 * map.params().resolution_m;
  for (int i = first; i <= last; ++i) {
    const Eigen::Vector3d q = Q.col(i);
    const Eigen::Vector3d R = Q.col(std::min(i + 1, n - 1)) - Q.col(std::max(i - 1, 0));
    // The path's crossing of the plane through Q_i normal to the tangent, nearest Q_i.
    Eigen::Vector3d gamma = path_.front();
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k + 1 < path_.size(); ++k) {
      const double sa = (path_[k] - q).dot(R), sb = (path_[k + 1] - q).dot(R);
      if ((sa > 0.0) == (sb > 0.0) && sa != 0.0) continue;
      const double w = std::abs(sa - sb) > 1e-12 ? sa / (sa - sb) : 0.0;
      const Eigen::Vector3d x = path_[k] + w * (path_[k + 1] - path_[k]);
      if ((x - q).norm() < best) best = (x - q).norm(), gamma = x;
    }
    if (!std::isfinite(best))
      for (const auto& x : path_)
        if ((x - q).norm() < best) best = (x - q).norm(), gamma = x;
    const Eigen::Vector3d dir = gamma - q;
    if (dir.norm() < 1e-6) continue;
    EgoAnchor a;
    a.index = i;
    a.v = dir.normalized();
    // The obstacle's surface: the first free point walking from Q_i towards the path.
    a.p = q;
    for (double s = 0.0; s <= dir.norm(); s += step) {
      a.p = q + s * a.v;
      if (!map.occupied(a.p)) break;
    }
    anchors_.push_back(a);
  }
  return true;
}

void EgoPlanner::fix_start(Eigen::Matrix3Xd* Q, double dt, const Eigen::Vector3d& p0, const Eigen::Vector3d& v0,
                           const Eigen::Vector3d& a0) const {
  Q->col(0) = p0 - dt * v0 + dt * dt / 3.0 * a0;
  Q->col(1) = p0 - dt * dt / 6.0 * a0;
  Q->col(2) = p0 + dt * v0 + dt * dt / 3.0 * a0;
}

EgoReport EgoPlanner::optimize(const LocalGridMap& map, UniformBspline* traj) {
  report_ = EgoReport{};
  anchors_.clear();
  Eigen::Matrix3Xd& Q = traj->ctrl;
  const int n = static_cast<int>(Q.cols());
  const Eigen::Matrix3Xd Q_initial = Q;
  const int m = n - 6;  // movable control points [3, n - 3)
  auto colliding = [&](int i) { return map.occupied(Eigen::Vector3d(Q.col(i))); };
  auto run_lbfgs = [&]() {
    if (m <= 0) return;
    LbfgsProblem pr{this, &Q, traj->dt_s, anchors_, Eigen::Matrix3Xd()};
    lbfgs_parameter_t lp;
    lbfgs_parameter_init(&lp);
    lp.m = 16;
    lp.max_iterations = params_.max_iterations;
    lp.epsilon = 1e-3;  // stop at |g| <= 1e-3 max(1, |x|), or a relative decrease below 1e-4 over 3 steps
    lp.past = 3;
    lp.delta = 1e-4;
    std::vector<lbfgsfloatval_t> x(static_cast<std::size_t>(3 * m));
    Eigen::Map<Eigen::Matrix3Xd>(x.data(), 3, m) = Q.middleCols(3, m);
    lbfgsfloatval_t fx = 0.0;
    report_.lbfgs_status = lbfgs(3 * m, x.data(), &fx, lbfgs_evaluate, nullptr, &pr, &lp);
    Q.middleCols(3, m) = Eigen::Map<const Eigen::Matrix3Xd>(x.data(), 3, m);  // the best point liblbfgs kept
  };
  for (int round = 0; round <= params_.max_rebounds; ++round) {
    // Collisions not explained by an existing anchor (all its d >= 0) are new obstacles.
    bool found = false;
    for (int i = 3; i < n - 3; ++i) {
      if (!colliding(i)) continue;
      bool explained = false;
      for (const EgoAnchor& a : anchors_)
        if (a.index == i && (Q.col(i) - a.p).dot(a.v) < 0.0) explained = true;
      if (explained) continue;
      int j = i;
      while (j + 1 < n - 3 && colliding(j + 1)) ++j;
      if (!add_anchors(map, Q, i, j)) {
        report_.outcome = EgoOutcome::no_path;
        report_.message = "A* found no path around a colliding segment";
        return report_;
      }
      found = true;
      i = j;
    }
    if (round > 0 && !found) break;
    if (round > 0) ++report_.rebounds;
    run_lbfgs();
    ++report_.rounds;
    if (!Q.allFinite()) {
      report_.outcome = EgoOutcome::optimizer_failed;
      report_.message = "L-BFGS left the finite range";
      return report_;
    }
  }
  report_.anchors = static_cast<int>(anchors_.size());
  report_.cost_initial = cost(Q_initial, traj->dt_s, anchors_, nullptr);
  report_.cost_final = cost(Q, traj->dt_s, anchors_, nullptr);
  for (int i = 3; i < n - 3; ++i)
    if (colliding(i)) {
      report_.outcome = EgoOutcome::still_colliding;
      report_.message = "a control point is still in collision after the rebounds";
      return report_;
    }
  // Time re-allocation: stretch the knot interval until the limits hold, keep the start state.
  for (int r = 0; r < 3; ++r) {
    double v_max = 0.0, a_max = 0.0;
    for (int i = 0; i + 1 < n; ++i)
      v_max = std::max(v_max, ((Q.col(i + 1) - Q.col(i)) / traj->dt_s).cwiseAbs().maxCoeff());
    for (int i = 0; i + 2 < n; ++i)
      a_max = std::max(
          a_max, ((Q.col(i + 2) - 2.0 * Q.col(i + 1) + Q.col(i)) / (traj->dt_s * traj->dt_s)).cwiseAbs().maxCoeff());
    const double ratio = std::max(v_max / params_.max_vel_mps, std::sqrt(a_max / params_.max_acc_mps2));
    if (ratio <= 1.0 + params_.feasibility_tolerance) break;
    Eigen::Vector3d p0, v0, a0;
    traj->evaluate(0.0, &p0, &v0, &a0);
    traj->dt_s *= ratio;
    fix_start(&Q, traj->dt_s, p0, v0, a0);
    ++report_.reallocations;
    run_lbfgs();
    for (int i = 3; i < n - 3; ++i)
      if (colliding(i)) {
        report_.outcome = EgoOutcome::still_colliding;
        report_.message = "re-allocation moved a control point into collision";
        return report_;
      }
  }
  return report_;
}

double EgoPlanner::first_collision(const LocalGridMap& map, const UniformBspline& traj, double t0) const {
  const double T = traj.duration();
  const double step = std::min(0.02, 0.5 * map.params().resolution_m / params_.max_vel_mps);
  Eigen::Vector3d p;
  for (double t = std::min(t0, T);; t += step) {
    traj.evaluate(std::min(t, T), &p);
    if (map.occupied(p)) return t;
    if (t >= T) return -1.0;
  }
}

// ---- the planner ----

namespace {
/// The task goal at time t after now (s): the task trajectory's sample there, extrapolated along
/// its last velocity beyond its horizon; the goal itself without a task trajectory.
void task_goal_at(const PlannerInput& in, double dt, double t, Eigen::Vector3d* p, Eigen::Vector3d* v) {
  if (in.task_N.empty()) {
    *p = in.goal_N + in.goal_v_N * t, *v = in.goal_v_N;
    return;
  }
  const int i = std::clamp(static_cast<int>(std::lround(t / dt)) - 1, 0, static_cast<int>(in.task_N.size()) - 1);
  const ReferencePoint& rp = in.task_N[static_cast<std::size_t>(i)];
  *p = rp.p_NB_N + rp.v_NB_N * std::max(0.0, t - rp.t_s), *v = rp.v_NB_N;
}
}  // namespace

bool EgoPlanner::replan(const Observation& obs, const PlannerInput& in) {
  const Eigen::Vector3d goal = in.goal_N, goal_v = in.goal_v_N;
  const double tau = obs.t_s - traj_t0_;
  Eigen::Vector3d p0 = obs.x_hat.p_NB_N, v0 = obs.x_hat.v_NB_N, a0 = Eigen::Vector3d::Zero();
  if (has_traj_ && !stopped_) {
    Eigen::Vector3d pt, vt, at;
    traj_.evaluate(tau, &pt, &vt, &at);
    if ((pt - p0).norm() <= params_.deviation_replan_m && tau <= traj_.duration()) p0 = pt, v0 = vt, a0 = at;
  }
  // The local goal: the task goal, or the point planning_horizon along the way to it; moved to
  // the nearest free cell when the map has it inside an obstacle.
  // A moving goal (orbit) is met where it will be: the task trajectory at the arrival time of a
  // plan to where it is now (conisim's adapter; Ego-Planner itself takes a fixed target).
  Eigen::Vector3d lg = goal, lv = goal_v;
  task_goal_at(in, ref_.dt_s, initial_duration((goal - p0).norm()), &lg, &lv);
  bool on_task = true;  // the plan ends on the task trajectory (not cut at the horizon, not moved)
  if ((lg - p0).norm() > params_.planning_horizon_m) {
    on_task = false;
    lg = p0 + (lg - p0).normalized() * params_.planning_horizon_m;
    lv.setZero();
  }
  if (map_.occupied(lg)) {
    const double res = map_.params().resolution_m;
    const int reach = static_cast<int>(std::ceil(1.5 / res));
    const Eigen::Vector3i c = map_.cell_of(lg);
    double best = std::numeric_limits<double>::infinity();
    Eigen::Vector3d free = lg;
    for (int dz = -reach; dz <= reach; ++dz)
      for (int dy = -reach; dy <= reach; ++dy)
        for (int dx = -reach; dx <= reach; ++dx) {
          const Eigen::Vector3i k = c + Eigen::Vector3i(dx, dy, dz);
          const double d2 = (dx * dx + dy * dy + dz * dz) * res * res;
          if (d2 < best && d2 <= 1.5 * 1.5 && !map_.occupied(k)) best = d2, free = map_.centre_of(k);
        }
    if (!std::isfinite(best)) {
      report_ = EgoReport{};
      report_.outcome = EgoOutcome::no_path;
      report_.message = "no free cell within 1.5 m of the local goal";
      return false;
    }
    lg = free;
    on_task = false;
  }
  UniformBspline traj = initial_trajectory(p0, v0, a0, lg, lv);
  const EgoReport r = optimize(map_, &traj);
  if (r.outcome != EgoOutcome::ok) return false;
  traj_ = traj;
  traj_t0_ = obs.t_s;
  traj_goal_ = goal, traj_goal_v_ = goal_v;
  traj_on_task_ = on_task;
  has_traj_ = true;
  stopped_ = false;
  return true;
}

PlanSummary EgoPlanner::plan(const PlannerInput& in, ReferenceTrajectory* out) {
  const Observation& obs = *in.observation;
  out->dt_s = ref_.dt_s;
  out->points.resize(static_cast<std::size_t>(ref_.horizon));
  const Eigen::Vector3d p = obs.x_hat.p_NB_N;
  if (!p.allFinite() || !obs.x_hat.v_NB_N.allFinite() || !in.goal_N.allFinite() || !in.goal_v_N.allFinite())
    return {PlanStatus::invalid_input, "non-finite state or goal"};
  const bool new_frame = obs.frame_seq != frame_seq_;
  if (new_frame) {
    map_.build(obs.points_N, p);
    frame_seq_ = obs.frame_seq;
  }
  const double tau = obs.t_s - traj_t0_;
  bool need = !has_traj_ || (stopped_ && new_frame);
  bool collision_ahead = false;
  double t_hit = -1.0;
  if (has_traj_ && !stopped_) {
    if (new_frame) {
      t_hit = first_collision(map_, traj_, tau);
      collision_ahead = t_hit >= 0.0;
    }
    Eigen::Vector3d p_plan;
    traj_.evaluate(tau, &p_plan);
    const Eigen::Vector3d goal_planned = traj_goal_ + traj_goal_v_ * tau;
    need = collision_ahead || (in.goal_N - goal_planned).norm() > params_.goal_replan_distance_m ||
           (p_plan - p).norm() > params_.deviation_replan_m ||
           (tau >= params_.replan_period_s && (in.goal_N - p).norm() > params_.no_replan_distance_m);
  }
  if (need) {
    ++stats_.replans;
    if (collision_ahead) ++stats_.replans_on_collision;
    if (!replan(obs, in)) {
      ++stats_.replan_failures;
      const double time_to_hit = collision_ahead ? std::max(0.0, std::min(t_hit, traj_.duration()) - tau) : 0.0;
      if (!stopped_ && (!has_traj_ || (collision_ahead && time_to_hit < params_.emergency_time_s))) {
        stopped_ = true;
        stop_p_ = p;
        ++stats_.emergency_stops;
      }
    }
  }
  Eigen::Quaterniond q_prev = obs.x_hat.q_NB;
  const double tau_now = obs.t_s - traj_t0_;
  for (int i = 0; i < ref_.horizon; ++i) {
    const double t = (i + 1) * ref_.dt_s;
    Eigen::Vector3d pr = stop_p_, vr = Eigen::Vector3d::Zero(), ar = Eigen::Vector3d::Zero();
    if (!stopped_) {
      const double T = traj_.duration(), tt = tau_now + t;
      traj_.evaluate(std::min(tt, T), &pr, &vr, &ar);
      // Past the end: the task itself when the plan ended on it, else on with the end velocity.
      if (tt > T) {
        if (traj_on_task_ && static_cast<std::size_t>(i) < in.task_N.size()) {
          pr = in.task_N[static_cast<std::size_t>(i)].p_NB_N, vr = in.task_N[static_cast<std::size_t>(i)].v_NB_N;
        } else {
          pr += vr * (tt - T);
        }
        ar.setZero();
      }
    }
    ReferencePoint& rp = out->points[static_cast<std::size_t>(i)];
    rp = flat_reference_point(ref_.theta_low_deg, t, pr, vr, ar, obs.n_hat, q_prev);
    q_prev = rp.q_NB;
  }
  if (stopped_)
    return {PlanStatus::emergency_stop, "no collision-free trajectory (" + report_.message + "): holding position"};
  if (map_.occupied_voxels().empty())
    return {PlanStatus::unmodulated, "no obstacle points: the goal-directed trajectory"};
  return {PlanStatus::ok, need && report_.outcome != EgoOutcome::ok ? "replan failed: " + report_.message : ""};
}

CONISIM_REGISTER_PLANNERS(ego_planner) {
  r.section<ReferenceParams>("reference");
  r.section<GridMapParams>("grid_map");
  r.section<EgoPlannerParams>("ego_planner");
  PlannerEntry e;
  e.name = "ego_planner";
  e.summary = "baseline: Ego-Planner (Zhou et al. 2021) on the local grid map (docs/baselines.md)";
  e.traits.baseline = e.traits.reference_grid = true;
  e.sections = {"ego_planner", "grid_map", "reference"};
  e.make = [](const PlannerConfig& c) -> std::unique_ptr<LocalPlanner> {
    return std::make_unique<EgoPlanner>(c.params<EgoPlannerParams>("ego_planner"), c.params<GridMapParams>("grid_map"),
                                        c.params<ReferenceParams>("reference"));
  };
  r.add(std::move(e));
}

}  // namespace conisim
