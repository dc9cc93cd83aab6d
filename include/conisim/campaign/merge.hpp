#pragma once
// `conisim merge`: the campaign.h5 files of `campaign --shard K/N` runs joined into one.
#include <cstdint>
#include <filesystem>
#include <vector>

namespace conisim {

struct MergeSummary {
  int shards = 0, of = 0;  // shards merged, of how many the campaign was cut into
  std::int64_t trials = 0;
  bool complete = false;  // every shard present and complete
};
/// Joins the campaign.h5 files of shards (files or their directories) into one, sorted by trial.
/// Refuses shards of different campaigns, of different cuts, a shard given twice, and trials
/// present in two shards (InputError).
MergeSummary merge_campaign_files(const std::vector<std::filesystem::path>& inputs, const std::filesystem::path& out);

/// `conisim merge --join AXIS`: campaigns that differ only in the levels of one paired axis (for
/// example a new planner flown on Table I's seeds) joined into one file whose AXIS has every
/// input's levels, in input order, so that `conisim table` (McNemar between the levels,
/// --paired-axis) compares them trial by trial. Refused (InputError) unless every input has the
/// same axes, the same levels of every other axis, the same trials per cell and campaign seed,
/// disjoint levels of AXIS, and, trial by trial, the same seed: the same trials.
MergeSummary join_campaign_files(const std::vector<std::filesystem::path>& inputs, const std::string& axis,
                                 const std::filesystem::path& out);
/// Whether a campaign fingerprint is that of a joined file (a joined file replays from its sources).
bool is_joined_fingerprint(const std::string& fingerprint);

}  // namespace conisim
