#pragma once
// What the `conisim` subcommands share: exit statuses, the options of the simulation-type
// commands, loading a scenario from YAML or a run's .h5, output checks and the JSON number
// formats the existing output is written in. Private to src/cli.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "conisim/config/loader.hpp"
#include "conisim/io/json.hpp"
#include "conisim/io/output_file.hpp"

namespace conisim::cli {

// Exit statuses (include/conisim/cli/commands.hpp): 0 done, 1 internal error or a broken limit, 2 bad input.
constexpr int kExitOk = 0;
constexpr int kExitFailed = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitInterrupted = 130;  // a campaign stopped by SIGINT/SIGTERM, resumable

// JSON numbers as the commands have always printed them: 10 significant digits for the
// per-command summaries (run, world, lidar, plan, calibrate); an ostream's default 6 for the
// benchmarks and for campaign/merge, which streamed their doubles unformatted. Scripts parse these
// lines, so the digits stay as they were.
constexpr io::JsonNumberFormat kSummaryNumbers{10};
constexpr io::JsonNumberFormat kStreamNumbers{6};

/// The state of one `conisim` invocation: the output streams, the argument storage each
/// subcommand binds its options to, and the exit status its callback leaves.
class CliContext {
 public:
  CliContext(std::ostream& out, std::ostream& log) : out(out), log(log) {}

  /// A default-constructed T owned by this context for the whole parse and callback: the
  /// storage CLI11 writes a subcommand's options into (its address stays fixed).
  template <class T> T& hold() {
    auto h = std::make_unique<Held<T>>();
    T& v = h->value;
    held_.push_back(std::move(h));
    return v;
  }

  std::ostream& out;                // results (JSON or text)
  std::ostream& log;                // progress and diagnostics
  int exit_status = kExitBadInput;  // set by the callback of the subcommand that ran

 private:
  struct HeldBase {
    virtual ~HeldBase() = default;
  };
  template <class T> struct Held : HeldBase { T value{}; };
  std::vector<std::unique_ptr<HeldBase>> held_;
};

/// Options every simulation-type subcommand shares.
struct CommonOptions {
  std::vector<std::string> overrides;
  bool json = false;
  std::string configs_dir;
};

/// --set, --json, --configs on `cmd`.
void add_common(CLI::App* cmd, CommonOptions& o);

/// A scenario YAML, a run's .h5 (re-run from its stored configuration) or, for an empty path,
/// the embedded default, with the overrides of `o`.
LoadedScenario load_any(const std::string& path, const CommonOptions& o);
/// A scenario from text (a campaign's configuration snapshot), with the options' overrides.
LoadedScenario load_text(const std::string& text, const std::string& name, const CommonOptions& o);

/// The files a command read for `loaded` (its YAML files, the OctoMap and scan-pattern files it
/// names) and `extra` (the scenario argument itself, a replayed campaign.h5): what no output may be.
std::vector<std::filesystem::path> scenario_inputs(const LoadedScenario& loaded,
                                                   std::vector<std::filesystem::path> extra);

/// io::check_output_file: `out` is a regular file or a new name in a writable directory, and none
/// of `inputs` (InputError, exit 2, before any work).
void check_out(const std::filesystem::path& out, const std::vector<std::filesystem::path>& inputs,
               const std::string& option = "--out");

using io::write_file_atomically;

}  // namespace conisim::cli
