// Fuzzes the scenario loader (YAML text, includes of the embedded parameter sets, every key
// checked). Property beyond "no crash": a scenario that loads dumps to YAML that loads back to
// the same dump (dump_yaml's contract).
#include <cstdint>
#include <cstdlib>
#include <string>

#include "conisim/config/loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const conisim::LoadedScenario s = conisim::load_scenario_text(text, "fuzz/scenario.yaml");
    const std::string dump = conisim::dump_yaml(s.scenario);
    if (conisim::dump_yaml(conisim::load_scenario_text(dump, "fuzz/dump.yaml").scenario) != dump) std::abort();
  } catch (const conisim::ConfigError&) {
  }
  return 0;
}
