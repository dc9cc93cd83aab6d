// Fuzzes the OctoMap world loader: the bytes as a binary (.bt) and as a full (.ot) OcTree file.
#include <cstdint>

#include "conisim/core/fields.hpp"
#include "conisim/math/rng.hpp"
#include "conisim/world/world.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  for (const char* name : {"map.bt", "map.ot"}) {
    conisim::WorldParams p;
    p.source = conisim::WorldSource::octomap;
    p.octomap_file = conisim::fuzz::write_input(name, data, size).string();
    conisim::Rng rng(1);
    try {
      conisim::build_world(p, rng);
    } catch (const conisim::InputError&) {
    }
  }
  return 0;
}
