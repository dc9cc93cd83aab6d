#include "conisim/campaign/records.hpp"

#include <stdexcept>

namespace conisim {

std::size_t record_metric_index(std::string_view name) {
  const auto& infos = record_metric_infos();
  for (std::size_t i = 0; i < infos.size(); ++i)
    if (name == infos[i].name) return i;
  throw std::out_of_range("no record metric '" + std::string(name) + "'");
}

double TrialRecord::metric(std::string_view name) const { return metrics.at(record_metric_index(name)); }
double& TrialRecord::metric(std::string_view name) { return metrics.at(record_metric_index(name)); }

TrialRecord without_wall_clock(TrialRecord r) {
  r.wall_time_s = 0.0;
  const auto& infos = record_metric_infos();
  for (std::size_t i = 0; i < infos.size() && i < r.metrics.size(); ++i)
    if (infos[i].clock == MetricClock::wall) r.metrics[i] = 0.0;
  return r;
}

namespace {
// The fixed columns around the metrics: kLeading before them, wall_time_s after.
constexpr std::size_t kLeading = 4;  // index, ran, outcome, outcome_time_s
}  // namespace

const std::vector<RecordColumn>& record_columns() {
  static const std::vector<RecordColumn> columns = [] {
    std::vector<RecordColumn> c = {{"index", "-", "position in the expansion", true},
                                   {"ran", "-", "0: the trial could not run (see message)", true},
                                   {"outcome", "-", "TrialOutcome (/enums/trial_outcome)", true},
                                   {"outcome_time_s", "s", "when the trial ended (simulated)", true}};
    const auto& infos = record_metric_infos();
    for (std::size_t i = 0; i < infos.size(); ++i)
      c.push_back({infos[i].name, infos[i].unit, infos[i].description, i < kOriginalRecordMetrics});
    c.push_back({"wall_time_s", "s", "wall time of the trial", true});
    return c;
  }();
  return columns;
}

double record_column_value(const TrialRecord& r, std::size_t c) {
  switch (c) {
    case 0:
      return static_cast<double>(r.index);
    case 1:
      return r.ran ? 1.0 : 0.0;
    case 2:
      return static_cast<double>(static_cast<int>(r.outcome));
    case 3:
      return r.outcome_time_s;
    default:
      break;
  }
  const std::size_t m = c - kLeading;
  return m < r.metrics.size() ? r.metrics[m] : r.wall_time_s;
}

void set_record_column(TrialRecord& r, std::size_t c, double value) {
  switch (c) {
    case 0:
      r.index = static_cast<std::int64_t>(value);
      return;
    case 1:
      r.ran = value != 0.0;
      return;
    case 2:
      r.outcome = static_cast<TrialOutcome>(static_cast<int>(value));
      return;
    case 3:
      r.outcome_time_s = value;
      return;
    default:
      break;
  }
  const std::size_t m = c - kLeading;
  if (m < r.metrics.size())
    r.metrics[m] = value;
  else
    r.wall_time_s = value;
}

}  // namespace conisim
