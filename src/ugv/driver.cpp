#include "conisim/ugv/driver.hpp"

#include <algorithm>
#include <cmath>
#include <queue>

#include "conisim/math/rotation.hpp"
#include "conisim/world/primitives.hpp"

namespace conisim {

OccupancyGrid2D::OccupancyGrid2D(const World& world, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi,
                                 double resolution_m, double height_m, double inflation_m)
    : lo_(lo), res_(resolution_m) {
  nx_ = std::max(1, static_cast<int>(std::ceil((hi.x() - lo.x()) / res_)));
  ny_ = std::max(1, static_cast<int>(std::ceil((hi.y() - lo.y()) / res_)));
  occ_.assign(static_cast<std::size_t>(nx_) * ny_, 0);
  // The UGV's height band, sampled at its bottom, middle and top.
  const double heights[3] = {0.05, 0.5 * height_m, height_m};
  for (const Primitive& p : world.primitives()) {
    const Aabb b = bounds(p);
    if (b.lo.z() > height_m) continue;  // passes over the UGV (rings, overhangs)
    const Eigen::Vector2i c0 = cell(b.lo.head<2>() - Eigen::Vector2d::Constant(inflation_m));
    const Eigen::Vector2i c1 = cell(b.hi.head<2>() + Eigen::Vector2d::Constant(inflation_m));
    for (int iy = std::max(0, c0.y()); iy <= std::min(ny_ - 1, c1.y()); ++iy)
      for (int ix = std::max(0, c0.x()); ix <= std::min(nx_ - 1, c1.x()); ++ix) {
        std::uint8_t& o = occ_[index(ix, iy)];
        if (o) continue;
        const Eigen::Vector2d c = centre(ix, iy);
        for (double z : heights)
          if (signed_distance(p, {c.x(), c.y(), z}) <= inflation_m) {
            o = 1;
            break;
          }
      }
  }
}

Eigen::Vector2i OccupancyGrid2D::cell(const Eigen::Vector2d& p) const {
  return {static_cast<int>(std::floor((p.x() - lo_.x()) / res_)),
          static_cast<int>(std::floor((p.y() - lo_.y()) / res_))};
}

Eigen::Vector2d OccupancyGrid2D::centre(int ix, int iy) const {
  return lo_ + res_ * Eigen::Vector2d(ix + 0.5, iy + 0.5);
}

std::vector<Eigen::Vector2d> OccupancyGrid2D::astar(const Eigen::Vector2d& from, const Eigen::Vector2d& to) const {
  const Eigen::Vector2i s = cell(from), g = cell(to);
  if (!inside(s.x(), s.y()) || occupied(g.x(), g.y())) return {};
  const std::size_t n = occ_.size(), start = index(s.x(), s.y()), goal = index(g.x(), g.y());
  std::vector<double> cost(n, std::numeric_limits<double>::infinity());
  std::vector<std::int32_t> parent(n, -1);
  std::vector<std::uint8_t> closed(n, 0);
  auto h = [&](std::size_t i) {  // octile distance (m)
    const double dx = std::abs(static_cast<double>(static_cast<int>(i % nx_) - g.x()));
    const double dy = std::abs(static_cast<double>(static_cast<int>(i / nx_) - g.y()));
    return res_ * (std::max(dx, dy) + (std::sqrt(2.0) - 1.0) * std::min(dx, dy));
  };
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  cost[start] = 0.0;
  open.push({h(start), start});
  while (!open.empty()) {
    const std::size_t i = open.top().second;
    open.pop();
    if (closed[i]) continue;
    closed[i] = 1;
    if (i == goal) break;
    const int ix = static_cast<int>(i % nx_), iy = static_cast<int>(i / nx_);
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (!dx && !dy) continue;
        const int jx = ix + dx, jy = iy + dy;
        if (occupied(jx, jy)) continue;
        if (dx && dy && (occupied(ix + dx, iy) || occupied(ix, iy + dy))) continue;  // no corner cutting
        const std::size_t j = index(jx, jy);
        const double c = cost[i] + res_ * (dx && dy ? std::sqrt(2.0) : 1.0);
        if (c < cost[j]) {
          cost[j] = c;
          parent[j] = static_cast<std::int32_t>(i);
          open.push({c + h(j), j});
        }
      }
  }
  if (!closed[goal]) return {};
  std::vector<Eigen::Vector2d> path;
  for (std::int64_t i = static_cast<std::int64_t>(goal); i >= 0; i = parent[static_cast<std::size_t>(i)]) {
    path.push_back(centre(static_cast<int>(i % nx_), static_cast<int>(i / nx_)));
    if (static_cast<std::size_t>(i) == start) break;
  }
  std::reverse(path.begin(), path.end());
  path.front() = from;
  path.back() = to;
  return path;
}

bool OccupancyGrid2D::segment_free(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
  const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm() / (0.5 * res_))));
  for (int i = 0; i <= steps; ++i) {
    const Eigen::Vector2i c = cell(a + (b - a) * (static_cast<double>(i) / steps));
    if (occupied(c.x(), c.y())) return false;
  }
  return true;
}

std::vector<Eigen::Vector2d> OccupancyGrid2D::smooth(const std::vector<Eigen::Vector2d>& path, double spacing_m) const {
  if (path.size() < 3) return path;
  std::vector<Eigen::Vector2d> taut{path.front()};
  for (std::size_t i = 0; i + 1 < path.size();) {
    std::size_t j = i + 1;
    while (j + 1 < path.size() && segment_free(path[i], path[j + 1])) ++j;
    taut.push_back(path[j]);
    i = j;
  }
  std::vector<Eigen::Vector2d> out{taut.front()};
  for (std::size_t i = 1; i < taut.size(); ++i) {
    const Eigen::Vector2d a = taut[i - 1], d = taut[i] - a;
    const int n = std::max(1, static_cast<int>(std::ceil(d.norm() / spacing_m)));
    for (int k = 1; k <= n; ++k) out.push_back(a + d * (static_cast<double>(k) / n));
  }
  return out;
}

namespace {
/// The curvature profile's speed limit per path point: sqrt(a_lat / kappa) with kappa the Menger
/// curvature of the points `window_m` either side, then braking at a_max backwards from each
/// limit so the UGV can reach it.
std::vector<double> curvature_speed_limit(const std::vector<Eigen::Vector2d>& path, double spacing_m, double window_m,
                                          double v_max, double a_lat, double a_max) {
  const std::size_t n = path.size();
  std::vector<double> v(n, v_max);
  const std::size_t w = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(window_m / spacing_m)));
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d &a = path[i >= w ? i - w : 0], &b = path[i], &c = path[std::min(n - 1, i + w)];
    const Eigen::Vector2d ab = b - a, bc = c - b, ac = c - a;
    const double cross = std::abs(ab.x() * bc.y() - ab.y() * bc.x());
    const double denom = ab.norm() * bc.norm() * ac.norm();
    const double kappa = denom > 0.0 ? 2.0 * cross / denom : 0.0;  // (1/m)
    if (kappa > 0.0) v[i] = std::min(v_max, std::sqrt(a_lat / kappa));
  }
  for (std::size_t i = n - 1; i-- > 0;)
    v[i] = std::min(v[i], std::sqrt(v[i + 1] * v[i + 1] + 2.0 * a_max * (path[i + 1] - path[i]).norm()));
  return v;
}
}  // namespace

RandomGoalDriver::RandomGoalDriver(const RandomGoalParams& params, const UgvParams& ugv, const World& world,
                                   const UgvState& start, Rng rng)
    : params_(params), ugv_(ugv) {
  const Eigen::Vector2d s(start.x_m, start.y_m);
  const Eigen::Vector4d& a = params.area_xy_m;
  const Eigen::Vector2d lo =
      Eigen::Vector2d(std::min(a[0], s.x()), std::min(a[2], s.y())).array() - params.grid_margin_m;
  const Eigen::Vector2d hi =
      Eigen::Vector2d(std::max(a[1], s.x()), std::max(a[3], s.y())).array() + params.grid_margin_m;
  const double radius = 0.5 * ugv.body_size_m.head<2>().norm();
  const OccupancyGrid2D grid(world, lo, hi, params.grid_resolution_m, ugv.body_size_m.z(),
                             radius + params.inflation_margin_m);
  int draws = 0, near = 0, blocked = 0, unreachable = 0;
  for (; draws < params.max_goal_draws; ++draws) {
    // y before x, one draw per statement: a call's arguments are evaluated in an unspecified
    // order (GCC: last first; clang: first first), and every result so far drew y first.
    const double goal_y = rng.uniform(a[2], a[3]);
    const double goal_x = rng.uniform(a[0], a[1]);
    const Eigen::Vector2d goal(goal_x, goal_y);
    if ((goal - s).norm() < params.min_goal_distance_m) {
      ++near;
      continue;
    }
    const Eigen::Vector2i c = grid.cell(goal);
    if (grid.occupied(c.x(), c.y())) {
      ++blocked;
      continue;
    }
    std::vector<Eigen::Vector2d> path = grid.astar(s, goal);
    if (path.empty()) {
      ++unreachable;
      continue;
    }
    goal_ = goal;
    path_ = grid.smooth(path, params.grid_resolution_m);
    speed_limit_ = params.speed_profile == UgvSpeedProfile::curvature
                       ? curvature_speed_limit(path_, params.grid_resolution_m, params.curvature_window_m,
                                               ugv.v_max_mps, params.lateral_accel_max_mps2, ugv.a_max_mps2)
                       : std::vector<double>(path_.size(), ugv.v_max_mps);
    status_ = UgvDriverStatus::driving;
    message_ = "goal (" + format_number(goal.x()) + ", " + format_number(goal.y()) + ") m, path " +
               format_number(path_length_m()) + " m, after " + std::to_string(draws + 1) + " draws";
    return;
  }
  message_ = "no free, reachable goal in " + std::to_string(draws) + " draws (" + std::to_string(near) + " too near, " +
             std::to_string(blocked) + " in obstacles, " + std::to_string(unreachable) + " unreachable)";
}

double RandomGoalDriver::path_length_m() const {
  double l = 0.0;
  for (std::size_t i = 1; i < path_.size(); ++i) l += (path_[i] - path_[i - 1]).norm();
  return l;
}

UgvCommand RandomGoalDriver::command(const UgvState& s) {
  if (status_ != UgvDriverStatus::driving) return {};
  const Eigen::Vector2d p(s.x_m, s.y_m);
  const double to_goal = (goal_ - p).norm();
  if (to_goal < params_.goal_tolerance_m) {
    status_ = UgvDriverStatus::reached;
    return {};
  }
  // Progress along the path: the nearest point within a forward window (the path never revisits).
  const std::size_t window = std::min(path_.size(), progress_ + 200);
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = progress_; i < window; ++i) {
    const double d = (path_[i] - p).squaredNorm();
    if (d < best) best = d, progress_ = i;
  }
  // Pure pursuit on the first path point at least a lookahead away.
  Eigen::Vector2d target = goal_;
  for (std::size_t i = progress_; i < path_.size(); ++i)
    if ((path_[i] - p).norm() >= params_.lookahead_m) {
      target = path_[i];
      break;
    }
  const Eigen::Vector2d d = target - p;
  const double alpha = std::remainder(std::atan2(d.y(), d.x()) - s.yaw_rad, 2.0 * M_PI);
  UgvCommand cmd;
  if (std::abs(alpha) > deg2rad(params_.turn_in_place_deg)) {
    cmd.omega_radps = std::copysign(ugv_.omega_max_radps, alpha);
    return cmd;
  }
  const double L = std::max(d.norm(), 1e-6);
  const double curvature = 2.0 * std::sin(alpha) / L;
  double v = ugv_.v_max_mps * std::min(1.0, to_goal / 1.0);  // slow down over the last metre
  if (params_.speed_profile == UgvSpeedProfile::curvature && !speed_limit_.empty())
    v = std::min(v, speed_limit_[std::min(progress_, speed_limit_.size() - 1)]);
  v = std::max(v, 0.1 * ugv_.v_max_mps);
  double omega = v * curvature;
  if (std::abs(omega) > ugv_.omega_max_radps) {  // keep the curvature, slow down
    v *= ugv_.omega_max_radps / std::abs(omega);
    omega = std::copysign(ugv_.omega_max_radps, omega);
  }
  cmd.v_mps = v;
  cmd.omega_radps = omega;
  return cmd;
}

}  // namespace conisim
