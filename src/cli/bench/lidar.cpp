// `conisim bench lidar`: Mid-360 frames in the dense forest (hovering and flying) and FCL clearance queries.
#include "conisim/sensors/lidar.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ostream>
#include <sstream>

#include "bench.hpp"
#include "conisim/math/rng.hpp"
#include "conisim/math/stats.hpp"
#include "conisim/world/clearance.hpp"
#include "conisim/world/world.hpp"
#include "support.hpp"

namespace conisim::cli {

BenchResult bench_lidar(const BenchOptions& o, std::ostream& log) {
  const int repeats = o.repeats;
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
    ms.push_back(ms_since(t0));
    rays = lidar.last_scan().rays;
    returns = static_cast<std::int64_t>(lidar.last_scan().points_S.size());
  }
  const double med_ms = percentile(ms, 0.5);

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
    ms_moving.push_back(ms_since(t0));
  }
  const double med_moving = percentile(ms_moving, 0.5);

  // FCL clearance queries at random points of the map, 0.5-2.5 m up.
  ClearanceQuery query(world);
  Rng q_rng(7, "bench_clearance");
  std::vector<Eigen::Vector3d> pts(10000);
  for (auto& p : pts) {  // z, y, x: one draw per statement (a call's argument order is unspecified)
    const double z = q_rng.uniform(0.5, 2.5), y = q_rng.uniform(-10, 10), x = q_rng.uniform(-13, 13);
    p = Eigen::Vector3d(x, y, z);
  }
  std::vector<double> ns;
  double sink = 0.0;
  for (int r = 0; r < std::max(repeats, 5); ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    for (const auto& p : pts) sink += query.sphere(p, sc.uav.collision_radius_m).distance_m;
    ns.push_back(std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() / pts.size());
  }
  const double clearance_ns = percentile(ns, 0.5);
  log << "bench lidar: " << frames << " frames, checksum " << sink << "\n";
  const auto obstacles = static_cast<std::int64_t>(world.obstacles().size());
  const double ns_per_ray = med_ms * 1e6 / static_cast<double>(rays);
  BenchRecord rec;
  rec.add("benchmark", std::string("lidar")).add("rays", rays).add("obstacles", obstacles);
  rec.add({"median_ms_per_frame", med_ms, "ms"}).add({"ns_per_ray", ns_per_ray, "ns"});
  rec.add("returns_per_frame", returns).add("frames", std::int64_t{frames});
  rec.add({"median_ms_per_frame_moving", med_moving, "ms"}).add({"clearance_median_ns", clearance_ns, "ns"});
  std::ostringstream text;
  text << "lidar (" << rays << " rays/frame, " << obstacles << " pillars, hovering): median " << med_ms
       << " ms per frame (" << ns_per_ray << " ns/ray), " << returns << " returns; flying at 3 m/s: " << med_moving
       << " ms per frame; FCL clearance: median " << clearance_ns << " ns per query\n";
  rec.text = text.str();
  return {{rec}};
}

}  // namespace conisim::cli
