#pragma once
// campaign.h5: the header (the campaign file, its fingerprint, axes and levels, build and host
// facts), /trials/NAME (one row per trial: the record columns of records.hpp, cell, trial,
// level_AXIS, and the text columns key, seed, message) and, for the trials kept, /series/trial_N
// (`conisim run`'s layout). docs/campaign.md describes the schema.
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "conisim/campaign/records.hpp"
#include "conisim/campaign/spec.hpp"

namespace conisim {

/// A campaign.h5 read back whole and checked, as `table`, `merge`, `regress` and replays read
/// it: every /trials column holds one row per trial, index, cell, trial and the level columns
/// are integers in range, outcomes index /enums/trial_outcome. Anything else (not HDF5, not a
/// campaign file, a column missing, short or out of range) is an InputError naming the file
/// and the dataset. Record columns newer than the file (a metric declared after the file was
/// written, e.g. the fault counters) read as zeros.
struct CampaignFileData {
  std::filesystem::path path;
  std::string fingerprint;         // /header/fingerprint (the journal's first line)
  std::string campaign_file;       // /header/campaign_file ("" when absent)
  std::string base_resolved_yaml;  // /header/base_resolved_yaml: the configuration the trials loaded ("" when absent)
  std::int64_t trials_per_cell = 0;
  bool complete = false;
  std::vector<std::string> axes;                           // /header/axis_order, the first slowest
  std::map<std::string, std::vector<std::string>> levels;  // /header/axes/AXIS: level names
  std::vector<std::string> outcome_labels;                 // /enums/trial_outcome
  std::size_t rows = 0;
  std::map<std::string, std::vector<double>> numeric;       // /trials/NAME: records, cell, trial, level_AXIS
  std::map<std::string, std::vector<std::string>> strings;  // /trials/{key,seed,message}
  const std::vector<double>& column(const std::string& name) const { return numeric.at(name); }
  /// Row `row` as a record (seed parsed from its decimal text).
  TrialRecord record(std::size_t row) const;
};
CampaignFileData read_campaign_file(const std::filesystem::path& path);

/// The numeric /trials columns every campaign.h5 has (besides level_AXIS per axis): the record
/// columns, then cell and trial.
std::vector<std::string> campaign_numeric_columns();
/// Columns taken from the expansion rather than the record (besides one level_AXIS per axis).
inline constexpr const char* kExpansionColumns[] = {"cell", "trial"};
/// The text columns of /trials.
inline constexpr const char* kStringColumns[] = {"key", "seed", "message"};

/// The /series group of trial `index` ("/series/trial_000042").
std::string series_group_name(std::int64_t index);

/// What the header says about the invocation that wrote the file.
struct CampaignRunFacts {
  std::string start_utc, end_utc;
  double wall_time_s = 0.0;
  int jobs = 1;
  TimeSeriesMode time_series = TimeSeriesMode::none;
  std::filesystem::path series_dir;  // per-trial run files (INDEX.h5) to copy into /series
  std::string base_resolved_yaml;    // the configuration every trial loaded (DIR/base_resolved.yaml)
};

/// Writes campaign.h5 (atomically) from the records (sorted by index here); returns how many
/// trials' time series went in.
std::int64_t write_campaign_file(const std::filesystem::path& path, const CampaignSpec& spec,
                                 const std::vector<CampaignTrial>& trials, std::vector<TrialRecord> records,
                                 const std::string& fingerprint, bool complete, const CampaignRunFacts& facts);

}  // namespace conisim
