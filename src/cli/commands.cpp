#include "conisim/cli/commands.hpp"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "conisim/config/loader.hpp"
#include "conisim/deps/libraries.hpp"
#include "conisim/io/build_info.hpp"
#include "conisim/io/h5.hpp"
#include "conisim/sim/run.hpp"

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

int not_yet(const std::string& what, const std::string& issue_topic) {
  std::cerr << "conisim " << what << ": not available in this version; it arrives with " << issue_topic
            << ". Nothing was run.\n";
  return kExitBadInput;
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

int cmd_run(const std::string& scenario_path, const std::string& out, bool print_config, const CommonOptions& o) {
  const LoadedScenario loaded = load_any(scenario_path, o);
  if (print_config) {
    std::cout << loaded.resolved_yaml;
    return 0;
  }
  const fs::path out_path = out.empty() ? fs::path(loaded.scenario.name + ".h5") : fs::path(out);
  if (out_path.has_parent_path() && !fs::is_directory(out_path.parent_path())) {
    std::cerr << "error: output directory " << out_path.parent_path().string() << " does not exist\n";
    return kExitBadInput;
  }
  std::cerr << "conisim run: scenario '" << loaded.scenario.name << "' (" << loaded.sources.front() << "), "
            << loaded.scenario.sim.duration_s << " s simulated, seed " << loaded.scenario.sim.seed << "\n";
  const RunSummary s = run_scenario(loaded.scenario, loaded.resolved_yaml, out_path);
  if (o.json) {
    std::cout << "{\"outcome\":\"" << to_string(s.outcome) << "\",\"message\":\"" << json_escape(s.message)
              << "\",\"outcome_time_s\":" << json_number(s.outcome_time_s) << ",\"sim_time_s\":" << json_number(s.sim_time_s)
              << ",\"wall_time_s\":" << json_number(s.wall_time_s) << ",\"real_time_factor\":"
              << json_number(s.real_time_factor) << ",\"samples\":" << s.samples << ",\"seed\":" << s.seed
              << ",\"output\":\"" << json_escape(s.output) << "\"}\n";
  } else {
    std::cout << "outcome: " << to_string(s.outcome) << " (" << s.message << ") at t = " << s.outcome_time_s << " s\n"
              << "simulated " << s.sim_time_s << " s in " << s.wall_time_s << " s wall (" << s.real_time_factor
              << "x real time), " << s.samples << " samples\n"
              << "output: " << s.output << "\n";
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
  add_common(run, common);

  auto* campaign = app.add_subcommand("campaign", "Monte-Carlo campaign from a YAML file [not available yet: "
                                                  "arrives with the Monte-Carlo campaign issue; exits 2]");
  campaign->allow_extras();
  auto* table = app.add_subcommand("table", "Success-rate table of a campaign file [not available yet: arrives with "
                                            "the Monte-Carlo campaign issue; exits 2]");
  table->allow_extras();
  auto* plan = app.add_subcommand("plan", "Plan one reference trajectory on recorded points [not available yet: "
                                          "arrives with the CoNi-OA planner issue; exits 2]");
  plan->allow_extras();

  std::string bench_target;
  int bench_repeats = 5;
  double bench_seconds = 10.0;
  bool bench_json = false;
  auto* bench = app.add_subcommand("bench", "Benchmarks users quote. Targets: physics (now); lidar, planner, mpc, "
                                            "trial arrive with their issues and exit 2 until then");
  bench->add_option("target", bench_target, "What to measure")->required();
  bench->add_option("--repeats", bench_repeats, "Repetitions; the median is reported")->check(CLI::PositiveNumber);
  bench->add_option("--seconds", bench_seconds, "Simulated seconds per repetition")->check(CLI::PositiveNumber);
  bench->add_flag("--json", bench_json, "Machine-readable output");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  }

  try {
    if (*version) return cmd_version(json_only);
    if (*run) return cmd_run(run_scenario_path, run_out, print_config, common);
    if (*campaign) return not_yet("campaign", "the Monte-Carlo campaign issue");
    if (*table) return not_yet("table", "the Monte-Carlo campaign issue");
    if (*plan) return not_yet("plan", "the CoNi-OA planner issue");
    if (*bench) {
      if (bench_target == "physics") return bench_physics(bench_repeats, bench_seconds, bench_json, std::cout, std::cerr);
      if (bench_target == "lidar") return bench_lidar(bench_repeats, bench_json, std::cout, std::cerr);
      if (bench_target == "planner") return not_yet("bench planner", "the CoNi-OA planner issue");
      if (bench_target == "mpc") return not_yet("bench mpc", "the CoNi-MPC issue");
      if (bench_target == "trial") return not_yet("bench trial", "the closed-loop issue");
      std::cerr << "error: unknown bench target '" << bench_target << "' (expected one of: physics, lidar, planner, mpc, trial)\n";
      return kExitBadInput;
    }
  } catch (const ConfigError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << "\n";
    return 1;
  }
  return kExitBadInput;
}

}  // namespace conisim
