#include "conisim/sim/run.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "conisim/config/loader.hpp"
#include "conisim/io/h5.hpp"

namespace conisim {
namespace {
namespace fs = std::filesystem;

// The datasets docs/output.md promises, with their widths.
const std::vector<std::pair<std::string, std::size_t>> kDocumented = {
    {"/time", 1},
    {"/uav/p_WB_W", 3},
    {"/uav/v_WB_W", 3},
    {"/uav/q_WB", 4},
    {"/uav/omega_B", 3},
    {"/uav/rotor_speed", 4},
    {"/ugv/p_WN_W", 3},
    {"/ugv/v_WN_W", 3},
    {"/ugv/q_WN", 4},
    {"/ugv/omega_N", 3},
    {"/ugv/command", 2},
    {"/relative/true/p_NB_N", 3},
    {"/relative/true/v_NB_N", 3},
    {"/relative/true/q_NB", 4},
    {"/relative/estimate/p_NB_N", 3},
    {"/relative/estimate/v_NB_N", 3},
    {"/relative/estimate/q_NB", 4},
    {"/noninertial/true/a_imu_N", 3},
    {"/noninertial/true/omega_N", 3},
    {"/noninertial/true/beta_N", 3},
    {"/noninertial/measured/a_imu_N", 3},
    {"/noninertial/measured/omega_N", 3},
    {"/noninertial/measured/beta_N", 3},
    {"/ugv/odometry", 4},
    {"/input/commanded", 4},
    {"/input/achieved", 4},
    {"/uav/clearance_m", 1},
    {"/uav/nearest_obstacle", 1},
    {"/lidar/points_N", 1},
    {"/uav/ugv_clearance_m", 1},
    {"/ugv/in_collision", 1},
};

TEST(Run, DefaultScenarioWritesTheDocumentedFile) {
  const fs::path out = fs::temp_directory_path() / "conisim_run_default.h5";
  fs::remove(out);
  const LoadedScenario l = load_scenario(CONISIM_SOURCE_DIR "/scenarios/open_loop_hover.yaml");
  const RunSummary s = run_scenario(l.scenario, l.resolved_yaml, out);
  EXPECT_EQ(s.outcome, TrialOutcome::completed);
  EXPECT_DOUBLE_EQ(s.sim_time_s, 10.0);
  EXPECT_EQ(s.samples, 1001);  // 100 Hz over 10 s, both ends

  io::H5Reader r(out);
  for (const auto& [path, width] : kDocumented) {
    ASSERT_TRUE(r.exists(path)) << path;
    std::size_t rows, cols;
    const auto data = r.matrix(path, &rows, &cols);
    EXPECT_EQ(rows, 1001u) << path;
    EXPECT_EQ(cols, width) << path;
    EXPECT_FALSE(r.string_attribute(path, "units").empty()) << path;
    r.string_attribute(path, "frame");
    EXPECT_FALSE(r.string_attribute(path, "description").empty()) << path;
    for (double x : data) ASSERT_TRUE(std::isfinite(x)) << path;
  }
  for (const char* key : {"format", "conisim_version", "git_commit", "host", "start_time_utc", "seed", "outcome"})
    EXPECT_FALSE(r.string_attribute("/", key).empty()) << key;
  EXPECT_EQ(r.string_attribute("/", "seed"), "1");
  EXPECT_EQ(r.text("/config/resolved_yaml"), l.resolved_yaml);
  std::size_t prow, pcol;
  r.matrix("/world/primitives", &prow, &pcol);
  EXPECT_EQ(prow, 150u);  // the medium forest
  EXPECT_EQ(pcol, 14u);
  EXPECT_GT(r.number_attribute("/", "min_clearance_m"), 0.0);
  EXPECT_EQ(r.number_attribute("/", "lidar_frames"), 100.0);
  std::size_t fr, fc;
  const auto ft = r.matrix("/lidar/frames/time", &fr, &fc);
  // Every 10th frame the stack received: frames 10..90; frame 100 completes at the last tick,
  // after the last control tick, so the stack never received it.
  ASSERT_EQ(fr, 9u);
  EXPECT_DOUBLE_EQ(ft[0], 1.0);
  const auto off = r.matrix("/lidar/frames/offsets", &fr, &fc);
  EXPECT_EQ(fr, 10u);
  r.matrix("/lidar/frames/points_N", &fr, &fc);
  EXPECT_EQ(static_cast<double>(fr), off.back());

  // Time runs at the record rate; the UGV really drove.
  std::size_t rows, cols;
  const auto t = r.matrix("/time", &rows, &cols);
  EXPECT_DOUBLE_EQ(t[1] - t[0], 0.01);
  const auto p = r.matrix("/ugv/p_WN_W", &rows, &cols);
  EXPECT_GT(std::hypot(p[3 * (rows - 1)], p[3 * (rows - 1) + 1]), 1.0);
  fs::remove(out);
}

TEST(Run, ResolvedConfigInTheFileReproducesTheRun) {
  const fs::path a = fs::temp_directory_path() / "conisim_run_a.h5";
  const LoadedScenario l = load_scenario(CONISIM_SOURCE_DIR "/scenarios/open_loop_hover.yaml");
  run_scenario(l.scenario, l.resolved_yaml, a);
  const std::string stored = io::H5Reader(a).text("/config/resolved_yaml");
  const LoadedScenario again = load_scenario_text(stored, "stored");
  Simulation s1(l.scenario), s2(again.scenario);
  for (bool more = true; more;) {
    const bool m1 = s1.advance(), m2 = s2.advance();
    ASSERT_EQ(m1, m2);
    ASSERT_EQ(s1.plant().uav().pack(), s2.plant().uav().pack());
    more = m1;
  }
  EXPECT_EQ(s1.tick(), s2.tick());
  fs::remove(a);
}

}  // namespace
}  // namespace conisim
