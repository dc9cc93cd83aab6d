#include "conisim/planning/velocity_obstacles.hpp"
#include "conisim/planning/factory.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "conisim/math/rotation.hpp"

namespace conisim {

std::vector<Eigen::Vector3d> unit_ball_samples(int n) {
  // Radius from the stratified volume fraction, direction from two van der Corput sequences
  // (bases 2 and 3) so that radius and direction are uncorrelated.
  auto radical_inverse = [](int k, int base) {
    double f = 1.0, r = 0.0;
    for (; k > 0; k /= base) f /= base, r += f * (k % base);
    return r;
  };
  std::vector<Eigen::Vector3d> s;
  s.reserve(static_cast<std::size_t>(n));
  s.emplace_back(Eigen::Vector3d::Zero());
  for (int k = 1; k < n; ++k) {
    const double r = std::cbrt((k + 0.5) / n);  // uniform in volume
    const double z = 1.0 - 2.0 * radical_inverse(k, 2), phi = 2.0 * kPi * radical_inverse(k, 3);
    const double ring = std::sqrt(std::max(0.0, 1.0 - z * z));
    s.emplace_back(r * ring * std::cos(phi), r * ring * std::sin(phi), r * z);
  }
  return s;
}

namespace {
Eigen::Vector3d clamp_norm(const Eigen::Vector3d& x, double limit) {
  const double n = x.norm();
  return n > limit ? Eigen::Vector3d(x * (limit / n)) : x;
}
}  // namespace

void PointTracker::update(std::span<const Eigen::Vector3f> points, double t_s, const Eigen::Vector3d& centre,
                          const Options& o) {
  const double range = o.range_m, radius = o.radius_m;
  std::swap(cur_, prev_);
  cur_.clear();
  const double dt = t_s - t_prev_;
  const bool associate = have_prev_ && dt > 1e-9;
  // Previous points bucketed (counting sort) in cells of the association radius over their
  // bounding box: a neighbour lies in the 27 cells around a point's own.
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  if (associate)
    for (const PointTrack& o2 : prev_) lo = lo.cwiseMin(o2.p), hi = hi.cwiseMax(o2.p);
  const bool buckets = associate && !prev_.empty();
  Eigen::Vector3i dims = Eigen::Vector3i::Ones();
  if (buckets) dims = (((hi - lo) / radius).array().floor().cast<int>() + 1).matrix();
  auto cell = [&](const Eigen::Vector3d& p) {
    return Eigen::Vector3i(static_cast<int>(std::floor((p.x() - lo.x()) / radius)),
                           static_cast<int>(std::floor((p.y() - lo.y()) / radius)),
                           static_cast<int>(std::floor((p.z() - lo.z()) / radius)));
  };
  auto slot = [&](const Eigen::Vector3i& c) {
    return (static_cast<std::size_t>(c.z()) * dims.y() + c.y()) * dims.x() + c.x();
  };
  if (buckets) {
    cell_start_.assign(static_cast<std::size_t>(dims.prod()) + 1, 0);
    for (const PointTrack& o2 : prev_) ++cell_start_[slot(cell(o2.p)) + 1];
    for (std::size_t i = 1; i < cell_start_.size(); ++i) cell_start_[i] += cell_start_[i - 1];
    cell_items_.resize(prev_.size());
    cell_fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < prev_.size(); ++i)
      cell_items_[static_cast<std::size_t>(cell_fill_[slot(cell(prev_[i].p))]++)] = static_cast<int>(i);
  }
  for (const Eigen::Vector3f& q : points) {
    if (!q.allFinite()) continue;
    PointTrack tr;
    tr.p = q.cast<double>();
    if ((tr.p - centre).squaredNorm() > range * range) continue;
    if (buckets) {
      double best = radius * radius;
      const PointTrack* match = nullptr;
      const Eigen::Vector3i c = cell(tr.p);
      // The point's own cell first; a neighbouring cell only when its box is nearer than the best.
      const Eigen::Vector3d u = (tr.p - lo) / radius - c.cast<double>();  // position inside the own cell, [0, 1)^3
      for (int pass = 0; pass < 27; ++pass) {
        const int code = pass == 0 ? 13 : (pass <= 13 ? pass - 1 : pass);  // 13 = (0, 0, 0)
        const int dx = code % 3 - 1, dy = (code / 3) % 3 - 1, dz = code / 9 - 1;
        const Eigen::Vector3i n = c + Eigen::Vector3i(dx, dy, dz);
        if ((n.array() < 0).any() || (n.array() >= dims.array()).any()) continue;
        if (pass > 0) {
          const Eigen::Vector3d gap(dx < 0   ? u.x()
                                    : dx > 0 ? 1.0 - u.x()
                                             : 0.0,
                                    dy < 0   ? u.y()
                                    : dy > 0 ? 1.0 - u.y()
                                             : 0.0,
                                    dz < 0   ? u.z()
                                    : dz > 0 ? 1.0 - u.z()
                                             : 0.0);
          if ((gap * radius).squaredNorm() >= best) continue;
        }
        const std::size_t sl = slot(n);
        for (int k = cell_start_[sl]; k < cell_start_[sl + 1]; ++k) {
          const PointTrack& o2 = prev_[static_cast<std::size_t>(cell_items_[static_cast<std::size_t>(k)])];
          const double d2 = (o2.p - tr.p).squaredNorm();
          if (d2 < best) best = d2, match = &o2;
        }
      }
      if (match) {
        const Eigen::Vector3d v_raw = clamp_norm((tr.p - match->p) / dt, o.max_speed_mps);
        tr.v = match->age >= 1 ? Eigen::Vector3d(o.filter * v_raw + (1.0 - o.filter) * match->v) : v_raw;
        if (match->age >= 1) {
          const Eigen::Vector3d a_raw = clamp_norm((tr.v - match->v) / dt, o.max_accel_mps2);
          tr.a = match->age >= 2 ? Eigen::Vector3d(o.filter * a_raw + (1.0 - o.filter) * match->a) : a_raw;
        }
        tr.age = std::min(2, match->age + 1);
      }
    }
    cur_.push_back(tr);
  }
  t_prev_ = t_s;
  have_prev_ = true;
}

PlanSummary VelocityObstaclePlanner::plan(const PlannerInput& in, ReferenceTrajectory* out) {
  const Observation& obs = *in.observation;
  out->dt_s = ref_.dt_s;
  out->points.resize(static_cast<std::size_t>(ref_.horizon));
  const Eigen::Vector3d p0 = obs.x_hat.p_NB_N, v0 = obs.x_hat.v_NB_N;
  if (!p0.allFinite() || !v0.allFinite() || !in.goal_N.allFinite() || !in.goal_v_N.allFinite())
    return {PlanStatus::invalid_input, "non-finite state or goal"};
  const VelocityObstacleCommon& c = common_;
  // Neighbours are taken within neighbor_dist of anywhere the rollout can reach, so the reference's
  // later steps see what lies ahead of them.
  const double reach_m = c.neighbor_dist_m + c.max_speed_mps * ref_.horizon * ref_.dt_s;
  if (obs.frame_seq != frame_seq_) {
    // Track every point that can become a neighbour before the next frame.
    PointTracker::Options o;
    o.range_m = reach_m + c.max_speed_mps * 0.2 + c.association_radius_m;
    o.radius_m = c.association_radius_m;
    const bool raw = c.obstacle_velocity == ObstacleVelocity::raw;
    o.filter = raw ? 1.0 : c.velocity_filter;
    o.max_speed_mps = raw ? std::numeric_limits<double>::infinity() : c.max_obstacle_speed_mps;
    o.max_accel_mps2 = raw ? std::numeric_limits<double>::infinity() : c.max_obstacle_accel_mps2;
    tracker_.update(obs.points_N, obs.points_time_s, p0, o);
    frame_seq_ = obs.frame_seq;
    // Candidates, once per frame. Planar: points as columns, one per 0.1 m x-y cell (the one
    // nearest the UAV), or a pillar's face of 50-150 points fills max_neighbors and hides the next.
    const auto tracks = tracker_.tracks();
    candidates_.clear();
    if (c.planar) {
      columns_.clear();
      for (std::size_t i = 0; i < tracks.size(); ++i) {
        const Eigen::Vector3d& q = tracks[i].p;
        const std::int64_t kx = static_cast<std::int64_t>(std::floor(q.x() / 0.1)),
                           ky = static_cast<std::int64_t>(std::floor(q.y() / 0.1));
        columns_.push_back(
            {(kx + (1 << 24)) * (1 << 25) + (ky + (1 << 24)), (q - p0).head<2>().squaredNorm(), static_cast<int>(i)});
      }
      std::sort(columns_.begin(), columns_.end(), [](const Column& a, const Column& b) {
        return a.key != b.key ? a.key < b.key : (a.d2 != b.d2 ? a.d2 < b.d2 : a.index < b.index);
      });
      for (std::size_t j = 0; j < columns_.size(); ++j)
        if (j == 0 || columns_[j].key != columns_[j - 1].key) candidates_.push_back(columns_[j].index);
    } else {
      for (std::size_t i = 0; i < tracks.size(); ++i) candidates_.push_back(static_cast<int>(i));
    }
  }
  // Neighbours: the nearest max_neighbors candidates within that reach, moved to the plan's time.
  const double age_s = std::max(0.0, obs.t_s - obs.points_time_s);
  order_.clear();
  const auto tracks = tracker_.tracks();
  // none: each point where the frame saw it, at rest in N.
  const bool at_rest = c.obstacle_velocity == ObstacleVelocity::none;
  for (const int i : candidates_) {
    const PointTrack& t = tracks[static_cast<std::size_t>(i)];
    Eigen::Vector3d d = (at_rest ? t.p : Eigen::Vector3d(t.p + t.v * age_s)) - p0;
    if (c.planar) d.z() = 0.0;
    const double d2 = d.squaredNorm();
    if (d2 <= reach_m * reach_m) order_.emplace_back(d2, i);
  }
  const std::size_t k = std::min(order_.size(), static_cast<std::size_t>(c.max_neighbors));
  std::partial_sort(order_.begin(), order_.begin() + static_cast<std::ptrdiff_t>(k), order_.end());
  neighbours_.clear();
  for (std::size_t i = 0; i < k; ++i) {
    const PointTrack& t = tracks[static_cast<std::size_t>(order_[i].second)];
    if (at_rest)
      neighbours_.push_back({t.p, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()});
    else  // the estimates' prediction to the plan's time, in this order (bit-identical to Table I's runs)
      neighbours_.push_back({t.p + t.v * age_s + 0.5 * t.a * age_s * age_s, t.v + t.a * age_s, t.a});
  }
  // Roll the planner's own agent model out over the horizon, re-deciding at every step.
  Eigen::Vector3d p = p0, v = v0;
  Eigen::Quaterniond q_prev = obs.x_hat.q_NB;
  for (int i = 0; i < ref_.horizon; ++i) {
    const bool on_task = static_cast<std::size_t>(i) < in.task_N.size();
    const Eigen::Vector3d goal = on_task ? in.task_N[static_cast<std::size_t>(i)].p_NB_N : in.goal_N;
    const Eigen::Vector3d goal_v = on_task ? in.task_N[static_cast<std::size_t>(i)].v_NB_N : in.goal_v_N;
    Eigen::Vector3d v_pref = goal_v + c.k_p * (goal - p);
    if (v_pref.norm() > c.max_speed_mps) v_pref *= c.max_speed_mps / v_pref.norm();
    const Eigen::Vector3d v_new = choose(p, v, v_pref, i * ref_.dt_s);
    const Eigen::Vector3d a = advance(v_new, ref_.dt_s, &p, &v);
    ReferencePoint& rp = out->points[static_cast<std::size_t>(i)];
    rp = flat_reference_point(ref_.theta_low_deg, (i + 1) * ref_.dt_s, p, v, a, obs.n_hat, q_prev);
    q_prev = rp.q_NB;
  }
  if (!p.allFinite()) return {PlanStatus::invalid_input, "the rollout left the finite range"};
  if (neighbours_.empty()) return {PlanStatus::unmodulated, "no obstacle points near the UAV: the preferred velocity"};
  return {PlanStatus::ok, ""};
}

// ---- VO ----

VoPlanner::VoPlanner(const VoParams& params, const ReferenceParams& ref)
    : VelocityObstaclePlanner(params, ref), params_(params), ball_(unit_ball_samples(params.samples)) {
  // Planar: candidates over the horizontal disc (the vertical velocity follows the preference).
  if (params_.planar)
    for (std::size_t k = 0; k < ball_.size(); ++k) {
      const double r = std::sqrt((k + 0.5) / ball_.size()), a = kPi * (3.0 - std::sqrt(5.0)) * k;
      ball_[k] = k == 0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(r * std::cos(a), r * std::sin(a), 0.0);
    }
}

void VoPlanner::load_neighbours(const Eigen::Vector3d& p, double t_s) {
  const auto nb = neighbours();
  rx_.resize(nb.size()), ry_.resize(nb.size()), rz_.resize(nb.size());
  vx_.resize(nb.size()), vy_.resize(nb.size()), vz_.resize(nb.size());
  for (std::size_t j = 0; j < nb.size(); ++j) {
    Eigen::Vector3d r = nb[j].p + nb[j].v * t_s - p;  // constant velocity: VO's model
    if (params_.planar) r.z() = 0.0;
    rx_[j] = static_cast<float>(r.x()), ry_[j] = static_cast<float>(r.y()), rz_[j] = static_cast<float>(r.z());
    vx_[j] = static_cast<float>(nb[j].v.x()), vy_[j] = static_cast<float>(nb[j].v.y()),
    vz_[j] = static_cast<float>(nb[j].v.z());
  }
}

namespace {
CONISIM_SIMD_INLINE float least_time_to_collision(const float* rx, const float* ry, const float* rz, const float* vx,
                                                  const float* vy, const float* vz, int n, float vcx, float vcy,
                                                  float vcz, float r2, float kz) {
  float tc = std::numeric_limits<float>::infinity();
#pragma omp simd reduction(min : tc)
  for (int j = 0; j < n; ++j) {
    const float ux = vcx - vx[j], uy = vcy - vy[j], uz = kz * (vcz - vz[j]);  // relative velocity
    const float a = ux * ux + uy * uy + uz * uz;
    const float b = rx[j] * ux + ry[j] * uy + rz[j] * uz;  // > 0: closing in
    const float c = rx[j] * rx[j] + ry[j] * ry[j] + rz[j] * rz[j] - r2;
    const float disc = b * b - a * c;
    const float t_hit = (b - std::sqrt(std::max(disc, 0.0f))) / std::max(a, 1e-12f);
    // Inside the combined radius only moving away (b < 0) is free of collision.
    const float t = c < 0.0f ? (b >= 0.0f ? 0.0f : std::numeric_limits<float>::infinity())
                             : (b > 0.0f && disc > 0.0f ? t_hit : std::numeric_limits<float>::infinity());
    tc = std::min(tc, t);
  }
  return tc;
}
float ltc_baseline(const float* rx, const float* ry, const float* rz, const float* vx, const float* vy, const float* vz,
                   int n, float vcx, float vcy, float vcz, float r2, float kz) {
  return least_time_to_collision(rx, ry, rz, vx, vy, vz, n, vcx, vcy, vcz, r2, kz);
}
CONISIM_TARGET_AVX2 float ltc_avx2(const float* rx, const float* ry, const float* rz, const float* vx, const float* vy,
                                   const float* vz, int n, float vcx, float vcy, float vcz, float r2, float kz) {
  return least_time_to_collision(rx, ry, rz, vx, vy, vz, n, vcx, vcy, vcz, r2, kz);
}
CONISIM_TARGET_AVX512 float ltc_avx512(const float* rx, const float* ry, const float* rz, const float* vx,
                                       const float* vy, const float* vz, int n, float vcx, float vcy, float vcz,
                                       float r2, float kz) {
  return least_time_to_collision(rx, ry, rz, vx, vy, vz, n, vcx, vcy, vcz, r2, kz);
}
}  // namespace

TimeToCollisionKernel time_to_collision_kernel(SimdLevel level) {
  return simd_variant<TimeToCollisionKernel>(level, ltc_baseline, ltc_avx2, ltc_avx512);
}

Eigen::Vector3d VoPlanner::choose(const Eigen::Vector3d& p, const Eigen::Vector3d& v, const Eigen::Vector3d& v_pref,
                                  double t_s) {
  load_neighbours(p, t_s);
  const VoParams& c = params_;
  const double reach = c.max_accel_mps2 * dt();  // velocities reachable within one step
  const double r = combined_radius();
  const int n = static_cast<int>(rx_.size());
  const float kz = c.planar ? 0.0f : 1.0f;  // planar: vertical motion does not clear a column
  auto penalty = [&](const Eigen::Vector3d& cand, double to_pref) {
    const double tc = time_to_collision_(rx_.data(), ry_.data(), rz_.data(), vx_.data(), vy_.data(), vz_.data(), n,
                                         static_cast<float>(cand.x()), static_cast<float>(cand.y()),
                                         static_cast<float>(cand.z()), static_cast<float>(r * r), kz);
    const double collision = tc <= c.time_horizon_s ? c.safety_factor / std::max(tc, 1e-3) : 0.0;
    return collision + to_pref;
  };
  // The preferred velocity itself when reachable, else its nearest reachable point, then the samples.
  Eigen::Vector3d best = v + (v_pref - v) * std::min(1.0, reach / std::max((v_pref - v).norm(), 1e-12));
  double best_cost = best.norm() <= c.max_speed_mps + 1e-9 ? penalty(best, (v_pref - best).norm())
                                                           : std::numeric_limits<double>::infinity();
  // Planar: every candidate climbs as the preference does; the disc gets the rest of the reach.
  const double dz = std::clamp(v_pref.z() - v.z(), -0.5 * reach, 0.5 * reach);  // half for the climb at most
  const double reach_xy = c.planar ? std::sqrt(std::max(0.0, reach * reach - dz * dz)) : reach;
  for (const Eigen::Vector3d& s : ball_) {
    Eigen::Vector3d cand = v + reach_xy * s;
    if (c.planar) cand.z() = v.z() + dz;
    if (cand.norm() > c.max_speed_mps + 1e-9) continue;
    // The collision term is >= 0 and rounding is monotone, so a candidate whose distance term alone
    // reaches the best cost cannot win: skipping it changes no decision and no bit.
    const double to_pref = (v_pref - cand).norm();
    if (!exhaustive_ && to_pref >= best_cost) continue;
    const double cost = penalty(cand, to_pref);
    if (cost < best_cost) best_cost = cost, best = cand;
  }
  if (!std::isfinite(best_cost)) best = v - reach * v.normalized();  // faster than the limit: slow down
  return best;
}

Eigen::Vector3d VoPlanner::advance(const Eigen::Vector3d& v_new, double dt, Eigen::Vector3d* p, Eigen::Vector3d* v) {
  const Eigen::Vector3d a = (v_new - *v) / dt;
  *p += v_new * dt;
  *v = v_new;
  return a;
}

// ---- AVO ----

namespace {
/// Largest violation of the half-spaces at v (0: feasible).
double worst_violation(std::span<const VelocityHalfSpace> planes, const Eigen::Vector3d& v) {
  double worst = 0.0;
  for (const auto& h : planes) worst = std::max(worst, -h.n.dot(v - h.q));
  return worst;
}

/// On the line p0 + t d (d unit) inside the ball of radius R about the origin and planes[0, count):
/// the point closest to target. Coordinates relative to the ball's centre.
bool lp_line(std::span<const VelocityHalfSpace> planes, std::size_t count, const Eigen::Vector3d& p0,
             const Eigen::Vector3d& d, double R, const Eigen::Vector3d& target, Eigen::Vector3d* w) {
  const double along = p0.dot(d);
  const double disc = along * along + R * R - p0.squaredNorm();
  if (disc < 0.0) return false;
  double lo = -along - std::sqrt(disc), hi = -along + std::sqrt(disc);
  for (std::size_t k = 0; k < count; ++k) {
    const double nd = planes[k].n.dot(d);
    const double need = planes[k].n.dot(planes[k].q - p0);  // nd * t >= need
    if (std::abs(nd) < 1e-12) {
      if (need > 1e-12) return false;
      continue;
    }
    if (nd > 0.0)
      lo = std::max(lo, need / nd);
    else
      hi = std::min(hi, need / nd);
    if (lo > hi) return false;
  }
  *w = p0 + std::clamp((target - p0).dot(d), lo, hi) * d;
  return true;
}

/// On plane i inside the ball and planes[0, i): the point closest to target.
bool lp_plane(std::span<const VelocityHalfSpace> planes, std::size_t i, double R, const Eigen::Vector3d& target,
              Eigen::Vector3d* w) {
  const Eigen::Vector3d& n = planes[i].n;
  const double b = n.dot(planes[i].q);
  if (std::abs(b) > R) return false;
  const Eigen::Vector3d pc = b * n;  // the plane's point nearest the centre
  const double rc = std::sqrt(R * R - b * b);
  Eigen::Vector3d x = target - (target - planes[i].q).dot(n) * n;
  if ((x - pc).norm() > rc) x = pc + rc * (x - pc).normalized();
  for (std::size_t j = 0; j < i; ++j) {
    if (planes[j].n.dot(x - planes[j].q) >= -1e-12) continue;
    Eigen::Vector3d d = n.cross(planes[j].n);
    const double dn = d.norm();
    if (dn < 1e-6) return false;  // (nearly) parallel and x violates j: nothing left on plane i
    d /= dn;
    const double c = n.dot(planes[j].n), bj = planes[j].n.dot(planes[j].q);
    const Eigen::Vector3d p0 = ((b - bj * c) * n + (bj - b * c) * planes[j].n) / (1.0 - c * c);
    if (!lp_line(planes, j, p0, d, R, target, &x)) return false;
    // lp_line keeps planes [0, j) and j itself by construction of p0, d; i as well.
  }
  *w = x;
  return true;
}
}  // namespace

bool solve_velocity_lp(std::span<const VelocityHalfSpace> planes_abs, const Eigen::Vector3d& centre, double radius,
                       const Eigen::Vector3d& target_abs, Eigen::Vector3d* v) {
  // Incremental 3D program (Seidel's scheme, as in RVO2-3D): keep the optimum; when plane i cuts
  // it off, the new optimum lies on plane i. Work relative to the ball's centre.
  thread_local std::vector<VelocityHalfSpace> planes;
  planes.resize(planes_abs.size());
  for (std::size_t i = 0; i < planes_abs.size(); ++i) planes[i] = {planes_abs[i].n, planes_abs[i].q - centre};
  Eigen::Vector3d target = target_abs - centre;
  Eigen::Vector3d w = target.norm() > radius ? Eigen::Vector3d(target.normalized() * radius) : target;
  bool feasible = true;
  for (std::size_t i = 0; i < planes.size() && feasible; ++i)
    if (planes[i].n.dot(w - planes[i].q) < -1e-12) feasible = lp_plane(planes, i, radius, target, &w);
  if (feasible) {
    *v = centre + w;
    return true;
  }
  // Infeasible: the sample of the ball with the least worst violation (ties: nearest the target);
  // with vertical planes only (the planar baselines) the horizontal disc, which keeps v_z.
  thread_local const std::vector<Eigen::Vector3d> ball = unit_ball_samples(512);
  bool vertical = true;
  for (const auto& h : planes) vertical = vertical && std::abs(h.n.z()) < 1e-12;
  double best = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& s : ball) {
    const Eigen::Vector3d cand =
        vertical ? Eigen::Vector3d(radius * s.x(), radius * s.y(), 0.0) : Eigen::Vector3d(radius * s);
    const double cost = worst_violation(planes, cand) + 1e-6 * (cand - target).norm();
    if (cost < best) best = cost, w = cand;
  }
  *v = centre + w;
  return false;
}

AvoPlanner::AvoPlanner(const AvoParams& params, const ReferenceParams& ref)
    : VelocityObstaclePlanner(params, ref), params_(params) {
  for (int k = 1; k <= params_.time_samples; ++k) {
    const double t = params_.time_horizon_s * k / params_.time_samples;
    const double e = 1.0 - std::exp(-t / params_.delta_s);
    samples_.push_back({t, e, t - params_.delta_s * e});
    t_max_s_ = std::max(t_max_s_, t), kt_max_s_ = std::max(kt_max_s_, samples_.back().kt);
    sample_t_.push_back(t), sample_e_.push_back(e), sample_kt_.push_back(samples_.back().kt);
  }
  sample_dist_.resize(samples_.size());
}

namespace {
/// Every time sample's |v_A - c(t)| - r / k(t) (+inf where k(t) < 1e-9), with the operations and
/// their order of the Eigen expressions in AvoPlanner::half_space: element-wise, so every vector
/// level gives the same bits. A 3-vector's norm is Eigen's sqrt((x^2 + y^2) + z^2).
struct AvoSampleWork {
  int n;
  const double *t, *e, *kt;
  double px, py, pz, vbx, vby, vbz, abx, aby, abz, vax, vay, vaz, delta, r;
  double* dist;
};
CONISIM_SIMD_INLINE void avo_sample_distances(const AvoSampleWork& w) {
  const double *ts = w.t, *es = w.e, *kts = w.kt;
  double* dist = w.dist;
#pragma omp simd
  for (int k = 0; k < w.n; ++k) {
    const double t = ts[k], kt = kts[k], s = 0.5 * t * t, de = w.delta * es[k];
    const double cx = (w.px + t * w.vbx + s * w.abx - de * w.vax) / kt;
    const double cy = (w.py + t * w.vby + s * w.aby - de * w.vay) / kt;
    const double cz = (w.pz + t * w.vbz + s * w.abz - de * w.vaz) / kt;
    const double dx = w.vax - cx, dy = w.vay - cy, dz = w.vaz - cz;
    const double d = std::sqrt(dx * dx + dy * dy + dz * dz) - w.r / kt;
    dist[k] = kt < 1e-9 ? std::numeric_limits<double>::infinity() : d;
  }
}
void avo_sample_distances_baseline(const AvoSampleWork& w) { avo_sample_distances(w); }
CONISIM_TARGET_AVX2 void avo_sample_distances_avx2(const AvoSampleWork& w) { avo_sample_distances(w); }
CONISIM_TARGET_AVX512 void avo_sample_distances_avx512(const AvoSampleWork& w) { avo_sample_distances(w); }
}  // namespace

bool AvoPlanner::half_space(const Eigen::Vector3d& p_BA, const Eigen::Vector3d& v_B, const Eigen::Vector3d& a_B,
                            const Eigen::Vector3d& v_A, VelocityHalfSpace* h) const {
  const AvoParams& c = params_;
  const double r = combined_radius();
  const double reach = c.delta_s * c.max_accel_mps2;
  // Collision at time t <=> |v_new - c(t)| < r / k(t), k(t) = t - delta (1 - exp(-t / delta)):
  // the agent's velocity relaxes to v_new, the obstacle moves with v_B and a_B.
  // Every sample's |v_A - c(t)| - r / k(t) >= reach <=> |t (v_A - v_B) - p_BA - t^2 a_B / 2| >= r + reach k(t),
  // since k(t) c(t) = p_BA + t v_B + t^2 a_B / 2 - delta e v_A and k(t) + delta e = t. The triangle
  // inequality bounds the left side from below for all t <= t_max at once: an obstacle that far is
  // never active. The margin dwarfs the loop's rounding, so this skip changes no result.
  const double lower = p_BA.norm() - t_max_s_ * (v_A - v_B).norm() - 0.5 * t_max_s_ * t_max_s_ * a_B.norm();
  if (!exhaustive_ && lower >= (r + reach * kt_max_s_) * (1.0 + 1e-9) + 1e-9) return false;
  // Each sample's distance (< 0: v_A inside that sphere), then the first least, as a scan.
  const AvoSampleWork work{static_cast<int>(samples_.size()),
                           sample_t_.data(),
                           sample_e_.data(),
                           sample_kt_.data(),
                           p_BA.x(),
                           p_BA.y(),
                           p_BA.z(),
                           v_B.x(),
                           v_B.y(),
                           v_B.z(),
                           a_B.x(),
                           a_B.y(),
                           a_B.z(),
                           v_A.x(),
                           v_A.y(),
                           v_A.z(),
                           c.delta_s,
                           r,
                           sample_dist_.data()};
  simd_variant<void (*)(const AvoSampleWork&)>(simd_, avo_sample_distances_baseline, avo_sample_distances_avx2,
                                               avo_sample_distances_avx512)(work);
  double best = std::numeric_limits<double>::infinity();
  int winner = -1;
  for (std::size_t k = 0; k < samples_.size(); ++k)
    if (sample_dist_[k] < best) best = sample_dist_[k], winner = static_cast<int>(k);
  if (!(best < reach)) return false;  // beyond the acceleration ball: never active
  const TimeSample& ts = samples_[static_cast<std::size_t>(winner)];
  const Eigen::Vector3d centre = (p_BA + ts.t * v_B + 0.5 * ts.t * ts.t * a_B - c.delta_s * ts.e * v_A) / ts.kt;
  const double rho_best = r / ts.kt;
  Eigen::Vector3d n = v_A - centre;
  n = n.norm() > 1e-12 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d(-p_BA.normalized());
  h->n = n;
  h->q = centre + rho_best * n;  // the sphere's surface nearest v_A
  return true;
}

Eigen::Vector3d AvoPlanner::choose(const Eigen::Vector3d& p, const Eigen::Vector3d& v, const Eigen::Vector3d& v_pref,
                                   double t_s) {
  planes_.clear();
  // Planar: the horizontal problem; the half-spaces' normals are then horizontal and leave v_z to
  // the preferred velocity.
  const Eigen::Vector3d kz(1.0, 1.0, params_.planar ? 0.0 : 1.0);
  for (const Neighbour& nb : neighbours()) {
    const Eigen::Vector3d p_B = nb.p + nb.v * t_s + 0.5 * nb.a * t_s * t_s;
    VelocityHalfSpace h;
    if (half_space((p_B - p).cwiseProduct(kz), (nb.v + nb.a * t_s).cwiseProduct(kz), nb.a.cwiseProduct(kz),
                   v.cwiseProduct(kz), &h)) {
      if (params_.planar) h.q.z() = v.z();  // n_z = 0: q's height is immaterial
      planes_.push_back(h);
    }
  }
  // Planar: the vertical change first, the horizontal program in the ball's slice with the rest.
  double reach = params_.delta_s * params_.max_accel_mps2;
  Eigen::Vector3d centre = v, target = v_pref;
  if (params_.planar) {
    const double dz = std::clamp(v_pref.z() - v.z(), -0.5 * reach, 0.5 * reach);  // half for the climb at most
    centre.z() += dz, target.z() = centre.z();
    reach = std::sqrt(std::max(0.0, reach * reach - dz * dz));
  }
  // The speed limit as the tangent plane of the speed sphere along the target (the LP is linear).
  if (target.norm() > 1e-9) {
    const Eigen::Vector3d u = target.normalized();
    planes_.push_back({-u, u * params_.max_speed_mps});
  }
  Eigen::Vector3d v_new;
  solve_velocity_lp(planes_, centre, reach, target, &v_new);
  return v_new;
}

Eigen::Vector3d AvoPlanner::advance(const Eigen::Vector3d& v_new, double dt, Eigen::Vector3d* p, Eigen::Vector3d* v) {
  // v(t) = v_new + (v0 - v_new) exp(-t / delta): the AVO agent model, exact over the step.
  const double d = params_.delta_s, e = std::exp(-dt / d);
  const Eigen::Vector3d v0 = *v;
  *p += dt * v_new + d * (1.0 - e) * (v0 - v_new);
  *v = v_new + (v0 - v_new) * e;
  return (v_new - v0) * (e / d);
}

CONISIM_REGISTER_PLANNERS(velocity_obstacles) {
  r.section<ReferenceParams>("reference");
  r.section<VoParams>("vo");
  r.section<AvoParams>("avo");
  PlannerEntry e;
  e.traits.baseline = e.traits.reference_grid = true;
  e.name = "vo";
  e.summary = "baseline: velocity obstacles (van den Berg et al. 2008), every point an obstacle (docs/baselines.md)";
  e.sections = {"vo", "reference"};
  e.make = [](const PlannerConfig& c) -> std::unique_ptr<LocalPlanner> {
    return std::make_unique<VoPlanner>(c.params<VoParams>("vo"), c.params<ReferenceParams>("reference"));
  };
  r.add(e);
  e.name = "avo";
  e.summary = "baseline: acceleration-velocity obstacles (van den Berg et al. 2011) in 3D (docs/baselines.md)";
  e.sections = {"avo", "reference"};
  e.make = [](const PlannerConfig& c) -> std::unique_ptr<LocalPlanner> {
    return std::make_unique<AvoPlanner>(c.params<AvoParams>("avo"), c.params<ReferenceParams>("reference"));
  };
  r.add(e);
}

}  // namespace conisim
