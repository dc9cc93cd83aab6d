#pragma once
// What both campaign.h5 harnesses do with a file: every reader conisim has for it.
#include <filesystem>

#include "conisim/core/fields.hpp"
#include "conisim/campaign/campaign.hpp"
#include "conisim/campaign/table.hpp"

namespace conisim::fuzz {

/// read_campaign_file, every row's record, then the table; InputError is the accepted answer.
inline void read_campaign_file_every_way(const std::filesystem::path& file) {
  try {
    const CampaignFileData d = read_campaign_file(file);
    for (std::size_t i = 0; i < d.rows; ++i) d.record(i);
    build_campaign_table(file);
  } catch (const InputError&) {
  }
}

}  // namespace conisim::fuzz
