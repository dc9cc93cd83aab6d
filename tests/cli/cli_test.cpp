// The command line as a user meets it: exit statuses, messages on stderr, JSON on stdout, and no
// output file left behind by bad input.
#include <gtest/gtest.h>

#include <cstdlib>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "conisim/io/h5.hpp"
#include "conisim/io/pointcloud.hpp"

namespace {
namespace fs = std::filesystem;

struct Result {
  int status = -1;
  std::string out, err;
};

Result run(const std::string& args) {
  // ctest runs these tests in parallel processes: one stderr file per process and call.
  static int calls = 0;
  const fs::path err_file = fs::temp_directory_path() / ("conisim_cli_stderr_" + std::to_string(::getpid()) + "_" +
                                                         std::to_string(calls++) + ".txt");
  const std::string cmd = std::string(CONISIM_BINARY) + " " + args + " 2>" + err_file.string();
  Result r;
  FILE* p = ::popen(cmd.c_str(), "r");
  std::array<char, 4096> buf;
  while (std::size_t n = std::fread(buf.data(), 1, buf.size(), p)) r.out.append(buf.data(), n);
  const int st = ::pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  std::ifstream in(err_file);
  r.err.assign(std::istreambuf_iterator<char>(in), {});
  fs::remove(err_file);
  return r;
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("conisim_cli_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }
  /// Runs `conisim run FILE --out X.h5` on bad input: status 2, the message, and no file left.
  void expect_rejected(const std::string& scenario_args, const std::string& message_part) {
    const fs::path out = dir_ / "out.h5";
    const Result r = run("run " + scenario_args + " --out " + out.string());
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find(message_part), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    for (const auto& e : fs::directory_iterator(dir_))
      EXPECT_EQ(e.path().extension() == ".h5" || e.path().string().find(".h5.tmp") != std::string::npos, false)
          << "left behind: " << e.path();
  }
  fs::path dir_;
};

TEST_F(Cli, VersionListsEveryLibrary) {
  const Result r = run("version --json");
  EXPECT_EQ(r.status, 0) << r.err;
  for (const char* lib : {"Eigen", "FCL", "OctoMap", "Ipopt", "liblbfgs", "yaml-cpp", "HDF5", "CLI11"})
    EXPECT_NE(r.out.find(std::string("\"name\":\"") + lib + "\""), std::string::npos) << lib;
  EXPECT_EQ(r.out.find("\"ok\":false"), std::string::npos) << r.out;
  // The malloc the binary really runs on, as configured (CONISIM_ALLOCATOR).
  EXPECT_NE(r.out.find(std::string("\"name\":\"allocator\",\"version\":\"") +
                       (std::string(CONISIM_ALLOCATOR_USED) == "jemalloc" ? "jemalloc " : "system malloc")),
            std::string::npos)
      << r.out;
}

TEST_F(Cli, EverySubcommandHasHelp) {
  for (const char* sub : {"run", "campaign", "merge", "table", "regress", "plan", "bench", "version"}) {
    const Result r = run(std::string(sub) + " --help");
    EXPECT_EQ(r.status, 0) << sub;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << sub;
  }
}

TEST_F(Cli, ExportOfAFileThatIsNotARunExits2WithTheReasonAndLeavesTheTargetAlone) {
  const fs::path target = dir_ / "keep.mcap";
  std::ofstream(target) << "an earlier file";
  const auto untouched = [&] {
    std::ifstream in(target);
    const std::string text((std::istreambuf_iterator<char>(in)), {});
    EXPECT_EQ(text, "an earlier file");
    for (const auto& e : fs::directory_iterator(dir_))
      EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << "left behind: " << e.path();
  };
  Result r = run("export " + write("notes.txt", "not hdf5") + " --out " + target.string());
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("not a readable HDF5 file"), std::string::npos) << r.err;
  untouched();
  {
    conisim::io::H5Writer w(dir_ / "other.h5");
    w.text("/note", "an HDF5 file of someone else's");
    w.attribute("/", "format", std::string("conisim-campaign"));
    w.commit();
  }
  r = run("export " + (dir_ / "other.h5").string() + " --out " + target.string());
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("not a conisim run file: its format is 'conisim-campaign'"), std::string::npos) << r.err;
  untouched();
  const fs::path run_file = dir_ / "hover.h5";
  ASSERT_EQ(
      run("run " CONISIM_SOURCE_DIR "/scenarios/mpc_hover.yaml --set sim.duration_s=0.2 --out " + run_file.string())
          .status,
      0);
  r = run("export " + run_file.string() + " --out " + (dir_ / "hover.txt").string());
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("ends in .mcap"), std::string::npos) << r.err;
  r = run("export " + run_file.string() + " --out " + target.string() + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("\"status\":\"complete\""), std::string::npos) << r.out;
  std::ifstream in(target, std::ios::binary);
  std::string head(8, '\0');
  in.read(head.data(), 8);
  EXPECT_EQ(head, std::string("\x89MCAP0\r\n", 8));
}

TEST_F(Cli, CampaignDryRunCountsTheShardsTrialsAndRunsNothing) {
  const fs::path out = dir_ / "dry";
  Result r =
      run("campaign " CONISIM_SOURCE_DIR "/scenarios/quick.yaml --out " + out.string() + " --shard 2/3 --dry-run");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("\"trials\":24,\"shard\":\"2/3\",\"selected\":8,\"dry_run\":true"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out)) << "a dry run writes nothing";
  // A bad level is refused at load time, as a real run would be.
  const std::string bad = write("bad.yaml", "campaign:\n  name: bad\n  base: " CONISIM_SOURCE_DIR
                                            "/scenarios/default.yaml\n  seed: 1\n  trials: 2\n  matrix:\n"
                                            "    - axis: planner\n      key: planner.type\n      values: [coni_oa, "
                                            "no_such_planner]\n");
  r = run("campaign " + bad + " --out " + out.string() + " --dry-run");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("no_such_planner"), std::string::npos) << r.err;
}

TEST_F(Cli, TableOfAMissingOrForeignFileExits2) {
  Result r = run("table " + (dir_ / "no_such.h5").string());
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("no_such.h5"), std::string::npos) << r.err;
  // A run file is an HDF5 file, but not a campaign's.
  const fs::path run_file = dir_ / "run.h5";
  ASSERT_EQ(
      run("run " CONISIM_SOURCE_DIR "/scenarios/mpc_hover.yaml --set sim.duration_s=0.2 --out " + run_file.string())
          .status,
      0);
  r = run("table " + run_file.string());
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("not a campaign file"), std::string::npos) << r.err;
}

TEST_F(Cli, RegressExits1BelowAFloorAnd2ForBadFloors) {
  // A real two-trial campaign, then floors that it meets, floors it misses, and broken floors.
  const std::string spec =
      write("c.yaml", "campaign:\n  name: floors\n  base: " CONISIM_SOURCE_DIR
                      "/scenarios/navigation_pillar.yaml\n  seed: 3\n  trials: 1\n  matrix:\n"
                      "    - {axis: planner, paired: true, key: planner.type, values: [none, ego_planner]}\n");
  const fs::path out = dir_ / "out";
  ASSERT_EQ(run("campaign " + spec + " --out " + out.string()).status, 0);
  const std::string h5 = (out / "campaign.h5").string();
  const fs::path floors = dir_ / "floors.yaml";
  Result r = run("regress " + h5 + " --floors " + floors.string() + " --write --slack 0");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("| ego_planner | 1 | 1 (0) |"), std::string::npos) << r.out;  // arrives past the pillar
  EXPECT_NE(r.out.find("| none | 0 | 1 (0) |"), std::string::npos) << r.out;         // flies into it
  r = run("regress " + h5 + " --floors " + floors.string());
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  // Raise none's floor above what it measured: a regression, exit 1, and the table says which.
  std::ifstream in(floors);
  std::string text((std::istreambuf_iterator<char>(in)), {});
  const auto at = text.find("none: {floor: 0");
  ASSERT_NE(at, std::string::npos) << text;
  text.replace(at, 15, "none: {floor: 1");
  write("floors.yaml", text);
  r = run("regress " + h5 + " --floors " + floors.string());
  EXPECT_EQ(r.status, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("below_floor"), std::string::npos) << r.out;
  // A floors file with an unknown key: exit 2, file, line and key.
  const std::string bad = write("bad.yaml", "campaign: \"x y\"\nfloors:\n  vo: {floor: 3, florr: 2}\n");
  r = run("regress " + h5 + " --floors " + bad);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("bad.yaml:3"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("floors.vo.florr"), std::string::npos) << r.err;
}

TEST_F(Cli, BenchScaleReadsAMillionPointsAndBuildsTenThousandObstacles) {
  // Handled, not rejected or crashed; its times are the benchmark's (exit 1 past a limit on a
  // busy machine is a measurement, so both 0 and 1 pass here, never 2 or a signal).
  const Result r = run("bench scale --json");
  EXPECT_TRUE(r.status == 0 || r.status == 1) << r.status << r.err;
  EXPECT_NE(r.out.find("\"points\":1000000,\"obstacles\":10000"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"within_limits\":"), std::string::npos) << r.out;
}

TEST_F(Cli, CampaignWithAMissingFileExits2AndWritesNothing) {
  const fs::path out = dir_ / "campaign_out";
  const Result r = run("campaign " + (dir_ / "no_such.yaml").string() + " --out " + out.string());
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("cannot read the campaign file"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(Cli, RunsTheMpcScenarioWithTheRealController) {
  const fs::path out = dir_ / "mpc.h5";
  const Result r =
      run("run " CONISIM_SOURCE_DIR "/scenarios/mpc_hover.yaml --set sim.duration_s=1 --json --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.rfind("{\"outcome\":\"completed\"", 0), 0u) << r.out;
  EXPECT_TRUE(fs::exists(out));
}

TEST_F(Cli, BenchMpcPrintsItsJsonRecord) {
  // Shortened (1 s per case) so the test stays quick; the benchmark itself runs 20 s + 5 s.
  const Result r = run("bench mpc --json --set sim.duration_s=1");
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* key : {"\"benchmark\":\"mpc\"", "\"horizon\":20",
                          "\"median_ms\":", "\"p95_ms\":", "\"p99_ms\":", "\"median_iterations\":", "\"failures\":0"})
    EXPECT_NE(r.out.find(key), std::string::npos) << key << " in " << r.out;
}

TEST_F(Cli, PlotTrialDrawsItsThreeFigures) {
  // scripts/plot_trial.py on a short default trial, with Debian's python3 (skipped without it).
  if (std::system("/usr/bin/python3 -c 'import h5py, matplotlib, numpy' >/dev/null 2>&1") != 0) GTEST_SKIP();
  const fs::path h5 = dir_ / "trial.h5";
  ASSERT_EQ(run("run " CONISIM_SOURCE_DIR "/scenarios/default.yaml --set sim.duration_s=1 --out " + h5.string()).status,
            0);
  const std::string cmd = "/usr/bin/python3 " CONISIM_SOURCE_DIR "/scripts/plot_trial.py " + h5.string() +
                          " --out-prefix " + (dir_ / "trial").string() + " >/dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  for (const char* s : {"trial_top.png", "trial_flight.png", "trial_3d.png"})
    EXPECT_GT(fs::file_size(dir_ / s), 10000u) << s;
}

TEST_F(Cli, BenchTrialPrintsItsJsonRecord) {
  const Result r = run("bench trial --json --repeats 1 --set sim.duration_s=1");
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* key : {"\"benchmark\":\"trial\"", "\"outcome\":\"timeout\"",
                          "\"median_real_time_factor\":", "\"planner_median_ms\":", "\"control_median_ms\":"})
    EXPECT_NE(r.out.find(key), std::string::npos) << key << " in " << r.out;
}

TEST_F(Cli, RunWritesFileAndJsonSummary) {
  const fs::path out = dir_ / "default.h5";
  // The default scenario is a random-goal trial: cut to 1 s, the UGV has not arrived (timeout, a
  // failed trial is data: exit status 0).
  const Result r =
      run("run " CONISIM_SOURCE_DIR "/scenarios/default.yaml --set sim.duration_s=1 --json --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.rfind("{\"outcome\":\"timeout\"", 0), 0u) << r.out;
  for (const char* key : {"\"min_clearance_m\":", "\"real_time_factor\":", "\"metrics\":{", "\"tracking_rmse_m\":",
                          "\"planner_median_ms\":", "\"control_p99_ms\":", "\"lidar_points_per_frame\":"})
    EXPECT_NE(r.out.find(key), std::string::npos) << key;
  EXPECT_NE(r.out.find("\"sim_time_s\":1,"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"real_time_factor\":"), std::string::npos);
  EXPECT_TRUE(fs::exists(out));
  // Re-running from the output file's own configuration.
  const fs::path again = dir_ / "again.h5";
  const Result r2 = run("run " + out.string() + " --json --out " + again.string());
  ASSERT_EQ(r2.status, 0) << r2.err;
  EXPECT_EQ(conisim::io::H5Reader(out).text("/config/resolved_yaml"),
            conisim::io::H5Reader(again).text("/config/resolved_yaml"));
}

TEST_F(Cli, RunWithoutScenarioUsesEmbeddedDefault) {
  const Result r = run("run --print-config");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("name: \"default\""), std::string::npos) << r.out;
}

TEST_F(Cli, BadInputClassesExit2WithLocationAndLeaveNoFile) {
  const std::string ok = CONISIM_SOURCE_DIR "/scenarios/default.yaml";
  expect_rejected(write("malformed.yaml", "uav:\n  mass_kg: [1,\n"), "malformed.yaml:");
  expect_rejected(write("unknown.yaml", "include: [sim]\nuav:\n  mas_kg: 1\n"),
                  "unknown.yaml:3:3: uav.mas_kg: unknown key; did you mean 'mass_kg'?");
  expect_rejected(write("type.yaml", "sim:\n  duration_s: long\n"),
                  "type.yaml:2:15: sim.duration_s: expected a number in (0, 86400] (s), got 'long'");
  expect_rejected(write("range.yaml", "uav:\n  thrust_to_weight: 0.5\n"),
                  "range.yaml:2:21: uav.thrust_to_weight: value 0.5 is out of range");
  expect_rejected((dir_ / "missing.yaml").string(), "missing.yaml: cannot read the scenario file: no such file");
  expect_rejected(write("inc.yaml", "include: [nope]\n"), "inc.yaml:1:11: include: parameter set 'nope' not found");
  expect_rejected(ok + " --set uav.mass_kg=-3", "--set #1 'uav.mass_kg=-3'");
  expect_rejected(ok + " --set sim.control_rate_hz=300", "sim.control_rate_hz: rate 300");
}

// The input files a user brings besides YAML -- point clouds, scan patterns, OctoMaps, HDF5
// files and campaign matrices -- each rejected with its location, status 2, and no output.
TEST_F(Cli, BadInputFilesOfEveryKindExit2WithLocationAndLeaveNoOutput) {
  const std::string ok = CONISIM_SOURCE_DIR "/scenarios/default.yaml --set sim.duration_s=0.5";
  // Scan pattern CSV: a row that is not three numbers.
  const std::string pattern = write("pattern.csv", "time,azimuth,zenith\n0,0,90\n1e-5,abc,90\n");
  expect_rejected(ok + " --set lidar.pattern.type=csv --set lidar.pattern.csv_file=" + pattern, "pattern.csv:3");
  // OctoMap: not an OctoMap at all, and a real one cut short.
  expect_rejected(ok + " --set world.source=octomap --set world.octomap_file=" + write("garbage.bt", "not an octree\n"),
                  "garbage.bt");
  const fs::path tree = dir_ / "tree.bt";
  ASSERT_EQ(run("world " CONISIM_SOURCE_DIR "/scenarios/leader_following_sparse.yaml --out " + tree.string()).status,
            0);
  {
    std::ifstream in(tree, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), {});
    fs::remove(tree);
    std::ofstream(dir_ / "cut.bt", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  }
  expect_rejected(ok + " --set world.source=octomap --set world.octomap_file=" + (dir_ / "cut.bt").string(), "cut.bt");
  // Point clouds: a PCD whose header lies about its size, and a CSV row with two columns.
  const std::string pcd = write("lying.pcd",
                                "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1000\nHEIGHT 1\n"
                                "POINTS 1000\nDATA binary\n0123456789ab");
  const std::string csv = write("short.csv", "x,y,z\n1,2,3\n4,5\n");
  for (const auto& [cloud, where] :
       {std::pair{pcd, std::string("lying.pcd")}, std::pair{csv, std::string("short.csv:3")}}) {
    const Result r =
        run("plan --points " + cloud + " --position 0,0,1 --goal 1,0,1 --out " + (dir_ / "traj.csv").string());
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find(where), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "traj.csv"));
  }
  // HDF5: a file that is not HDF5, given to every command that reads a campaign file.
  const std::string not_h5 = write("campaign.h5", "this is not an HDF5 file\n");
  for (const std::string& cmd :
       {"table " + not_h5, "run --replay " + not_h5 + " --trial 0 --out " + (dir_ / "replay.h5").string(),
        "merge " + not_h5 + " --out " + (dir_ / "merged.h5").string(),
        "regress " + not_h5 + " --floors " CONISIM_SOURCE_DIR "/tests/regression/floors.yaml"}) {
    const Result r = run(cmd);
    EXPECT_EQ(r.status, 2) << cmd << ": " << r.err;
    EXPECT_NE(r.err.find("campaign.h5"), std::string::npos) << cmd << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "replay.h5"));
    EXPECT_FALSE(fs::exists(dir_ / "merged.h5"));
  }
  // A campaign whose matrix sets an unknown key: rejected at load time, at the line of the value.
  const std::string campaign = write("c.yaml", "campaign:\n  name: c\n  base: " CONISIM_SOURCE_DIR
                                               "/scenarios/leader_following_sparse.yaml\n  matrix:\n    - axis: n\n"
                                               "      key: world.random_forest.pilars\n      values: [100]\n");
  const Result r = run("campaign " + campaign + " --out " + (dir_ / "c_out").string());
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("c.yaml:7:16: world.random_forest.pilars: unknown key"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "c_out"));
}

TEST_F(Cli, UnknownOptionsAndTargetsExit2) {
  EXPECT_EQ(run("run --no-such-flag").status, 2);
  EXPECT_EQ(run("bench nonsense").status, 2);
  EXPECT_EQ(run("").status, 2);
}

TEST_F(Cli, WorldExportsOctomapAndPrimitives) {
  const std::string bt = (dir_ / "map.bt").string(), yaml = (dir_ / "map.yaml").string();
  const Result r =
      run("world " CONISIM_SOURCE_DIR "/scenarios/default.yaml --out " + bt + " --dump " + yaml + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("\"obstacles\":150"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(bt));
  // The exported map loads back as an OctoMap world.
  const Result again = run(
      "world " CONISIM_SOURCE_DIR "/scenarios/default.yaml --set world.source=octomap --set world.octomap_file=" + bt +
      " --out " + (dir_ / "again.bt").string() + " --json");
  ASSERT_EQ(again.status, 0) << again.err;
  // A file that is not an OctoMap: clear error, status 2.
  std::ofstream(dir_ / "junk.bt") << "not a map";
  const Result bad =
      run("world " CONISIM_SOURCE_DIR "/scenarios/default.yaml --set world.source=octomap --set world.octomap_file=" +
          (dir_ / "junk.bt").string() + " --out " + (dir_ / "x.bt").string());
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("junk.bt"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir_ / "x.bt"));
}

TEST_F(Cli, LidarExportsAFrameAsPcd) {
  const std::string pcd = (dir_ / "frame.pcd").string();
  const Result r =
      run("lidar " CONISIM_SOURCE_DIR "/scenarios/default.yaml --time 0.5 --binary --out " + pcd + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("\"frame_end_s\":0.5"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"rays\":20000"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(pcd));
  const Result p = run("lidar --pattern-out " + (dir_ / "pattern.csv").string() + " --pattern-seconds 0.01");
  ASSERT_EQ(p.status, 0) << p.err;
  EXPECT_EQ(run("lidar --time 0.01 --out " + pcd).status, 2);  // before the first frame
  std::ofstream(dir_ / "bad.csv") << "1,2\n";
  const Result bad =
      run("run --set lidar.pattern.type=csv --set lidar.pattern.csv_file=" + (dir_ / "bad.csv").string() + " --out " +
          (dir_ / "r.h5").string());
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("bad.csv:1:"), std::string::npos) << bad.err;
}

TEST_F(Cli, PlanOnPcdAndCsvGivesTheSameTrajectory) {
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 60; ++i) pts.emplace_back(2.0f, -0.3f + 0.01f * i, 1.0f);
  const std::string pcd = (dir_ / "p.pcd").string(), csv = (dir_ / "p.csv").string();
  conisim::io::write_pcd(pcd, pts, true);
  {
    std::ofstream f(csv);
    f << "x,y,z\n";
    f.precision(9);
    for (const auto& p : pts) f << p.x() << "," << p.y() << "," << p.z() << "\n";
  }
  const std::string common =
      " --position 0,0.1,1 --goal 4,0,1 --set planner.coni_oa.d_scal_m=0.05 --set planner.coni_oa.w_max=4 --json";
  const Result a = run("plan --points " + pcd + common + " --out " + (dir_ / "a.csv").string());
  const Result b = run("plan --points " + csv + common + " --out " + (dir_ / "b.csv").string());
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  EXPECT_NE(a.out.find("\"method\":\"coni_oa\",\"status\":\"ok\",\"points\":60,\"steps\":20"), std::string::npos)
      << a.out;
  std::ifstream fa(dir_ / "a.csv"), fb(dir_ / "b.csv");
  const std::string sa((std::istreambuf_iterator<char>(fa)), {}), sb((std::istreambuf_iterator<char>(fb)), {});
  EXPECT_EQ(sa, sb);
  EXPECT_EQ(sa.rfind("t,px,py,pz,vx,vy,vz,qw,qx,qy,qz\n", 0), 0u);
  // Malformed inputs: exit 2, a message, no trajectory file.
  std::ofstream(dir_ / "bad.csv") << "1,2,3\n4,oops,6\n";
  const Result bad = run("plan --points " + (dir_ / "bad.csv").string() + " --position 0,0,1 --goal 1,0,1 --out " +
                         (dir_ / "c.csv").string());
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("bad.csv:2:"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir_ / "c.csv"));
  EXPECT_EQ(run("plan --points " + pcd + " --position 0,0 --goal 1,0,1 --out " + (dir_ / "d.csv").string()).status, 2);
  EXPECT_EQ(
      run("plan --points " + pcd + " --position 0,0,1 --goal 1,0,1 --method rrt --out " + (dir_ / "d.csv").string())
          .status,
      2);
}

TEST_F(Cli, PlanReadsAFrameStoredInARunFile) {
  const std::string h5 = (dir_ / "run.h5").string();
  ASSERT_EQ(run("run " CONISIM_SOURCE_DIR "/scenarios/default.yaml --set sim.duration_s=2.05 --out " + h5).status, 0);
  const Result r =
      run("plan --points " + h5 + " --frame-time 1.5 --goal 2,0,1 --json --out " + (dir_ / "t.csv").string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("frame ending at 1 s"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("\"steps\":20"), std::string::npos) << r.out;
  EXPECT_EQ(run("plan --points " + h5 + " --frame-time 0.5 --goal 2,0,1 --out " + (dir_ / "u.csv").string()).status, 2);
}

TEST_F(Cli, CalibrateSuggestsWeights) {
  const Result r = run("calibrate --json --out " + (dir_ / "profile.csv").string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("\"suggested_d_scal_m\":0.112"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(dir_ / "profile.csv"));
  EXPECT_EQ(run("calibrate --onset-m 0.2 --reverse-m 0.5").status, 2);
}

TEST_F(Cli, BenchPhysicsPrintsJson) {
  const Result r = run("bench physics --repeats 1 --seconds 0.5 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.rfind("{\"benchmark\":\"physics\"", 0), 0u) << r.out;
  EXPECT_NE(r.out.find("\"median_ns_per_tick\":"), std::string::npos);
}

}  // namespace
