#pragma once
// What several benchmark targets share: embedded scenarios, the dense-forest frames the planner
// and grid-map benchmarks plan on, a scratch directory, a stopwatch.
#include <chrono>
#include <filesystem>
#include <string>
#include <utility>

#include "conisim/config/loader.hpp"
#include "conisim/msgs/observation.hpp"

namespace conisim::cli {

/// A scenario embedded in the binary (scenarios/..., configs/...), so that a benchmark measures
/// the same thing wherever it is run from.
LoadedScenario load_embedded(const std::string& path, const LoadOptions& opts);

/// Two consecutive LiDAR frames (0.1 s apart) of scenarios/leader_following_dense.yaml, seed 1, as
/// the UAV stack sees them 2 s into the trial (200 pillars, the UGV driving): what the baselines
/// and CoNi-OA plan on in the dense cells of Table I.
std::pair<Observation, Observation> dense_forest_frames();

/// Milliseconds since t0.
inline double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

/// A fresh directory under the system's temporary directory, removed with everything in it when
/// the benchmark ends, also when it ends by an exception. mkdtemp(3) replaces the trailing
/// "XXXXXX" of its template with a unique suffix.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& prefix);
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace conisim::cli
