// `conisim campaign`: run (or resume) every trial of a campaign file.
#include <atomic>
#include <csignal>
#include <unistd.h>

#include "conisim/campaign/spec.hpp"
#include "conisim/campaign/campaign.hpp"
#include "subcommands.hpp"

namespace conisim::cli {
namespace {

struct CampaignArgs {
  std::string file, out, shard = "1/1", time_series;
  int jobs = 1;
  bool dry_run = false;
};

// SIGINT/SIGTERM during `conisim campaign`: the runner polls this flag and stops its workers.
std::atomic<bool> g_campaign_stop{false};
void on_campaign_stop(int) { g_campaign_stop = true; }

int cmd_campaign(const CampaignArgs& a, CliContext& ctx) {
  const CampaignSpec spec = load_campaign(a.file);
  CampaignRunOptions o;
  o.out_dir = a.out;
  o.jobs = a.jobs;
  parse_shard(a.shard, o);
  if (a.dry_run) {
    // Every cell's scenario resolved (load_campaign), the shard's trials counted, the output
    // checked: what a cluster submission verifies before it queues any work.
    io::check_output_directory(o.out_dir);
    const int methods = check_campaign_methods(spec);  // Python modules imported, plugins built
    const auto trials = expand_campaign(spec);
    std::int64_t selected = 0;
    for (const auto& t : trials) selected += t.index % o.shards == o.shard - 1;
    io::JsonWriter w(ctx.out, kStreamNumbers);
    w.begin_object().field("campaign", spec.name).field("trials", static_cast<std::int64_t>(trials.size()));
    w.field("shard", a.shard).field("selected", selected).field("dry_run", true);
    w.field("foreign_methods_checked", methods).end_object();
    ctx.out << "\n";
    return kExitOk;
  }
  o.progress_bar = ::isatty(STDERR_FILENO) == 1;
  if (!a.time_series.empty())
    for (const auto& e : enum_labels(TimeSeriesMode{}))
      if (a.time_series == e.label) o.time_series_override = static_cast<int>(e.value);
  o.stop_requested = [] { return g_campaign_stop.load(); };
  const auto old_int = std::signal(SIGINT, on_campaign_stop), old_term = std::signal(SIGTERM, on_campaign_stop);
  const CampaignRunSummary s = run_campaign(spec, o, ctx.log);
  std::signal(SIGINT, old_int), std::signal(SIGTERM, old_term);
  io::JsonWriter w(ctx.out, kStreamNumbers);
  w.begin_object().field("campaign", spec.name).field("selected", s.selected).field("already_done", s.already_done);
  w.field("finished", s.finished).field("interrupted", s.interrupted).field("wall_time_s", s.wall_time_s);
  w.field("time_series", s.series).field("journal_lines_discarded", s.journal_discarded);
  w.field("pool", to_string(s.pool)).field("output", s.h5.string()).end_object();
  ctx.out << "\n";
  if (s.pool == PoolStatus::fork_failed || s.pool == PoolStatus::worker_failed) {
    ctx.log << "error: " << s.pool_message << " (" << s.finished << " of " << s.selected
            << " trials recorded; the same command resumes)\n";
    return kExitFailed;
  }
  return s.interrupted ? kExitInterrupted : kExitOk;
}

}  // namespace

void add_campaign_command(CLI::App& app, CliContext& ctx) {
  CampaignArgs& a = ctx.hold<CampaignArgs>();
  auto* cmd = app.add_subcommand("campaign", "Run (or resume) every trial of a campaign file (docs/campaign.md)");
  cmd->add_option("file", a.file, "Campaign YAML (a `campaign:` section)")->required();
  cmd->add_option("--out", a.out, "Output directory: journal.tsv (resumable) and campaign.h5")->required();
  cmd->add_option("-j,--jobs", a.jobs, "Worker processes")->check(CLI::PositiveNumber);
  cmd->add_option("--shard", a.shard, "K/N: run the trials whose index % N == K - 1");
  cmd->add_option("--time-series", a.time_series,
                  "none | failures | all: trials whose full time series go into "
                  "campaign.h5 (default: the file's campaign.time_series, else none)")
      ->check(CLI::IsMember({"none", "failures", "all"}));
  cmd->add_flag("--dry-run", a.dry_run,
                "Load the campaign and every cell's scenario, count the shard's trials, check --out, run nothing");
  cmd->callback([&ctx, &a] { ctx.exit_status = cmd_campaign(a, ctx); });
}

}  // namespace conisim::cli
