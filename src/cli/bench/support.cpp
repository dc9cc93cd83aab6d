#include "support.hpp"

#include <stdlib.h>

#include <vector>

#include "conisim/sim/simulation.hpp"

namespace conisim::cli {

LoadedScenario load_embedded(const std::string& path, const LoadOptions& opts) {
  for (const auto& [name, text] : embedded_files())
    if (name == path) return load_scenario_text(text, name, opts);
  throw InputError(path + " is not embedded in this binary");
}

std::pair<Observation, Observation> dense_forest_frames() {
  LoadOptions opts;
  opts.overrides = {"planner.type=none", "sim.duration_s=3.0"};
  const LoadedScenario loaded = load_embedded("scenarios/leader_following_dense.yaml", opts);
  Simulation sim(loaded.scenario);
  std::vector<Observation> frames;
  std::int64_t seq = 0;
  while (sim.advance() && frames.size() < 2)
    if (sim.time() >= 2.0 && sim.stack().observation().frame_seq != seq) {
      seq = sim.stack().observation().frame_seq;
      frames.push_back(sim.stack().observation());
    }
  if (frames.size() < 2) throw InputError("bench planner: the dense-forest trial ended before two frames");
  return {frames[0], frames[1]};
}

ScratchDir::ScratchDir(const std::string& prefix) {
  std::string templ = (std::filesystem::temp_directory_path() / (prefix + "-XXXXXX")).string();
  if (!::mkdtemp(templ.data())) throw InputError("cannot make a temporary directory under " + templ);
  path_ = templ;
}

ScratchDir::~ScratchDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

}  // namespace conisim::cli
