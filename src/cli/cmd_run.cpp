// `conisim run`: simulate one scenario (or replay one trial of a campaign) into an HDF5 file.
#include "conisim/campaign/campaign.hpp"
#include "conisim/sim/run.hpp"
#include "subcommands.hpp"

namespace conisim::cli {
namespace {
namespace fs = std::filesystem;

struct RunArgs {
  std::string scenario, out, replay_file, replay_trial, mcap;
  bool print_config = false;
  CommonOptions common;
};

/// `text`: the scenario itself (a campaign's snapshot), named by `scenario_path`; null: read the path.
int cmd_run(const std::string& scenario_path, const std::string& out, const std::string& mcap, bool print_config,
            CommonOptions o, std::vector<fs::path> inputs, CliContext& ctx, const std::string* text = nullptr) {
  inputs.emplace_back(scenario_path);
  // A recording shows every frame the UAV planned on, so the run stores every one.
  if (!mcap.empty()) o.overrides.push_back("sim.record_lidar_every=1");
  const LoadedScenario loaded = text ? load_text(*text, scenario_path, o) : load_any(scenario_path, o);
  if (print_config) {
    ctx.out << loaded.resolved_yaml;
    return kExitOk;
  }
  // The default name comes from the scenario file: it may only name a file in the working directory.
  if (out.empty()) io::check_file_name(loaded.scenario.name, "scenario name (the default --out <name>.h5)");
  const fs::path out_path = out.empty() ? fs::path(loaded.scenario.name + ".h5") : fs::path(out);
  check_out(out_path, scenario_inputs(loaded, inputs));
  if (!mcap.empty()) {
    if (fs::path(mcap).extension() != ".mcap") throw InputError("--mcap: an MCAP file's name ends in .mcap");
    check_out(mcap, scenario_inputs(loaded, inputs), "--mcap");
    if (fs::weakly_canonical(mcap) == fs::weakly_canonical(out_path))
      throw InputError("--mcap and --out name one file");
  }
  ctx.log << "conisim run: scenario '" << loaded.scenario.name << "' (" << loaded.sources.front() << "), "
          << loaded.scenario.sim.duration_s << " s simulated, seed " << loaded.scenario.sim.seed << "\n";
  const RunSummary s = run_scenario(loaded.scenario, loaded.resolved_yaml, out_path);
  // A method that failed is said so, whatever the outcome (docs/extending.md, "A method that fails").
  const TrialMetrics& m = s.metrics;
  if (m.planner_failed || m.planner_invalid_input || m.controller_failed || m.planner_late)
    ctx.log << "conisim run: warning: the method failed in this trial: " << m.planner_failed << " of "
            << m.planner_calls << " plans failed, " << m.planner_invalid_input << " refused their input, "
            << m.planner_late << " were late; " << m.controller_failed
            << " control ticks had no command (planner.on_failure: " << to_string(loaded.scenario.planner.on_failure)
            << ")\n";
  if (!mcap.empty()) {
    const RunMcapSummary m = export_run_file(out_path, mcap, McapCompression::zstd, nullptr);
    ctx.log << "conisim run: wrote " << mcap << " (" << m.bytes << " bytes, " << m.statistics.message_count
            << " messages, " << m.lidar_frames_exported << " LiDAR frames)\n";
  }
  if (o.json) {
    io::JsonWriter w(ctx.out, kSummaryNumbers);
    w.begin_object().field("outcome", to_string(s.outcome)).field("message", s.message);
    w.field("outcome_time_s", s.outcome_time_s).field("sim_time_s", s.sim_time_s).field("wall_time_s", s.wall_time_s);
    w.field("real_time_factor", s.real_time_factor).field("min_clearance_m", s.min_clearance_m);
    w.field("obstacles", s.obstacles)
        .field("lidar_frames", s.lidar_frames)
        .field("samples", s.samples)
        .field("seed", s.seed);
    w.field("output", s.output).key("metrics").begin_object();
    for (const auto& [name, value] : metric_values(s.metrics)) w.field(name, value);
    w.end_object().end_object();
    ctx.out << "\n";
  } else {
    ctx.out << "outcome: " << to_string(s.outcome) << " (" << s.message << ") at t = " << s.outcome_time_s << " s\n"
            << "simulated " << s.sim_time_s << " s in " << s.wall_time_s << " s wall (" << s.real_time_factor
            << "x real time), " << s.samples << " samples\n"
            << "world: " << s.obstacles << " obstacles; minimum clearance " << s.min_clearance_m
            << " m at t = " << s.min_clearance_time_s << " s; " << s.lidar_frames << " LiDAR frames\n"
            << "output: " << s.output << "\n";
  }
  return kExitOk;
}

int run_or_replay(const RunArgs& a, CliContext& ctx) {
  if (a.replay_file.empty() != a.replay_trial.empty()) throw InputError("--replay and --trial go together");
  if (a.replay_file.empty()) return cmd_run(a.scenario, a.out, a.mcap, a.print_config, a.common, {}, ctx);
  // The trial's own scenario: the base and its overrides, then any --set given here.
  const ReplaySpec r = replay_spec(a.replay_file, a.replay_trial);
  ctx.log << "conisim run: replaying " << r.record.key << " (seed " << r.record.seed << "; recorded outcome "
          << to_string(r.record.outcome) << ", minimum clearance " << r.record.metric("min_clearance_m") << " m)\n";
  CommonOptions replay = a.common;
  replay.overrides = r.overrides;
  replay.overrides.insert(replay.overrides.end(), a.common.overrides.begin(), a.common.overrides.end());
  return cmd_run(r.base.string(), a.out, a.mcap, a.print_config, replay, {a.replay_file}, ctx,
                 r.base_yaml.empty() ? nullptr : &r.base_yaml);
}

}  // namespace

void add_run_command(CLI::App& app, CliContext& ctx) {
  RunArgs& a = ctx.hold<RunArgs>();
  auto* run =
      app.add_subcommand("run", "Simulate one scenario and write its HDF5 time series (layout: docs/output.md)");
  run->add_option("scenario", a.scenario,
                  "Scenario YAML, or an output .h5 file to re-run from its stored configuration "
                  "(default: the embedded scenarios/default.yaml)");
  run->add_option("--out,-o", a.out, "Output HDF5 file (default: <scenario name>.h5)")->type_name("FILE.h5");
  run->add_option("--mcap", a.mcap,
                  "Also write the run as an MCAP recording of ROS 2 messages (docs/visualisation.md); the run then "
                  "stores every LiDAR frame (sim.record_lidar_every=1)")
      ->type_name("FILE.mcap");
  run->add_flag("--print-config", a.print_config, "Print the resolved configuration as YAML and exit");
  run->add_option("--replay", a.replay_file, "Re-run one trial of a campaign.h5 alone, with its full time series")
      ->type_name("CAMPAIGN.h5");
  run->add_option("--trial", a.replay_trial, "With --replay: the trial's index or key");
  add_common(run, a.common);
  run->callback([&ctx, &a] { ctx.exit_status = run_or_replay(a, ctx); });
}

}  // namespace conisim::cli
