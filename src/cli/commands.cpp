#include "conisim/cli/commands.hpp"

#include <CLI/CLI.hpp>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "conisim/config/loader.hpp"
#include "conisim/deps/libraries.hpp"
#include "conisim/io/build_info.hpp"
#include "conisim/io/h5.hpp"
#include "conisim/io/pointcloud.hpp"
#include "conisim/sim/run.hpp"
#include "conisim/campaign/campaign.hpp"
#include "conisim/campaign/regression.hpp"
#include "conisim/campaign/table.hpp"
#include "conisim/world/world.hpp"

#include <octomap/OcTree.h>
#include <fstream>
#include <charconv>
#include <chrono>
#include "conisim/perception/frame_assembly.hpp"
#include "conisim/planning/factory.hpp"
#include "conisim/sensors/lidar.hpp"

namespace conisim {
namespace fs = std::filesystem;

namespace {

constexpr int kExitBadInput = 2;

std::string json_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '"': o += "\\\""; break;
      case '\\': o += "\\\\"; break;
      case '\n': o += "\\n"; break;
      case '\t': o += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          o += buf;
        } else {
          o += c;
        }
    }
  }
  return o;
}

std::string json_number(double x) {
  if (!std::isfinite(x)) return "null";
  std::ostringstream o;
  o.precision(10);
  o << x;
  return o.str();
}

/// Options every simulation-type subcommand shares.
struct CommonOptions {
  std::vector<std::string> overrides;
  bool json = false;
  std::string configs_dir;
};

void add_common(CLI::App* cmd, CommonOptions& o) {
  cmd->add_option("--set", o.overrides, "Override a configuration value: key.path=value (repeatable)")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
  cmd->add_flag("--json", o.json, "Print a machine-readable summary on stdout (logs stay on stderr)");
  cmd->add_option("--configs", o.configs_dir, "Directory searched first for `include:` parameter sets")
      ->type_name("DIR");
}

LoadedScenario load_any(const std::string& path, const CommonOptions& o) {
  LoadOptions opts;
  opts.overrides = o.overrides;
  if (!o.configs_dir.empty()) opts.configs_dir = o.configs_dir;
  if (path.empty()) return load_default_scenario(opts);
  if (fs::path(path).extension() == ".h5") {  // re-run from an output file's own resolved config
    std::string text;
    try {
      text = io::H5Reader(path).text("/config/resolved_yaml");
    } catch (const std::exception& e) {
      throw ConfigError(ConfigError::Kind::missing_file, {path}, "", e.what());
    }
    return load_scenario_text(text, path + "#/config/resolved_yaml", opts);
  }
  return load_scenario(path, opts);
}

// SIGINT/SIGTERM during `conisim campaign`: the runner polls this flag and stops its workers.
std::atomic<bool> g_campaign_stop{false};
void on_campaign_stop(int) { g_campaign_stop = true; }

int cmd_campaign(const std::string& file, const std::string& out, int jobs, const std::string& shard, const std::string& time_series) {
  const CampaignSpec spec = load_campaign(file);
  CampaignRunOptions o;
  o.out_dir = out;
  o.jobs = jobs;
  parse_shard(shard, o);
  o.progress_bar = ::isatty(STDERR_FILENO) == 1;
  if (!time_series.empty())
    for (const auto& e : enum_labels(TimeSeriesMode{}))
      if (time_series == e.label) o.time_series_override = static_cast<int>(e.value);
  o.stop_requested = [] { return g_campaign_stop.load(); };
  const auto old_int = std::signal(SIGINT, on_campaign_stop), old_term = std::signal(SIGTERM, on_campaign_stop);
  const CampaignRunSummary s = run_campaign(spec, o, std::cerr);
  std::signal(SIGINT, old_int), std::signal(SIGTERM, old_term);
  std::cout << "{\"campaign\":\"" << spec.name << "\",\"selected\":" << s.selected << ",\"already_done\":" << s.already_done
            << ",\"finished\":" << s.finished << ",\"interrupted\":" << (s.interrupted ? "true" : "false") << ",\"wall_time_s\":"
            << s.wall_time_s << ",\"time_series\":" << s.series << ",\"output\":\"" << s.h5.string() << "\"}\n";
  return s.interrupted ? 130 : 0;
}

int cmd_regress(const std::string& file, const std::string& floors_path, bool write, int slack) {
  const CampaignTable t = build_campaign_table(file);
  if (write) {
    const FloorsFile f = floors_from(t, "", slack);
    save_floors(f, floors_path, "Set by `conisim regress " + std::filesystem::path(file).filename().string() + " --floors " +
                                    std::filesystem::path(floors_path).filename().string() + " --write` at commit " +
                                    build_info().git_commit + (build_info().git_dirty ? "-dirty" : "") + ", " +
                                    utc_now_iso8601() + ".");
    RegressionReport r = check_floors(t, f);
    print_regression(r, std::cout);
    std::cout << "floors written to " << floors_path << "\n";
    return 0;
  }
  const RegressionReport r = check_floors(t, load_floors(floors_path));
  print_regression(r, std::cout);
  return r.passed() ? 0 : 1;
}

int cmd_version(bool json) {
  const BuildInfo& b = build_info();
  const auto libs = check_libraries();
  bool all_ok = true;
  for (const auto& l : libs) all_ok = all_ok && l.ok;
  const std::string commit = std::string(b.git_commit) + (b.git_dirty ? "-dirty" : "");
  if (json) {
    std::cout << "{\"version\":\"" << b.version << "\",\"git_commit\":\"" << commit << "\",\"build_type\":\""
              << b.build_type << "\",\"compiler\":\"" << json_escape(b.compiler) << "\",\"libraries\":[";
    for (std::size_t i = 0; i < libs.size(); ++i)
      std::cout << (i ? "," : "") << "{\"name\":\"" << libs[i].name << "\",\"version\":\"" << json_escape(libs[i].version)
                << "\",\"ok\":" << (libs[i].ok ? "true" : "false") << "}";
    std::cout << "]}\n";
  } else {
    std::cout << "conisim " << b.version << " (commit " << commit << ", " << b.build_type << ", " << b.compiler << ")\n";
    for (const auto& l : libs)
      std::cout << "  " << l.name << " " << l.version << (l.ok ? "  ok: " : "  FAILED: ") << l.detail << "\n";
  }
  return all_ok ? 0 : 1;
}

void check_out_dir(const fs::path& out) {
  if (out.has_parent_path() && !fs::is_directory(out.parent_path()))
    throw InputError("output directory " + out.parent_path().string() + " does not exist");
}

int cmd_run(const std::string& scenario_path, const std::string& out, bool print_config, const CommonOptions& o) {
  const LoadedScenario loaded = load_any(scenario_path, o);
  if (print_config) {
    std::cout << loaded.resolved_yaml;
    return 0;
  }
  const fs::path out_path = out.empty() ? fs::path(loaded.scenario.name + ".h5") : fs::path(out);
  check_out_dir(out_path);
  std::cerr << "conisim run: scenario '" << loaded.scenario.name << "' (" << loaded.sources.front() << "), "
            << loaded.scenario.sim.duration_s << " s simulated, seed " << loaded.scenario.sim.seed << "\n";
  const RunSummary s = run_scenario(loaded.scenario, loaded.resolved_yaml, out_path);
  if (o.json) {
    std::cout << "{\"outcome\":\"" << to_string(s.outcome) << "\",\"message\":\"" << json_escape(s.message)
              << "\",\"outcome_time_s\":" << json_number(s.outcome_time_s) << ",\"sim_time_s\":" << json_number(s.sim_time_s)
              << ",\"wall_time_s\":" << json_number(s.wall_time_s) << ",\"real_time_factor\":"
              << json_number(s.real_time_factor) << ",\"min_clearance_m\":" << json_number(s.min_clearance_m)
              << ",\"obstacles\":" << s.obstacles << ",\"lidar_frames\":" << s.lidar_frames << ",\"samples\":" << s.samples << ",\"seed\":" << s.seed
              << ",\"output\":\"" << json_escape(s.output) << "\",\"metrics\":{";
    bool first = true;
    for (const auto& [name, value] : metric_values(s.metrics)) {
      std::cout << (first ? "" : ",") << "\"" << name << "\":" << json_number(value);
      first = false;
    }
    std::cout << "}}\n";
  } else {
    std::cout << "outcome: " << to_string(s.outcome) << " (" << s.message << ") at t = " << s.outcome_time_s << " s\n"
              << "simulated " << s.sim_time_s << " s in " << s.wall_time_s << " s wall (" << s.real_time_factor
              << "x real time), " << s.samples << " samples\n"
              << "world: " << s.obstacles << " obstacles; minimum clearance " << s.min_clearance_m << " m at t = "
              << s.min_clearance_time_s << " s; " << s.lidar_frames << " LiDAR frames\n"
              << "output: " << s.output << "\n";
  }
  return 0;
}

int cmd_world(const std::string& scenario_path, const std::string& out, const std::string& dump, double resolution,
              const CommonOptions& o) {
  const LoadedScenario loaded = load_any(scenario_path, o);
  if (out.empty() && dump.empty()) throw InputError("nothing to write: give --out MAP.bt|MAP.ot and/or --dump FILE.yaml");
  Rng map_rng(loaded.scenario.sim.seed, "map");
  const World world = build_world(loaded.scenario.world, map_rng);
  std::size_t voxels = 0;
  if (!out.empty()) {
    const fs::path p(out);
    check_out_dir(p);
    if (p.extension() != ".bt" && p.extension() != ".ot") throw InputError(out + ": the map file must end in .bt or .ot");
    std::unique_ptr<octomap::OcTree> owned;
    const octomap::OcTree* tree = world.octree().get();
    if (!tree || !world.primitives().empty()) {
      owned = voxelize(world, resolution);
      tree = owned.get();
    }
    voxels = tree->getNumLeafNodes();
    const std::string tmp = out + ".tmp";
    const bool ok = p.extension() == ".bt" ? const_cast<octomap::OcTree*>(tree)->writeBinary(tmp) : tree->write(tmp);
    if (!ok) throw InputError("cannot write " + out);
    fs::rename(tmp, p);
  }
  if (!dump.empty()) {
    check_out_dir(dump);
    std::ofstream f(dump + ".tmp");
    f << primitives_yaml(world);
    f.close();
    if (!f) throw InputError("cannot write " + dump);
    fs::rename(dump + ".tmp", dump);
  }
  const Aabb& b = world.bounds();
  if (o.json) {
    std::cout << "{\"obstacles\":" << world.obstacles().size() << ",\"primitives\":" << world.primitives().size()
              << ",\"voxels\":" << voxels << ",\"resolution_m\":" << json_number(resolution) << ",\"map\":\""
              << json_escape(out) << "\",\"dump\":\"" << json_escape(dump) << "\"}\n";
  } else {
    std::cout << "world: " << world.obstacles().size() << " obstacles (" << world.primitives().size() << " pieces)";
    if (!b.empty()) std::cout << " within [" << b.lo.transpose() << "] .. [" << b.hi.transpose() << "] m";
    std::cout << "\n";
    if (!out.empty()) std::cout << "map: " << out << " (" << voxels << " leaves at " << resolution << " m)\n";
    if (!dump.empty()) std::cout << "primitives: " << dump << "\n";
  }
  return 0;
}

int cmd_lidar(const std::string& scenario_path, double time, const std::string& out, bool binary,
              const std::string& frame_name, const std::string& pattern_out, double pattern_seconds, const CommonOptions& o) {
  LoadedScenario loaded = load_any(scenario_path, o);
  Scenario& sc = loaded.scenario;
  if (!pattern_out.empty()) {
    check_out_dir(pattern_out);
    const ScanPattern pattern = ScanPattern::build(sc.lidar.pattern);
    std::ofstream f(pattern_out + ".tmp");
    f << "Time/s,Azimuth/deg,Zenith/deg\n";
    f.precision(9);
    const auto n = static_cast<std::int64_t>(pattern_seconds * pattern.rate_hz());
    for (std::int64_t i = 0; i < n; ++i)
      f << static_cast<double>(i) / pattern.rate_hz() << "," << pattern.azimuth_deg(i) << "," << 90.0 - pattern.elevation_deg(i) << "\n";
    f.close();
    if (!f) throw InputError("cannot write " + pattern_out);
    fs::rename(pattern_out + ".tmp", pattern_out);
    std::cerr << "conisim lidar: " << n << " pattern rays written to " << pattern_out << "\n";
    if (out.empty()) return 0;
  }
  if (out.empty()) throw InputError("give --out FRAME.pcd (and/or --pattern-out FILE.csv)");
  check_out_dir(out);
  if (!sc.lidar.enabled) throw InputError("lidar.enabled is false in this scenario");
  if (frame_name != "N" && frame_name != "S" && frame_name != "W")
    throw InputError("--frame must be N (what the UAV stack sees), S (raw sensor frame) or W (true hits)");
  const double period = 1.0 / sc.lidar.frame_rate_hz;
  if (time < period) throw InputError("--time must be at least one frame period (" + format_number(period) + " s)");
  sc.sim.duration_s = std::max(sc.sim.duration_s, time + 2.0 / sc.sim.control_rate_hz);
  sc.lidar.record_truth = sc.lidar.record_truth || frame_name == "W";
  Simulation sim(sc);
  const auto target = static_cast<std::int64_t>(std::floor(time / period + 1e-9));
  while (!sim.ended() && (sim.lidar()->frames_completed() < target || sim.last_observation().frame_seq < target)) sim.advance();
  if (sim.last_observation().frame_seq < target)
    throw InputError("the run ended (" + sim.outcome_message() + ") before t = " + format_number(time) + " s");
  const LidarFrame& f = sim.lidar()->last_frame();
  std::vector<Eigen::Vector3f> pts;
  if (frame_name == "N") pts = sim.last_observation().points_N;
  if (frame_name == "S") pts = f.points_S;
  if (frame_name == "W")
    for (const auto& p : f.hit_W) pts.push_back(p.cast<float>());
  io::write_pcd(out, pts, binary);
  if (o.json) {
    std::cout << "{\"frame_start_s\":" << json_number(f.t_start) << ",\"frame_end_s\":" << json_number(f.t_end)
              << ",\"rays\":" << f.rays << ",\"returns\":" << f.points_S.size() << ",\"points\":" << pts.size()
              << ",\"frame\":\"" << frame_name << "\",\"output\":\"" << json_escape(out) << "\"}\n";
  } else {
    std::cout << "frame [" << f.t_start << ", " << f.t_end << ") s: " << f.rays << " rays, " << f.points_S.size()
              << " returns; wrote " << pts.size() << " points in " << frame_name << " to " << out << "\n";
  }
  return 0;
}

Eigen::Vector3d parse_xyz(const std::string& option, const std::string& text) {
  Eigen::Vector3d v;
  std::stringstream ss(text);
  std::string part;
  int k = 0;
  while (std::getline(ss, part, ',')) {
    double x;
    const auto r = std::from_chars(part.data(), part.data() + part.size(), x);
    if (k >= 3 || r.ec != std::errc() || r.ptr != part.data() + part.size() || !std::isfinite(x))
      throw InputError(option + ": expected x,y,z (three numbers), got '" + text + "'");
    v[k++] = x;
  }
  if (k != 3) throw InputError(option + ": expected x,y,z (three numbers), got '" + text + "'");
  return v;
}

struct PlanArgs {
  std::string scenario, points, position, goal, velocity = "0,0,0", a_imu, omega = "0,0,0", method, out;
  double frame_time = -1.0;  // for .h5 inputs: the stored frame ending at or before this time (< 0: the last)
};

/// A stored LiDAR frame of a `conisim run` file, and the position estimate it was placed with.
std::vector<Eigen::Vector3f> read_run_frame(const std::string& file, double t, Eigen::Vector3d* p_NB_N, double* t_frame) {
  std::unique_ptr<io::H5Reader> r;
  try {
    r = std::make_unique<io::H5Reader>(file);
  } catch (const std::exception& e) {
    throw InputError(e.what());
  }
  if (!r->exists("/lidar/frames/time"))
    throw InputError(file + ": holds no LiDAR frames (run with sim.record_lidar_every > 0 and the LiDAR on)");
  std::size_t n, c, m, k;
  const auto times = r->matrix("/lidar/frames/time", &n, &c);
  const auto offsets = r->matrix("/lidar/frames/offsets", &m, &c);
  const auto pts = r->matrix("/lidar/frames/points_N", &k, &c);
  const auto pos = r->matrix("/lidar/frames/p_NB_N", &m, &c);
  if (n == 0) throw InputError(file + ": holds no LiDAR frames");
  std::size_t f = n - 1;
  if (t >= 0.0) {
    if (t < times[0]) throw InputError(file + ": the first stored frame ends at " + format_number(times[0]) + " s");
    while (times[f] > t) --f;
  }
  *t_frame = times[f];
  *p_NB_N = Eigen::Vector3d(pos[3 * f], pos[3 * f + 1], pos[3 * f + 2]);
  std::vector<Eigen::Vector3f> out;
  for (auto i = static_cast<std::size_t>(offsets[f]); i < static_cast<std::size_t>(offsets[f + 1]); ++i)
    out.emplace_back(static_cast<float>(pts[3 * i]), static_cast<float>(pts[3 * i + 1]), static_cast<float>(pts[3 * i + 2]));
  return out;
}

int cmd_plan(const PlanArgs& a, const CommonOptions& o) {
  LoadedScenario loaded = load_any(a.scenario, o);
  PlannerConfig cfg = loaded.scenario.planner;
  if (!a.method.empty()) {
    bool found = false;
    for (const auto& e : enum_labels(PlannerType{}))
      if (a.method == e.label) cfg.type = e.value, found = true;
    if (!found) throw InputError("--method: unknown planner '" + a.method + "' (expected coni_oa, foa_pointmass, none, ego_planner, vo or avo)");
  }
  const fs::path pts(a.points);
  const bool from_run = pts.extension() == ".h5";
  if (a.points.empty() || (a.position.empty() && !from_run) || a.goal.empty() || a.out.empty())
    throw InputError("plan needs --points FILE, --position x,y,z (optional for .h5), --goal x,y,z and --out traj.csv");
  Observation obs;
  if (pts.extension() == ".pcd") obs.points_N = io::read_pcd(pts);
  else if (pts.extension() == ".csv" || pts.extension() == ".txt") obs.points_N = io::read_xyz_csv(pts);
  else if (from_run) {
    double t_frame = 0.0;
    obs.points_N = read_run_frame(a.points, a.frame_time, &obs.x_hat.p_NB_N, &t_frame);
    std::cerr << "conisim plan: frame ending at " << t_frame << " s of " << a.points << "\n";
  } else {
    throw InputError(a.points + ": expected a .pcd, .csv (x,y,z) or conisim run .h5 file");
  }
  if (!a.position.empty()) obs.x_hat.p_NB_N = parse_xyz("--position", a.position);
  obs.x_hat.v_NB_N = parse_xyz("--velocity", a.velocity);
  const double g = loaded.scenario.sim.gravity_mps2;
  obs.n_hat.setZero();
  obs.n_hat.segment<3>(0) = a.a_imu.empty() ? Eigen::Vector3d(0.0, 0.0, g) : parse_xyz("--a-imu", a.a_imu);
  obs.n_hat.segment<3>(3) = parse_xyz("--omega", a.omega);
  PlannerInput in;
  in.observation = &obs;
  in.goal_N = parse_xyz("--goal", a.goal);
  in.gravity_mps2 = g;
  const auto planner = make_planner(cfg);
  ReferenceTrajectory traj;
  const auto t0 = std::chrono::steady_clock::now();
  const PlanSummary summary = planner->plan(in, &traj);
  const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  check_out_dir(a.out);
  {
    std::ofstream f(a.out + ".tmp");
    f << "t,px,py,pz,vx,vy,vz,qw,qx,qy,qz\n";
    f.precision(10);
    for (const auto& rp : traj.points)
      f << rp.t_s << "," << rp.p_NB_N.x() << "," << rp.p_NB_N.y() << "," << rp.p_NB_N.z() << "," << rp.v_NB_N.x() << ","
        << rp.v_NB_N.y() << "," << rp.v_NB_N.z() << "," << rp.q_NB.w() << "," << rp.q_NB.x() << "," << rp.q_NB.y() << ","
        << rp.q_NB.z() << "\n";
    f.close();
    if (!f) throw InputError("cannot write " + a.out);
  }
  fs::rename(a.out + ".tmp", a.out);
  if (o.json) {
    std::cout << "{\"method\":\"" << planner->name() << "\",\"status\":\"" << to_string(summary.status)
              << "\",\"points\":" << obs.points_N.size() << ",\"steps\":" << traj.points.size()
              << ",\"compute_us\":" << json_number(us) << ",\"output\":\"" << json_escape(a.out) << "\"}\n";
  } else {
    std::cout << planner->name() << ": " << to_string(summary.status) << (summary.message.empty() ? "" : " (" + summary.message + ")")
              << ", " << obs.points_N.size() << " points, " << traj.points.size() << " steps in " << us << " us; wrote "
              << a.out << "\n";
  }
  return 0;
}

/// The calibration profile of docs/coni_oa.md: one pillar (radius 0.3 m, 3 m tall) seen by the
/// scenario's LiDAR and perception from a UAV 1.5 m up at distances d from its surface; per d
/// the frame's point count, S(d) = sum 1 / D_o^2 (the raw weight sum for D_scal = 1, s = 2) and,
/// with the current parameters, |r|, lambda_r and lambda_t for a velocity towards the pillar.
int cmd_calibrate(const std::string& scenario_path, const std::string& out, double onset_m, double reverse_m,
                  const CommonOptions& o) {
  LoadedScenario loaded = load_any(scenario_path, o);
  Scenario sc = loaded.scenario;
  if (!(onset_m > reverse_m && reverse_m > 0.0)) throw InputError("--onset-m must exceed --reverse-m > 0");
  sc.world = WorldParams{};
  sc.world.source = WorldSource::primitives;
  sc.world.primitives.cylinders = {{0.0, 0.0, 0.0, 3.0, 0.3}};
  sc.lidar.range_noise_sigma_m = 0.0;
  sc.lidar.angular_noise_sigma_deg = 0.0;
  Rng map_rng(sc.sim.seed, "map");
  const World world = build_world(sc.world, map_rng);
  auto pattern = std::make_shared<const ScanPattern>(ScanPattern::build(sc.lidar.pattern));
  const auto tracer = make_ray_tracer(world, sc.lidar.backend, sc.lidar.grid_cell_m);
  const ConiOaParams& p = sc.planner.coni_oa;
  struct Row {
    double d, points, S, r, lr, lt;
  };
  std::vector<Row> rows;
  for (double d = 0.05; d <= 5.0 + 1e-9; d += 0.05) {
    LidarSensor lidar(sc.lidar, pattern, *tracer, Rng(1, "calibration"));
    Pose pose;  // UAV level, x towards the pillar; N = W here (a standing UGV at the origin of W)
    pose.p = Eigen::Vector3d(-(0.3 + d), 0.0, 1.5) + sc.lidar.T_BS().translation();
    lidar.cast(0.0, 1.0 / sc.lidar.frame_rate_hz, pose, pose);
    FrameAssembler assembler(sc.perception, sc.lidar.T_BS(), Eigen::Vector3d::Constant(-1e3), Eigen::Vector3d::Constant(-1e3));
    RelativeState x;
    x.p_NB_N = Eigen::Vector3d(-(0.3 + d), 0.0, 1.5);
    assembler.push_estimate(0.0, x);
    std::vector<Eigen::Vector3f> pts;
    assembler.assemble(lidar.last_frame(), &pts);
    double raw = 0.0;  // sum of (D_scal / D_o)^2: S = raw / D_scal^2 (s = 2), planar or not as configured
    const Eigen::Vector3d r = reference_direction(p, x.p_NB_N, pts, &raw);
    const double S = raw / (p.d_scal_m * p.d_scal_m);
    const Eigen::Vector3d v(1.0, 0.0, 0.0);
    rows.push_back({d, static_cast<double>(pts.size()), S, r.norm(), lambda_r(r.norm(), r.dot(v) > 0.0 && r.norm() > 1.0),
                    lambda_t(r.norm())});
  }
  // Suggested values: the raw weight sum reaches 1 at the onset distance, and |r| ~ sum / w_max
  // reaches 1 (normal velocity stops, then reverses) at the reversal distance.
  auto S_at = [&](double d) {
    const Row* best = &rows.front();
    for (const Row& r : rows)
      if (std::abs(r.d - d) < std::abs(best->d - d)) best = &r;
    return best->S;
  };
  const double d_scal = 1.0 / std::sqrt(S_at(onset_m));
  const double w_max = d_scal * d_scal * S_at(reverse_m);
  if (!out.empty()) {
    check_out_dir(out);
    std::ofstream f(out + ".tmp");
    f << "# conisim calibrate: pillar r = 0.3 m; current d_scal_m = " << p.d_scal_m << ", w_max = " << p.w_max
      << "; suggested d_scal_m = " << d_scal << ", w_max = " << w_max << " for onset " << onset_m << " m, reversal "
      << reverse_m << " m\n";
    f << "distance_m,points,S,r_norm,lambda_r,lambda_t\n";
    for (const Row& r : rows) f << r.d << "," << r.points << "," << r.S << "," << r.r << "," << r.lr << "," << r.lt << "\n";
    f.close();
    if (!f) throw InputError("cannot write " + out);
    fs::rename(out + ".tmp", out);
  }
  if (o.json) {
    std::cout << "{\"suggested_d_scal_m\":" << json_number(d_scal) << ",\"suggested_w_max\":" << json_number(w_max)
              << ",\"onset_m\":" << json_number(onset_m) << ",\"reverse_m\":" << json_number(reverse_m)
              << ",\"points_at_1m\":" << json_number(rows[19].points) << ",\"output\":\"" << json_escape(out) << "\"}\n";
  } else {
    std::cout << "suggested planner.coni_oa.d_scal_m = " << d_scal << ", w_max = " << w_max << " (onset " << onset_m
              << " m, reversal " << reverse_m << " m; " << rows[19].points << " points at 1 m)\n";
  }
  return 0;
}

}  // namespace

int cli_main(int argc, char** argv) {
  CLI::App app{"conisim: closed-loop simulation of quadrotor obstacle avoidance in UAV-UGV cooperation "
               "(CoNi-OA + CoNi-MPC, with baselines), headless."};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("conisim ") + build_info().version);

  CommonOptions common;
  bool json_only = false;

  auto* version = app.add_subcommand("version", "Print the version, commit and the libraries linked (each exercised once)");
  version->add_flag("--json", json_only, "Machine-readable output");

  std::string run_scenario_path, run_out;
  bool print_config = false;
  auto* run = app.add_subcommand("run", "Simulate one scenario and write its HDF5 time series (layout: docs/output.md)");
  run->add_option("scenario", run_scenario_path,
                  "Scenario YAML, or an output .h5 file to re-run from its stored configuration "
                  "(default: the embedded scenarios/default.yaml)");
  run->add_option("--out,-o", run_out, "Output HDF5 file (default: <scenario name>.h5)")->type_name("FILE.h5");
  run->add_flag("--print-config", print_config, "Print the resolved configuration as YAML and exit");
  std::string replay_file, replay_trial;
  run->add_option("--replay", replay_file, "Re-run one trial of a campaign.h5 alone, with its full time series")->type_name("CAMPAIGN.h5");
  run->add_option("--trial", replay_trial, "With --replay: the trial's index or key");
  add_common(run, common);

  std::string world_scenario, world_out, world_dump;
  double world_resolution = 0.1;
  CommonOptions world_common;
  auto* world_cmd = app.add_subcommand("world", "Build a scenario's obstacle world and export it: OctoMap (.bt/.ot, "
                                                "viewable in octovis) and/or the primitives as YAML");
  world_cmd->add_option("scenario", world_scenario, "Scenario YAML (default: the embedded default)");
  world_cmd->add_option("--out,-o", world_out, "OctoMap file to write (.bt binary or .ot full)")->type_name("MAP.bt");
  world_cmd->add_option("--dump", world_dump, "Write the primitives as a loadable parameter set")->type_name("FILE.yaml");
  world_cmd->add_option("--resolution", world_resolution, "Voxel size of the OctoMap (m)")->check(CLI::PositiveNumber);
  add_common(world_cmd, world_common);

  std::string lidar_scenario, lidar_out, lidar_frame = "N", lidar_pattern_out;
  double lidar_time = 1.0, lidar_pattern_seconds = 1.0;
  bool lidar_binary = false;
  CommonOptions lidar_common;
  auto* lidar_cmd = app.add_subcommand("lidar", "Simulate a scenario up to a time and export the LiDAR frame then "
                                                "complete as PCD (for CloudCompare or pcl_viewer), or export the scan pattern");
  lidar_cmd->add_option("scenario", lidar_scenario, "Scenario YAML (default: the embedded default)");
  lidar_cmd->add_option("--time,-t", lidar_time, "Export the last frame completed by this time (s)");
  lidar_cmd->add_option("--out,-o", lidar_out, "PCD file to write")->type_name("FRAME.pcd");
  lidar_cmd->add_flag("--binary", lidar_binary, "Binary PCD instead of ASCII");
  lidar_cmd->add_option("--frame", lidar_frame, "N: the points the UAV stack sees (default); S: raw sensor frame; W: true hits");
  lidar_cmd->add_option("--pattern-out", lidar_pattern_out, "Write the scan pattern as a Livox CSV (time, azimuth, zenith)")
      ->type_name("FILE.csv");
  lidar_cmd->add_option("--pattern-seconds", lidar_pattern_seconds, "Seconds of pattern to write")->check(CLI::PositiveNumber);
  add_common(lidar_cmd, lidar_common);

  std::string cal_scenario, cal_out;
  double cal_onset = 1.5, cal_reverse = 0.5;
  CommonOptions cal_common;
  auto* calibrate = app.add_subcommand("calibrate", "CoNi-OA weight calibration: |r|, lambda_r, lambda_t against the "
                                                    "distance to a pillar as the LiDAR sees it, and suggested D_scal, w_max");
  calibrate->add_option("scenario", cal_scenario, "Scenario whose lidar, perception and planner sections to use");
  calibrate->add_option("--out,-o", cal_out, "Profile CSV (plot with scripts/plot_calibration.py)")->type_name("profile.csv");
  calibrate->add_option("--onset-m", cal_onset, "Distance to the surface where modulation should start (m)");
  calibrate->add_option("--reverse-m", cal_reverse, "Distance where the normal velocity should stop and reverse (m)");
  add_common(calibrate, cal_common);

  auto* campaign = app.add_subcommand("campaign", "Run (or resume) every trial of a campaign file (docs/campaign.md)");
  std::string campaign_file, campaign_out, campaign_shard = "1/1";
  int campaign_jobs = 1;
  campaign->add_option("file", campaign_file, "Campaign YAML (a `campaign:` section)")->required();
  campaign->add_option("--out", campaign_out, "Output directory: journal.tsv (resumable) and campaign.h5")->required();
  campaign->add_option("-j,--jobs", campaign_jobs, "Worker processes")->check(CLI::PositiveNumber);
  campaign->add_option("--shard", campaign_shard, "K/N: run the trials whose index % N == K - 1");
  std::string campaign_series;
  campaign->add_option("--time-series", campaign_series, "none | failures | all: trials whose full time series go into "
                                                         "campaign.h5 (default: the file's campaign.time_series, else none)")
      ->check(CLI::IsMember({"none", "failures", "all"}));
  auto* regress = app.add_subcommand("regress", "Check a campaign's success counts per planner against stored floors "
                                                "(exit 1 below a floor; tests/regression/README.md)");
  std::string regress_file, regress_floors;
  bool regress_write = false;
  int regress_slack = 2;
  regress->add_option("file", regress_file, "campaign.h5 of the regression campaign")->required();
  regress->add_option("--floors", regress_floors, "floors.yaml")->required();
  regress->add_flag("--write", regress_write, "Refresh: write floors = measured - slack from this campaign");
  regress->add_option("--slack", regress_slack, "With --write: successes a planner may lose before it fails")->check(CLI::NonNegativeNumber);
  auto* merge = app.add_subcommand("merge", "Join the campaign.h5 files of `campaign --shard K/N` runs into one");
  std::vector<std::string> merge_inputs;
  std::string merge_out;
  merge->add_option("shards", merge_inputs, "campaign.h5 files (or their directories)")->required();
  merge->add_option("--out", merge_out, "Merged campaign.h5")->required();
  auto* table = app.add_subcommand("table", "Success-rate table of a campaign.h5 (Wilson intervals, McNemar tests, the paper's values)");
  std::string table_file, table_format = "md";
  table->add_option("file", table_file, "campaign.h5 written by `conisim campaign`")->required();
  table->add_option("--format", table_format, "md | csv | json")->check(CLI::IsMember({"md", "csv", "json"}));
  PlanArgs plan_args;
  CommonOptions plan_common;
  auto* plan = app.add_subcommand("plan", "Plan one reference trajectory on recorded points (PCD or CSV x,y,z, in N) "
                                          "and write it as CSV t,px,py,pz,vx,vy,vz,qw,qx,qy,qz");
  plan->add_option("--scenario", plan_args.scenario, "Scenario whose `planner` section to use (default: embedded)");
  plan->add_option("--points", plan_args.points, "Point cloud in N: .pcd (ASCII/binary), .csv x,y,z, or a frame stored in "
                                                 "a `conisim run` .h5 file")->type_name("FILE");
  plan->add_option("--frame-time", plan_args.frame_time, "For .h5: the stored frame ending at or before this time (s); "
                                                         "default the last; --position defaults to its estimate");
  plan->add_option("--position", plan_args.position, "UAV position in N (m)")->type_name("x,y,z");
  plan->add_option("--goal", plan_args.goal, "Goal in N (m)")->type_name("x,y,z");
  plan->add_option("--velocity", plan_args.velocity, "UAV velocity in N (m/s), default 0,0,0")->type_name("x,y,z");
  plan->add_option("--a-imu", plan_args.a_imu, "UGV IMU specific force in N (m/s^2), default 0,0,g")->type_name("x,y,z");
  plan->add_option("--omega", plan_args.omega, "UGV body rate in N (rad/s), default 0,0,0")->type_name("x,y,z");
  plan->add_option("--method", plan_args.method, "coni_oa (default) | foa_pointmass | none");
  plan->add_option("--out,-o", plan_args.out, "Trajectory CSV to write")->type_name("traj.csv");
  add_common(plan, plan_common);

  std::string bench_target;
  int bench_repeats = 5;
  double bench_seconds = 10.0;
  bool bench_json = false;
  auto* bench = app.add_subcommand("bench", "Benchmarks users quote. Targets: physics, lidar, planner, gridmap, mpc, trial, campaign, scale");
  bench->add_option("target", bench_target, "What to measure")->required();
  bench->add_option("--repeats", bench_repeats, "Repetitions; the median is reported")->check(CLI::PositiveNumber);
  bench->add_option("--seconds", bench_seconds, "Simulated seconds per repetition")->check(CLI::PositiveNumber);
  bench->add_flag("--json", bench_json, "Machine-readable output");
  std::string bench_method = "coni_oa";
  bench->add_option("--method", bench_method, "Planner for `bench planner` (coni_oa, foa_pointmass, none, ego_planner, vo, avo)");
  std::vector<std::string> bench_set;
  bench->add_option("--set", bench_set, "Override for `bench mpc` and `bench trial`, key.path=value (repeatable), e.g. "
                                        "uav_controller.mpc.hessian=exact")->type_name("KEY=VALUE");
  std::string bench_campaign_file = "scenarios/table1.yaml", bench_shard = "1/100";
  std::vector<int> bench_jobs{1, 2};
  bench->add_option("--campaign", bench_campaign_file, "Campaign for `bench campaign` (default scenarios/table1.yaml)");
  bench->add_option("--shard", bench_shard, "Slice of it for `bench campaign` (default 1/100: trial 0 of each of Table I's 48 cells)");
  bench->add_option("--jobs-list", bench_jobs, "Worker counts for `bench campaign` (default 1,2)")->delimiter(',');

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  }

  try {
    if (*version) return cmd_version(json_only);
    if (*run) {
      if (replay_file.empty() != replay_trial.empty()) throw InputError("--replay and --trial go together");
      if (!replay_file.empty()) {
        // The trial's own scenario: the base and its overrides, then any --set given here.
        const ReplaySpec r = replay_spec(replay_file, replay_trial);
        std::cerr << "conisim run: replaying " << r.record.key << " (seed " << r.record.seed << "; recorded outcome "
                  << to_string(r.record.outcome) << ", minimum clearance " << r.record.metric("min_clearance_m") << " m)\n";
        CommonOptions replay = common;
        replay.overrides = r.overrides;
        replay.overrides.insert(replay.overrides.end(), common.overrides.begin(), common.overrides.end());
        return cmd_run(r.base.string(), run_out, print_config, replay);
      }
      return cmd_run(run_scenario_path, run_out, print_config, common);
    }
    if (*world_cmd) return cmd_world(world_scenario, world_out, world_dump, world_resolution, world_common);
    if (*lidar_cmd)
      return cmd_lidar(lidar_scenario, lidar_time, lidar_out, lidar_binary, lidar_frame, lidar_pattern_out,
                       lidar_pattern_seconds, lidar_common);
    if (*campaign) return cmd_campaign(campaign_file, campaign_out, campaign_jobs, campaign_shard, campaign_series);
    if (*regress) return cmd_regress(regress_file, regress_floors, regress_write, regress_slack);
    if (*merge) {
      const std::vector<std::filesystem::path> in(merge_inputs.begin(), merge_inputs.end());
      const MergeSummary m = merge_campaign_files(in, merge_out);
      std::cout << "{\"merged_shards\":" << m.shards << ",\"of\":" << m.of << ",\"trials\":" << m.trials
                << ",\"complete\":" << (m.complete ? "true" : "false") << ",\"output\":\"" << merge_out << "\"}\n";
      return 0;
    }
    if (*table) {
      const CampaignTable t = build_campaign_table(table_file);
      if (table_format == "csv") print_table_csv(t, std::cout);
      else if (table_format == "json") print_table_json(t, std::cout);
      else print_table_markdown(t, std::cout);
      return 0;
    }
    if (*plan) return cmd_plan(plan_args, plan_common);
    if (*calibrate) return cmd_calibrate(cal_scenario, cal_out, cal_onset, cal_reverse, cal_common);
    if (*bench) {
      if (bench_target == "physics") return bench_physics(bench_repeats, bench_seconds, bench_json, std::cout, std::cerr);
      if (bench_target == "lidar") return bench_lidar(bench_repeats, bench_json, std::cout, std::cerr);
      if (bench_target == "planner") return bench_planner(bench_method, bench_repeats, bench_json, std::cout, std::cerr);
      if (bench_target == "gridmap") return bench_gridmap(bench_repeats, bench_json, std::cout, std::cerr);
      if (bench_target == "mpc") return bench_mpc(bench_set, bench_json, std::cout, std::cerr);
      if (bench_target == "trial") return bench_trial(bench_repeats, bench_set, bench_json, std::cout, std::cerr);
      if (bench_target == "scale") return bench_scale(bench_json, std::cout, std::cerr);
      if (bench_target == "campaign")
        return bench_campaign(bench_campaign_file, bench_shard, bench_jobs, bench_json, std::cout, std::cerr);
      std::cerr << "error: unknown bench target '" << bench_target
                << "' (expected one of: physics, lidar, planner, gridmap, mpc, trial, campaign, scale)\n";
      return kExitBadInput;
    }
  } catch (const ConfigError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << "\n";
    return 1;
  } catch (...) {  // a library's own exception type (HDF5's is no std::exception)
    std::cerr << "internal error: an exception of a third-party type\n";
    return 1;
  }
  return kExitBadInput;
}

}  // namespace conisim
