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

}  // namespace conisim
