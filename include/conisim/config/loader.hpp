#pragma once
// Loading a scenario: YAML files (with `include:` of parameter sets from configs/), then
// `--set key.path=value` overrides, parsed into a Scenario with every key checked.
#include <filesystem>
#include <string>
#include <vector>

#include "conisim/core/error.hpp"
#include "conisim/config/scenario.hpp"

namespace conisim {

struct LoadOptions {
  /// Directory searched first for `include: [name]` parameter sets; empty = search
  /// <scenario dir>/../configs, <scenario dir>/configs, then the copies embedded in the binary.
  std::filesystem::path configs_dir;
  /// Overrides "key.path=value" in order; value is YAML (a scalar, or a flow list like [1, 2, 3]).
  std::vector<std::string> overrides;
};

struct LoadedScenario {
  Scenario scenario;
  std::string resolved_yaml;         // every key with its value: a self-contained scenario
  std::vector<std::string> sources;  // files read, in order
};

/// Loads a scenario file. Throws ConfigError (file, line, column, key, what was expected).
LoadedScenario load_scenario(const std::filesystem::path& file, const LoadOptions& options = {});
/// Loads a scenario from text; `name` is used in messages and as the base for relative includes.
LoadedScenario load_scenario_text(const std::string& text, const std::string& name, const LoadOptions& options = {});
/// The embedded default scenario (scenarios/default.yaml as built into the binary).
LoadedScenario load_default_scenario(const LoadOptions& options = {});

/// Resolved configuration as YAML, every field present; loading it back gives the same Scenario.
std::string dump_yaml(const Scenario& scenario);

/// Files built into the binary: "configs/uav.yaml", "scenarios/default.yaml", ...
const std::vector<std::pair<std::string, std::string>>& embedded_files();

}  // namespace conisim
