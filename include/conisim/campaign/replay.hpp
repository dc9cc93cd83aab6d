#pragma once
// `conisim run --replay CAMPAIGN.h5 --trial ID`: one trial of a campaign file rebuilt alone.
#include <filesystem>
#include <string>
#include <vector>

#include "conisim/campaign/records.hpp"

namespace conisim {

/// What replays one trial of a campaign file alone: its base scenario and overrides, and the
/// record to compare with.
struct ReplaySpec {
  std::filesystem::path base;
  std::string base_yaml;  // the campaign's configuration snapshot (its header); empty in older files: `base`
  std::vector<std::string> overrides;
  TrialRecord record;  // as campaign.h5 holds it (compute times included)
};
/// Finds trial `id` (its index, or its key) in campaign.h5 and rebuilds its scenario from the
/// campaign file named in the header: the header's configuration snapshot with the trial's overrides. Throws InputError
/// when the trial is not in the file, or the campaign file is gone or no longer expands to the same trials
/// (fingerprint).
ReplaySpec replay_spec(const std::filesystem::path& campaign_h5, const std::string& id);

}  // namespace conisim
