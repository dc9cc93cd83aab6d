#pragma once
// `conisim campaign`: every trial of a campaign file, in worker processes (MUMPS is not
// thread-safe, docs/mpc.md), each finished trial appended durably to a journal so that a killed
// run resumes without losing or repeating one; at the end the records go to campaign.h5.
#include <cstdint>
#include <filesystem>
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "conisim/config/campaign.hpp"
#include "conisim/sim/simulation.hpp"

namespace conisim {

/// One finished trial, as the journal and campaign.h5 keep it.
struct TrialRecord {
  std::int64_t index = 0;
  std::string key;
  std::uint64_t seed = 0;
  bool ran = true;                // false: the trial could not be set up or threw (message says why)
  TrialOutcome outcome = TrialOutcome::completed;
  double outcome_time_s = 0.0, min_clearance_m = 0.0, tracking_rmse_m = 0.0, uav_path_m = 0.0, ugv_path_m = 0.0;
  double planner_median_ms = 0.0, planner_p99_ms = 0.0, control_median_ms = 0.0, control_p99_ms = 0.0;
  std::int64_t controller_failures = 0;
  std::int64_t faults_injected = 0;  // by the scenario's `faults` section (sensors/faults.hpp)
  std::int64_t inputs_rejected = 0;  // non-finite LiDAR points and IMU samples the stack's guards caught
  double wall_time_s = 0.0;       // with the *_ms compute times, the only fields that differ between runs
  std::string message;
};

/// A campaign.h5 read back whole and checked, as `table`, `merge`, `regress` and replays read
/// it: every /trials column holds one row per trial, index, cell, trial and the level columns
/// are integers in range, outcomes index /enums/trial_outcome. Anything else (not HDF5, not a
/// campaign file, a column missing, short or out of range) is an InputError naming the file
/// and the dataset. Record columns newer than the file (the fault counters) read as zeros.
struct CampaignFileData {
  std::filesystem::path path;
  std::string fingerprint;                 // /header/fingerprint (the journal's first line)
  std::string campaign_file;               // /header/campaign_file ("" when absent)
  std::int64_t trials_per_cell = 0;
  bool complete = false;
  std::vector<std::string> axes;           // /header/axis_order, the first slowest
  std::map<std::string, std::vector<std::string>> levels;  // /header/axes/AXIS: level names
  std::vector<std::string> outcome_labels; // /enums/trial_outcome
  std::size_t rows = 0;
  std::map<std::string, std::vector<double>> numeric;       // /trials/NAME: records, cell, trial, level_AXIS
  std::map<std::string, std::vector<std::string>> strings;  // /trials/{key,seed,message}
  const std::vector<double>& column(const std::string& name) const { return numeric.at(name); }
  /// Row `row` as a record (seed parsed from its decimal text).
  TrialRecord record(std::size_t row) const;
};
CampaignFileData read_campaign_file(const std::filesystem::path& path);
/// The numeric /trials columns every campaign.h5 has (besides level_AXIS per axis); the text
/// columns are key, seed and message.
std::vector<std::string> campaign_numeric_columns();

struct CampaignRunOptions {
  std::filesystem::path out_dir;  // journal.tsv and campaign.h5 go here
  int jobs = 1;                   // worker processes
  int shard = 1, shards = 1;      // run trials whose index % shards == shard - 1
  double progress_period_s = 5.0; // a progress line on the log this often
  bool progress_bar = false;      // a terminal: one bar redrawn in place (twice a second) instead
  int time_series_override = -1;  // >= 0: a TimeSeriesMode replacing the campaign file's
};

struct CampaignRunSummary {
  std::int64_t selected = 0;      // trials of this shard
  std::int64_t already_done = 0;  // found in the journal at the start
  std::int64_t finished = 0;      // in the journal at the end
  bool interrupted = false;       // SIGINT or SIGTERM: the file holds the trials finished so far
  double wall_time_s = 0.0;       // of this invocation
  std::int64_t series = 0;        // trials with their time series in the file
  std::filesystem::path h5;
};

/// Parses "K/N" (--shard) into options.shard and options.shards; InputError when malformed.
void parse_shard(const std::string& text, CampaignRunOptions& options);

/// The journal's identity line for a campaign: refuses to resume another campaign's journal.
std::string campaign_fingerprint(const CampaignSpec& spec, const CampaignRunOptions& options);

/// Runs (or resumes) the campaign. Throws InputError for an unusable output directory or a
/// journal of a different campaign.
CampaignRunSummary run_campaign(const CampaignSpec& spec, const CampaignRunOptions& options, std::ostream& log);

struct MergeSummary {
  int shards = 0, of = 0;       // shards merged, of how many the campaign was cut into
  std::int64_t trials = 0;
  bool complete = false;        // every shard present and complete
};
/// Joins the campaign.h5 files of shards (files or their directories) into one, sorted by trial.
/// Refuses shards of different campaigns, of different cuts, a shard given twice, and trials
/// present in two shards (InputError).
MergeSummary merge_campaign_files(const std::vector<std::filesystem::path>& inputs, const std::filesystem::path& out);

/// What replays one trial of a campaign file alone: its base scenario and overrides, and the
/// record to compare with.
struct ReplaySpec {
  std::filesystem::path base;
  std::vector<std::string> overrides;
  TrialRecord record;  // as campaign.h5 holds it (compute times included)
};
/// Finds trial `id` (its index, or its key) in campaign.h5 and rebuilds its scenario from the
/// campaign file named in the header. Throws InputError when the trial is not in the file, or the
/// campaign file is gone or no longer expands to the same trials (fingerprint).
ReplaySpec replay_spec(const std::filesystem::path& campaign_h5, const std::string& id);

/// One trial in this process (what each worker does). With a non-empty `series_h5` and a
/// `mode` other than none, the trial's full time series go there (`conisim run`'s layout) when
/// the mode keeps the trial (failures: every outcome but success).
TrialRecord run_campaign_trial(const CampaignSpec& spec, const CampaignTrial& trial, const std::filesystem::path& series_h5 = {},
                               TimeSeriesMode mode = TimeSeriesMode::none);

/// Journal lines: one per finished trial; a torn last line (a kill mid-write) is ignored.
std::string journal_line(const TrialRecord& r);
std::vector<TrialRecord> read_journal(const std::filesystem::path& journal, const std::string& fingerprint);

}  // namespace conisim
