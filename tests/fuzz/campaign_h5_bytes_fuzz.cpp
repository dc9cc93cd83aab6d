// Fuzzes the campaign.h5 readers (read_campaign_file, every record, the table) on the raw bytes
// of a file, so the HDF5 format itself is mutated. libhdf5 1.10 has memory errors of its own on
// forged files, so scripts/sanitize.sh does not run this one for time; its seeds and crashers run
// in ctest like every harness's (tests/fuzz/README.md). campaign_h5_fuzz.cpp fuzzes the contents.
#include <cstdint>

#include "campaign_file_reads.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  conisim::fuzz::read_campaign_file_every_way(conisim::fuzz::write_input("campaign.h5", data, size));
  return 0;
}
