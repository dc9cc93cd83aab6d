#pragma once
// The `conisim` command line: thin wrappers that parse, call a library function and print.
// Exit status: 0 done (a failed trial is data, still 0), 2 bad input or a capability that is not
// there yet, 1 an internal error.
#include <iosfwd>
#include <string>
#include <vector>

namespace conisim {

int cli_main(int argc, char** argv);

/// `conisim bench physics`: median physics-tick cost of the default scenario.
int bench_physics(int repeats, double seconds, bool json, std::ostream& out, std::ostream& log);
/// `conisim bench lidar`: 20,000-ray Mid-360 frames in the dense forest, and FCL clearance queries.
int bench_lidar(int repeats, bool json, std::ostream& out, std::ostream& log);
/// `conisim bench planner [--method NAME]`: one trajectory (20 steps) on 1000 / 4000 / 16000 points.
int bench_planner(const std::string& method, int repeats, bool json, std::ostream& out, std::ostream& log);
/// The baselines' local grid map against OctoMap on a dense-forest frame.
int bench_gridmap(int repeats, bool json, std::ostream& out, std::ostream& log);
/// `conisim bench mpc [--set k=v]`: closed-loop CoNi-MPC solve times (orbit + far start).
int bench_mpc(const std::vector<std::string>& overrides, bool json, std::ostream& out, std::ostream& log);
/// `conisim bench trial [--repeats N] [--set k=v]`: whole default trials, wall time and real-time factor.
int bench_trial(int repeats, const std::vector<std::string>& overrides, bool json, std::ostream& out, std::ostream& log);
/// `conisim bench campaign [--campaign FILE] [--shard K/N] [--jobs-list 1,2]`: one campaign slice
/// from scratch per worker count: wall time, trials/s, speed-up, records identical (exit 1 if not).
/// `conisim bench scale`: a 1,000,000-point cloud file and a 10,000-obstacle map, read, planned,
/// built, ray cast and queried, each against a stated time or memory limit (exit 1 over one).
int bench_scale(bool json, std::ostream& out, std::ostream& log);
int bench_campaign(const std::string& file, const std::string& shard, const std::vector<int>& jobs_list, bool json,
                   std::ostream& out, std::ostream& log);

}  // namespace conisim
