// `conisim bench trial [--repeats N] [--set k=v]`: whole default trials, wall time, real-time
// factor and where the wall time goes.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <ostream>
#include <sstream>

#include "bench.hpp"
#include "conisim/math/stats.hpp"
#include "conisim/sim/run.hpp"
#include "conisim/sim/simulation.hpp"
#include "support.hpp"

namespace conisim::cli {

BenchResult bench_trial(const BenchOptions& o, std::ostream& log) {
  const int repeats = o.repeats;
  // One whole trial of the default scenario (random goal, medium forest, CoNi-OA + CoNi-MPC,
  // LiDAR, FCL): wall time per simulated second and where it goes.
  LoadOptions opts;
  opts.overrides = o.overrides;
  const LoadedScenario loaded = load_default_scenario(opts);
  std::vector<double> rtf, wall;
  std::vector<ComponentTimes> parts;
  std::vector<double> record_s;
  TrialMetrics m;
  double sim_s = 0.0;
  TrialOutcome outcome = TrialOutcome::completed;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    Simulation sim(loaded.scenario);
    sim.time_components(true);
    RunRecorder recorder(sim.plan().total / sim.plan().record + 2, loaded.scenario.uav_controller.mpc.horizon);
    double rec = 0.0;
    do {  // as run_scenario does, recording included
      sim.run_events();
      const auto tr = std::chrono::steady_clock::now();
      if (sim.tick() % sim.plan().record == 0) recorder.sample(sim);
      if (sim.tick() % sim.plan().control == 0) recorder.sample_frame(sim, loaded.scenario.sim.record_lidar_every);
      rec += std::chrono::duration<double>(std::chrono::steady_clock::now() - tr).count();
      sim.step_physics();
    } while (!sim.ended());
    const double w = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    parts.push_back(sim.component_times());
    record_s.push_back(rec);
    wall.push_back(w);
    rtf.push_back(sim.time() / w);
    m = sim.metrics();
    sim_s = sim.time();
    outcome = sim.outcome();
    log << "bench trial: repeat " << r + 1 << "/" << repeats << ": " << to_string(outcome) << " after " << sim_s
        << " s, " << w << " s wall\n";
  }
  // Per-component budget of the median repeat: wall seconds per simulated second.
  const double median_wall = percentile(wall, 0.5);
  const std::size_t mid = static_cast<std::size_t>(
      std::min_element(wall.begin(), wall.end(),
                       [&](double a, double b) { return std::abs(a - median_wall) < std::abs(b - median_wall); }) -
      wall.begin());
  const ComponentTimes& c = parts[mid];
  const double per = 1.0 / std::max(sim_s, 1e-9);
  const std::pair<const char*, double> budget[] = {
      {"physics", c.physics_s * per},       {"lidar", c.lidar_s * per},     {"clearance", c.clearance_s * per},
      {"perception", c.perception_s * per}, {"planner", c.planner_s * per}, {"nmpc", c.control_s * per},
      {"recording", record_s[mid] * per}};
  const double median_rtf = percentile(rtf, 0.5);
  BenchObject per_sim_s;
  for (const auto& [name, v] : budget) per_sim_s.push_back({name, v});
  BenchRecord rec;
  rec.add("benchmark", std::string("trial")).add("scenario", loaded.scenario.name);
  rec.add("outcome", std::string(to_string(outcome))).add("sim_time_s", sim_s).add("repeats", std::int64_t{repeats});
  rec.add({"median_wall_s", median_wall, "s"}).add({"median_real_time_factor", median_rtf, "x"});
  rec.add({"planner_median_ms", m.planner_median_ms, "ms"}).add({"control_median_ms", m.control_median_ms, "ms"});
  rec.add({"control_p99_ms", m.control_p99_ms, "ms"}).add("lidar_points_per_frame", m.lidar_points_per_frame);
  rec.add("wall_s_per_sim_s", per_sim_s);
  std::ostringstream text;
  text << "trial (" << loaded.scenario.name << ", " << to_string(outcome) << " after " << sim_s << " s): median "
       << median_wall << " s wall, " << median_rtf << "x real time; planner " << m.planner_median_ms << " ms, NMPC "
       << m.control_median_ms << " ms median per 10 ms tick; wall s per simulated s:";
  for (const auto& [name, v] : budget) text << " " << name << " " << v;
  text << "\n";
  rec.text = text.str();
  return {{rec}};
}

}  // namespace conisim::cli
