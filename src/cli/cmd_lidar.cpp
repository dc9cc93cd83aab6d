// `conisim lidar`: simulate up to a time and export the LiDAR frame then complete (PCD), or the scan pattern (CSV).
#include "conisim/io/pointcloud.hpp"
#include "conisim/sim/simulation.hpp"
#include "subcommands.hpp"

namespace conisim::cli {
namespace {
namespace fs = std::filesystem;

struct LidarArgs {
  std::string scenario, out, frame = "N", pattern_out;
  double time_s = 1.0, pattern_seconds = 1.0;
  bool binary = false;
  CommonOptions common;
};

int cmd_lidar(const LidarArgs& a, CliContext& ctx) {
  const std::string& out = a.out;
  const std::string& frame_name = a.frame;
  const std::string& pattern_out = a.pattern_out;
  const double time = a.time_s;
  LoadedScenario loaded = load_any(a.scenario, a.common);
  Scenario& sc = loaded.scenario;
  const auto inputs = scenario_inputs(loaded, {a.scenario});
  if (!out.empty()) check_out(out, inputs);
  if (!pattern_out.empty()) check_out(pattern_out, inputs, "--pattern-out");
  if (!out.empty() && !pattern_out.empty() && fs::weakly_canonical(out) == fs::weakly_canonical(pattern_out))
    throw InputError("--out and --pattern-out name the same file " + out);
  if (!pattern_out.empty()) {
    const ScanPattern pattern = ScanPattern::build(sc.lidar.pattern);
    const auto n = static_cast<std::int64_t>(a.pattern_seconds * pattern.rate_hz());
    write_file_atomically(pattern_out, [&](std::ostream& f) {
      f << "Time/s,Azimuth/deg,Zenith/deg\n";
      f.precision(9);
      for (std::int64_t i = 0; i < n; ++i)
        f << static_cast<double>(i) / pattern.rate_hz() << "," << pattern.azimuth_deg(i) << ","
          << 90.0 - pattern.elevation_deg(i) << "\n";
    });
    ctx.log << "conisim lidar: " << n << " pattern rays written to " << pattern_out << "\n";
    if (out.empty()) return kExitOk;
  }
  if (out.empty()) throw InputError("give --out FRAME.pcd (and/or --pattern-out FILE.csv)");
  if (!sc.lidar.enabled) throw InputError("lidar.enabled is false in this scenario");
  if (frame_name != "N" && frame_name != "S" && frame_name != "W")
    throw InputError("--frame must be N (what the UAV stack sees), S (raw sensor frame) or W (true hits)");
  const double period = 1.0 / sc.lidar.frame_rate_hz;
  if (time < period) throw InputError("--time must be at least one frame period (" + format_number(period) + " s)");
  sc.sim.duration_s = std::max(sc.sim.duration_s, time + 2.0 / sc.sim.control_rate_hz);
  sc.lidar.record_truth = sc.lidar.record_truth || frame_name == "W";
  Simulation sim(sc);
  const auto target = static_cast<std::int64_t>(std::floor(time / period + 1e-9));
  while (!sim.ended() &&
         (sim.plant().lidar()->frames_completed() < target || sim.stack().observation().frame_seq < target))
    sim.advance();
  if (sim.stack().observation().frame_seq < target)
    throw InputError("the run ended (" + sim.outcome_message() + ") before t = " + format_number(time) + " s");
  const LidarScan& f = sim.plant().lidar()->last_scan();
  std::vector<Eigen::Vector3f> pts;
  if (frame_name == "N") pts = sim.stack().observation().points_N;
  if (frame_name == "S") pts = f.points_S;
  if (frame_name == "W")
    for (const auto& p : sim.plant().lidar()->last_truth().hit_W) pts.push_back(p.cast<float>());
  io::write_pcd(out, pts, a.binary);
  if (a.common.json) {
    io::JsonWriter w(ctx.out, kSummaryNumbers);
    w.begin_object().field("frame_start_s", f.t_start).field("frame_end_s", f.t_end).field("rays", f.rays);
    w.field("returns", f.points_S.size()).field("points", pts.size()).field("frame", frame_name).field("output", out);
    w.end_object();
    ctx.out << "\n";
  } else {
    ctx.out << "frame [" << f.t_start << ", " << f.t_end << ") s: " << f.rays << " rays, " << f.points_S.size()
            << " returns; wrote " << pts.size() << " points in " << frame_name << " to " << out << "\n";
  }
  return kExitOk;
}

}  // namespace

void add_lidar_command(CLI::App& app, CliContext& ctx) {
  LidarArgs& a = ctx.hold<LidarArgs>();
  auto* cmd = app.add_subcommand("lidar",
                                 "Simulate a scenario up to a time and export the LiDAR frame then "
                                 "complete as PCD (for CloudCompare or pcl_viewer), or export the scan pattern");
  cmd->add_option("scenario", a.scenario, "Scenario YAML (default: the embedded default)");
  cmd->add_option("--time,-t", a.time_s, "Export the last frame completed by this time (s)");
  cmd->add_option("--out,-o", a.out, "PCD file to write")->type_name("FRAME.pcd");
  cmd->add_flag("--binary", a.binary, "Binary PCD instead of ASCII");
  cmd->add_option("--frame", a.frame, "N: the points the UAV stack sees (default); S: raw sensor frame; W: true hits");
  cmd->add_option("--pattern-out", a.pattern_out, "Write the scan pattern as a Livox CSV (time, azimuth, zenith)")
      ->type_name("FILE.csv");
  cmd->add_option("--pattern-seconds", a.pattern_seconds, "Seconds of pattern to write")->check(CLI::PositiveNumber);
  add_common(cmd, a.common);
  cmd->callback([&ctx, &a] { ctx.exit_status = cmd_lidar(a, ctx); });
}

}  // namespace conisim::cli
