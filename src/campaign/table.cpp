#include "conisim/campaign/table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <tuple>

#include "conisim/core/fields.hpp"
#include "conisim/campaign/campaign_file.hpp"
#include "conisim/io/json.hpp"
#include "conisim/sim/trial_metrics.hpp"

namespace conisim {

double paper_success_percent(const std::string& task, const std::string& obstacles, const std::string& speed,
                             const std::string& planner) {
  // Table I of the paper: [task][density][speed][planner], planners coni_oa, ego_planner, vo, avo.
  static const double lf[3][2][4] = {
      {{94, 66, 62, 61}, {78, 48, 51, 38}}, {{82, 58, 19, 32}, {57, 28, 38, 23}}, {{58, 39, 9, 28}, {24, 14, 20, 12}}};
  static const double of[3][2][4] = {
      {{72, 31, 56, 49}, {53, 25, 45, 47}}, {{58, 13, 25, 42}, {32, 11, 24, 14}}, {{36, 11, 6, 18}, {21, 8, 15, 9}}};
  const int t = task == "leader_following" ? 0 : task == "orbit" ? 1 : -1;
  const int d = obstacles == "100" ? 0 : obstacles == "150" ? 1 : obstacles == "200" ? 2 : -1;
  const int s = speed == "slow" ? 0 : speed == "fast" ? 1 : -1;
  const char* names[] = {"coni_oa", "ego_planner", "vo", "avo"};
  int p = -1;
  for (int i = 0; i < 4; ++i)
    if (planner == names[i]) p = i;
  if (t < 0 || d < 0 || s < 0 || p < 0) return -1.0;
  return t == 0 ? lf[d][s][p] : of[d][s][p];
}

namespace {

using PairKey = std::tuple<std::size_t, std::size_t, std::size_t, std::int64_t>;  // row, speed, planner, trial
struct PairedTrial {
  bool success = false;
  std::string seed;  // the trial's seed (decimal): equal seeds make two runs' trials a pair
};

/// The table's cells (counts, intervals, outcomes) and, for every trial that counts (not
/// no_ugv_goal), its success by (row, speed, planner, trial) for the pairings.
/// The outcome label of row k under `rule` (see ScoringRule).
std::string rescored(const ScoringRule& rule, const CampaignFileData& d, std::size_t k, const std::string& label) {
  if (rule.as_run() || label == "not_run" || label == to_string(TrialOutcome::no_ugv_goal)) return label;
  std::string out = label;
  if (rule.rescore_collision) {
    const double threshold_run = d.column("collision_threshold_centre_m")[k];
    const double centre = d.column("min_centre_clearance_m")[k], sphere = d.column("min_clearance_m")[k];
    if (!(threshold_run > 0.0))
      throw InputError(d.path.string() + ": trial '" + d.strings.at("key")[k] +
                       "' was recorded without its collision rule (collision_threshold_centre_m), by a conisim "
                       "older than re-scoring: it cannot be re-scored");
    if (std::isfinite(centre)) {  // infinite: no obstacle in the world, nothing to re-score
      const double radius = centre - sphere;
      const double threshold = rule.margin_m + (rule.collision == CollisionReference::sphere ? radius : 0.0);
      if (threshold < threshold_run - 1e-9)
        throw InputError(d.path.string() + ": trial '" + d.strings.at("key")[k] +
                         "' ended at its own rule (the UAV's " + "centre within " + format_number(threshold_run) +
                         " m); a looser rule (" + format_number(threshold) +
                         " m) needs a run with sim.collision_reference: centre and a " + "margin no larger");
      // At least as strict as the run's: a run's collision stays one, and any approach nearer
      // than the threshold came before whatever ended the run.
      if (centre < threshold) out = to_string(TrialOutcome::collision);
    }
  }
  if (rule.tracking_rmse_below_m > 0.0 && out == to_string(TrialOutcome::success) &&
      !(d.column("tracking_rmse_m")[k] < rule.tracking_rmse_below_m))
    out = to_string(TrialOutcome::tracking_failed);
  return out;
}

/// The collision rule row k is scored by, as a distance of the UAV's centre (m).
double scored_threshold_centre(const ScoringRule& rule, const CampaignFileData& d, std::size_t k) {
  if (!rule.rescore_collision) return d.column("collision_threshold_centre_m")[k];
  const double radius = d.column("min_centre_clearance_m")[k] - d.column("min_clearance_m")[k];
  return rule.margin_m + (rule.collision == CollisionReference::sphere ? radius : 0.0);
}

/// failure_cause() of row k, scored with `label`.
std::string cause_of(const ScoringRule& rule, const CampaignFileData& d, std::size_t k, const std::string& label) {
  const double radius = d.column("min_centre_clearance_m")[k] - d.column("min_clearance_m")[k];
  return failure_cause(label, d.column("diagnosed")[k] != 0.0, d.column("min_clearance_plan_clearance_m")[k], radius,
                       scored_threshold_centre(rule, d, k), d.column("min_clearance_closing_speed_mps")[k],
                       static_cast<std::int64_t>(d.column("min_clearance_saturated_inputs")[k]));
}

double median_or_nan(const std::vector<double>& v) {
  return v.empty() ? std::numeric_limits<double>::quiet_NaN() : percentile(v, 0.5);
}

CampaignTable collect_table(const std::filesystem::path& path, std::map<PairKey, PairedTrial>* success_of,
                            const ScoringRule& rule) {
  CampaignTable t;
  t.scoring = rule.describe();
  const CampaignFileData d = read_campaign_file(path);  // every index below is checked there
  const auto& axes = d.axes;
  t.campaign = d.fingerprint;
  t.trials_per_cell = d.trials_per_cell;
  t.complete = d.complete;
  std::map<std::string, std::vector<double>> level;
  std::map<std::string, std::vector<std::string>> names = d.levels;
  for (const auto& a : axes) level[a] = d.column("level_" + a);
  if (!level.count("planner")) throw InputError(path.string() + ": the table needs an axis named `planner`");
  const auto& outcome = d.column("outcome");
  const auto& ran = d.column("ran");
  const auto& trial = d.column("trial");
  // Files older than these columns have none: no method failure was counted then.
  const auto optional_column = [&](const char* name) -> const std::vector<double>* {
    const auto it = d.numeric.find(name);
    return it == d.numeric.end() ? nullptr : &it->second;
  };
  const std::vector<double>* planner_failed = optional_column("planner_failed");
  const std::vector<double>* controller_failed = optional_column("controller_failed");
  const auto& seeds = d.strings.at("seed");
  const auto& labels = d.outcome_labels;
  const std::size_t n = d.rows;
  const bool has_speed = level.count("speed") > 0;
  for (const auto& a : axes)
    if (a != "planner" && a != "speed") t.row_axes.push_back(a);
  t.planners = names["planner"];
  t.speeds = has_speed ? names["speed"] : std::vector<std::string>{""};
  // Rows: the cartesian product of the row axes' levels (first slowest).
  std::vector<std::size_t> counts;
  std::size_t n_rows = 1;
  for (const auto& a : t.row_axes) counts.push_back(names[a].size()), n_rows *= names[a].size();
  for (std::size_t r = 0; r < n_rows; ++r) {
    std::vector<std::string> row(t.row_axes.size());
    std::size_t rest = r;
    for (std::size_t i = t.row_axes.size(); i-- > 0;)
      row[i] = names[t.row_axes[i]][rest % counts[i]], rest /= counts[i];
    t.rows.push_back(row);
  }
  auto row_of = [&](std::size_t k) {
    std::size_t r = 0;
    for (std::size_t i = 0; i < t.row_axes.size(); ++i)
      r = r * counts[i] + static_cast<std::size_t>(level[t.row_axes[i]][k]);
    return r;
  };
  t.cells.resize(n_rows * t.speeds.size() * t.planners.size());
  for (std::size_t r = 0; r < n_rows; ++r)
    for (std::size_t s = 0; s < t.speeds.size(); ++s)
      for (std::size_t p = 0; p < t.planners.size(); ++p) {
        TableCell& c = t.cells[(r * t.speeds.size() + s) * t.planners.size() + p];
        c.row = t.rows[r], c.speed = t.speeds[s], c.planner = t.planners[p];
        const auto task_it = std::find(t.row_axes.begin(), t.row_axes.end(), "task");
        const auto obs_it = std::find(t.row_axes.begin(), t.row_axes.end(), "obstacles");
        if (task_it != t.row_axes.end() && obs_it != t.row_axes.end())
          c.paper_percent =
              paper_success_percent(c.row[static_cast<std::size_t>(task_it - t.row_axes.begin())],
                                    c.row[static_cast<std::size_t>(obs_it - t.row_axes.begin())], c.speed, c.planner);
      }
  const std::string success_label = to_string(TrialOutcome::success);
  const std::string no_goal_label = to_string(TrialOutcome::no_ugv_goal);
  const std::string collision_label = to_string(TrialOutcome::collision);
  std::vector<std::vector<double>> closing(t.cells.size()), at_v_max(t.cells.size());
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t r = row_of(k), s = has_speed ? static_cast<std::size_t>(level["speed"][k]) : 0,
                      p = static_cast<std::size_t>(level["planner"][k]);
    TableCell& c = t.cells[(r * t.speeds.size() + s) * t.planners.size() + p];
    const bool did_run = ran[k] != 0.0;
    const std::string label =
        rescored(rule, d, k, did_run ? labels[static_cast<std::size_t>(outcome[k])] : std::string("not_run"));
    ++c.outcomes[label];
    if (label == no_goal_label) {
      ++c.excluded;  // no pair either: McNemar pairs trials both planners flew
      continue;
    }
    if (!did_run) {
      ++c.not_run;  // nothing flew: neither in n nor in a pair
      continue;
    }
    ++c.trials;
    if ((planner_failed && (*planner_failed)[k] > 0.0) || (controller_failed && (*controller_failed)[k] > 0.0))
      ++c.method_failure_trials;
    const bool ok = label == success_label;
    c.successes += ok;
    (*success_of)[{r, s, p, static_cast<std::int64_t>(trial[k])}] = {ok, seeds[k]};
    if (ok) continue;
    ++c.causes[cause_of(rule, d, k, label)];
    const double v = d.column("min_clearance_closing_speed_mps")[k];
    if (label == collision_label && d.column("diagnosed")[k] != 0.0 && std::isfinite(v)) {
      const std::size_t i = static_cast<std::size_t>(&c - t.cells.data());
      closing[i].push_back(v);
      at_v_max[i].push_back(d.column("ugv_at_v_max_frac")[k]);
    }
  }
  for (std::size_t i = 0; i < t.cells.size(); ++i) {
    TableCell& c = t.cells[i];
    c.ci = wilson_interval(c.successes, c.trials);
    c.missing = std::max<std::int64_t>(0, t.trials_per_cell - c.trials - c.excluded);
    c.collision_closing_speed_median_mps = median_or_nan(closing[i]);
    c.collision_ugv_at_v_max_median = median_or_nan(at_v_max[i]);
  }
  return t;
}

/// Discordant pairs between cell (r, s, pa) of `a` and cell (r, s, pb) of `b`, paired by trial
/// index: {a only, b only, pairs}. Only complete pairs count.
/// A's trials of cell (r, s, pa), each with B's trial of the same index in cell (rb, sb, pb).
std::tuple<std::int64_t, std::int64_t, std::int64_t> discordant(const std::map<PairKey, PairedTrial>& a,
                                                                const std::map<PairKey, PairedTrial>& b, std::size_t r,
                                                                std::size_t s, std::size_t pa, std::size_t rb,
                                                                std::size_t sb, std::size_t pb) {
  std::int64_t a_only = 0, b_only = 0, pairs = 0;
  for (auto x = a.lower_bound({r, s, pa, std::numeric_limits<std::int64_t>::min()});
       x != a.end() && std::get<0>(x->first) == r && std::get<1>(x->first) == s && std::get<2>(x->first) == pa; ++x) {
    const auto y = b.find({rb, sb, pb, std::get<3>(x->first)});
    if (y == b.end()) continue;
    ++pairs;
    a_only += x->second.success && !y->second.success;
    b_only += !x->second.success && y->second.success;
  }
  return {a_only, b_only, pairs};
}

}  // namespace

std::string failure_cause(const std::string& outcome_label, bool diagnosed, double plan_clearance_m,
                          double uav_radius_m, double threshold_centre_m, double closing_speed_mps,
                          std::int64_t saturated_inputs) {
  if (outcome_label != to_string(TrialOutcome::collision)) return outcome_label;
  if (!diagnosed) return "collision_undiagnosed";
  // A NaN plan clearance (no plan yet) compares false: the plan is not blamed.
  if (plan_clearance_m + uav_radius_m < threshold_centre_m) return "collision_planner";
  const std::string kind = closing_speed_mps > kApproachSpeedMps ? "collision_approach" : "collision_tracking";
  return saturated_inputs > 0 ? kind + "_saturated" : kind;
}

std::string ScoringRule::describe() const {
  if (as_run()) return "Scoring: as run (each record's outcome).";
  std::string s = "Scoring: re-scored from the records:";
  if (rescore_collision)
    s += std::string(" a collision when the UAV's ") + (collision == CollisionReference::sphere ? "sphere" : "centre") +
         " came within " + format_number(margin_m) + " m of an obstacle;";
  if (tracking_rmse_below_m > 0.0)
    s += " a success needs the tracking RMSE below " + format_number(tracking_rmse_below_m) + " m;";
  s.back() = '.';
  return s;
}

CampaignTable build_campaign_table(const std::filesystem::path& path, const ScoringRule& rule) {
  std::map<PairKey, PairedTrial> success_of;
  CampaignTable t = collect_table(path, &success_of, rule);
  const auto coni = std::find(t.planners.begin(), t.planners.end(), "coni_oa");
  if (coni != t.planners.end()) {
    const std::size_t pc = static_cast<std::size_t>(coni - t.planners.begin());
    for (std::size_t r = 0; r < t.rows.size(); ++r)
      for (std::size_t s = 0; s < t.speeds.size(); ++s)
        for (std::size_t p = 0; p < t.planners.size(); ++p) {
          if (p == pc) continue;
          TableCell& c = t.cells[(r * t.speeds.size() + s) * t.planners.size() + p];
          // CoNi-OA's trials of this row and speed, each with the baseline's trial of the same index.
          const auto [b, d, pairs] = discordant(success_of, success_of, r, s, pc, r, s, p);
          c.discordant_coni_only = b, c.discordant_other_only = d;
          if (pairs > 0) c.mcnemar_p = mcnemar_exact_p(b, d);
        }
  }
  return t;
}

CampaignComparison compare_campaigns(const std::filesystem::path& a_path, const std::filesystem::path& b_path,
                                     const ScoringRule& rule) {
  std::map<PairKey, PairedTrial> sa, sb;
  const CampaignTable a = collect_table(a_path, &sa, rule), b = collect_table(b_path, &sb, rule);
  if (a.row_axes != b.row_axes || a.speeds.front().empty() != b.speeds.front().empty())
    throw InputError(a_path.string() + " and " + b_path.string() +
                     ": the campaigns' axes differ, so their cells cannot be compared");
  // Cells are matched by their levels' names: a user's campaign over a subset of Table I's cells,
  // with Table I's axis and level names and seed, has Table I's seeds (docs/extending.md). A's
  // cells that B lacks are named and left out.
  const auto index_in = [](const auto& list, const auto& item) -> std::ptrdiff_t {
    const auto it = std::find(list.begin(), list.end(), item);
    return it == list.end() ? -1 : it - list.begin();
  };
  std::vector<std::ptrdiff_t> row_b(a.rows.size()), speed_b(a.speeds.size());
  for (std::size_t r = 0; r < a.rows.size(); ++r) row_b[r] = index_in(b.rows, a.rows[r]);
  for (std::size_t s = 0; s < a.speeds.size(); ++s) speed_b[s] = index_in(b.speeds, a.speeds[s]);
  std::vector<std::string> cells_left_out;
  std::int64_t cells_shared = 0;
  for (std::size_t r = 0; r < a.rows.size(); ++r)
    for (std::size_t s = 0; s < a.speeds.size(); ++s) {
      if (row_b[r] >= 0 && speed_b[s] >= 0) {
        ++cells_shared;
        continue;
      }
      std::string name;
      for (std::size_t i = 0; i < a.row_axes.size(); ++i) name += (i ? "/" : "") + a.row_axes[i] + "=" + a.rows[r][i];
      if (!a.speeds[s].empty()) name += "/speed=" + a.speeds[s];
      cells_left_out.push_back(name);
    }
  if (cells_shared == 0)
    throw InputError(a_path.string() + " and " + b_path.string() +
                     ": the runs share no cell (no levels of the same names), so they cannot be compared");
  // The planners both runs flew, in A's order (a run of some planners against a run of them all);
  // a planner of one run only has no pairs and is named in planners_left_out.
  std::vector<std::pair<std::size_t, std::size_t>> shared;  // planner index in A, in B
  std::vector<std::string> left_out;
  for (std::size_t p = 0; p < a.planners.size(); ++p) {
    const auto it = std::find(b.planners.begin(), b.planners.end(), a.planners[p]);
    if (it == b.planners.end())
      left_out.push_back(a.planners[p]);
    else
      shared.emplace_back(p, static_cast<std::size_t>(it - b.planners.begin()));
  }
  for (const std::string& name : b.planners)
    if (std::find(a.planners.begin(), a.planners.end(), name) == a.planners.end()) left_out.push_back(name);
  if (shared.empty())
    throw InputError(a_path.string() + " and " + b_path.string() +
                     ": the runs share no planner, so their cells cannot be compared");
  // A pair is the same trial flown twice: the same seed (the campaign seed and the trial's key).
  for (const auto& [key, x] : sa) {
    const auto [r, s, p, k] = key;
    const auto pb = index_in(b.planners, a.planners[p]);
    if (row_b[r] < 0 || speed_b[s] < 0 || pb < 0) continue;
    const auto y = sb.find(
        {static_cast<std::size_t>(row_b[r]), static_cast<std::size_t>(speed_b[s]), static_cast<std::size_t>(pb), k});
    if (y != sb.end() && y->second.seed != x.seed)
      throw InputError(a_path.string() + " and " + b_path.string() + ": trial " + std::to_string(std::get<3>(key)) +
                       " of cell " + std::to_string(std::get<0>(key)) + " has seed " + x.seed + " in one and " +
                       y->second.seed + " in the other: the runs are not paired (a different campaign seed?)");
  }
  CampaignComparison out;
  out.a = a_path.string(), out.b = b_path.string(), out.scoring = a.scoring;
  out.row_axes = a.row_axes, out.speeds = a.speeds, out.planners_left_out = left_out;
  out.cells_left_out = cells_left_out;
  out.cells_compared = cells_shared;
  out.cells_in_b = static_cast<std::int64_t>(b.rows.size() * b.speeds.size());
  for (const auto& [pa, pb] : shared) out.planners.push_back(a.planners[pa]);
  for (std::size_t r = 0; r < a.rows.size(); ++r)
    for (std::size_t s = 0; s < a.speeds.size(); ++s)
      for (const auto& [pa, pb] : shared) {
        if (row_b[r] < 0 || speed_b[s] < 0) continue;
        const auto rb = static_cast<std::size_t>(row_b[r]), sb_ = static_cast<std::size_t>(speed_b[s]);
        const TableCell &ca = a.at(r, s, pa), &cb = b.at(rb, sb_, pb);
        ComparisonCell c;
        c.row = ca.row, c.speed = ca.speed, c.planner = ca.planner;
        c.successes_a = ca.successes, c.trials_a = ca.trials, c.successes_b = cb.successes, c.trials_b = cb.trials;
        std::tie(c.a_only, c.b_only, c.pairs) = discordant(sa, sb, r, s, pa, rb, sb_, pb);
        if (c.pairs > 0) c.mcnemar_p = mcnemar_exact_p(c.a_only, c.b_only);
        out.cells.push_back(c);
      }
  return out;
}

PairedAxisComparison compare_axis_levels(const std::filesystem::path& path, const std::string& axis,
                                         const std::string& reference, const ScoringRule& rule) {
  const CampaignFileData d = read_campaign_file(path);
  PairedAxisComparison out;
  out.file = path.string(), out.scoring = rule.describe(), out.axis = axis, out.reference = reference;
  if (std::find(d.axes.begin(), d.axes.end(), axis) == d.axes.end())
    throw InputError(path.string() + ": the campaign has no axis `" + axis + "`");
  const std::vector<std::string>& names = d.levels.at(axis);
  if (out.reference.empty()) out.reference = names.at(0);
  const auto ref_it = std::find(names.begin(), names.end(), out.reference);
  if (ref_it == names.end())
    throw InputError(path.string() + ": axis `" + axis + "` has no level `" + out.reference + "`");
  const std::size_t ref_level = static_cast<std::size_t>(ref_it - names.begin());
  std::vector<std::string> others;
  for (const auto& a : d.axes)
    if (a != axis) others.push_back(a);
  out.other_axes = others;
  // Trials by (the other axes' levels, trial index) and this axis' level.
  using Key = std::pair<std::vector<std::size_t>, std::int64_t>;
  std::map<Key, std::map<std::size_t, PairedTrial>> by_key;
  const auto& outcome = d.column("outcome");
  const auto& ran = d.column("ran");
  const auto& trial = d.column("trial");
  const auto& seeds = d.strings.at("seed");
  const std::string no_goal_label = to_string(TrialOutcome::no_ugv_goal);
  for (std::size_t k = 0; k < d.rows; ++k) {
    const std::string label = rescored(
        rule, d, k, ran[k] != 0.0 ? d.outcome_labels[static_cast<std::size_t>(outcome[k])] : std::string("not_run"));
    if (label == no_goal_label || label == "not_run") continue;  // not flown: no pair
    std::vector<std::size_t> lv;
    for (const auto& a : others) lv.push_back(static_cast<std::size_t>(d.column("level_" + a)[k]));
    by_key[{lv, static_cast<std::int64_t>(trial[k])}][static_cast<std::size_t>(d.column("level_" + axis)[k])] = {
        label == to_string(TrialOutcome::success), seeds[k]};
  }
  // One test per (other levels, level): accumulate the pairs.
  std::map<std::pair<std::vector<std::size_t>, std::size_t>, AxisPairTest> tests;
  for (const auto& [key, levels] : by_key) {
    const auto r = levels.find(ref_level);
    if (r == levels.end()) continue;
    for (const auto& [level, x] : levels) {
      if (level == ref_level) continue;
      if (x.seed != r->second.seed)
        throw InputError(path.string() + ": axis `" + axis + "` is not paired: trial " + std::to_string(key.second) +
                         " has seed " + r->second.seed + " at `" + out.reference + "` and " + x.seed + " at `" +
                         names[level] + "` (declare the axis `paired: true` to compare its levels trial by trial)");
      AxisPairTest& t = tests[{key.first, level}];
      ++t.pairs;
      t.successes_reference += r->second.success;
      t.successes_level += x.success;
      t.reference_only += r->second.success && !x.success;
      t.level_only += !r->second.success && x.success;
    }
  }
  std::vector<double> ps;
  for (auto& [key, t] : tests) {
    for (std::size_t i = 0; i < others.size(); ++i) t.others.push_back(d.levels.at(others[i])[key.first[i]]);
    t.level = names[key.second];
    t.mcnemar_p = mcnemar_exact_p(t.reference_only, t.level_only);
    ps.push_back(t.mcnemar_p);
    out.tests.push_back(t);
  }
  const std::vector<double> holm = holm_adjusted(ps);
  for (std::size_t i = 0; i < out.tests.size(); ++i) out.tests[i].holm_p = holm[i];
  return out;
}

namespace {
std::string pct(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", x);
  return buf;
}
std::string pval(double p) {
  char buf[32];
  std::snprintf(buf, sizeof buf, p < 0.001 ? "%.1e" : "%.3f", p);
  return buf;
}
std::string speed_label(const std::string& s) { return s.empty() ? "" : s + ": "; }
}  // namespace

namespace {
/// The sorted union of the keys of one count map over every cell.
std::vector<std::string> keys_of(const CampaignTable& t, std::map<std::string, std::int64_t> TableCell::*counts) {
  std::vector<std::string> keys;
  for (const auto& c : t.cells)
    for (const auto& [k, v] : c.*counts)
      if (std::find(keys.begin(), keys.end(), k) == keys.end()) keys.push_back(k);
  std::sort(keys.begin(), keys.end());
  return keys;
}

/// A one-line-per-cell table: the cell's axes, then `columns`: the header and its separator.
void per_cell_header(const CampaignTable& t, const std::vector<std::string>& columns, std::ostream& out) {
  out << "|";
  for (const auto& a : t.row_axes) out << " " << a << " |";
  if (!t.speeds[0].empty()) out << " speed |";
  out << " planner |";
  for (const auto& l : columns) out << " " << l << " |";
  out << "\n|";
  for (std::size_t i = 0; i < t.row_axes.size() + (t.speeds[0].empty() ? 0 : 1) + 1 + columns.size(); ++i)
    out << " --- |";
  out << "\n";
}

/// The opening cells of a cell's line in a per_cell_header() table.
void per_cell_lead(const CampaignTable& t, const TableCell& c, std::ostream& out) {
  out << "|";
  for (const auto& v : c.row) out << " " << v << " |";
  if (!t.speeds[0].empty()) out << " " << c.speed << " |";
  out << " " << c.planner << " |";
}

/// The counts of `keys` in one of the cell's count maps, one column each.
void count_cells(const std::map<std::string, std::int64_t>& counts, const std::vector<std::string>& keys,
                 std::ostream& out) {
  for (const auto& l : keys) {
    const auto it = counts.find(l);
    out << " " << (it == counts.end() ? 0 : it->second) << " |";
  }
}

void print_failure_causes_markdown(const CampaignTable& t, std::ostream& out) {
  const std::vector<std::string> causes = keys_of(t, &TableCell::causes);
  out << "\nFailure causes per cell (counts; collision_planner: the latest plan, against the obstacles where they "
         "were at the minimum clearance, broke the collision rule; collision_approach: it was free and the obstacle "
         "approached in N; collision_tracking: it was free and the obstacle did not approach; _saturated: an input "
         "was at its bound; docs/campaign.md), with the collisions' median closing speed of the obstacle in N and "
         "median time fraction of the UGV at >= 90 % of v_max\n\n";
  std::vector<std::string> columns{"failures"};
  columns.insert(columns.end(), causes.begin(), causes.end());
  columns.insert(columns.end(), {"closing speed (m/s)", "UGV at v_max"});
  per_cell_header(t, columns, out);
  auto num = [](double x) {
    return std::isfinite(x) ? format_number(std::round(x * 100.0) / 100.0) : std::string("-");
  };
  for (const auto& c : t.cells) {
    per_cell_lead(t, c, out);
    out << " " << c.trials - c.successes << " |";
    count_cells(c.causes, causes, out);
    out << " " << num(c.collision_closing_speed_median_mps) << " | " << num(c.collision_ugv_at_v_max_median) << " |\n";
  }
}
}  // namespace

void print_table_markdown(const CampaignTable& t, std::ostream& out) {
  out << t.scoring << "\n\n";
  out << "Success rate (%) [Wilson 95 % interval], n trials; (paper: Table I; p: exact McNemar, coni_oa against the "
         "cell's planner, paired by trial)\n\n";
  out << "|";
  for (const auto& a : t.row_axes) out << " " << a << " |";
  for (const auto& s : t.speeds)
    for (const auto& p : t.planners) out << " " << speed_label(s) << p << " |";
  out << "\n|";
  for (std::size_t i = 0; i < t.row_axes.size() + t.speeds.size() * t.planners.size(); ++i) out << " --- |";
  out << "\n";
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    out << "|";
    for (const auto& v : t.rows[r]) out << " " << v << " |";
    for (std::size_t s = 0; s < t.speeds.size(); ++s)
      for (std::size_t p = 0; p < t.planners.size(); ++p) {
        const TableCell& c = t.at(r, s, p);
        out << " " << (c.trials ? pct(100.0 * static_cast<double>(c.successes) / static_cast<double>(c.trials)) : "-")
            << " [" << pct(100.0 * c.ci.low) << ", " << pct(100.0 * c.ci.high) << "] n=" << c.trials;
        if (c.missing) out << " (" << c.missing << " missing)";
        if (c.excluded) out << " (" << c.excluded << " without a UGV goal)";
        if (c.not_run) out << " (" << c.not_run << " not run)";
        if (c.flagged()) out << " (! method failed in " << c.method_failure_trials << ")";
        std::string extra;
        if (c.paper_percent >= 0.0) extra += "paper " + pct(c.paper_percent);
        if (c.mcnemar_p >= 0.0) extra += std::string(extra.empty() ? "" : "; ") + "p=" + pval(c.mcnemar_p);
        if (!extra.empty()) out << " (" << extra << ")";
        out << " |";
      }
    out << "\n";
  }
  // Every outcome, one line per cell.
  const std::vector<std::string> labels = keys_of(t, &TableCell::outcomes);
  out << "\nOutcomes per cell (counts)\n\n";
  std::vector<std::string> columns = labels;
  columns.push_back("missing");
  per_cell_header(t, columns, out);
  for (const auto& c : t.cells) {
    per_cell_lead(t, c, out);
    count_cells(c.outcomes, labels, out);
    out << " " << c.missing << " |\n";
  }
  print_failure_causes_markdown(t, out);
  std::int64_t flagged = 0;
  for (const auto& c : t.cells) flagged += c.flagged();
  if (flagged)
    out << "\n! " << flagged << " cell(s): in some trials the method itself failed (a plan with status failed, or a "
        << "control tick without a command: planner_failed, controller_failed). Their rates score a method that did "
        << "not always run; see planner.on_failure (docs/extending.md).\n";
}

void print_table_csv(const CampaignTable& t, std::ostream& out) {
  for (const auto& a : t.row_axes) out << a << ",";
  out << "speed,planner,successes,trials,success_rate,ci_low,ci_high,paper_success_rate\n";
  for (const auto& c : t.cells) {
    for (const auto& v : c.row) out << v << ",";
    out << c.speed << "," << c.planner << "," << c.successes << "," << c.trials << ","
        << (c.trials ? pct(100.0 * static_cast<double>(c.successes) / static_cast<double>(c.trials)) : "") << ","
        << pct(100.0 * c.ci.low) << "," << pct(100.0 * c.ci.high) << ","
        << (c.paper_percent >= 0.0 ? pct(c.paper_percent) : "") << "\n";
  }
}

void print_table_json(const CampaignTable& t, std::ostream& out) {
  // Six significant digits, as this table always printed them.
  io::JsonWriter w(out, io::JsonNumberFormat{6});
  w.begin_object()
      .field("scoring", t.scoring)
      .field("trials_per_cell", t.trials_per_cell)
      .field("complete", t.complete)
      .key("row_axes")
      .begin_array();
  for (const std::string& axis : t.row_axes) w.value(axis);
  w.end_array().key("cells").begin_array();
  for (const TableCell& c : t.cells) {
    w.begin_object();
    for (std::size_t a = 0; a < t.row_axes.size(); ++a) w.field(t.row_axes[a], c.row[a]);
    w.field("speed", c.speed).field("planner", c.planner).field("successes", c.successes).field("trials", c.trials);
    w.field("missing", c.missing).field("excluded", c.excluded).field("not_run", c.not_run);
    w.field("method_failure_trials", c.method_failure_trials)
        .field("method_failure_fraction", c.method_failure_fraction())
        .field("flagged", c.flagged());
    w.field("ci_low", c.ci.low).field("ci_high", c.ci.high);
    if (c.paper_percent >= 0.0) w.field("paper_percent", c.paper_percent);
    if (c.mcnemar_p >= 0.0)
      w.field("mcnemar_p", c.mcnemar_p)
          .field("coni_oa_only", c.discordant_coni_only)
          .field("other_only", c.discordant_other_only);
    w.key("outcomes").begin_object();
    for (const auto& [label, count] : c.outcomes) w.field(label, count);
    w.end_object().key("failure_causes").begin_object();
    for (const auto& [cause, count] : c.causes) w.field(cause, count);
    w.end_object();
    if (std::isfinite(c.collision_closing_speed_median_mps))
      w.field("collision_closing_speed_median_mps", c.collision_closing_speed_median_mps)
          .field("collision_ugv_at_v_max_median", c.collision_ugv_at_v_max_median);
    w.end_object();
  }
  w.end_array().end_object();
  out << "\n";
}

void print_comparison_markdown(const CampaignComparison& c, std::ostream& out) {
  out << c.scoring << "\n\nRun comparison: A = " << c.a << ", B = " << c.b
      << "\n\nSuccess rate (%) in A and B, n trials; paired by trial (the same seed): A only / B only = trials that "
         "succeeded in one run alone; p: exact McNemar (two-sided)\n\n";
  if (!c.planners_left_out.empty()) {
    out << "Planners flown in one run only, left out:";
    for (const std::string& name : c.planners_left_out) out << " " << name;
    out << "\n\n";
  }
  out << "Cells compared: " << c.cells_compared << " of A's (B has " << c.cells_in_b << ")";
  if (!c.cells_left_out.empty()) {
    out << "; A's cells B lacks, left out:";
    for (const std::string& name : c.cells_left_out) out << " " << name;
  }
  out << "\n\n";
  out << "|";
  for (const auto& a : c.row_axes) out << " " << a << " |";
  if (!c.speeds[0].empty()) out << " speed |";
  out << " planner | A | B | B - A (points) | pairs | A only | B only | p |\n|";
  for (std::size_t i = 0; i < c.row_axes.size() + (c.speeds[0].empty() ? 0 : 1) + 8; ++i) out << " --- |";
  out << "\n";
  auto rate = [](std::int64_t s, std::int64_t n) {
    return n ? 100.0 * static_cast<double>(s) / static_cast<double>(n) : 0.0;
  };
  for (const ComparisonCell& x : c.cells) {
    out << "|";
    for (const auto& v : x.row) out << " " << v << " |";
    if (!c.speeds[0].empty()) out << " " << x.speed << " |";
    out << " " << x.planner << " | " << pct(rate(x.successes_a, x.trials_a)) << " (" << x.successes_a << "/"
        << x.trials_a << ") | " << pct(rate(x.successes_b, x.trials_b)) << " (" << x.successes_b << "/" << x.trials_b
        << ") | " << pct(rate(x.successes_b, x.trials_b) - rate(x.successes_a, x.trials_a)) << " | " << x.pairs << " | "
        << x.a_only << " | " << x.b_only << " | " << (x.mcnemar_p >= 0.0 ? pval(x.mcnemar_p) : "-") << " |\n";
  }
}

void print_comparison_csv(const CampaignComparison& c, std::ostream& out) {
  for (const auto& a : c.row_axes) out << a << ",";
  out << "speed,planner,successes_a,trials_a,successes_b,trials_b,pairs,a_only,b_only,mcnemar_p\n";
  for (const ComparisonCell& x : c.cells) {
    for (const auto& v : x.row) out << v << ",";
    out << x.speed << "," << x.planner << "," << x.successes_a << "," << x.trials_a << "," << x.successes_b << ","
        << x.trials_b << "," << x.pairs << "," << x.a_only << "," << x.b_only << ","
        << (x.mcnemar_p >= 0.0 ? pval(x.mcnemar_p) : "") << "\n";
  }
}

void print_comparison_json(const CampaignComparison& c, std::ostream& out) {
  io::JsonWriter w(out, io::JsonNumberFormat{6});
  w.begin_object().field("scoring", c.scoring).field("a", c.a).field("b", c.b).key("row_axes").begin_array();
  for (const std::string& axis : c.row_axes) w.value(axis);
  w.end_array().key("planners_left_out").begin_array();
  for (const std::string& name : c.planners_left_out) w.value(name);
  w.end_array().field("cells_compared", c.cells_compared).field("cells_in_b", c.cells_in_b);
  w.key("cells_left_out").begin_array();
  for (const std::string& name : c.cells_left_out) w.value(name);
  w.end_array().key("cells").begin_array();
  for (const ComparisonCell& x : c.cells) {
    w.begin_object();
    for (std::size_t a = 0; a < c.row_axes.size(); ++a) w.field(c.row_axes[a], x.row[a]);
    w.field("speed", x.speed).field("planner", x.planner);
    w.field("successes_a", x.successes_a).field("trials_a", x.trials_a);
    w.field("successes_b", x.successes_b).field("trials_b", x.trials_b);
    w.field("pairs", x.pairs).field("a_only", x.a_only).field("b_only", x.b_only);
    if (x.mcnemar_p >= 0.0) w.field("mcnemar_p", x.mcnemar_p);
    w.end_object();
  }
  w.end_array().end_object();
  out << "\n";
}

void print_axis_comparison_markdown(const PairedAxisComparison& c, std::ostream& out) {
  out << c.scoring << "\n\nLevels of axis `" << c.axis << "` against `" << c.reference << "` in " << c.file
      << ", paired by trial (equal seeds): reference only / level only = pairs that succeeded at one level alone; "
         "p: exact McNemar (two-sided); Holm: adjusted over the "
      << c.tests.size() << " tests\n\n|";
  for (const auto& a : c.other_axes) out << " " << a << " |";
  out << " " << c.axis << " | " << c.reference << " | level | pairs | " << c.reference
      << " only | level only | p | Holm p |\n|";
  for (std::size_t i = 0; i < c.other_axes.size() + 8; ++i) out << " --- |";
  out << "\n";
  auto rate = [](std::int64_t s, std::int64_t n) {
    return n ? 100.0 * static_cast<double>(s) / static_cast<double>(n) : 0.0;
  };
  for (const AxisPairTest& t : c.tests) {
    out << "|";
    for (const auto& v : t.others) out << " " << v << " |";
    out << " " << t.level << " | " << pct(rate(t.successes_reference, t.pairs)) << " (" << t.successes_reference
        << ") | " << pct(rate(t.successes_level, t.pairs)) << " (" << t.successes_level << ") | " << t.pairs << " | "
        << t.reference_only << " | " << t.level_only << " | " << pval(t.mcnemar_p) << " | " << pval(t.holm_p) << " |\n";
  }
}

void print_axis_comparison_csv(const PairedAxisComparison& c, std::ostream& out) {
  for (const auto& a : c.other_axes) out << a << ",";
  out << c.axis << ",reference,successes_reference,successes_level,pairs,reference_only,level_only,mcnemar_p,holm_p\n";
  for (const AxisPairTest& t : c.tests) {
    for (const auto& v : t.others) out << v << ",";
    out << t.level << "," << c.reference << "," << t.successes_reference << "," << t.successes_level << "," << t.pairs
        << "," << t.reference_only << "," << t.level_only << "," << pval(t.mcnemar_p) << "," << pval(t.holm_p) << "\n";
  }
}

void print_axis_comparison_json(const PairedAxisComparison& c, std::ostream& out) {
  io::JsonWriter w(out, io::JsonNumberFormat{6});
  w.begin_object().field("scoring", c.scoring).field("file", c.file).field("axis", c.axis);
  w.field("reference", c.reference).key("other_axes").begin_array();
  for (const std::string& a : c.other_axes) w.value(a);
  w.end_array().key("tests").begin_array();
  for (const AxisPairTest& t : c.tests) {
    w.begin_object();
    for (std::size_t a = 0; a < c.other_axes.size(); ++a) w.field(c.other_axes[a], t.others[a]);
    w.field("level", t.level).field("successes_reference", t.successes_reference);
    w.field("successes_level", t.successes_level).field("pairs", t.pairs);
    w.field("reference_only", t.reference_only).field("level_only", t.level_only);
    w.field("mcnemar_p", t.mcnemar_p).field("holm_p", t.holm_p).end_object();
  }
  w.end_array().end_object();
  out << "\n";
}

}  // namespace conisim
