#include "common.hpp"

#include "conisim/io/h5.hpp"

namespace conisim::cli {
namespace fs = std::filesystem;

void add_common(CLI::App* cmd, CommonOptions& o) {
  cmd->add_option("--set", o.overrides, "Override a configuration value: key.path=value (repeatable)")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
  cmd->add_flag("--json", o.json, "Print a machine-readable summary on stdout (logs stay on stderr)");
  cmd->add_option("--configs", o.configs_dir, "Directory searched first for `include:` parameter sets")
      ->type_name("DIR");
}

namespace {
LoadOptions load_options(const CommonOptions& o) {
  LoadOptions opts;
  opts.overrides = o.overrides;
  if (!o.configs_dir.empty()) opts.configs_dir = o.configs_dir;
  return opts;
}
}  // namespace

LoadedScenario load_text(const std::string& text, const std::string& name, const CommonOptions& o) {
  return load_scenario_text(text, name, load_options(o));
}

LoadedScenario load_any(const std::string& path, const CommonOptions& o) {
  const LoadOptions opts = load_options(o);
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

std::vector<fs::path> scenario_inputs(const LoadedScenario& loaded, std::vector<fs::path> extra) {
  for (const auto& s : loaded.sources) extra.emplace_back(s);
  if (!loaded.scenario.world.octomap_file.empty()) extra.emplace_back(loaded.scenario.world.octomap_file);
  if (!loaded.scenario.lidar.pattern.csv_file.empty()) extra.emplace_back(loaded.scenario.lidar.pattern.csv_file);
  return extra;
}

void check_out(const fs::path& out, const std::vector<fs::path>& inputs, const std::string& option) {
  io::check_output_file(out, inputs, option);
}

}  // namespace conisim::cli
