#pragma once
// One finished trial as the journal and campaign.h5 keep it. Its columns are generated from the
// metric declaration (TrialMetrics::visit, sim/trial_metrics.hpp): the fixed columns of the
// expansion and the outcome, then every record metric in declaration order, then wall_time_s.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "conisim/sim/trial_metrics.hpp"

namespace conisim {

/// Record metrics the first campaign format had (min_clearance_m .. controller_failures): every
/// journal and campaign.h5 holds them. Those declared after them are newer: a journal line or a
/// file written before a metric existed reads it as 0.
inline constexpr std::size_t kOriginalRecordMetrics = 9;

struct TrialRecord {
  std::int64_t index = 0;
  std::string key;
  std::uint64_t seed = 0;
  bool ran = true;  // false: the trial could not be set up or threw (message says why)
  TrialOutcome outcome = TrialOutcome::completed;
  double outcome_time_s = 0.0;
  std::vector<double> metrics = std::vector<double>(record_metric_infos().size(), 0.0);  // record_metric_infos() order
  double wall_time_s = 0.0;  // with the wall-clock metrics, the only fields that differ between runs
  std::string message;

  /// The record metric `name` (std::out_of_range for a name that is not a record metric).
  double metric(std::string_view name) const;
  double& metric(std::string_view name);
};

/// Position of record metric `name` in TrialRecord::metrics (std::out_of_range when none).
std::size_t record_metric_index(std::string_view name);

/// The record with its wall-clock fields (wall_time_s and the compute times) zeroed: two runs of
/// one trial give equal records after this.
TrialRecord without_wall_clock(TrialRecord r);

/// One numeric column of campaign.h5's /trials: the record's fixed numeric fields and its metrics.
struct RecordColumn {
  std::string name;
  const char* unit;
  const char* description;
  bool required;  // false: newer than some files (reads as 0 when absent)
};
/// index, ran, outcome, outcome_time_s, the record metrics, wall_time_s.
const std::vector<RecordColumn>& record_columns();
/// Column `c` (record_columns() order) of a record, and back.
double record_column_value(const TrialRecord& r, std::size_t c);
void set_record_column(TrialRecord& r, std::size_t c, double value);

}  // namespace conisim
