// `conisim bench export [--repeats N]`: the default trial, stored with every LiDAR frame, exported
// as MCAP: the export's wall time (read, encode, compress, write) against its one-second limit, and
// the file's size.
#include <chrono>
#include <ostream>
#include <sstream>

#include "bench.hpp"
#include "conisim/math/stats.hpp"
#include "conisim/sim/run.hpp"
#include "support.hpp"
#include "../subcommands.hpp"

namespace conisim::cli {

BenchResult bench_export(const BenchOptions& o, std::ostream& log) {
  LoadOptions opts;
  opts.overrides = o.overrides;
  opts.overrides.push_back("sim.record_lidar_every=1");
  const LoadedScenario loaded = load_default_scenario(opts);
  const ScratchDir scratch("conisim-bench-export");
  const auto run = scratch.path() / "default.h5", out = scratch.path() / "default.mcap";
  const RunSummary trial = run_scenario(loaded.scenario, loaded.resolved_yaml, run);
  log << "bench export: default trial " << to_string(trial.outcome) << " after " << trial.sim_time_s << " s\n";
  std::vector<double> wall;
  RunMcapSummary s;
  for (int r = 0; r < std::max(1, o.repeats); ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    s = export_run_file(run, out, McapCompression::zstd, nullptr);
    wall.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  const double median = percentile(wall, 0.5);
  const auto h5_bytes = static_cast<std::int64_t>(std::filesystem::file_size(run));
  BenchRecord rec;
  rec.add("benchmark", std::string("export")).add("scenario", std::string("default"));
  rec.add("repeats", static_cast<std::int64_t>(wall.size()));
  rec.add(BenchFigure{"median_wall_s", median, "s", 1.0});
  rec.add("bytes", static_cast<std::int64_t>(s.bytes)).add("run_h5_bytes", h5_bytes);
  rec.add("messages", static_cast<std::int64_t>(s.statistics.message_count));
  rec.add("chunks", static_cast<std::int64_t>(s.statistics.chunk_count));
  rec.add("lidar_frames", s.lidar_frames_exported);
  std::ostringstream text;
  text << "export of the default trial (" << s.lidar_frames_exported << " LiDAR frames, " << s.statistics.message_count
       << " messages): median " << median << " s over " << wall.size() << " repeats; " << s.bytes << " bytes of MCAP ("
       << h5_bytes << " bytes of HDF5)\n";
  rec.text = text.str();
  return {{rec}, median <= 1.0 ? BenchOutcome::measured : BenchOutcome::limit_broken};
}

}  // namespace conisim::cli
