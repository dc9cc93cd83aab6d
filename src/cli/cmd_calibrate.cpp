// `conisim calibrate`: the CoNi-OA weight calibration profile (planning/coni_oa_calibration.hpp)
// with the scenario's LiDAR and perception looking at one pillar; writes the CSV and prints the suggestion.
#include "conisim/perception/frame_assembly.hpp"
#include "conisim/planning/coni_oa_calibration.hpp"
#include "conisim/sensors/lidar.hpp"
#include "conisim/world/world.hpp"
#include "subcommands.hpp"

namespace conisim::cli {
namespace {

struct CalibrateArgs {
  std::string scenario, out;
  ConiOaCalibrationOptions options;
  CommonOptions common;
};

int cmd_calibrate(const CalibrateArgs& a, CliContext& ctx) {
  const ConiOaCalibrationOptions& co = a.options;
  LoadedScenario loaded = load_any(a.scenario, a.common);
  Scenario sc = loaded.scenario;
  if (!(co.onset_m > co.reverse_m && co.reverse_m > 0.0)) throw InputError("--onset-m must exceed --reverse-m > 0");
  if (!a.out.empty()) check_out(a.out, scenario_inputs(loaded, {a.scenario}));
  // One pillar at the origin of W (= N: a standing UGV there), no range or angular noise.
  sc.world = WorldParams{};
  sc.world.source = WorldSource::primitives;
  sc.world.primitives.cylinders = {{0.0, 0.0, 0.0, 3.0, co.pillar_radius_m}};
  sc.lidar.range_noise_sigma_m = 0.0;
  sc.lidar.angular_noise_sigma_deg = 0.0;
  Rng map_rng(sc.sim.seed, "map");
  const World world = build_world(sc.world, map_rng);
  auto pattern = std::make_shared<const ScanPattern>(ScanPattern::build(sc.lidar.pattern));
  const auto tracer = make_ray_tracer(world, sc.lidar.backend, sc.lidar.grid_cell_m);
  auto frame_at = [&](const Eigen::Vector3d& p_NB_N) {
    LidarSensor lidar(sc.lidar, pattern, *tracer, Rng(1, "calibration"));
    Pose pose;  // UAV level, x towards the pillar
    pose.p = p_NB_N + sc.lidar.T_BS().translation();
    lidar.cast(0.0, 1.0 / sc.lidar.frame_rate_hz, pose, pose);
    FrameAssembler assembler(sc.perception, sc.lidar.T_BS(), Eigen::Vector3d::Constant(-1e3),
                             Eigen::Vector3d::Constant(-1e3));
    RelativeState x;
    x.p_NB_N = p_NB_N;
    assembler.push_estimate(0.0, x);
    std::vector<Eigen::Vector3f> pts;
    assembler.assemble(lidar.last_scan(), &pts);
    return pts;
  };
  const ConiOaParams& p = sc.planner.params<ConiOaParams>("coni_oa");
  const ConiOaCalibration cal = calibrate_coni_oa(p, co, frame_at);
  const double d_scal = cal.suggested_d_scal_m, w_max = cal.suggested_w_max;
  if (!a.out.empty()) {
    write_file_atomically(a.out, [&](std::ostream& f) {
      f << "# conisim calibrate: pillar r = " << co.pillar_radius_m << " m; current d_scal_m = " << p.d_scal_m
        << ", w_max = " << p.w_max << "; suggested d_scal_m = " << d_scal << ", w_max = " << w_max << " for onset "
        << co.onset_m << " m, reversal " << co.reverse_m << " m\n";
      f << "distance_m,points,S,r_norm,lambda_r,lambda_t\n";
      for (const ConiOaCalibrationRow& r : cal.rows)
        f << r.distance_m << "," << r.points << "," << r.S << "," << r.r_norm << "," << r.lambda_r << "," << r.lambda_t
          << "\n";
    });
  }
  const double points_at_1m = cal.nearest(1.0).points;
  if (a.common.json) {
    io::JsonWriter w(ctx.out, kSummaryNumbers);
    w.begin_object().field("suggested_d_scal_m", d_scal).field("suggested_w_max", w_max).field("onset_m", co.onset_m);
    w.field("reverse_m", co.reverse_m).field("points_at_1m", points_at_1m).field("output", a.out).end_object();
    ctx.out << "\n";
  } else {
    ctx.out << "suggested planner.coni_oa.d_scal_m = " << d_scal << ", w_max = " << w_max << " (onset " << co.onset_m
            << " m, reversal " << co.reverse_m << " m; " << points_at_1m << " points at 1 m)\n";
  }
  return kExitOk;
}

}  // namespace

void add_calibrate_command(CLI::App& app, CliContext& ctx) {
  CalibrateArgs& a = ctx.hold<CalibrateArgs>();
  auto* cmd = app.add_subcommand("calibrate",
                                 "CoNi-OA weight calibration: |r|, lambda_r, lambda_t against the "
                                 "distance to a pillar as the LiDAR sees it, and suggested D_scal, w_max");
  cmd->add_option("scenario", a.scenario, "Scenario whose lidar, perception and planner sections to use");
  cmd->add_option("--out,-o", a.out, "Profile CSV (plot with scripts/plot_calibration.py)")->type_name("profile.csv");
  cmd->add_option("--onset-m", a.options.onset_m, "Distance to the surface where modulation should start (m)");
  cmd->add_option("--reverse-m", a.options.reverse_m, "Distance where the normal velocity should stop and reverse (m)");
  add_common(cmd, a.common);
  cmd->callback([&ctx, &a] { ctx.exit_status = cmd_calibrate(a, ctx); });
}

}  // namespace conisim::cli
