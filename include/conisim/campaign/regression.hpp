#pragma once
// `conisim regress`: success-rate floors per planner, checked against a campaign.h5. CI runs a
// reduced campaign (tests/regression/regression.yaml) and fails when any planner's successes,
// pooled over its cells, drop below the floor stored in tests/regression/floors.yaml. Missing
// trials count as failures. The planners' ordering is reported, never enforced.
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
};

struct FloorsFile {
  std::string campaign;    // the campaign name the floors belong to
  std::int64_t slack = 2;  // floor = measured - slack when refreshed
  std::vector<PlannerFloor> floors;
};

/// Reads floors.yaml as scenarios are read (config/document.hpp); throws ConfigError with file,
/// line and key.
FloorsFile load_floors(const std::filesystem::path& file);
/// Writes floors.yaml (atomically) with a comment saying how it was made.
void save_floors(const FloorsFile& f, const std::filesystem::path& file, const std::string& provenance);

enum class FloorStatus { pass, below_floor, missing_planner };
inline constexpr EnumLabel<FloorStatus> kFloorStatusLabels[] = {{FloorStatus::pass, "pass"},
                                                                {FloorStatus::below_floor, "below_floor"},
                                                                {FloorStatus::missing_planner, "missing_planner"}};
inline std::span<const EnumLabel<FloorStatus>> enum_labels(FloorStatus) { return kFloorStatusLabels; }

struct FloorCheck {
  std::string planner;
  std::int64_t successes = 0, trials = 0, expected_trials = 0;  // expected - trials were missing (counted as failures)
  Interval ci;
  std::int64_t floor = 0;
  FloorStatus status = FloorStatus::pass;
};

struct RegressionReport {
  std::vector<FloorCheck> checks;  // in the floors file's order
  bool passed() const;
};

/// Successes per planner pooled over every cell of the table (trials present; expected = cells x trials per cell).
std::vector<FloorCheck> planner_totals(const CampaignTable& t);
RegressionReport check_floors(const CampaignTable& t, const FloorsFile& floors);
/// New floors from a campaign's totals: measured - slack (at least 0).
FloorsFile floors_from(const CampaignTable& t, const std::string& campaign, std::int64_t slack);
void print_regression(const RegressionReport& r, std::ostream& out);

}  // namespace conisim
