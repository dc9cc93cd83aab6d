// The one table of `conisim bench` targets.
#include <array>

#include "bench.hpp"

namespace conisim::cli {
namespace {

constexpr std::array kTargets{
    BenchTarget{"physics", "median physics-tick cost of the open-loop hover scenario", bench_physics},
    BenchTarget{"lidar",
                "20,000-ray Mid-360 frames in the dense forest, hovering and flying, and FCL clearance queries",
                bench_lidar},
    BenchTarget{"planner", "one trajectory on a dense-forest frame, then CoNi-OA on 1000 / 4000 / 16000 points",
                bench_planner},
    BenchTarget{"gridmap", "the baselines' local grid map against OctoMap on a dense-forest frame", bench_gridmap},
    BenchTarget{"mpc", "closed-loop CoNi-MPC solve times (orbit + far start)", bench_mpc},
    BenchTarget{"trial", "whole default trials: wall time, real-time factor, per-component budget", bench_trial},
    BenchTarget{"campaign",
                "one campaign slice from scratch per worker count: wall time, trials/s, speed-up, "
                "records identical (exit 1 if not)",
                bench_campaign},
    BenchTarget{"scale",
                "a 1,000,000-point cloud file and a 10,000-obstacle map, each figure against a stated "
                "time or memory limit (exit 1 over one)",
                bench_scale},
    BenchTarget{"export", "the default trial with every LiDAR frame as MCAP: export wall time (limit 1 s), file size",
                bench_export},
    BenchTarget{"simd",
                "the kernels with AVX2 / AVX-512 variants, every level this CPU runs, interleaved: time per call "
                "and outputs bit for bit against the baseline's (exit 1 if any differ)",
                bench_simd},
};

}  // namespace

std::span<const BenchTarget> bench_targets() { return kTargets; }

const BenchTarget* find_bench_target(std::string_view name) {
  for (const BenchTarget& t : kTargets)
    if (t.name == name) return &t;
  return nullptr;
}

std::string bench_target_names() {
  std::string s;
  for (const BenchTarget& t : kTargets) s += (s.empty() ? "" : ", ") + std::string(t.name);
  return s;
}

}  // namespace conisim::cli
