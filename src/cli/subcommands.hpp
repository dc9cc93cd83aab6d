#pragma once
// One function per `conisim` subcommand: each adds its subcommand, options and callback to the
// app. cli_main (commands.cpp) calls them from its one table, in the order `--help` lists them.
#include <CLI/CLI.hpp>

#include "common.hpp"

namespace conisim::cli {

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

}  // namespace conisim::cli
