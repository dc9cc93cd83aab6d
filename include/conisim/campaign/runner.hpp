#pragma once
// `conisim campaign`: every trial of a campaign file, in worker processes (worker_pool.hpp), each
// finished trial appended durably to the journal (journal.hpp) so that a killed run resumes
// without losing or repeating one; at the end the records go to campaign.h5 (campaign_file.hpp).
#include <cstdint>
#include <filesystem>
#include <functional>
#include <ostream>
#include <string>

#include "conisim/campaign/journal.hpp"
#include "conisim/campaign/records.hpp"
#include "conisim/campaign/spec.hpp"
#include "conisim/campaign/worker_pool.hpp"

namespace conisim {

struct CampaignRunOptions {
  std::filesystem::path out_dir;   // journal.tsv and campaign.h5 go here
  int jobs = 1;                    // worker processes
  int shard = 1, shards = 1;       // run trials whose index % shards == shard - 1
  double progress_period_s = 5.0;  // a progress line on the log this often
  bool progress_bar = false;       // a terminal: one bar redrawn in place (twice a second) instead
  int time_series_override = -1;   // >= 0: a TimeSeriesMode replacing the campaign file's
  /// Polled while the trials run (the CLI's SIGINT/SIGTERM flag): true stops the workers, and the
  /// file holds the trials finished so far. Empty: never.
  std::function<bool()> stop_requested;
  /// How workers are started (WorkerPoolOptions::fork_process); empty: ::fork. Tests inject failures.
  std::function<pid_t()> fork_process;
};

struct CampaignRunSummary {
  std::int64_t selected = 0;                // trials of this shard
  std::int64_t already_done = 0;            // found in the journal at the start
  std::int64_t finished = 0;                // in the journal at the end
  bool interrupted = false;                 // stop requested: the file holds the trials finished so far
  PoolStatus pool = PoolStatus::completed;  // fork_failed, worker_failed: the CLI exits 1 (resumable)
  std::string pool_message;                 // why, for every pool status but completed
  std::int64_t journal_discarded = 0;       // journal lines not trusted at the start (JournalRead)
  std::int64_t journal_legacy = 0;          // format-1 lines taken without a checksum
  double wall_time_s = 0.0;                 // of this invocation
  std::int64_t series = 0;                  // trials with their time series in the file
  std::filesystem::path h5;
};

/// Parses "K/N" (--shard) into options.shard and options.shards; InputError when malformed.
void parse_shard(const std::string& text, CampaignRunOptions& options);

/// The journal's identity line for the campaign and the options' shard.
inline std::string campaign_fingerprint(const CampaignSpec& spec, const CampaignRunOptions& options) {
  return campaign_fingerprint(spec, options.shard, options.shards);
}

/// Runs (or resumes) the campaign. Before any trial: InputError for an unusable output directory
/// (io::check_output_directory, and journal.tsv, campaign.h5 and campaign.lock inside it must be
/// regular files or new, and none of the campaign's inputs), one locked by another campaign, or a
/// journal of a different campaign. io::WriteError when campaign.h5 cannot be written.
CampaignRunSummary run_campaign(const CampaignSpec& spec, const CampaignRunOptions& options, std::ostream& log);

/// Builds every cell's planner and controller once, each distinct one in a child process (an
/// interpreter or a library's static state never reaches the workers through the parent), before
/// any trial runs: a Python module that cannot be imported, or a planner or controller whose
/// constructor throws, is an InputError naming the cell, not thousands of not_run trials.
/// run_campaign and `campaign --dry-run` call it. Returns the number of distinct methods built.
int check_campaign_methods(const CampaignSpec& spec);

/// One trial in this process (what each worker does). With a non-empty `series_h5` and a
/// `mode` other than none, the trial's full time series go there (`conisim run`'s layout) when
/// the mode keeps the trial (failures: every outcome but success). Anything going wrong inside the
/// trial is its record (ran = 0 and the message), except io::WriteError for its series file: the
/// disk, not the trial, so it throws and the trial gets no record.
/// `base_yaml`: the campaign's snapshot of its resolved base scenario, which the trial loads
/// instead of the files (null: spec.base from the files, as they are now).
TrialRecord run_campaign_trial(const CampaignSpec& spec, const CampaignTrial& trial,
                               const std::filesystem::path& series_h5 = {}, TimeSeriesMode mode = TimeSeriesMode::none,
                               const std::string* base_yaml = nullptr);

}  // namespace conisim
