#include <algorithm>
#include <chrono>
#include <ostream>
#include <vector>

#include "conisim/cli/commands.hpp"
#include "conisim/config/loader.hpp"
#include "conisim/sim/simulation.hpp"

namespace conisim {

int bench_physics(int repeats, double seconds, bool json, std::ostream& out, std::ostream& log) {
  LoadOptions opts;
  opts.overrides = {"sim.duration_s=" + std::to_string(seconds)};
  const LoadedScenario loaded = load_default_scenario(opts);
  std::vector<double> ns_per_tick;
  std::int64_t ticks = 0;
  for (int r = 0; r < repeats; ++r) {
    Simulation sim(loaded.scenario);
    const auto t0 = std::chrono::steady_clock::now();
    while (sim.advance()) {
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ticks = sim.tick();
    ns_per_tick.push_back(s * 1e9 / static_cast<double>(ticks));
    log << "bench physics: repeat " << r + 1 << "/" << repeats << ": " << ns_per_tick.back() << " ns/tick\n";
  }
  std::sort(ns_per_tick.begin(), ns_per_tick.end());
  const double median = ns_per_tick[ns_per_tick.size() / 2];
  const double h = 1.0 / loaded.scenario.sim.physics_rate_hz;
  const double rtf = h * 1e9 / median;
  if (json) {
    out << "{\"benchmark\":\"physics\",\"scenario\":\"default\",\"ticks\":" << ticks << ",\"repeats\":" << repeats
        << ",\"median_ns_per_tick\":" << median << ",\"min_ns_per_tick\":" << ns_per_tick.front()
        << ",\"real_time_factor\":" << rtf << "}\n";
  } else {
    out << "physics (UAV + UGV RK4, rate loop, IMU, estimate, open-loop stack): median " << median
        << " ns per " << h * 1e3 << " ms tick over " << repeats << " repeats of " << ticks << " ticks ("
        << rtf << "x real time)\n";
  }
  return 0;
}

}  // namespace conisim
