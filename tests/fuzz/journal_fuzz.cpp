// libFuzzer harness: read_journal on the bytes after a valid fingerprint line, once as a journal
// of this format and once as a format-1 one. Besides not crashing, every record it returns must be
// one of the expansion's trials, with its key and seed, at most once, in index order: no content
// puts a wrong record in campaign.h5. The seeds are valid journals, so libFuzzer's bit flips and
// byte edits of real lines are covered (tests/fuzz/README.md).
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "conisim/campaign/campaign.hpp"
#include "conisim/core/fields.hpp"
#include "fuzz_input.hpp"

namespace {
/// Eight trials: trial i has key "t=i" and seed 100 + i (the seeds' lines are theirs).
std::vector<conisim::CampaignTrial> expansion() {
  std::vector<conisim::CampaignTrial> e(8);
  for (int i = 0; i < 8; ++i) {
    e[static_cast<std::size_t>(i)].index = i;
    e[static_cast<std::size_t>(i)].key = "t=" + std::to_string(i);
    e[static_cast<std::size_t>(i)].seed = 100 + static_cast<std::uint64_t>(i);
  }
  return e;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::vector<conisim::CampaignTrial> trials = expansion();
  const std::string fingerprint = std::string(conisim::kJournalMagic) + "\tfuzz\t0123456789abcdef\tshard 1/1";
  const std::string format1 = std::string(conisim::kJournalMagicFormat1) + "\tfuzz\t0123456789abcdef\tshard 1/1";
  const auto file = conisim::fuzz::scratch_dir() / "journal.tsv";
  for (const std::string& head : {fingerprint, format1}) {
    {
      std::ofstream out(file, std::ios::binary | std::ios::trunc);
      out << head << "\n";
      out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    }
    try {
      const conisim::JournalRead r = conisim::read_journal(file, fingerprint, trials);
      std::int64_t last = -1;
      for (const conisim::TrialRecord& rec : r.records) {
        if (rec.index <= last || rec.index >= 8) std::abort();
        const auto& t = trials[static_cast<std::size_t>(rec.index)];
        if (rec.key != t.key || rec.seed != t.seed) std::abort();
        last = rec.index;
      }
    } catch (const conisim::InputError&) {
    }
  }
  return 0;
}
