#include <stdlib.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <ostream>
#include <vector>

#include "conisim/cli/commands.hpp"
#include "conisim/config/loader.hpp"
#include "conisim/campaign/campaign.hpp"
#include "conisim/sim/run.hpp"
#include "conisim/sim/simulation.hpp"
#include "conisim/math/rng.hpp"

namespace conisim {

namespace {
LoadedScenario load_embedded(const std::string& path, const LoadOptions& opts) {
  for (const auto& [name, text] : embedded_files())
    if (name == path) return load_scenario_text(text, name, opts);
  throw InputError(path + " is not embedded in this binary");
}
}  // namespace

int bench_physics(int repeats, double seconds, bool json, std::ostream& out, std::ostream& log) {
  LoadOptions opts;
  // The physics tick alone (both robots, rate loop, IMU, estimate, clearance) under the open-loop
  // stack of scenarios/open_loop_hover.yaml: LiDAR off, it has its own benchmark.
  opts.overrides = {"sim.duration_s=" + std::to_string(seconds), "lidar.enabled=false"};
  const LoadedScenario loaded = load_embedded("scenarios/open_loop_hover.yaml", opts);
  std::vector<double> ns_per_tick;
  std::int64_t ticks = 0;
  for (int r = 0; r < repeats; ++r) {
    Simulation sim(loaded.scenario);
    const auto t0 = std::chrono::steady_clock::now();
    while (sim.advance()) {
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ticks = sim.tick();
    ns_per_tick.push_back(s * 1e9 / static_cast<double>(ticks));
    log << "bench physics: repeat " << r + 1 << "/" << repeats << ": " << ns_per_tick.back() << " ns/tick\n";
  }
  std::sort(ns_per_tick.begin(), ns_per_tick.end());
  const double median = ns_per_tick[ns_per_tick.size() / 2];
  const double h = 1.0 / loaded.scenario.sim.physics_rate_hz;
  const double rtf = h * 1e9 / median;
  if (json) {
    out << "{\"benchmark\":\"physics\",\"scenario\":\"open_loop_hover\",\"ticks\":" << ticks << ",\"repeats\":" << repeats
        << ",\"median_ns_per_tick\":" << median << ",\"min_ns_per_tick\":" << ns_per_tick.front()
        << ",\"real_time_factor\":" << rtf << "}\n";
  } else {
    out << "physics (UAV + UGV RK4, rate loop, IMU, estimate, FCL clearance, open-loop stack): median " << median
        << " ns per " << h * 1e3 << " ms tick over " << repeats << " repeats of " << ticks << " ticks ("
        << rtf << "x real time)\n";
  }
  return 0;
}

}  // namespace conisim

namespace conisim {

namespace {
double median_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
}  // namespace

int bench_lidar(int repeats, bool json, std::ostream& out, std::ostream& log) {
  // The paper's dense map (200 pillars); the UAV hovers 1.2 m up near the map centre.
  LoadOptions opts;
  opts.overrides = {"world.random_forest.pillars=200", "world.random_forest.keep_out=[[0, 0, 1.0]]"};
  const LoadedScenario loaded = load_default_scenario(opts);
  const Scenario& sc = loaded.scenario;
  Rng map_rng(sc.sim.seed, "map");
  const World world = build_world(sc.world, map_rng);
  auto pattern = std::make_shared<const ScanPattern>(ScanPattern::build(sc.lidar.pattern));
  const auto tracer = make_ray_tracer(world, sc.lidar.backend, sc.lidar.grid_cell_m);
  LidarSensor lidar(sc.lidar, pattern, *tracer, Rng(sc.sim.seed, "lidar_noise"));
  Pose pose;
  pose.p = Eigen::Vector3d(0.0, 0.0, 1.2);
  const double period = 1.0 / sc.lidar.frame_rate_hz;
  std::vector<double> ms;
  std::int64_t rays = 0, returns = 0;
  const int frames = std::max(repeats, 5) * 10;
  for (int f = 0; f < frames; ++f) {
    const auto t0 = std::chrono::steady_clock::now();
    lidar.cast(f * period, (f + 1) * period, pose, pose);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    rays = lidar.last_frame().rays;
    returns = static_cast<std::int64_t>(lidar.last_frame().points_S.size());
  }
  const double med_ms = median_of(ms);

  // The same, flying: 3 m/s along x while yawing at 1 rad/s, cast per 1 ms physics step as in a
  // run (the polar index rebuilds every 0.25 m).
  LidarSensor flying(sc.lidar, pattern, *tracer, Rng(sc.sim.seed, "lidar_noise_flying"));
  auto pose_at = [](double t) {
    Pose p;
    p.p = Eigen::Vector3d(-1.5 + 3.0 * std::fmod(t, 1.0), 0.0, 1.2);
    p.q = Eigen::Quaterniond(Eigen::AngleAxisd(t, Eigen::Vector3d::UnitZ()));
    return p;
  };
  std::vector<double> ms_moving;
  for (int f = 0; f < frames; ++f) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < 100; ++k) {
      const double ta = f * period + k * 1e-3, tb = ta + 1e-3;
      flying.cast(ta, tb, pose_at(ta), pose_at(tb));
    }
    ms_moving.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  const double med_moving = median_of(ms_moving);

  // FCL clearance queries at random points of the map, 0.5-2.5 m up.
  ClearanceQuery query(world);
  Rng q_rng(7, "bench_clearance");
  std::vector<Eigen::Vector3d> pts(10000);
  for (auto& p : pts) p = Eigen::Vector3d(q_rng.uniform(-13, 13), q_rng.uniform(-10, 10), q_rng.uniform(0.5, 2.5));
  std::vector<double> ns;
  double sink = 0.0;
  for (int r = 0; r < std::max(repeats, 5); ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    for (const auto& p : pts) sink += query.sphere(p, sc.uav.collision_radius_m).distance_m;
    ns.push_back(std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() / pts.size());
  }
  const double clearance_ns = median_of(ns);
  log << "bench lidar: " << frames << " frames, checksum " << sink << "\n";
  if (json) {
    out << "{\"benchmark\":\"lidar\",\"rays\":" << rays << ",\"obstacles\":" << world.obstacles().size()
        << ",\"median_ms_per_frame\":" << med_ms << ",\"ns_per_ray\":" << med_ms * 1e6 / static_cast<double>(rays)
        << ",\"returns_per_frame\":" << returns << ",\"frames\":" << frames
        << ",\"median_ms_per_frame_moving\":" << med_moving << ",\"clearance_median_ns\":" << clearance_ns << "}\n";
  } else {
    out << "lidar (" << rays << " rays/frame, " << world.obstacles().size() << " pillars, hovering): median " << med_ms
        << " ms per frame (" << med_ms * 1e6 / static_cast<double>(rays) << " ns/ray), " << returns
        << " returns; flying at 3 m/s: " << med_moving << " ms per frame; FCL clearance: median " << clearance_ns
        << " ns per query\n";
  }
  return 0;
}

}  // namespace conisim

#include "conisim/dynamics/noninertial_model.hpp"
#include "conisim/math/rotation.hpp"
#include "conisim/planning/factory.hpp"
#include <octomap/OcTree.h>

namespace conisim {

namespace {
/// Two consecutive LiDAR frames (0.1 s apart) of scenarios/leader_following_dense.yaml, seed 1, as
/// the UAV stack sees them 2 s into the trial (200 pillars, the UGV driving): what the baselines
/// and CoNi-OA plan on in the dense cells of Table I.
std::pair<Observation, Observation> dense_forest_frames() {
  LoadOptions opts;
  opts.overrides = {"planner.type=none", "sim.duration_s=3.0"};
  const LoadedScenario loaded = load_embedded("scenarios/leader_following_dense.yaml", opts);
  Simulation sim(loaded.scenario);
  std::vector<Observation> frames;
  std::int64_t seq = 0;
  while (sim.advance() && frames.size() < 2)
    if (sim.time() >= 2.0 && sim.last_observation().frame_seq != seq) {
      seq = sim.last_observation().frame_seq;
      frames.push_back(sim.last_observation());
    }
  if (frames.size() < 2) throw InputError("bench planner: the dense-forest trial ended before two frames");
  return {frames[0], frames[1]};
}

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}
struct Percentiles {
  double median, p95, p99;
};
Percentiles percentiles_of(const std::vector<double>& us) { return {percentile(us, 0.5), percentile(us, 0.95), percentile(us, 0.99)}; }
}  // namespace

int bench_planner(const std::string& method, int repeats, bool json, std::ostream& out, std::ostream& log) {
  PlannerConfig cfg;
  bool found = false;
  for (const auto& e : enum_labels(PlannerType{}))
    if (method == e.label) cfg.type = e.value, found = true;
  if (!found) throw InputError("bench planner --method: unknown planner '" + method + "'");
  // 1) Every method on a real dense-forest frame. Each call gets a new frame (the two alternate,
  // with rising sequence numbers), so the baselines rebuild their map, re-associate points and,
  // for ego_planner (replan_period_s = 0, no_replan_distance_m = 0), replan from scratch: the per-frame worst case, not
  // the cheap calls between frames.
  cfg.ego_planner.replan_period_s = 0.0;
  cfg.ego_planner.no_replan_distance_m = 0.0;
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
    const Percentiles p = percentiles_of(us);
    if (json) {
      out << "{\"benchmark\":\"planner\",\"method\":\"" << planner->name() << "\",\"frame\":\"forest_dense\",\"points\":"
          << f0.points_N.size() << ",\"steps\":" << traj.points.size() << ",\"calls\":" << us.size()
          << ",\"median_us\":" << p.median << ",\"p95_us\":" << p.p95 << ",\"p99_us\":" << p.p99 << "}\n";
    } else {
      out << planner->name() << " on a dense-forest frame (" << f0.points_N.size() << " points, a new frame every call): median "
          << p.median << " us, p95 " << p.p95 << " us, p99 " << p.p99 << " us over " << us.size() << " calls\n";
    }
    log << "bench planner: dense-forest frame done\n";
  }
  if (cfg.baseline()) return 0;
  // 2) CoNi-OA's kernel on synthetic clouds: sizes 1000..16000 show the O(n h) scaling.
  // (points, steps): n scaling at the NMPC's 20 steps, then h scaling at 4000 points.
  for (auto [n, h] : {std::pair{1000, 20}, std::pair{4000, 20}, std::pair{16000, 20}, std::pair{4000, 10}, std::pair{4000, 40}}) {
    cfg.coni_oa.horizon = h;
    const auto planner = make_planner(cfg);
    Rng rng(11, "bench_planner");
    Observation obs;
    obs.x_hat.p_NB_N = Eigen::Vector3d(0.0, 0.0, 1.0);
    obs.n_hat = inertial_noninertial(9.81);
    for (int i = 0; i < n; ++i) {
      const double a = rng.uniform(0.0, 2.0 * kPi);
      const Eigen::Vector2d c(rng.uniform(1.0, 8.0), rng.uniform(-4.0, 4.0));
      obs.points_N.emplace_back(static_cast<float>(c.x() + 0.3 * std::cos(a)), static_cast<float>(c.y() + 0.3 * std::sin(a)),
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
    const Percentiles p = percentiles_of(us);
    const char* path = cfg.coni_oa.power_s == 2.0 ? "simd_float" : "reference_double";
    if (json) {
      out << "{\"benchmark\":\"planner\",\"method\":\"" << planner->name() << "\",\"path\":\"" << path << "\",\"points\":" << n
          << ",\"steps\":" << traj.points.size() << ",\"median_us\":" << p.median << ",\"p95_us\":" << p.p95
          << ",\"p99_us\":" << p.p99 << "}\n";
    } else {
      out << planner->name() << " (" << path << " path): " << n << " points x " << traj.points.size() << " steps: median "
          << p.median << " us, p95 " << p.p95 << " us, p99 " << p.p99 << " us\n";
    }
    log << "bench planner: " << n << " points x " << h << " steps done\n";
  }
  return 0;
}

int bench_gridmap(int repeats, bool json, std::ostream& out, std::ostream& log) {
  // The baselines' local map from one dense-forest frame: conisim's dense grid (build with
  // inflation, then occupancy queries) against OctoMap's OcTree at the same resolution (insert the
  // frame's points as occupied leaves, then searches), 3D and planar.
  PlannerConfig cfg;
  const auto [f0, f1] = dense_forest_frames();
  (void)f1;
  const Eigen::Vector3d centre = f0.x_hat.p_NB_N;
  Rng rng(13, "bench_gridmap");
  std::vector<Eigen::Vector3d> queries;
  for (int i = 0; i < 20000; ++i)
    queries.emplace_back(centre + Eigen::Vector3d(rng.uniform(-7.5, 7.5), rng.uniform(-7.5, 7.5), rng.uniform(-0.5, 1.5)));
  struct Result {
    const char* name;
    double build_us, query_ns;
  };
  std::vector<Result> results;
  for (bool planar : {false, true}) {
    GridMapParams gp;
    gp.planar = planar;
    LocalGridMap map(gp);
    std::vector<double> build, query;
    volatile int sink = 0;
    for (int r = 0; r < std::max(repeats, 5) * 4; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      map.build(f0.points_N, centre);
      const auto t1 = std::chrono::steady_clock::now();
      int hits = 0;
      for (const auto& q : queries) hits += map.occupied(q);
      const auto t2 = std::chrono::steady_clock::now();
      sink = sink + hits;
      build.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      query.push_back(std::chrono::duration<double, std::nano>(t2 - t1).count() / static_cast<double>(queries.size()));
    }
    results.push_back({planar ? "dense_grid_planar" : "dense_grid_3d", percentiles_of(build).median, percentiles_of(query).median});
  }
  {
    std::vector<double> build, query;
    volatile int sink = 0;
    for (int r = 0; r < std::max(repeats, 5) * 4; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      octomap::OcTree tree(GridMapParams{}.resolution_m);
      for (const auto& q : f0.points_N) tree.updateNode(octomap::point3d(q.x(), q.y(), q.z()), true, true);
      tree.updateInnerOccupancy();
      const auto t1 = std::chrono::steady_clock::now();
      int hits = 0;
      for (const auto& q : queries) {
        const octomap::OcTreeNode* n = tree.search(q.x(), q.y(), q.z());
        hits += n && tree.isNodeOccupied(n);
      }
      const auto t2 = std::chrono::steady_clock::now();
      sink = sink + hits;
      build.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      query.push_back(std::chrono::duration<double, std::nano>(t2 - t1).count() / static_cast<double>(queries.size()));
    }
    results.push_back({"octomap_no_inflation", percentiles_of(build).median, percentiles_of(query).median});
  }
  for (const Result& r : results) {
    if (json)
      out << "{\"benchmark\":\"gridmap\",\"map\":\"" << r.name << "\",\"points\":" << f0.points_N.size()
          << ",\"median_build_us\":" << r.build_us << ",\"median_query_ns\":" << r.query_ns << "}\n";
    else
      out << r.name << ": build " << r.build_us << " us per " << f0.points_N.size() << "-point frame, query " << r.query_ns << " ns\n";
  }
  log << "bench gridmap: done\n";
  return 0;
}

}  // namespace conisim

namespace conisim {


int bench_mpc(const std::vector<std::string>& overrides, bool json, std::ostream& out, std::ostream& log) {
  // Closed loop with the simulator (body-rate loop and motor lag between the NMPC and the rigid
  // body): the orbit of scenarios/mpc_orbit.yaml (r = 1 m at 0.5 rad/s about a UGV that turns at
  // 0.5 rad/s and accelerates), 20 s = 2000 warm-started solves; then a stressed start 5 m from
  // the reference (500 solves).
  struct Case {
    const char* name;
    std::vector<std::string> set;
  };
  const Case cases[] = {{"orbit", {}},
                        {"far_start", {"sim.duration_s=5.0", "initial.uav_p_NB_N=[-2.0, -3.0, 3.0]"}}};
  std::vector<double> ms, ms_case[2];
  std::vector<double> iters;
  std::int64_t failures = 0, solves = 0;
  int horizon = 0;
  double rmse_orbit = 0.0;
  HessianKind hessian = HessianKind::gauss_newton;
  for (int c = 0; c < 2; ++c) {
    LoadOptions opts;
    opts.overrides = cases[c].set;
    opts.overrides.insert(opts.overrides.end(), overrides.begin(), overrides.end());
    const LoadedScenario loaded = load_embedded("scenarios/mpc_orbit.yaml", opts);
    horizon = loaded.scenario.uav_controller.mpc.horizon;
    hessian = loaded.scenario.uav_controller.mpc.hessian;
    Simulation sim(loaded.scenario);
    const auto* mpc = dynamic_cast<const MpcController*>(&sim.controller());
    if (!mpc) throw InputError("bench mpc needs uav_controller.type: mpc");
    double se = 0.0;
    std::int64_t n_se = 0;
    while (!sim.ended()) {
      const bool control = sim.tick() % sim.plan().control == 0;
      sim.run_events();
      if (control) {
        const NmpcSummary& s = mpc->last_summary();
        ms.push_back(s.solve_time_s * 1e3);
        ms_case[c].push_back(s.solve_time_s * 1e3);
        iters.push_back(s.iterations);
        ++solves;
        if (!s.usable()) ++failures;
        if (c == 0 && sim.time() >= 5.0) {
          const TaskSample goal = task_sample(loaded.scenario.task, sim.time());
          se += (sim.true_relative().p_NB_N - goal.p_N).squaredNorm();
          ++n_se;
        }
      }
      sim.step_physics();
    }
    if (c == 0) rmse_orbit = std::sqrt(se / static_cast<double>(std::max<std::int64_t>(n_se, 1)));
    log << "bench mpc: " << cases[c].name << ": " << ms_case[c].size() << " solves, median " << percentile(ms_case[c], 0.5)
        << " ms, p99 " << percentile(ms_case[c], 0.99) << " ms\n";
  }
  const double med = percentile(ms, 0.5), p95 = percentile(ms, 0.95), p99 = percentile(ms, 0.99);
  if (json) {
    out << "{\"benchmark\":\"mpc\",\"horizon\":" << horizon << ",\"hessian\":\"" << to_string(hessian) << "\",\"solves\":" << solves
        << ",\"median_ms\":" << med << ",\"p95_ms\":" << p95 << ",\"p99_ms\":" << p99
        << ",\"max_ms\":" << percentile(ms, 1.0) << ",\"median_iterations\":" << percentile(iters, 0.5)
        << ",\"failures\":" << failures << ",\"orbit_median_ms\":" << percentile(ms_case[0], 0.5)
        << ",\"far_start_median_ms\":" << percentile(ms_case[1], 0.5) << ",\"far_start_p99_ms\":" << percentile(ms_case[1], 0.99)
        << ",\"orbit_rmse_m\":" << rmse_orbit << "}\n";
  } else {
    out << "mpc (H = " << horizon << ", " << to_string(hessian) << " Hessian, closed loop): " << solves << " solves, median "
        << med << " ms, p95 " << p95 << " ms, p99 " << p99 << " ms, median " << percentile(iters, 0.5) << " iterations, "
        << failures << " failures; orbit tracking RMSE after 5 s " << rmse_orbit << " m\n";
  }
  return 0;
}

}  // namespace conisim

namespace conisim {

int bench_trial(int repeats, const std::vector<std::string>& overrides, bool json, std::ostream& out, std::ostream& log) {
  // One whole trial of the default scenario (random goal, medium forest, CoNi-OA + CoNi-MPC,
  // LiDAR, FCL): wall time per simulated second and where it goes.
  LoadOptions opts;
  opts.overrides = overrides;
  const LoadedScenario loaded = load_default_scenario(opts);
  std::vector<double> rtf, wall;
  std::vector<ComponentTimes> parts;
  std::vector<double> record_s;
  TrialMetrics m;
  double sim_s = 0.0;
  TrialOutcome outcome = TrialOutcome::completed;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    Simulation sim(loaded.scenario);
    sim.time_components(true);
    RunRecorder recorder(sim.plan().total / sim.plan().record + 2, loaded.scenario.uav_controller.mpc.horizon);
    double rec = 0.0;
    do {  // as run_scenario does, recording included
      sim.run_events();
      const auto tr = std::chrono::steady_clock::now();
      if (sim.tick() % sim.plan().record == 0) recorder.sample(sim);
      if (sim.tick() % sim.plan().control == 0) recorder.sample_frame(sim, loaded.scenario.sim.record_lidar_every);
      rec += std::chrono::duration<double>(std::chrono::steady_clock::now() - tr).count();
      sim.step_physics();
    } while (!sim.ended());
    const double w = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    parts.push_back(sim.component_times());
    record_s.push_back(rec);
    wall.push_back(w);
    rtf.push_back(sim.time() / w);
    m = sim.metrics();
    sim_s = sim.time();
    outcome = sim.outcome();
    log << "bench trial: repeat " << r + 1 << "/" << repeats << ": " << to_string(outcome) << " after " << sim_s << " s, "
        << w << " s wall\n";
  }
  // Per-component budget of the median repeat: wall seconds per simulated second.
  const std::size_t mid = static_cast<std::size_t>(std::min_element(wall.begin(), wall.end(), [&](double a, double b) {
                                                     return std::abs(a - percentile(wall, 0.5)) < std::abs(b - percentile(wall, 0.5));
                                                   }) - wall.begin());
  const ComponentTimes& c = parts[mid];
  const double per = 1.0 / std::max(sim_s, 1e-9);
  const std::pair<const char*, double> budget[] = {
      {"physics", c.physics_s * per},     {"lidar", c.lidar_s * per},   {"clearance", c.clearance_s * per},
      {"perception", c.perception_s * per}, {"planner", c.planner_s * per}, {"nmpc", c.control_s * per},
      {"recording", record_s[mid] * per}};
  if (json) {
    out << "{\"benchmark\":\"trial\",\"scenario\":\"" << loaded.scenario.name << "\",\"outcome\":\"" << to_string(outcome)
        << "\",\"sim_time_s\":" << sim_s << ",\"repeats\":" << repeats << ",\"median_wall_s\":" << percentile(wall, 0.5)
        << ",\"median_real_time_factor\":" << percentile(rtf, 0.5) << ",\"planner_median_ms\":" << m.planner_median_ms
        << ",\"control_median_ms\":" << m.control_median_ms << ",\"control_p99_ms\":" << m.control_p99_ms
        << ",\"lidar_points_per_frame\":" << m.lidar_points_per_frame << ",\"wall_s_per_sim_s\":{";
    for (std::size_t i = 0; i < std::size(budget); ++i) out << (i ? "," : "") << "\"" << budget[i].first << "\":" << budget[i].second;
    out << "}}\n";
  } else {
    out << "trial (" << loaded.scenario.name << ", " << to_string(outcome) << " after " << sim_s << " s): median "
        << percentile(wall, 0.5) << " s wall, " << percentile(rtf, 0.5) << "x real time; planner " << m.planner_median_ms
        << " ms, NMPC " << m.control_median_ms << " ms median per 10 ms tick; wall s per simulated s:";
    for (const auto& [name, v] : budget) out << " " << name << " " << v;
    out << "\n";
  }
  return 0;
}

}  // namespace conisim

namespace conisim {

namespace {
/// A fresh directory under the system's temporary directory, removed with everything in it when
/// the benchmark ends, also when it ends by an exception. mkdtemp(3) replaces the trailing
/// "XXXXXX" of its template with a unique suffix.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& prefix) {
    std::string templ = (std::filesystem::temp_directory_path() / (prefix + "-XXXXXX")).string();
    if (!::mkdtemp(templ.data())) throw InputError("cannot make a temporary directory under " + templ);
    path_ = templ;
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};
}  // namespace

int bench_campaign(const std::string& file, const std::string& shard, const std::vector<int>& jobs_list, bool json,
                   std::ostream& out, std::ostream& log) {
  // The same campaign slice with each worker count, from scratch in a fresh directory: wall time,
  // trials per second, the speed-up over the first count, and whether the records agree.
  const CampaignSpec spec = load_campaign(file);
  CampaignRunOptions base;
  parse_shard(shard, base);
  if (jobs_list.empty()) throw InputError("--jobs-list: give at least one worker count");
  const ScratchDir scratch("conisim-bench-campaign");
  const std::filesystem::path& root = scratch.path();
  struct Result {
    int jobs;
    double wall_s;
    std::int64_t trials;
  };
  std::vector<Result> results;
  std::vector<std::vector<TrialRecord>> records;
  for (int j : jobs_list) {
    CampaignRunOptions o = base;
    o.jobs = j;
    o.out_dir = root / ("jobs_" + std::to_string(j));
    o.progress_period_s = 30.0;
    const CampaignRunSummary s = run_campaign(spec, o, log);
    results.push_back({j, s.wall_time_s, s.finished});
    records.push_back(read_journal(o.out_dir / "journal.tsv", campaign_fingerprint(spec, o)));
    std::sort(records.back().begin(), records.back().end(), [](const TrialRecord& a, const TrialRecord& b) { return a.index < b.index; });
  }
  // Every field but the wall and compute times must agree between worker counts.
  auto same = [](const TrialRecord& a, const TrialRecord& b) {
    return journal_line(without_wall_clock(a)) == journal_line(without_wall_clock(b));
  };
  bool identical = true;
  for (std::size_t k = 1; k < records.size(); ++k) {
    identical = identical && records[k].size() == records[0].size();
    for (std::size_t i = 0; identical && i < records[k].size(); ++i) identical = same(records[0][i], records[k][i]);
  }
  const double full_factor = static_cast<double>(base.shards);
  if (json) {
    out << "{\"benchmark\":\"campaign\",\"campaign\":\"" << spec.name << "\",\"shard\":\"" << shard << "\",\"runs\":[";
    for (std::size_t i = 0; i < results.size(); ++i)
      out << (i ? "," : "") << "{\"jobs\":" << results[i].jobs << ",\"trials\":" << results[i].trials << ",\"wall_s\":" << results[i].wall_s
          << ",\"trials_per_s\":" << static_cast<double>(results[i].trials) / results[i].wall_s
          << ",\"speedup\":" << results[0].wall_s / results[i].wall_s << ",\"whole_campaign_estimate_s\":" << results[i].wall_s * full_factor
          << "}";
    out << "],\"records_identical\":" << (identical ? "true" : "false") << "}\n";
  } else {
    for (const auto& r : results)
      out << "campaign " << spec.name << " shard " << shard << ", -j " << r.jobs << ": " << r.trials << " trials in " << r.wall_s << " s ("
          << static_cast<double>(r.trials) / r.wall_s << " trials/s, " << results[0].wall_s / r.wall_s << "x; whole campaign ~"
          << r.wall_s * full_factor / 3600.0 << " h)\n";
    out << "records " << (identical ? "identical" : "DIFFER") << " across worker counts\n";
  }
  return identical ? 0 : 1;
}

}  // namespace conisim

#include <sys/resource.h>

#include <fstream>

#include "conisim/io/pointcloud.hpp"
#include "conisim/planning/grid_map.hpp"

namespace conisim {

namespace {
/// Peak resident set of this process so far (MB): getrusage's ru_maxrss (KB on Linux).
double peak_rss_mb() {
  rusage u{};
  ::getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}
double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

int bench_scale(bool json, std::ostream& out, std::ostream& log) {
  // Inputs far beyond the paper's: a 1,000,000-point cloud file (PCD binary and ASCII, CSV), read
  // and planned on; a 10,000-obstacle map (pillars in 300 x 300 m), built, ray cast and queried.
  // Each figure has a stated limit (docs/robustness.md); the benchmark exits 1 when one is broken.
  struct Figure {
    const char* name;
    double value, limit;
    const char* unit;
  };
  std::vector<Figure> figures;
  const ScratchDir scratch("conisim-bench-scale");
  const std::filesystem::path& root = scratch.path();
  const double rss0 = peak_rss_mb();

  // ---- 1M points: a 40 x 40 x 4 m box of random points about the UAV, as a dense map export.
  constexpr std::size_t kPoints = 1000000;
  Rng rng(11, "bench_scale_points");
  std::vector<Eigen::Vector3f> cloud(kPoints);
  for (auto& p : cloud)
    p = Eigen::Vector3f(static_cast<float>(rng.uniform(-20, 20)), static_cast<float>(rng.uniform(-20, 20)),
                        static_cast<float>(rng.uniform(-1, 3)));
  io::write_pcd(root / "cloud_binary.pcd", cloud, true);
  io::write_pcd(root / "cloud_ascii.pcd", cloud, false);
  {
    std::ofstream csv(root / "cloud.csv");
    csv << "x,y,z\n";
    for (const auto& p : cloud) csv << p.x() << ',' << p.y() << ',' << p.z() << '\n';
  }
  std::vector<Eigen::Vector3f>().swap(cloud);
  auto t0 = std::chrono::steady_clock::now();
  std::vector<Eigen::Vector3f> read_bin = io::read_pcd(root / "cloud_binary.pcd");
  figures.push_back({"pcd_binary_1m_read_ms", ms_since(t0), 1000.0, "ms"});
  t0 = std::chrono::steady_clock::now();
  const std::size_t n_ascii = io::read_pcd(root / "cloud_ascii.pcd").size();
  figures.push_back({"pcd_ascii_1m_read_ms", ms_since(t0), 5000.0, "ms"});
  t0 = std::chrono::steady_clock::now();
  const std::size_t n_csv = io::read_xyz_csv(root / "cloud.csv").size();
  figures.push_back({"csv_1m_read_ms", ms_since(t0), 5000.0, "ms"});
  if (read_bin.size() != kPoints || n_ascii != kPoints || n_csv != kPoints)
    throw InputError("bench scale: a reader returned the wrong number of points");

  // CoNi-OA on all of them (Eqs. 5-7 over 1M points x 20 steps), and the baselines' grid map.
  Observation obs;
  obs.points_N = std::move(read_bin);
  obs.n_hat.setZero();
  obs.n_hat(2) = 9.81;
  PlannerInput in;
  in.observation = &obs;
  in.goal_N = Eigen::Vector3d(6.0, 0.0, 0.5);
  in.gravity_mps2 = 9.81;
  const LoadedScenario loaded = load_default_scenario();
  const auto planner = make_planner(loaded.scenario.planner);
  ReferenceTrajectory traj;
  // The first call sizes the planner's workspace for 1M points (allocation, page faults); later
  // calls on a cloud of the same size reuse it, as in a run.
  t0 = std::chrono::steady_clock::now();
  PlanSummary plan = planner->plan(in, &traj);
  figures.push_back({"coni_oa_1m_points_first_plan_ms", ms_since(t0), 500.0, "ms"});
  std::vector<double> plan_ms;
  for (int r = 0; r < 5; ++r) {
    t0 = std::chrono::steady_clock::now();
    plan = planner->plan(in, &traj);
    plan_ms.push_back(ms_since(t0));
  }
  figures.push_back({"coni_oa_1m_points_plan_median_ms", percentile(plan_ms, 0.5), 100.0, "ms"});
  LocalGridMap grid(loaded.scenario.planner.grid_map);
  t0 = std::chrono::steady_clock::now();
  grid.build(obs.points_N, Eigen::Vector3d::Zero());
  figures.push_back({"grid_map_1m_points_build_ms", ms_since(t0), 500.0, "ms"});
  figures.push_back({"peak_rss_after_points_mb", peak_rss_mb() - rss0, 600.0, "MB"});
  log << "bench scale: plan on 1M points: " << to_string(plan.status) << ", " << traj.points.size() << " steps\n";
  std::vector<Eigen::Vector3f>().swap(obs.points_N);

  // ---- 10,000 pillars in 300 x 300 m (the paper's density is 100-200 in 26 x 20 m).
  LoadOptions opts;
  opts.overrides = {"world.source=random_forest", "world.random_forest.pillars=10000", "world.random_forest.size_xy_m=[300, 300]",
                    "world.random_forest.keep_out=[[0, 0, 2.0]]"};
  const LoadedScenario big = load_default_scenario(opts);
  Rng map_rng(big.scenario.sim.seed, "map");
  t0 = std::chrono::steady_clock::now();
  const World world = build_world(big.scenario.world, map_rng);
  figures.push_back({"map_10k_build_ms", ms_since(t0), 5000.0, "ms"});
  t0 = std::chrono::steady_clock::now();
  const auto tracer = make_ray_tracer(world, big.scenario.lidar.backend, big.scenario.lidar.grid_cell_m);
  ClearanceQuery query(world);
  figures.push_back({"map_10k_tracer_and_fcl_build_ms", ms_since(t0), 5000.0, "ms"});
  auto pattern = std::make_shared<const ScanPattern>(ScanPattern::build(big.scenario.lidar.pattern));
  LidarSensor lidar(big.scenario.lidar, pattern, *tracer, Rng(1, "bench_scale_lidar"));
  Pose pose;
  pose.p = Eigen::Vector3d(0.0, 0.0, 1.2);
  std::vector<double> frame_ms;
  for (int f = 0; f < 20; ++f) {
    t0 = std::chrono::steady_clock::now();
    lidar.cast(0.1 * f, 0.1 * (f + 1), pose, pose);
    frame_ms.push_back(ms_since(t0));
  }
  figures.push_back({"map_10k_lidar_frame_median_ms", percentile(frame_ms, 0.5), 10.0, "ms"});
  Rng q_rng(7, "bench_scale_clearance");
  std::vector<double> query_us;
  double sink = 0.0;
  for (int r = 0; r < 5; ++r) {
    t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < 10000; ++k)
      sink += query.sphere(Eigen::Vector3d(q_rng.uniform(-150, 150), q_rng.uniform(-150, 150), q_rng.uniform(0.5, 2.5)), 0.2).distance_m;
    query_us.push_back(ms_since(t0) * 1e3 / 10000.0);
  }
  figures.push_back({"map_10k_clearance_median_us", percentile(query_us, 0.5), 10.0, "us"});
  figures.push_back({"peak_rss_total_mb", peak_rss_mb() - rss0, 1500.0, "MB"});
  log << "bench scale: " << world.obstacles().size() << " obstacles, " << lidar.last_frame().points_S.size()
      << " returns per frame, clearance checksum " << sink << "\n";

  bool ok = world.obstacles().size() == 10000;
  for (const auto& f : figures) ok = ok && f.value <= f.limit;
  if (json) {
    out << "{\"benchmark\":\"scale\",\"points\":" << kPoints << ",\"obstacles\":" << world.obstacles().size();
    for (const auto& f : figures) out << ",\"" << f.name << "\":" << f.value << ",\"" << f.name << "_limit\":" << f.limit;
    out << ",\"within_limits\":" << (ok ? "true" : "false") << "}\n";
  } else {
    for (const auto& f : figures)
      out << f.name << ": " << f.value << " " << f.unit << " (limit " << f.limit << ")" << (f.value <= f.limit ? "" : "  OVER") << "\n";
    out << (ok ? "within every limit\n" : "a limit was broken\n");
  }
  return ok ? 0 : 1;
}

}  // namespace conisim
