#include "conisim/campaign/regression.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "conisim/config/document.hpp"
#include "conisim/core/error.hpp"
#include "conisim/core/fields.hpp"
#include "conisim/io/output_file.hpp"
#include "conisim/math/stats.hpp"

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
  check_config_keys(root, "", {"campaign", "slack", "scoring", "reference", "alpha", "floors"});
  FloorsFile f;
  const ConfigNode* campaign = root.find("campaign");
  if (!campaign || campaign->type != ConfigNode::Type::scalar)
    throw ConfigError(Kind::invalid, campaign ? campaign->mark : SourceMark{file, 1, 1}, "campaign",
                      "required: the campaign's name and expansion hash (\"name hash\")");
  f.campaign = campaign->scalar;
  if (const ConfigNode* slack = root.find("slack")) f.slack = count(*slack, "slack");
  if (const ConfigNode* scoring = root.find("scoring")) read_config_value(*scoring, "scoring", f.scoring);
  if (const ConfigNode* reference = root.find("reference")) read_config_value(*reference, "reference", f.reference);
  if (const ConfigNode* alpha = root.find("alpha"))
    read_config_value(*alpha, "alpha", f.alpha, "-", Check{0.0, 1.0, true, true});
  const ConfigNode* fl = root.find("floors");
  if (!fl || fl->type != ConfigNode::Type::map)
    throw ConfigError(Kind::invalid, fl ? fl->mark : SourceMark{file, 1, 1}, "floors",
                      "required: a mapping planner -> {floor, measured, trials}");
  for (const auto& [name, entry] : fl->entries) {
    const std::string key = "floors." + name;
    if (entry.type != ConfigNode::Type::map) config_type_error(entry, key, "{floor, measured, trials}");
    check_config_keys(entry, key + ".", {"floor", "measured", "trials", "must_beat_reference"});
    PlannerFloor p;
    p.planner = name;
    const ConfigNode* floor = entry.find("floor");
    if (!floor) throw ConfigError(Kind::invalid, entry.mark, key + ".floor", "required");
    p.floor = count(*floor, key + ".floor");
    if (const ConfigNode* n = entry.find("measured")) p.measured = count(*n, key + ".measured");
    if (const ConfigNode* n = entry.find("trials")) p.trials = count(*n, key + ".trials");
    if (const ConfigNode* n = entry.find("must_beat_reference"))
      read_config_value(*n, key + ".must_beat_reference", p.must_beat_reference);
    if (p.trials > 0 && p.floor > p.trials)
      throw ConfigError(Kind::out_of_range, floor->mark, key + ".floor", "exceeds the planner's trials");
    f.floors.push_back(p);
  }
  if (!f.reference.empty() &&
      std::none_of(f.floors.begin(), f.floors.end(), [&](const PlannerFloor& p) { return p.planner == f.reference; }))
    throw ConfigError(Kind::invalid, root.find("reference")->mark, "reference",
                      "names planner \"" + f.reference + "\", which has no entry under `floors`");
  return f;
}

void save_floors(const FloorsFile& f, const std::filesystem::path& file, const std::string& provenance) {
  std::ostringstream o;
  o << "# Success-rate floors of the CI regression campaign (tests/regression/README.md).\n"
    << "# " << provenance << "\n"
    << "# floor = measured - slack: a change that turns more than `slack` of a planner's successes\n"
    << "# into failures fails ctest. Refresh only with a reason stated in the commit.\n";
  if (!f.reference.empty())
    o << "# Every other planner must also beat `reference` paired over the same trials (exact\n"
      << "# McNemar, two-sided p < alpha, pooled over the cells).\n";
  o << "campaign: \"" << f.campaign << "\"\n";
  if (!f.scoring.empty()) o << "scoring: \"" << f.scoring << "\"\n";
  o << "slack: " << f.slack << "\n";
  if (!f.reference.empty()) o << "reference: " << f.reference << "\nalpha: " << f.alpha << "\n";
  o << "floors:\n";
  for (const auto& p : f.floors) {
    o << "  " << p.planner << ": {floor: " << p.floor << ", measured: " << p.measured << ", trials: " << p.trials;
    if (!f.reference.empty() && p.planner != f.reference)
      o << ", must_beat_reference: " << (p.must_beat_reference ? "true" : "false");
    o << "}\n";
  }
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

namespace {
/// A planner's paired tests against the reference, pooled over the cells: (pairs, planner only, reference only).
std::array<std::int64_t, 3> pooled_against_reference(const std::string& planner,
                                                     std::span<const AxisPairTest> vs_reference) {
  std::array<std::int64_t, 3> s{0, 0, 0};
  for (const AxisPairTest& p : vs_reference)
    if (p.level == planner) s[0] += p.pairs, s[1] += p.level_only, s[2] += p.reference_only;
  return s;
}
}  // namespace

std::int64_t loss_until_not_better(std::int64_t b, std::int64_t c, double alpha) {
  const auto better = [&](std::int64_t wins) { return wins > c && mcnemar_exact_p(wins, c) < alpha; };
  if (!better(b)) return 0;
  std::int64_t k = 1;
  while (better(b - k)) ++k;
  return k;
}

RegressionReport check_floors(const CampaignTable& t, const FloorsFile& floors,
                              std::span<const AxisPairTest> vs_reference) {
  if (!floors.reference.empty() && vs_reference.empty())
    throw InputError("the floors require every planner to beat \"" + floors.reference +
                     "\", but no paired tests against it were given");
  if (campaign_identity(t) != floors.campaign)
    throw InputError("the floors are for campaign \"" + floors.campaign + "\", the file is \"" + campaign_identity(t) +
                     "\": the regression campaign changed; refresh the floors (tests/regression/README.md)");
  // Floors set under one scoring rule say nothing about counts under another.
  const std::string as_run = ScoringRule{}.describe();
  const std::string floors_scoring = floors.scoring.empty() ? as_run : floors.scoring;
  const std::string table_scoring = t.scoring.empty() ? as_run : t.scoring;
  if (table_scoring != floors_scoring)
    throw InputError("the floors were set under \"" + floors_scoring + "\" but the table is scored \"" + table_scoring +
                     "\": give the floors' --collision / --margin / --tracking-rmse-below");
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
      c.loss_caught_by_floor = std::max<std::int64_t>(0, c.successes - f.floor + 1);
    }
    if (!floors.reference.empty() && f.planner != floors.reference && c.status != FloorStatus::missing_planner) {
      c.has_reference = true;
      c.must_beat_reference = f.must_beat_reference;
      const auto [pairs, planner_only, reference_only] = pooled_against_reference(f.planner, vs_reference);
      c.pairs = pairs, c.planner_only = planner_only, c.reference_only = reference_only;
      c.mcnemar_p = mcnemar_exact_p(c.planner_only, c.reference_only);
      c.loss_caught_by_reference = loss_until_not_better(c.planner_only, c.reference_only, floors.alpha);
      if (c.must_beat_reference && c.status == FloorStatus::pass && c.loss_caught_by_reference == 0)
        c.status = FloorStatus::not_better_than_reference;
    }
    r.checks.push_back(c);
  }
  return r;
}

FloorsFile floors_from(const CampaignTable& t, const std::string& campaign, std::int64_t slack,
                       const std::string& reference, double alpha, std::span<const AxisPairTest> vs_reference) {
  FloorsFile f;
  f.campaign = campaign.empty() ? campaign_identity(t) : campaign;
  f.slack = slack;
  f.scoring = t.scoring;
  f.reference = reference;
  f.alpha = alpha;
  for (const auto& c : planner_totals(t)) {
    const auto [pairs, planner_only, reference_only] = pooled_against_reference(c.planner, vs_reference);
    const bool beats = !reference.empty() && loss_until_not_better(planner_only, reference_only, alpha) > 0;
    f.floors.push_back(
        {c.planner, std::max<std::int64_t>(0, c.successes - slack), c.successes, c.expected_trials, beats});
  }
  return f;
}

void print_regression(const RegressionReport& r, std::ostream& out) {
  const bool reference =
      std::any_of(r.checks.begin(), r.checks.end(), [](const FloorCheck& c) { return c.has_reference; });
  out << "| planner | successes | trials (missing) | rate % [Wilson 95 %] | floor | caught at a loss of |";
  if (reference) out << " wins / losses vs reference | McNemar p | must beat it | reference test caught at a loss of |";
  out << " status |\n| --- | --- | --- | --- | --- | --- |" << (reference ? " --- | --- | --- | --- |" : "")
      << " --- |\n";
  char buf[512];
  for (const auto& c : r.checks) {
    const double rate =
        c.expected_trials > 0 ? 100.0 * static_cast<double>(c.successes) / static_cast<double>(c.expected_trials) : 0.0;
    std::snprintf(buf, sizeof buf, "| %s | %lld | %lld (%lld) | %.1f [%.1f, %.1f] | %lld | %lld |", c.planner.c_str(),
                  static_cast<long long>(c.successes), static_cast<long long>(c.expected_trials),
                  static_cast<long long>(c.expected_trials - c.trials), rate, 100.0 * c.ci.low, 100.0 * c.ci.high,
                  static_cast<long long>(c.floor), static_cast<long long>(c.loss_caught_by_floor));
    out << buf;
    if (reference) {
      if (c.has_reference)
        std::snprintf(buf, sizeof buf, " %lld / %lld of %lld | %.2g | %s | %s |",
                      static_cast<long long>(c.planner_only), static_cast<long long>(c.reference_only),
                      static_cast<long long>(c.pairs), c.mcnemar_p, c.must_beat_reference ? "yes" : "no (reported)",
                      c.must_beat_reference ? std::to_string(c.loss_caught_by_reference).c_str() : "-");
      else
        std::snprintf(buf, sizeof buf, " - | - | - | - |");
      out << buf;
    }
    out << " " << to_string(c.status) << " |\n";
  }
  out << (r.passed() ? "regression: every planner at or above its floor" : "regression: FAILED")
      << (reference && r.passed() ? " and better than the reference" : "") << "\n";
}

}  // namespace conisim
