// `conisim bench planner [--method NAME]`: a method on dense-forest frames, then CoNi-OA's kernel
// on synthetic clouds of 1000 / 4000 / 16000 points.
#include <chrono>
#include <cmath>
#include <ostream>
#include <sstream>

#include "bench.hpp"
#include "conisim/dynamics/noninertial_model.hpp"
#include "conisim/math/rng.hpp"
#include "conisim/math/rotation.hpp"
#include "conisim/math/stats.hpp"
#include "conisim/planning/coni_oa.hpp"
#include "conisim/planning/ego_planner.hpp"
#include "conisim/planning/factory.hpp"
#include "support.hpp"

namespace conisim::cli {
namespace {

/// Median, p95 and p99 of call times (us) as three figures.
void add_percentiles(BenchRecord& rec, const std::vector<double>& us, double* median, double* p95, double* p99) {
  *median = percentile(us, 0.5);
  *p95 = percentile(us, 0.95);
  *p99 = percentile(us, 0.99);
  rec.add({"median_us", *median, "us"}).add({"p95_us", *p95, "us"}).add({"p99_us", *p99, "us"});
}

}  // namespace

BenchResult bench_planner(const BenchOptions& o, std::ostream& log) {
  const int repeats = o.repeats;
  PlannerConfig cfg;
  if (!planner_registry().find(o.method)) {
    std::string names;
    for (const auto& n : planner_registry().names()) names += (names.empty() ? "" : ", ") + n;
    throw InputError("bench planner --method: unknown planner '" + o.method + "' (expected one of: " + names + ")");
  }
  cfg.type = o.method;
  BenchResult result;
  // 1) Every method on a real dense-forest frame. Each call gets a new frame (the two alternate,
  // with rising sequence numbers), so the baselines rebuild their map, re-associate points and,
  // for ego_planner (replan_period_s = 0, no_replan_distance_m = 0), replan from scratch: the per-frame worst case, not
  // the cheap calls between frames.
  cfg.params<EgoPlannerParams>("ego_planner").replan_period_s = 0.0;
  cfg.params<EgoPlannerParams>("ego_planner").no_replan_distance_m = 0.0;
  const auto [f0, f1] = dense_forest_frames();
  {
    const auto planner = make_planner(cfg);
    PlannerInput in;
    // The goal 6 m ahead, across the forest: the planners must route through it (Ego-Planner's
    // A* and rebounds work; at the leader-following point itself it would replan a hover).
    in.goal_N = f0.x_hat.p_NB_N + Eigen::Vector3d(6.0, 0.0, 0.0);
    ReferenceTrajectory traj;
    std::vector<double> us;
    const int calls = std::max(repeats, 5) * 40;
    Observation obs = f0;
    for (int r = 0; r < calls + 10; ++r) {
      const Observation& src = r % 2 ? f1 : f0;
      obs.points_N = src.points_N;
      obs.x_hat = src.x_hat;
      obs.n_hat = src.n_hat;
      obs.t_s = 2.0 + 0.1 * r;
      obs.points_time_s = obs.t_s;
      obs.frame_seq = r + 1;
      in.observation = &obs;
      const auto t0 = std::chrono::steady_clock::now();
      planner->plan(in, &traj);
      const double dt = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
      if (r >= 10) us.push_back(dt);  // the first calls fill the trackers and workspaces
    }
    const auto points = static_cast<std::int64_t>(f0.points_N.size());
    BenchRecord rec;
    rec.add("benchmark", std::string("planner")).add("method", std::string(planner->name()));
    rec.add("frame", std::string("forest_dense")).add("points", points);
    rec.add("steps", static_cast<std::int64_t>(traj.points.size())).add("calls", static_cast<std::int64_t>(us.size()));
    double median, p95, p99;
    add_percentiles(rec, us, &median, &p95, &p99);
    std::ostringstream text;
    text << planner->name() << " on a dense-forest frame (" << points << " points, a new frame every call): median "
         << median << " us, p95 " << p95 << " us, p99 " << p99 << " us over " << us.size() << " calls\n";
    rec.text = text.str();
    result.records.push_back(std::move(rec));
    log << "bench planner: dense-forest frame done\n";
  }
  if (cfg.baseline()) return result;
  // 2) CoNi-OA's kernel on synthetic clouds: sizes 1000..16000 show the O(n h) scaling.
  // (points, steps): n scaling at the NMPC's 20 steps, then h scaling at 4000 points.
  for (auto [n, h] :
       {std::pair{1000, 20}, std::pair{4000, 20}, std::pair{16000, 20}, std::pair{4000, 10}, std::pair{4000, 40}}) {
    cfg.params<ConiOaParams>("coni_oa").horizon = h;
    const auto planner = make_planner(cfg);
    Rng rng(11, "bench_planner");
    Observation obs;
    obs.x_hat.p_NB_N = Eigen::Vector3d(0.0, 0.0, 1.0);
    obs.n_hat = inertial_noninertial(9.81);
    for (int i = 0; i < n; ++i) {
      const double a = rng.uniform(0.0, 2.0 * kPi);
      const double cy = rng.uniform(-4.0, 4.0), cx = rng.uniform(1.0, 8.0);  // y, x: as every figure so far
      const Eigen::Vector2d c(cx, cy);
      obs.points_N.emplace_back(static_cast<float>(c.x() + 0.3 * std::cos(a)),
                                static_cast<float>(c.y() + 0.3 * std::sin(a)),
                                static_cast<float>(rng.uniform(0.0, 3.0)));
    }
    PlannerInput in;
    in.observation = &obs;
    in.goal_N = Eigen::Vector3d(10.0, 0.0, 1.0);
    ReferenceTrajectory traj;
    std::vector<double> us;
    for (int r = 0; r < std::max(repeats, 5) * 10; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      planner->plan(in, &traj);
      us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    }
    const char* path = cfg.params<ConiOaParams>("coni_oa").power_s == 2.0 ? "simd_float" : "reference_double";
    BenchRecord rec;
    rec.add("benchmark", std::string("planner")).add("method", std::string(planner->name()));
    rec.add("path", std::string(path)).add("points", std::int64_t{n});
    rec.add("steps", static_cast<std::int64_t>(traj.points.size()));
    double median, p95, p99;
    add_percentiles(rec, us, &median, &p95, &p99);
    std::ostringstream text;
    text << planner->name() << " (" << path << " path): " << n << " points x " << traj.points.size()
         << " steps: median " << median << " us, p95 " << p95 << " us, p99 " << p99 << " us\n";
    rec.text = text.str();
    result.records.push_back(std::move(rec));
    log << "bench planner: " << n << " points x " << h << " steps done\n";
  }
  return result;
}

}  // namespace conisim::cli
