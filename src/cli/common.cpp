#include "common.hpp"

#include <fstream>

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

void check_out_dir(const fs::path& out) {
  if (out.has_parent_path() && !fs::is_directory(out.parent_path()))
    throw InputError("output directory " + out.parent_path().string() + " does not exist");
}

void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  check_out_dir(path);
  std::ofstream f(path + ".tmp");
  write(f);
  f.close();
  if (!f) throw InputError("cannot write " + path);
  fs::rename(path + ".tmp", path);
}

}  // namespace conisim::cli
