// Fuzzes the campaign loader: the `campaign:` section, the matrix, and the check of every
// cell's overrides against a base scenario (a copy of the embedded default, base.yaml beside
// the input). A campaign that loads must expand to cells x trials trials with distinct keys.
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <set>
#include <string>

#include "conisim/campaign/spec.hpp"
#include "conisim/config/loader.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool base_written = [] {
    for (const auto& [name, text] : conisim::embedded_files())
      if (name == "scenarios/default.yaml") std::ofstream(conisim::fuzz::scratch_dir() / "base.yaml") << text;
    return true;
  }();
  (void)base_written;
  const auto file = conisim::fuzz::write_input("campaign.yaml", data, size);
  try {
    const conisim::CampaignSpec spec = conisim::load_campaign(file);
    std::int64_t cells = 1;
    for (const auto& a : spec.axes) cells *= static_cast<std::int64_t>(a.levels.size());
    if (cells * spec.trials > 100000)
      return 0;  // loading bounded it (kMaxCampaignTrials); expanding that many is slow, not wrong
    const auto trials = conisim::expand_campaign(spec);
    if (static_cast<std::int64_t>(trials.size()) != cells * spec.trials) std::abort();
    std::set<std::string> keys;  // the loader refuses two levels of one name on an axis
    for (const auto& t : trials)
      if (!keys.insert(t.key).second) std::abort();
  } catch (const conisim::ConfigError&) {
  }
  return 0;
}
