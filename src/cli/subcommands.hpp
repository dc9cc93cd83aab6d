#pragma once
// One function per `conisim` subcommand: each adds its subcommand, options and callback to the
// app. cli_main (commands.cpp) calls them from its one table, in the order `--help` lists them.
#include <CLI/CLI.hpp>

#include "common.hpp"

#include "conisim/campaign/table.hpp"
#include "conisim/export/run_mcap.hpp"

namespace conisim::cli {

/// `--collision`, `--margin`, `--tracking-rmse-below`: re-scoring a campaign from its records, as
/// `conisim table` and `conisim regress` take it (docs/campaign.md).
struct ScoringArgs {
  std::string collision;
  double margin_m = 0.1, tracking_rmse_below_m = 0.0;
  bool margin_given = false;
  void add_to(CLI::App* cmd);
  /// Throws InputError for --margin without --collision.
  ScoringRule rule() const;
};

void add_version_command(CLI::App& app, CliContext& ctx);
void add_run_command(CLI::App& app, CliContext& ctx);
void add_world_command(CLI::App& app, CliContext& ctx);
void add_lidar_command(CLI::App& app, CliContext& ctx);
void add_calibrate_command(CLI::App& app, CliContext& ctx);
void add_campaign_command(CLI::App& app, CliContext& ctx);
void add_regress_command(CLI::App& app, CliContext& ctx);
void add_merge_command(CLI::App& app, CliContext& ctx);
void add_table_command(CLI::App& app, CliContext& ctx);
void add_plan_command(CLI::App& app, CliContext& ctx);
void add_bench_command(CLI::App& app, CliContext& ctx);
void add_export_command(CLI::App& app, CliContext& ctx);

/// The run file `run` as MCAP (`out` written atomically unless empty; the bytes to `bytes` when
/// given). InputError, naming the file, when it is not a conisim run file.
RunMcapSummary export_run_file(const std::filesystem::path& run, const std::filesystem::path& out,
                               McapCompression compression, std::string* bytes);
void print_export_summary(const RunMcapSummary& s, const std::string& out, bool json, CliContext& ctx);

}  // namespace conisim::cli
