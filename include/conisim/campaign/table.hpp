#pragma once
// `conisim table`: the success-rate table of a campaign.h5 in the paper's layout (rows: every axis
// but planner and speed; columns: speed x planner), each cell with its Wilson 95 % interval and
// n, the paper's Table I value beside it, the exact McNemar test of coni_oa against the cell's
// planner (paired by trial), and the count of every outcome. Never a rate without its n and the
// trials missing from it.
#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "conisim/config/scenario.hpp"
#include "conisim/math/stats.hpp"

namespace conisim {

/// How `conisim table` scores the records: as run (the default), or re-scored from the recorded
/// minima to another collision rule or with a tracking criterion. A collision rule can only be
/// re-scored to one at least as strict as the run's (the run stopped at its own rule, so what a
/// looser one would have seen afterwards was never simulated): run with `sim.collision_reference:
/// centre` to keep every rule open.
struct ScoringRule {
  bool rescore_collision = false;
  CollisionReference collision = CollisionReference::sphere;
  double margin_m = 0.1;               // (m) the paper's 0.1 m
  double tracking_rmse_below_m = 0.0;  // a success needs the tracking RMSE below this (m); 0: off
  bool as_run() const { return !rescore_collision && !(tracking_rmse_below_m > 0.0); }
  /// One sentence for the table's header.
  std::string describe() const;
};

/// A cell is flagged when more of its counted trials than this had a failed plan or control tick.
inline constexpr std::int64_t kFlagMethodFailureTrials = 0;

struct TableCell {
  std::vector<std::string> row;  // level names of the row axes
  std::string speed;             // "" without a speed axis
  std::string planner;
  std::int64_t successes = 0, trials = 0, missing = 0;  // trials: records counted; missing: expected - present
  // Trials whose map leaves the UGV no reachable goal (outcome no_ugv_goal): the UGV cannot
  // drive, whatever the planner, so they are left out of n and shown beside it.
  std::int64_t excluded = 0;
  // Trials that never ran (their configuration could not be built: a record with ran = 0): not a
  // result of the planner, so never counted into n either; shown beside it.
  std::int64_t not_run = 0;
  // Counted trials in which the method itself failed at least once: a plan with status failed
  // or a control tick without a command (planner_failed, controller_failed). A cell with any is
  // flagged: its rate scores a method that did not always run (docs/extending.md).
  std::int64_t method_failure_trials = 0;
  double method_failure_fraction() const {
    return trials ? static_cast<double>(method_failure_trials) / static_cast<double>(trials) : 0.0;
  }
  bool flagged() const { return method_failure_trials > kFlagMethodFailureTrials; }
  Interval ci;
  double paper_percent = -1.0;  // Table I's value; < 0: none
  double mcnemar_p = -1.0;      // coni_oa against this planner; < 0: not applicable
  std::int64_t discordant_coni_only = 0, discordant_other_only = 0;
  std::map<std::string, std::int64_t> outcomes;  // outcome label (or "not_run") -> count
  /// Every counted failure by cause (failure_cause()): cause -> count.
  std::map<std::string, std::int64_t> causes;
  /// The collisions' median closing speed of the obstacle in N at the minimum clearance (m/s),
  /// and the median fraction of the time the UGV drove at >= 90 % of v_max; NaN: none diagnosed.
  double collision_closing_speed_median_mps = std::numeric_limits<double>::quiet_NaN();
  double collision_ugv_at_v_max_median = std::numeric_limits<double>::quiet_NaN();
};

struct CampaignTable {
  std::string campaign;
  std::string scoring;  // ScoringRule::describe()
  std::vector<std::string> row_axes;
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> speeds;  // {""} without a speed axis
  std::vector<std::string> planners;
  std::int64_t trials_per_cell = 0;
  bool complete = false;         // the file's `complete` attribute: every trial of its shard is in
  std::vector<TableCell> cells;  // rows x speeds x planners, in that order
  const TableCell& at(std::size_t row, std::size_t speed, std::size_t planner) const {
    return cells[(row * speeds.size() + speed) * planners.size() + planner];
  }
};

/// Why a counted trial failed, from its record (docs/campaign.md, "Failure causes"). A collision
/// is split by the state at the minimum clearance:
///  - collision_planner: the latest plan, against the obstacles where they were then (N's pose
///    frozen: a single-frame planner's own view), broke the collision rule on its horizon;
///  - collision_approach: the plan was free, and the obstacle approached the UAV in N faster than
///    kApproachSpeedMps (the frame's motion, which no single frame shows, brought it);
///  - collision_tracking: the plan was free and the obstacle did not approach: the UAV left it;
///  - a suffix _saturated when an applied input was at its bound then;
///  - collision_undiagnosed for records older than the diagnostics.
/// Any other failure is its outcome label. `threshold_centre_m`: the rule the trial is scored
/// by, as a distance of the UAV's centre (m).
inline constexpr double kApproachSpeedMps = 0.1;  // (m/s)
std::string failure_cause(const std::string& outcome_label, bool diagnosed, double plan_clearance_m,
                          double uav_radius_m, double threshold_centre_m, double closing_speed_mps,
                          std::int64_t saturated_inputs);

/// McNemar tests between the levels of one paired axis (any axis, not only the planner): within
/// each combination of the other axes' levels, every level's trials against the reference
/// level's trials of the same index (equal seeds required), with Holm's correction over all.
struct AxisPairTest {
  std::vector<std::string> others;  // the other axes' level names
  std::string level;
  std::int64_t successes_reference = 0, successes_level = 0, pairs = 0;
  std::int64_t reference_only = 0, level_only = 0;  // discordant pairs
  double mcnemar_p = -1.0;                          // exact, two-sided; < 0: no pairs
  double holm_p = -1.0;                             // Holm-adjusted over every test of the axis
};
struct PairedAxisComparison {
  std::string file, scoring, axis, reference;
  std::vector<std::string> other_axes;
  std::vector<AxisPairTest> tests;
};
/// `reference` empty: the axis' first level. Throws InputError when the axis or level does not
/// exist, or when the axis is not paired (a
/// level's trial has a different seed from the reference's trial of the same index).
PairedAxisComparison compare_axis_levels(const std::filesystem::path& h5, const std::string& axis,
                                         const std::string& reference, const ScoringRule& rule = {});
void print_axis_comparison_markdown(const PairedAxisComparison& c, std::ostream& out);
void print_axis_comparison_csv(const PairedAxisComparison& c, std::ostream& out);
void print_axis_comparison_json(const PairedAxisComparison& c, std::ostream& out);

/// One cell of two runs of the same campaign (the same axes, levels and seeds), compared trial by
/// trial: did a change (a solver, a parameter, a build) move the success rate beyond the noise?
struct ComparisonCell {
  std::vector<std::string> row;
  std::string speed, planner;
  std::int64_t successes_a = 0, trials_a = 0, successes_b = 0, trials_b = 0;
  std::int64_t pairs = 0;               // trials present (and counted) in both runs
  std::int64_t a_only = 0, b_only = 0;  // pairs that succeeded in one run only
  double mcnemar_p = -1.0;              // exact, two-sided; < 0: no pairs
};

struct CampaignComparison {
  std::string a, b;  // the files
  std::string scoring;
  std::vector<std::string> row_axes, speeds, planners;  // planners: those both runs flew, in A's order
  std::vector<std::string> planners_left_out;           // flown in one run only: no pairs, no cells
  std::vector<std::string> cells_left_out;              // A's cells (row levels and speed, by name) that B lacks
  std::int64_t cells_compared = 0;                      // A's cells B has too
  std::int64_t cells_in_b = 0;
  std::vector<ComparisonCell> cells;  // rows x speeds x planners, in that order
};

/// The paper's Table I success rate (%) for a cell; < 0 when the paper has none.
double paper_success_percent(const std::string& task, const std::string& obstacles, const std::string& speed,
                             const std::string& planner);

/// Reads campaign.h5 and builds the table. Throws InputError when the file is not a campaign file
/// or has no `planner` axis.
CampaignTable build_campaign_table(const std::filesystem::path& h5, const ScoringRule& rule = {});

/// Compares two campaign.h5 files cell by cell, pairing trials by index, over the planners both
/// flew (a run of some planners against a run of all: the others are listed, not compared) and
/// the cells both have, matched by their levels' names (a run of some cells against a run of all:
/// A's others are listed). Throws InputError when their axes differ, when they share no planner or
/// no cell, or when a paired trial's seed differs (not the same trials).
CampaignComparison compare_campaigns(const std::filesystem::path& a, const std::filesystem::path& b,
                                     const ScoringRule& rule = {});

void print_table_markdown(const CampaignTable& t, std::ostream& out);
/// Long form: task,obstacles,speed,planner,successes,trials,success_rate,ci_low,ci_high,paper_success_rate
/// (rates in percent; the row axes' names head their columns).
void print_table_csv(const CampaignTable& t, std::ostream& out);
void print_table_json(const CampaignTable& t, std::ostream& out);
void print_comparison_markdown(const CampaignComparison& c, std::ostream& out);
void print_comparison_csv(const CampaignComparison& c, std::ostream& out);
void print_comparison_json(const CampaignComparison& c, std::ostream& out);

}  // namespace conisim
