#pragma once
// `conisim regress`: success-rate floors per planner, checked against a campaign.h5. CI runs a
// reduced campaign (tests/regression/regression.yaml) and fails when any planner's successes,
// pooled over its cells, drop below the floor stored in tests/regression/floors.yaml. Missing
// trials count as failures. With a reference planner (`none`, no avoidance at all), every other
// planner must also beat it, paired trial by trial (exact McNemar, pooled over the cells): a floor
// alone passes a planner that lost its benefit when the cells got easier for everyone. The
// planners' ordering among themselves is reported, never enforced.
#include <cstdint>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include <span>

#include "conisim/core/fields.hpp"
#include "conisim/campaign/table.hpp"

namespace conisim {

struct PlannerFloor {
  std::string planner;
  std::int64_t floor = 0;     // least successes that pass
  std::int64_t measured = 0;  // successes when the floor was set (for the reader)
  std::int64_t trials = 0;    // trials the campaign gives this planner
  // With a reference: whether this planner must beat it. Refreshing sets it to whether it did
  // (a planner that never beat `none` in these cells is tested and reported, not required to).
  bool must_beat_reference = true;
};

struct FloorsFile {
  std::string campaign;    // the campaign name the floors belong to
  std::int64_t slack = 2;  // floor = measured - slack when refreshed
  std::string scoring;     // ScoringRule::describe() the floors were set under; empty: as run
  std::string reference;   // planner every other one must beat (paired); empty: no such check
  double alpha = 0.05;     // ... with an exact two-sided McNemar p below this
  std::vector<PlannerFloor> floors;
};

/// Reads floors.yaml as scenarios are read (config/document.hpp); throws ConfigError with file,
/// line and key.
FloorsFile load_floors(const std::filesystem::path& file);
/// Writes floors.yaml (atomically) with a comment saying how it was made.
void save_floors(const FloorsFile& f, const std::filesystem::path& file, const std::string& provenance);

enum class FloorStatus { pass, below_floor, missing_planner, not_better_than_reference };
inline constexpr EnumLabel<FloorStatus> kFloorStatusLabels[] = {
    {FloorStatus::pass, "pass"},
    {FloorStatus::below_floor, "below_floor"},
    {FloorStatus::missing_planner, "missing_planner"},
    {FloorStatus::not_better_than_reference, "not_better_than_reference"}};
inline std::span<const EnumLabel<FloorStatus>> enum_labels(FloorStatus) { return kFloorStatusLabels; }

struct FloorCheck {
  std::string planner;
  std::int64_t successes = 0, trials = 0, expected_trials = 0;  // expected - trials were missing (counted as failures)
  Interval ci;
  std::int64_t floor = 0;
  FloorStatus status = FloorStatus::pass;
  // Against the reference planner, pooled over the cells (checked when `has_reference`):
  bool has_reference = false, must_beat_reference = false;
  std::int64_t pairs = 0, planner_only = 0, reference_only = 0;  // discordant: one of the two succeeded
  double mcnemar_p = -1.0;                                       // exact, two-sided
  // The least successes this planner can lose before the check fails, in the worst case (losses
  // in pairs only it won): by its floor, and by the reference test. 0: failing now.
  std::int64_t loss_caught_by_floor = 0, loss_caught_by_reference = 0;
};

struct RegressionReport {
  std::vector<FloorCheck> checks;  // in the floors file's order
  bool passed() const;
};

/// Successes per planner pooled over every cell of the table (trials present; expected = cells x trials per cell).
std::vector<FloorCheck> planner_totals(const CampaignTable& t);
/// `vs_reference`: McNemar tests of the planner axis against `floors.reference`
/// (compare_axis_levels); required, and throws InputError when empty, if the floors name one.
RegressionReport check_floors(const CampaignTable& t, const FloorsFile& floors,
                              std::span<const AxisPairTest> vs_reference = {});
/// The least k >= 1 such that b - k discordant wins against c are no longer a McNemar win at
/// `alpha` (b - k <= c or p >= alpha); 0 when b against c is not a win already.
std::int64_t loss_until_not_better(std::int64_t b, std::int64_t c, double alpha);
/// New floors from a campaign's totals: measured - slack (at least 0); `reference` and `alpha`
/// carried into the file, and each planner required to beat the reference when `vs_reference`
/// (its tests, as for check_floors) shows that it does now.
FloorsFile floors_from(const CampaignTable& t, const std::string& campaign, std::int64_t slack,
                       const std::string& reference = "", double alpha = 0.05,
                       std::span<const AxisPairTest> vs_reference = {});
void print_regression(const RegressionReport& r, std::ostream& out);

}  // namespace conisim
