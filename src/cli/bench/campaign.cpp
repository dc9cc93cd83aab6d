// `conisim bench campaign [--campaign FILE] [--shard K/N] [--jobs-list 1,2]`: one campaign slice
// from scratch per worker count: wall time, trials/s, speed-up, and whether the records agree.
#include "conisim/campaign/spec.hpp"

#include <algorithm>
#include <ostream>
#include <sstream>

#include "bench.hpp"
#include "conisim/campaign/campaign.hpp"
#include "support.hpp"

namespace conisim::cli {

BenchResult bench_campaign(const BenchOptions& o, std::ostream& log) {
  // The same campaign slice with each worker count, from scratch in a fresh directory: wall time,
  // trials per second, the speed-up over the first count, and whether the records agree.
  const std::string& shard = o.shard;
  const CampaignSpec spec = load_campaign(o.campaign_file);
  CampaignRunOptions base;
  parse_shard(shard, base);
  if (o.jobs_list.empty()) throw InputError("--jobs-list: give at least one worker count");
  const ScratchDir scratch("conisim-bench-campaign");
  const std::filesystem::path& root = scratch.path();
  struct Run {
    int jobs;
    double wall_s;
    std::int64_t trials;
  };
  std::vector<Run> runs;
  std::vector<std::vector<TrialRecord>> records;
  for (int j : o.jobs_list) {
    CampaignRunOptions ro = base;
    ro.jobs = j;
    ro.out_dir = root / ("jobs_" + std::to_string(j));
    ro.progress_period_s = 30.0;
    const CampaignRunSummary s = run_campaign(spec, ro, log);
    runs.push_back({j, s.wall_time_s, s.finished});
    records.push_back(read_journal(ro.out_dir / "journal.tsv", campaign_fingerprint(spec, ro), expand_campaign(spec),
                                   ro.shard, ro.shards)
                          .records);
  }
  // Every field but the wall and compute times must agree between worker counts.
  auto same = [](const TrialRecord& a, const TrialRecord& b) {
    return journal_line(without_wall_clock(a)) == journal_line(without_wall_clock(b));
  };
  bool identical = true;
  for (std::size_t k = 1; k < records.size(); ++k) {
    identical = identical && records[k].size() == records[0].size();
    for (std::size_t i = 0; identical && i < records[k].size(); ++i) identical = same(records[0][i], records[k][i]);
  }
  // A slice's wall time holds one tail: the last trials run while other workers idle. The whole
  // campaign has one tail too, not one per slice, so besides wall x shards (an upper estimate) the
  // campaign is projected from the trials' own wall times: their sum x shards / jobs. The
  // steady-state speed-up compares those sums (what parallel work costs each trial); `balance` is
  // the share of the workers' time the slice spent in trials.
  const double full_factor = static_cast<double>(base.shards);
  std::vector<double> trial_s(runs.size(), 0.0);
  for (std::size_t k = 0; k < runs.size(); ++k)
    for (const TrialRecord& r : records[k]) trial_s[k] += r.wall_time_s;
  std::vector<BenchObject> run_objects;
  std::ostringstream text;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const Run& r = runs[k];
    const double trials_per_s = static_cast<double>(r.trials) / r.wall_s, speedup = runs[0].wall_s / r.wall_s;
    const double whole_s = r.wall_s * full_factor;
    const double per_worker_s = trial_s[k] / r.jobs, per_worker_0_s = trial_s[0] / runs[0].jobs;
    const double steady_s = per_worker_s * full_factor, steady_speedup = per_worker_0_s / per_worker_s;
    const double balance = per_worker_s / r.wall_s;
    run_objects.push_back(
        {{"jobs", std::int64_t{r.jobs}},
         {"trials", r.trials},
         {"wall_s", BenchFigure{"wall_s", r.wall_s, "s"}},
         {"trials_per_s", trials_per_s},
         {"speedup", BenchFigure{"speedup", speedup, "x"}},
         {"whole_campaign_estimate_s", BenchFigure{"whole_campaign_estimate_s", whole_s, "s"}},
         {"trial_wall_sum_s", BenchFigure{"trial_wall_sum_s", trial_s[k], "s"}},
         {"balance", balance},
         {"steady_state_speedup", BenchFigure{"steady_state_speedup", steady_speedup, "x"}},
         {"whole_campaign_steady_estimate_s", BenchFigure{"whole_campaign_steady_estimate_s", steady_s, "s"}}});
    text << "campaign " << spec.name << " shard " << shard << ", -j " << r.jobs << ": " << r.trials << " trials in "
         << r.wall_s << " s (" << trials_per_s << " trials/s, " << speedup << "x; whole campaign ~" << whole_s / 3600.0
         << " h); trials " << trial_s[k] << " s, balance " << balance << ", steady state " << steady_speedup
         << "x, whole campaign ~" << steady_s / 3600.0 << " h\n";
  }
  text << "records " << (identical ? "identical" : "DIFFER") << " across worker counts\n";
  BenchRecord rec;
  rec.add("benchmark", std::string("campaign")).add("campaign", spec.name).add("shard", shard);
  rec.add("runs", run_objects).add("records_identical", identical);
  rec.text = text.str();
  return {{rec}, identical ? BenchOutcome::measured : BenchOutcome::results_differ};
}

}  // namespace conisim::cli
