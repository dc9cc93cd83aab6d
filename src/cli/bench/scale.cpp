// `conisim bench scale`: a 1,000,000-point cloud file and a 10,000-obstacle map, read, planned,
// built, ray cast and queried, each figure against a stated time or memory limit (exit 1 over one).
#include <sys/resource.h>

#include <fstream>
#include <ostream>

#include "bench.hpp"
#include "conisim/io/pointcloud.hpp"
#include "conisim/math/rng.hpp"
#include "conisim/math/stats.hpp"
#include "conisim/planning/factory.hpp"
#include "conisim/planning/grid_map.hpp"
#include "conisim/sensors/lidar.hpp"
#include "conisim/world/clearance.hpp"
#include "conisim/world/world.hpp"
#include "support.hpp"

namespace conisim::cli {
namespace {
/// Peak resident set of this process so far (MB): getrusage's ru_maxrss (KB on Linux).
double peak_rss_mb() {
  rusage u{};
  ::getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}
}  // namespace

BenchResult bench_scale(const BenchOptions&, std::ostream& log) {
  // Inputs far beyond the paper's: a 1,000,000-point cloud file (PCD binary and ASCII, CSV), read
  // and planned on; a 10,000-obstacle map (pillars in 300 x 300 m), built, ray cast and queried.
  // Each figure has a stated limit (docs/robustness.md); the benchmark exits 1 when one is broken.
  std::vector<BenchFigure> figures;
  auto figure = [&figures](const char* name, double value, double limit, const char* unit) {
    figures.push_back({name, value, unit, limit});
  };
  const ScratchDir scratch("conisim-bench-scale");
  const std::filesystem::path& root = scratch.path();
  const double rss0 = peak_rss_mb();

  // ---- 1M points: a 40 x 40 x 4 m box of random points about the UAV, as a dense map export.
  constexpr std::size_t kPoints = 1000000;
  Rng rng(11, "bench_scale_points");
  std::vector<Eigen::Vector3f> cloud(kPoints);
  for (auto& p : cloud) {  // z, y, x: one draw per statement (a call's argument order is unspecified)
    const double z = rng.uniform(-1, 3), y = rng.uniform(-20, 20), x = rng.uniform(-20, 20);
    p = Eigen::Vector3d(x, y, z).cast<float>();
  }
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
  figure("pcd_binary_1m_read_ms", ms_since(t0), 1000.0, "ms");
  t0 = std::chrono::steady_clock::now();
  const std::size_t n_ascii = io::read_pcd(root / "cloud_ascii.pcd").size();
  figure("pcd_ascii_1m_read_ms", ms_since(t0), 5000.0, "ms");
  t0 = std::chrono::steady_clock::now();
  const std::size_t n_csv = io::read_xyz_csv(root / "cloud.csv").size();
  figure("csv_1m_read_ms", ms_since(t0), 5000.0, "ms");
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
  figure("coni_oa_1m_points_first_plan_ms", ms_since(t0), 500.0, "ms");
  std::vector<double> plan_ms;
  for (int r = 0; r < 5; ++r) {
    t0 = std::chrono::steady_clock::now();
    plan = planner->plan(in, &traj);
    plan_ms.push_back(ms_since(t0));
  }
  figure("coni_oa_1m_points_plan_median_ms", percentile(plan_ms, 0.5), 100.0, "ms");
  LocalGridMap grid(loaded.scenario.planner.params<GridMapParams>("grid_map"));
  t0 = std::chrono::steady_clock::now();
  grid.build(obs.points_N, Eigen::Vector3d::Zero());
  figure("grid_map_1m_points_build_ms", ms_since(t0), 500.0, "ms");
  figure("peak_rss_after_points_mb", peak_rss_mb() - rss0, 600.0, "MB");
  log << "bench scale: plan on 1M points: " << to_string(plan.status) << ", " << traj.points.size() << " steps\n";
  std::vector<Eigen::Vector3f>().swap(obs.points_N);

  // A random forest of `pillars` in side x side m, built with its ray tracer and FCL objects, each
  // step timed against its limit. The World lives on the heap: the tracer and FCL point into it.
  struct TimedMap {
    LoadedScenario loaded;
    std::unique_ptr<World> world;
    std::unique_ptr<RayTracer> tracer;
    std::unique_ptr<ClearanceQuery> query;
  };
  auto timed_map = [&](int pillars, int side_m, const std::string& name, double build_limit_ms) {
    LoadOptions o;
    o.overrides = {"world.source=random_forest", "world.random_forest.pillars=" + std::to_string(pillars),
                   "world.random_forest.size_xy_m=[" + std::to_string(side_m) + ", " + std::to_string(side_m) + "]",
                   "world.random_forest.max_attempts=" + std::to_string(10 * pillars + 200000),
                   "world.random_forest.keep_out=[[0, 0, 2.0]]"};
    TimedMap m{load_default_scenario(o), nullptr, nullptr, nullptr};
    Rng rng(m.loaded.scenario.sim.seed, "map");
    auto t = std::chrono::steady_clock::now();
    m.world = std::make_unique<World>(build_world(m.loaded.scenario.world, rng));
    figure(("map_" + name + "_build_ms").c_str(), ms_since(t), build_limit_ms, "ms");
    t = std::chrono::steady_clock::now();
    m.tracer = make_ray_tracer(*m.world, m.loaded.scenario.lidar.backend, m.loaded.scenario.lidar.grid_cell_m);
    m.query = std::make_unique<ClearanceQuery>(*m.world);
    figure(("map_" + name + "_tracer_and_fcl_build_ms").c_str(), ms_since(t), 5000.0, "ms");
    return m;
  };

  // ---- 10,000 pillars in 300 x 300 m (the paper's density is 100-200 in 26 x 20 m).
  const TimedMap big_map = timed_map(10000, 300, "10k", 5000.0);
  const LoadedScenario& big = big_map.loaded;
  const World& world = *big_map.world;
  const auto& tracer = big_map.tracer;
  ClearanceQuery& query = *big_map.query;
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
  figure("map_10k_lidar_frame_median_ms", percentile(frame_ms, 0.5), 10.0, "ms");
  Rng q_rng(7, "bench_scale_clearance");
  std::vector<double> query_us;
  double sink = 0.0;
  for (int r = 0; r < 5; ++r) {
    t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < 10000; ++k) {  // z, y, x: one draw per statement (a call's argument order is unspecified)
      const double z = q_rng.uniform(0.5, 2.5), y = q_rng.uniform(-150, 150), x = q_rng.uniform(-150, 150);
      sink += query.sphere(Eigen::Vector3d(x, y, z), 0.2).distance_m;
    }
    query_us.push_back(ms_since(t0) * 1e3 / 10000.0);
  }
  figure("map_10k_clearance_median_us", percentile(query_us, 0.5), 10.0, "us");
  log << "bench scale: " << world.obstacles().size() << " obstacles, " << lidar.last_scan().points_S.size()
      << " returns per frame, clearance checksum " << sink << "\n";

  // ---- 100,000 pillars in 1,000 x 1,000 m: the placement's spatial hash keeps it linear (it was
  // quadratic: every candidate compared with every placed pillar, so this limit broke).
  const TimedMap huge_map = timed_map(100000, 1000, "100k", 2000.0);
  const World& huge_world = *huge_map.world;
  figure("peak_rss_total_mb", peak_rss_mb() - rss0, 1500.0, "MB");

  bool ok = world.obstacles().size() == 10000 && huge_world.obstacles().size() == 100000;
  for (const auto& f : figures) ok = ok && f.within_limit();
  BenchRecord rec;
  rec.add("benchmark", std::string("scale")).add("points", static_cast<std::int64_t>(kPoints));
  rec.add("obstacles", static_cast<std::int64_t>(world.obstacles().size()));
  rec.add("obstacles_large_map", static_cast<std::int64_t>(huge_world.obstacles().size()));
  for (BenchFigure& f : figures) rec.add(std::move(f));
  rec.add("within_limits", ok);
  rec.text = ok ? "within every limit\n" : "a limit was broken\n";
  return {{rec}, ok ? BenchOutcome::measured : BenchOutcome::limit_broken};
}

}  // namespace conisim::cli
