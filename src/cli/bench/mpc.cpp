// `conisim bench mpc [--set k=v]`: closed-loop CoNi-MPC solve times (orbit + far start).
#include <cmath>
#include <ostream>
#include <sstream>

#include "bench.hpp"
#include "conisim/math/stats.hpp"
#include "conisim/mpc/mpc_controller.hpp"
#include "conisim/planning/task.hpp"
#include "conisim/sim/simulation.hpp"
#include "support.hpp"

namespace conisim::cli {

BenchResult bench_mpc(const BenchOptions& o, std::ostream& log) {
  // Closed loop with the simulator (body-rate loop and motor lag between the NMPC and the rigid
  // body): the orbit of scenarios/mpc_orbit.yaml (r = 1 m at 0.5 rad/s about a UGV that turns at
  // 0.5 rad/s and accelerates), 20 s = 2000 warm-started solves; then a stressed start 5 m from
  // the reference (500 solves).
  struct Case {
    const char* name;
    std::vector<std::string> set;
  };
  const Case cases[] = {{"orbit", {}}, {"far_start", {"sim.duration_s=5.0", "initial.uav_p_NB_N=[-2.0, -3.0, 3.0]"}}};
  std::vector<double> ms, ms_case[2];
  std::vector<double> iters;
  std::int64_t failures = 0, solves = 0;
  int horizon = 0;
  double rmse_orbit = 0.0;
  HessianKind hessian = HessianKind::gauss_newton;
  for (int c = 0; c < 2; ++c) {
    LoadOptions opts;
    opts.overrides = cases[c].set;
    opts.overrides.insert(opts.overrides.end(), o.overrides.begin(), o.overrides.end());
    const LoadedScenario loaded = load_embedded("scenarios/mpc_orbit.yaml", opts);
    horizon = loaded.scenario.uav_controller.mpc.horizon;
    hessian = loaded.scenario.uav_controller.mpc.hessian;
    Simulation sim(loaded.scenario);
    const auto* mpc = dynamic_cast<const MpcController*>(&sim.stack().controller());
    if (!mpc) throw InputError("bench mpc needs uav_controller.type: mpc");
    double se = 0.0;
    std::int64_t n_se = 0;
    while (!sim.ended()) {
      const bool control = sim.tick() % sim.plan().control == 0;
      sim.run_events();
      if (control) {
        const NmpcSummary& s = mpc->last_summary();
        ms.push_back(s.solve_time_s * 1e3);
        ms_case[c].push_back(s.solve_time_s * 1e3);
        iters.push_back(s.iterations);
        ++solves;
        if (!s.usable()) ++failures;
        if (c == 0 && sim.time() >= 5.0) {
          const TaskSample goal = task_sample(loaded.scenario.task, sim.time());
          se += (sim.plant().true_relative().p_NB_N - goal.p_N).squaredNorm();
          ++n_se;
        }
      }
      sim.step_physics();
    }
    if (c == 0) rmse_orbit = std::sqrt(se / static_cast<double>(std::max<std::int64_t>(n_se, 1)));
    log << "bench mpc: " << cases[c].name << ": " << ms_case[c].size() << " solves, median "
        << percentile(ms_case[c], 0.5) << " ms, p99 " << percentile(ms_case[c], 0.99) << " ms\n";
  }
  const double med = percentile(ms, 0.5), p95 = percentile(ms, 0.95), p99 = percentile(ms, 0.99);
  const double median_iterations = percentile(iters, 0.5);
  BenchRecord rec;
  rec.add("benchmark", std::string("mpc"))
      .add("horizon", std::int64_t{horizon})
      .add("hessian", std::string(to_string(hessian)));
  rec.add("solves", solves).add({"median_ms", med, "ms"}).add({"p95_ms", p95, "ms"}).add({"p99_ms", p99, "ms"});
  rec.add({"max_ms", percentile(ms, 1.0), "ms"}).add("median_iterations", median_iterations).add("failures", failures);
  rec.add({"orbit_median_ms", percentile(ms_case[0], 0.5), "ms"})
      .add({"far_start_median_ms", percentile(ms_case[1], 0.5), "ms"});
  rec.add({"far_start_p99_ms", percentile(ms_case[1], 0.99), "ms"}).add({"orbit_rmse_m", rmse_orbit, "m"});
  std::ostringstream text;
  text << "mpc (H = " << horizon << ", " << to_string(hessian) << " Hessian, closed loop): " << solves
       << " solves, median " << med << " ms, p95 " << p95 << " ms, p99 " << p99 << " ms, median " << median_iterations
       << " iterations, " << failures << " failures; orbit tracking RMSE after 5 s " << rmse_orbit << " m\n";
  rec.text = text.str();
  return {{rec}};
}

}  // namespace conisim::cli
