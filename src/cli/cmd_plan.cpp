// `conisim plan`: one reference trajectory on recorded points (PCD, CSV or a run's stored frame), as CSV.
#include <charconv>
#include <chrono>
#include <sstream>

#include "conisim/io/h5.hpp"
#include "conisim/io/pointcloud.hpp"
#include "conisim/planning/factory.hpp"
#include "subcommands.hpp"

namespace conisim::cli {
namespace {
namespace fs = std::filesystem;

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
  CommonOptions common;
};

/// A stored LiDAR frame of a `conisim run` file, and the position estimate it was placed with.
std::vector<Eigen::Vector3f> read_run_frame(const std::string& file, double t, Eigen::Vector3d* p_NB_N,
                                            double* t_frame) {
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
    out.emplace_back(static_cast<float>(pts[3 * i]), static_cast<float>(pts[3 * i + 1]),
                     static_cast<float>(pts[3 * i + 2]));
  return out;
}

int cmd_plan(const PlanArgs& a, CliContext& ctx) {
  const CommonOptions& o = a.common;
  LoadedScenario loaded = load_any(a.scenario, o);
  PlannerConfig cfg = loaded.scenario.planner;
  if (!a.method.empty()) {
    if (!planner_registry().find(a.method)) {
      std::string names;
      for (const auto& n : planner_registry().names()) names += (names.empty() ? "" : ", ") + n;
      throw InputError("--method: unknown planner '" + a.method + "' (expected one of: " + names + ")");
    }
    cfg.type = a.method;
  }
  const fs::path pts(a.points);
  const bool from_run = pts.extension() == ".h5";
  if (a.points.empty() || (a.position.empty() && !from_run) || a.goal.empty() || a.out.empty())
    throw InputError("plan needs --points FILE, --position x,y,z (optional for .h5), --goal x,y,z and --out traj.csv");
  check_out(a.out, scenario_inputs(loaded, {a.scenario, pts}));
  Observation obs;
  if (pts.extension() == ".pcd")
    obs.points_N = io::read_pcd(pts);
  else if (pts.extension() == ".csv" || pts.extension() == ".txt")
    obs.points_N = io::read_xyz_csv(pts);
  else if (from_run) {
    double t_frame = 0.0;
    obs.points_N = read_run_frame(a.points, a.frame_time, &obs.x_hat.p_NB_N, &t_frame);
    ctx.log << "conisim plan: frame ending at " << t_frame << " s of " << a.points << "\n";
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
  write_file_atomically(a.out, [&](std::ostream& f) {
    f << "t,px,py,pz,vx,vy,vz,qw,qx,qy,qz\n";
    f.precision(10);
    for (const auto& rp : traj.points)
      f << rp.t_s << "," << rp.p_NB_N.x() << "," << rp.p_NB_N.y() << "," << rp.p_NB_N.z() << "," << rp.v_NB_N.x() << ","
        << rp.v_NB_N.y() << "," << rp.v_NB_N.z() << "," << rp.q_NB.w() << "," << rp.q_NB.x() << "," << rp.q_NB.y()
        << "," << rp.q_NB.z() << "\n";
  });
  if (o.json) {
    io::JsonWriter w(ctx.out, kSummaryNumbers);
    w.begin_object().field("method", planner->name()).field("status", to_string(summary.status));
    w.field("points", obs.points_N.size())
        .field("steps", traj.points.size())
        .field("compute_us", us)
        .field("output", a.out);
    w.end_object();
    ctx.out << "\n";
  } else {
    ctx.out << planner->name() << ": " << to_string(summary.status)
            << (summary.message.empty() ? "" : " (" + summary.message + ")") << ", " << obs.points_N.size()
            << " points, " << traj.points.size() << " steps in " << us << " us; wrote " << a.out << "\n";
  }
  return kExitOk;
}

}  // namespace

void add_plan_command(CLI::App& app, CliContext& ctx) {
  PlanArgs& a = ctx.hold<PlanArgs>();
  auto* plan = app.add_subcommand("plan",
                                  "Plan one reference trajectory on recorded points (PCD or CSV x,y,z, in N) "
                                  "and write it as CSV t,px,py,pz,vx,vy,vz,qw,qx,qy,qz");
  plan->add_option("--scenario", a.scenario, "Scenario whose `planner` section to use (default: embedded)");
  plan->add_option("--points", a.points,
                   "Point cloud in N: .pcd (ASCII/binary), .csv x,y,z, or a frame stored in "
                   "a `conisim run` .h5 file")
      ->type_name("FILE");
  plan->add_option("--frame-time", a.frame_time,
                   "For .h5: the stored frame ending at or before this time (s); "
                   "default the last; --position defaults to its estimate");
  plan->add_option("--position", a.position, "UAV position in N (m)")->type_name("x,y,z");
  plan->add_option("--goal", a.goal, "Goal in N (m)")->type_name("x,y,z");
  plan->add_option("--velocity", a.velocity, "UAV velocity in N (m/s), default 0,0,0")->type_name("x,y,z");
  plan->add_option("--a-imu", a.a_imu, "UGV IMU specific force in N (m/s^2), default 0,0,g")->type_name("x,y,z");
  plan->add_option("--omega", a.omega, "UGV body rate in N (rad/s), default 0,0,0")->type_name("x,y,z");
  plan->add_option("--method", a.method, "coni_oa (default) | foa_pointmass | none");
  plan->add_option("--out,-o", a.out, "Trajectory CSV to write")->type_name("traj.csv");
  add_common(plan, a.common);
  plan->callback([&ctx, &a] { ctx.exit_status = cmd_plan(a, ctx); });
}

}  // namespace conisim::cli
