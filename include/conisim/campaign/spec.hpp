#pragma once
// Campaign files: a base scenario, overrides for every trial, a matrix of axes (each level a set
// of overrides; any scenario key may be an axis) and trials per cell, under one seed. Expanding
// one gives every trial's key, overrides and seed. Seeds follow common random numbers: an axis
// marked `paired` (the planner, in Table I) is left out of the seed, so trial k of a cell sees
// the same map, UGV start and goals, and noise streams under every paired level.
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "conisim/core/error.hpp"
#include "conisim/core/fields.hpp"

namespace conisim {

struct CampaignLevel {
  std::string name;
  std::vector<std::string> overrides;  // "key.path=value", as --set takes them
  std::vector<SourceMark> marks;       // where each override is written in the campaign file
};

struct CampaignAxis {
  std::string name;
  bool paired = false;  // left out of the trial seed (common random numbers across its levels)
  std::vector<CampaignLevel> levels;
};

/// Which trials keep their full time series (the `conisim run` file layout) in campaign.h5.
enum class TimeSeriesMode { none, failures, all };
inline constexpr EnumLabel<TimeSeriesMode> kTimeSeriesModeLabels[] = {
    {TimeSeriesMode::none, "none"}, {TimeSeriesMode::failures, "failures"}, {TimeSeriesMode::all, "all"}};
inline std::span<const EnumLabel<TimeSeriesMode>> enum_labels(TimeSeriesMode) { return kTimeSeriesModeLabels; }

struct CampaignSpec {
  std::string name;
  std::filesystem::path file;  // the campaign file itself
  std::filesystem::path base;  // base scenario, resolved against the campaign file's directory
  std::uint64_t seed = 1;
  int trials = 1;                          // per cell
  std::vector<std::string> overrides;      // for every trial, before the levels'
  std::vector<SourceMark> override_marks;  // where each is written in the campaign file
  std::vector<CampaignAxis> axes;
  TimeSeriesMode time_series = TimeSeriesMode::none;  // not part of the records: a resume may change it
  /// SHA-256 of every plugin library a trial loads (planner.plugin, uav_controller.plugin), sorted:
  /// code conisim did not build decides the records too, so it is part of the campaign's identity.
  std::vector<std::string> code_hashes;
};

/// One trial: its cell (row-major over the axes, the first axis slowest), the level index per
/// axis, its index within the cell, its seed and its readable key.
struct CampaignTrial {
  std::int64_t index = 0;  // position in the expansion: cell * trials + trial
  std::int64_t cell = 0;
  std::vector<int> levels;
  int trial = 0;
  std::uint64_t seed = 0;
  std::string key;  // "planner=coni_oa/density=sparse/trial=3"
};

/// At most this many trials in one campaign (cells x trials): a bigger expansion is a typo, and
/// the expansion and the journal's index are held in memory.
inline constexpr std::int64_t kMaxCampaignTrials = 10'000'000;
/// Up to this many cells, loading a campaign loads every cell's scenario; beyond it, each level
/// alone (base + campaign.set + that level).
inline constexpr std::int64_t kMaxCheckedCells = 1024;

/// Reads a campaign file (`campaign:` section; docs/campaign.md) and loads the base scenario with
/// every cell's overrides, so a bad key or value anywhere fails here, before any trial runs. The
/// file is read as scenarios are (config/document.hpp): duplicate keys are refused, unknown keys
/// get a suggestion, values are read by the loader's typed readers. Throws ConfigError with file,
/// line, column and key for anything malformed; an error in an override names the line of the
/// campaign file where that override is written.
CampaignSpec load_campaign(const std::filesystem::path& file);

/// Every trial of the campaign, in a fixed order (cells row-major, trials inner).
std::vector<CampaignTrial> expand_campaign(const CampaignSpec& spec);

/// The overrides that make a trial's scenario from the base: the campaign's, its levels' (axis
/// order), then sim.seed.
std::vector<std::string> trial_overrides(const CampaignSpec& spec, const CampaignTrial& trial);

}  // namespace conisim
