// Fuzzes the Livox scan-mode CSV reader (time, azimuth, zenith rows).
#include <cstdint>

#include "conisim/core/fields.hpp"
#include "conisim/sensors/scan_pattern.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    conisim::ScanPattern::from_csv(conisim::fuzz::write_input("pattern.csv", data, size), 200000.0);
  } catch (const conisim::InputError&) {
  }
  return 0;
}
