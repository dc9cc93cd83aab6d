// Fuzzes the campaign journal reader (the resume path): the input follows a valid fingerprint
// line, as a damaged journal of the right campaign would.
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <string>

#include "conisim/core/fields.hpp"
#include "conisim/campaign/campaign.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string fingerprint = "conisim-campaign-journal/1\tfuzz\t0123456789abcdef\tshard 1/1";
  const auto file = conisim::fuzz::scratch_dir() / "journal.tsv";
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out << fingerprint << "\n";
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    for (const conisim::TrialRecord& r : conisim::read_journal(file, fingerprint))
      if (r.index < 0) std::abort();  // the reader drops lines with a negative index
  } catch (const conisim::InputError&) {
  }
  return 0;
}
