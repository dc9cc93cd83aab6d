#include "conisim/campaign/regression.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "conisim/config/document.hpp"
#include "conisim/core/error.hpp"
#include "conisim/core/fields.hpp"
#include "conisim/io/output_file.hpp"

namespace conisim {

namespace {
using Kind = ConfigError::Kind;

std::int64_t count(const ConfigNode& n, const std::string& key) {
  std::int64_t v = 0;
  read_config_value(n, key, v, "-", Check::non_negative());
  return v;
}
}  // namespace

FloorsFile load_floors(const std::filesystem::path& path) {
  // The scenario loader's parser: located errors, duplicate keys refused, unknown keys suggested.
  const std::string file = path.string();
  const ConfigNode root = read_config_file(path, "floors file");
  if (root.type != ConfigNode::Type::map)
    throw ConfigError(Kind::invalid, {file, 1, 1}, "", "expected a mapping with `campaign`, `slack` and `floors`");
  check_config_keys(root, "", {"campaign", "slack", "floors"});
  FloorsFile f;
  const ConfigNode* campaign = root.find("campaign");
  if (!campaign || campaign->type != ConfigNode::Type::scalar)
    throw ConfigError(Kind::invalid, campaign ? campaign->mark : SourceMark{file, 1, 1}, "campaign",
                      "required: the campaign's name and expansion hash (\"name hash\")");
  f.campaign = campaign->scalar;
  if (const ConfigNode* slack = root.find("slack")) f.slack = count(*slack, "slack");
  const ConfigNode* fl = root.find("floors");
  if (!fl || fl->type != ConfigNode::Type::map)
    throw ConfigError(Kind::invalid, fl ? fl->mark : SourceMark{file, 1, 1}, "floors",
                      "required: a mapping planner -> {floor, measured, trials}");
  for (const auto& [name, entry] : fl->entries) {
    const std::string key = "floors." + name;
    if (entry.type != ConfigNode::Type::map) config_type_error(entry, key, "{floor, measured, trials}");
    check_config_keys(entry, key + ".", {"floor", "measured", "trials"});
    PlannerFloor p;
    p.planner = name;
    const ConfigNode* floor = entry.find("floor");
    if (!floor) throw ConfigError(Kind::invalid, entry.mark, key + ".floor", "required");
    p.floor = count(*floor, key + ".floor");
    if (const ConfigNode* n = entry.find("measured")) p.measured = count(*n, key + ".measured");
    if (const ConfigNode* n = entry.find("trials")) p.trials = count(*n, key + ".trials");
    if (p.trials > 0 && p.floor > p.trials)
      throw ConfigError(Kind::out_of_range, floor->mark, key + ".floor", "exceeds the planner's trials");
    f.floors.push_back(p);
  }
  return f;
}

void save_floors(const FloorsFile& f, const std::filesystem::path& file, const std::string& provenance) {
  std::ostringstream o;
  o << "# Success-rate floors of the CI regression campaign (tests/regression/README.md).\n"
    << "# " << provenance << "\n"
    << "# floor = measured - slack: a change that turns more than `slack` of a planner's successes\n"
    << "# into failures fails ctest. Refresh only with a reason stated in the commit.\n"
    << "campaign: \"" << f.campaign << "\"\n"
    << "slack: " << f.slack << "\n"
    << "floors:\n";
  for (const auto& p : f.floors)
    o << "  " << p.planner << ": {floor: " << p.floor << ", measured: " << p.measured << ", trials: " << p.trials
      << "}\n";
  io::write_file_atomically(file, o.view());
}

bool RegressionReport::passed() const {
  return std::all_of(checks.begin(), checks.end(), [](const FloorCheck& c) { return c.status == FloorStatus::pass; });
}

std::vector<FloorCheck> planner_totals(const CampaignTable& t) {
  std::vector<FloorCheck> out;
  for (std::size_t p = 0; p < t.planners.size(); ++p) {
    FloorCheck c;
    c.planner = t.planners[p];
    for (std::size_t r = 0; r < t.rows.size(); ++r)
      for (std::size_t s = 0; s < t.speeds.size(); ++s) {
        const TableCell& cell = t.at(r, s, p);
        c.successes += cell.successes;
        c.trials += cell.trials;
        c.expected_trials += cell.trials + cell.missing;
      }
    // Missing trials are failures here: a floor cannot be met by dropping trials.
    c.ci = wilson_interval(c.successes, c.expected_trials);
    out.push_back(c);
  }
  return out;
}

namespace {
/// "name hash" of a campaign table's fingerprint (magic, name, hash, shard).
std::string campaign_identity(const CampaignTable& t) {
  std::vector<std::string> f;
  std::stringstream ss(t.campaign);
  std::string item;
  while (std::getline(ss, item, '\t')) f.push_back(item);
  return f.size() >= 3 ? f[1] + " " + f[2] : t.campaign;
}
}  // namespace

RegressionReport check_floors(const CampaignTable& t, const FloorsFile& floors) {
  if (campaign_identity(t) != floors.campaign)
    throw InputError("the floors are for campaign \"" + floors.campaign + "\", the file is \"" + campaign_identity(t) +
                     "\": the regression campaign changed; refresh the floors (tests/regression/README.md)");
  const auto totals = planner_totals(t);
  RegressionReport r;
  for (const auto& f : floors.floors) {
    FloorCheck c;
    c.planner = f.planner;
    c.floor = f.floor;
    const auto it =
        std::find_if(totals.begin(), totals.end(), [&](const FloorCheck& x) { return x.planner == f.planner; });
    if (it == totals.end()) {
      c.status = FloorStatus::missing_planner;
    } else {
      c.successes = it->successes, c.trials = it->trials, c.expected_trials = it->expected_trials, c.ci = it->ci;
      c.status = c.successes >= f.floor ? FloorStatus::pass : FloorStatus::below_floor;
    }
    r.checks.push_back(c);
  }
  return r;
}

FloorsFile floors_from(const CampaignTable& t, const std::string& campaign, std::int64_t slack) {
  FloorsFile f;
  f.campaign = campaign.empty() ? campaign_identity(t) : campaign;
  f.slack = slack;
  for (const auto& c : planner_totals(t))
    f.floors.push_back({c.planner, std::max<std::int64_t>(0, c.successes - slack), c.successes, c.expected_trials});
  return f;
}

void print_regression(const RegressionReport& r, std::ostream& out) {
  out << "| planner | successes | trials (missing) | rate % [Wilson 95 %] | floor | status |\n"
      << "| --- | --- | --- | --- | --- | --- |\n";
  char buf[256];
  for (const auto& c : r.checks) {
    const double rate =
        c.expected_trials > 0 ? 100.0 * static_cast<double>(c.successes) / static_cast<double>(c.expected_trials) : 0.0;
    std::snprintf(buf, sizeof buf, "| %s | %lld | %lld (%lld) | %.1f [%.1f, %.1f] | %lld | %s |\n", c.planner.c_str(),
                  static_cast<long long>(c.successes), static_cast<long long>(c.expected_trials),
                  static_cast<long long>(c.expected_trials - c.trials), rate, 100.0 * c.ci.low, 100.0 * c.ci.high,
                  static_cast<long long>(c.floor), to_string(c.status));
    out << buf;
  }
  out << (r.passed() ? "regression: every planner at or above its floor\n"
                     : "regression: FAILED (a planner below its floor)\n");
}

}  // namespace conisim
