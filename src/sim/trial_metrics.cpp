#include "conisim/sim/trial_metrics.hpp"

namespace conisim {

const std::vector<MetricInfo>& metric_infos() {
  // The declaration's descriptions do not depend on the values: read them off a default record.
  static const std::vector<MetricInfo> infos = [] {
    std::vector<MetricInfo> out;
    TrialMetrics{}.visit([&](const MetricInfo& info, double) { out.push_back(info); });
    return out;
  }();
  return infos;
}

const std::vector<MetricInfo>& record_metric_infos() {
  static const std::vector<MetricInfo> infos = [] {
    std::vector<MetricInfo> out;
    for (const MetricInfo& m : metric_infos())
      if (m.in_record()) out.push_back(m);
    return out;
  }();
  return infos;
}

std::vector<double> record_metric_values(const TrialMetrics& m) {
  std::vector<double> out;
  m.visit([&](const MetricInfo& info, double value) {
    if (info.in_record()) out.push_back(value);
  });
  return out;
}

std::vector<std::pair<std::string, double>> metric_values(const TrialMetrics& m) {
  std::vector<std::pair<std::string, double>> out;
  m.visit([&](const MetricInfo& info, double value) {
    if (info.in_run()) out.emplace_back(info.name, value);
  });
  return out;
}

}  // namespace conisim
