// `conisim bench physics`: median physics-tick cost of the open-loop hover scenario.
#include <algorithm>
#include <chrono>
#include <ostream>
#include <sstream>

#include "bench.hpp"
#include "conisim/math/stats.hpp"
#include "conisim/sim/simulation.hpp"
#include "support.hpp"

namespace conisim::cli {

BenchResult bench_physics(const BenchOptions& o, std::ostream& log) {
  LoadOptions opts;
  // The physics tick alone (both robots, rate loop, IMU, estimate, clearance) under the open-loop
  // stack of scenarios/open_loop_hover.yaml: LiDAR off, it has its own benchmark.
  opts.overrides = {"sim.duration_s=" + std::to_string(o.seconds), "lidar.enabled=false"};
  const LoadedScenario loaded = load_embedded("scenarios/open_loop_hover.yaml", opts);
  std::vector<double> ns_per_tick;
  std::int64_t ticks = 0;
  for (int r = 0; r < o.repeats; ++r) {
    Simulation sim(loaded.scenario);
    const auto t0 = std::chrono::steady_clock::now();
    while (sim.advance()) {
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ticks = sim.tick();
    ns_per_tick.push_back(s * 1e9 / static_cast<double>(ticks));
    log << "bench physics: repeat " << r + 1 << "/" << o.repeats << ": " << ns_per_tick.back() << " ns/tick\n";
  }
  const double median = percentile(ns_per_tick, 0.5);
  const double fastest = *std::min_element(ns_per_tick.begin(), ns_per_tick.end());
  const double h = 1.0 / loaded.scenario.sim.physics_rate_hz;
  const double rtf = h * 1e9 / median;
  BenchRecord rec;
  rec.add("benchmark", std::string("physics")).add("scenario", std::string("open_loop_hover")).add("ticks", ticks);
  rec.add("repeats", std::int64_t{o.repeats}).add({"median_ns_per_tick", median, "ns"});
  rec.add({"min_ns_per_tick", fastest, "ns"}).add({"real_time_factor", rtf, "x"});
  std::ostringstream text;
  text << "physics (UAV + UGV RK4, rate loop, IMU, estimate, FCL clearance, open-loop stack): median " << median
       << " ns per " << h * 1e3 << " ms tick over " << o.repeats << " repeats of " << ticks << " ticks (" << rtf
       << "x real time)\n";
  rec.text = text.str();
  return {{rec}};
}

}  // namespace conisim::cli
