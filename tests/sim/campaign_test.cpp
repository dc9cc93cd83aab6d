#include "conisim/sim/campaign.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "conisim/config/fields.hpp"
#include "conisim/config/loader.hpp"
#include "conisim/io/h5.hpp"

namespace conisim {
namespace {

namespace fs = std::filesystem;

/// Two planners x `trials` short leader-following trials (2.5 s each, about 0.3 s of wall time).
fs::path write_tiny(const fs::path& dir, int trials) {
  fs::create_directories(dir);
  const fs::path p = dir / "tiny.yaml";
  std::ofstream(p) << "campaign:\n  name: tiny\n  base: " CONISIM_SOURCE_DIR "/scenarios/leader_following_sparse.yaml\n"
                   << "  seed: 7\n  trials: " << trials << "\n  set: [sim.duration_s=2.5]\n  matrix:\n"
                   << "    - {axis: planner, paired: true, key: planner.type, values: [coni_oa, vo]}\n";
  return p;
}

class CampaignRun : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("conisim_campaign_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::vector<TrialRecord> run(const fs::path& spec_file, const fs::path& out, int jobs, CampaignRunSummary* summary = nullptr) {
    const CampaignSpec spec = load_campaign(spec_file);
    CampaignRunOptions o;
    o.out_dir = out;
    o.jobs = jobs;
    std::ostringstream log;
    const CampaignRunSummary s = run_campaign(spec, o, log);
    if (summary) *summary = s;
    return sorted(read_journal(out / "journal.tsv", campaign_fingerprint(spec, o)));
  }
  static std::vector<TrialRecord> sorted(std::vector<TrialRecord> r) {
    std::sort(r.begin(), r.end(), [](const TrialRecord& a, const TrialRecord& b) { return a.index < b.index; });
    return r;
  }
  /// Every field but the measured compute times (wall clock), in the journal's exact text form.
  static std::string without_timings(TrialRecord r) {
    r.wall_time_s = r.planner_median_ms = r.planner_p99_ms = r.control_median_ms = r.control_p99_ms = 0.0;
    return journal_line(r);
  }
  static void expect_same_records(const std::vector<TrialRecord>& a, const std::vector<TrialRecord>& b) {
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(without_timings(a[i]), without_timings(b[i])) << i;
  }
  /// The CLI in its own process group, so a kill reaches its workers too.
  static pid_t spawn_cli(const std::vector<std::string>& args) {
    const pid_t pid = fork();
    if (pid == 0) {
      ::setpgid(0, 0);
      std::vector<char*> argv;
      std::string bin = CONISIM_BINARY;
      argv.push_back(bin.data());
      std::vector<std::string> copy = args;
      for (auto& a : copy) argv.push_back(a.data());
      argv.push_back(nullptr);
      const int devnull = ::open("/dev/null", O_WRONLY);
      ::dup2(devnull, 1), ::dup2(devnull, 2);
      ::execv(bin.c_str(), argv.data());
      _exit(127);
    }
    ::setpgid(pid, pid);
    return pid;
  }
  static int records_in(const fs::path& journal) {
    std::ifstream in(journal);
    std::string line;
    int n = 0;
    while (std::getline(in, line))
      if (line.rfind("R\t", 0) == 0 && line.size() > 4 && line.substr(line.size() - 3) == "END") ++n;
    return n;
  }
  static void wait_for_records(const fs::path& journal, int n) {
    const auto t0 = std::chrono::steady_clock::now();
    while (records_in(journal) < n && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120))
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  fs::path dir_;
};

TEST_F(CampaignRun, TwoWorkerProcessesGiveTheRecordsOfOne) {
  const fs::path spec = write_tiny(dir_, 3);
  CampaignRunSummary s1, s2;
  const auto one = run(spec, dir_ / "j1", 1, &s1);
  const auto two = run(spec, dir_ / "j2", 2, &s2);
  EXPECT_EQ(s1.selected, 6);
  EXPECT_EQ(s1.finished, 6);
  EXPECT_EQ(s2.finished, 6);
  expect_same_records(one, two);
  // Paired planners share their trial's seed; the campaign file holds every record.
  EXPECT_EQ(one[0].seed, one[3].seed);
  EXPECT_NE(one[0].seed, one[1].seed);
  io::H5Reader h5(dir_ / "j2" / "campaign.h5");
  std::size_t rows = 0, cols = 0;
  const auto clr = h5.matrix("/trials/min_clearance_m", &rows, &cols);
  ASSERT_EQ(rows, 6u);
  for (std::size_t i = 0; i < rows; ++i) EXPECT_EQ(clr[i], one[i].min_clearance_m);
  EXPECT_EQ(h5.number_attribute("/", "complete"), 1.0);
}

// The determinism contract (docs/robustness.md): one seed, one set of records, whatever the
// run -- again, with another worker count, or cut into shards and merged. All four planners and
// the fault injector draw on their random streams, so any shared or global RNG would show.
TEST_F(CampaignRun, TheSameSeedGivesBitIdenticalRecordsAcrossRunsJobsAndShards) {
  const fs::path spec_file = dir_ / "det.yaml";
  std::ofstream(spec_file) << "campaign:\n  name: det\n  base: " CONISIM_SOURCE_DIR "/scenarios/leader_following_sparse.yaml\n"
                           << "  seed: 99\n  trials: 1\n  set: [sim.duration_s=2.5, faults.point_nonfinite_probability=0.001,\n"
                           << "        faults.imu_spike_probability=0.01, faults.empty_frame_probability=0.05]\n  matrix:\n"
                           << "    - {axis: planner, paired: true, key: planner.type, values: [coni_oa, ego_planner, vo, avo]}\n";
  const CampaignSpec spec = load_campaign(spec_file);
  run(spec_file, dir_ / "a", 1);
  run(spec_file, dir_ / "b", 1);
  run(spec_file, dir_ / "c", 2);
  std::ostringstream log;
  for (int k = 1; k <= 3; ++k) {  // 3 shards of 4 trials: uneven slices
    CampaignRunOptions o;
    o.out_dir = dir_ / ("s" + std::to_string(k));
    o.shard = k, o.shards = 3, o.jobs = 2;
    run_campaign(spec, o, log);
  }
  merge_campaign_files({dir_ / "s3", dir_ / "s1", dir_ / "s2"}, dir_ / "merged.h5");
  const CampaignFileData ref = read_campaign_file(dir_ / "a" / "campaign.h5");
  ASSERT_EQ(ref.rows, 4u);
  std::int64_t faults = 0;
  for (std::size_t i = 0; i < ref.rows; ++i) faults += ref.record(i).faults_injected;
  EXPECT_GT(faults, 0);  // the fault streams did draw
  const std::set<std::string> timings = {"planner_median_ms", "planner_p99_ms", "control_median_ms", "control_p99_ms", "wall_time_s"};
  for (const fs::path& other : {dir_ / "b" / "campaign.h5", dir_ / "c" / "campaign.h5", dir_ / "merged.h5"}) {
    const CampaignFileData d = read_campaign_file(other);
    ASSERT_EQ(d.rows, ref.rows) << other;
    for (const auto& [name, col] : ref.numeric) {
      if (timings.count(name)) continue;
      const auto& v = d.column(name);
      for (std::size_t i = 0; i < ref.rows; ++i)  // bit for bit: memcmp, so NaN == NaN and -0 != +0
        EXPECT_EQ(std::memcmp(&v[i], &col[i], sizeof(double)), 0) << other << " " << name << "[" << i << "]: " << v[i] << " vs " << col[i];
    }
    EXPECT_EQ(d.strings.at("key"), ref.strings.at("key")) << other;
    EXPECT_EQ(d.strings.at("seed"), ref.strings.at("seed")) << other;
    EXPECT_EQ(d.strings.at("message"), ref.strings.at("message")) << other;
  }
}

TEST_F(CampaignRun, ASigkilledCampaignResumesLosingAndRepeatingNoTrial) {
  const fs::path spec = write_tiny(dir_, 4);
  const auto reference = run(spec, dir_ / "reference", 1);
  const fs::path out = dir_ / "killed";
  const pid_t pid = spawn_cli({"campaign", spec.string(), "--out", out.string(), "-j", "2"});
  wait_for_records(out / "journal.tsv", 2);
  ::kill(-pid, SIGKILL);  // the parent and its workers, mid-campaign
  int status = 0;
  ::waitpid(pid, &status, 0);
  const int before = records_in(out / "journal.tsv");
  EXPECT_GE(before, 2);
  EXPECT_LT(before, 8) << "the kill came too late to test anything";
  CampaignRunSummary s;
  const auto resumed = run(spec, out, 2, &s);
  EXPECT_EQ(s.already_done, before);
  EXPECT_EQ(s.finished, 8);
  EXPECT_EQ(records_in(out / "journal.tsv"), 8);  // nothing repeated
  expect_same_records(reference, resumed);
}

TEST_F(CampaignRun, SigintFinishesCleanlyWithAValidPartialFile) {
  const fs::path spec = write_tiny(dir_, 4);
  const fs::path out = dir_ / "interrupted";
  const pid_t pid = spawn_cli({"campaign", spec.string(), "--out", out.string(), "-j", "1"});
  wait_for_records(out / "journal.tsv", 1);
  ::kill(pid, SIGINT);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  io::H5Reader h5(out / "campaign.h5");
  std::size_t rows = 0, cols = 0;
  h5.matrix("/trials/index", &rows, &cols);
  EXPECT_GE(rows, 1u);
  EXPECT_LT(rows, 8u);
  EXPECT_EQ(h5.number_attribute("/", "complete"), 0.0);
}

TEST_F(CampaignRun, ATornJournalLineIsRerunAndAForeignJournalRefused) {
  const fs::path spec_file = write_tiny(dir_, 1);
  const CampaignSpec spec = load_campaign(spec_file);
  const fs::path out = dir_ / "torn";
  const auto reference = run(spec_file, dir_ / "reference", 1);
  // The journal as a kill mid-write leaves it: one whole record, then half of the next.
  fs::create_directories(out);
  {
    std::ofstream j(out / "journal.tsv");
    const std::string second = journal_line(reference[1]);
    j << campaign_fingerprint(spec, CampaignRunOptions{}) << "\n" << journal_line(reference[0]) << second.substr(0, second.size() / 2);
  }
  CampaignRunSummary s;
  const auto resumed = run(spec_file, out, 1, &s);
  EXPECT_EQ(s.already_done, 1);
  EXPECT_EQ(s.finished, 2);
  expect_same_records(reference, resumed);
  // Another campaign's journal is refused, not overwritten.
  CampaignSpec other = spec;
  other.seed = 8;
  CampaignRunOptions o;
  o.out_dir = out;
  std::ostringstream log;
  EXPECT_THROW(run_campaign(other, o, log), InputError);
}

TEST_F(CampaignRun, ADamagedJournalLineIsRerunNotACrash) {
  const fs::path spec_file = write_tiny(dir_, 1);
  const CampaignSpec spec = load_campaign(spec_file);
  const auto reference = run(spec_file, dir_ / "reference", 1);
  // Whole lines (they end in END) with a field that does not parse: index, outcome, a number.
  const std::vector<std::pair<std::size_t, std::string>> damage = {{1, "-1"}, {5, "sucess"}, {7, "1.5x"}, {15, ""}};
  for (const auto& [field, garbage] : damage) {
    const fs::path out = dir_ / ("damaged_" + std::to_string(field));
    fs::create_directories(out);
    std::vector<std::string> f;
    std::stringstream ss(journal_line(reference[1]));
    for (std::string item; std::getline(ss, item, '\t');) f.push_back(item);
    ASSERT_GT(f.size(), field);
    f[field] = garbage;
    std::string second;
    for (std::size_t i = 0; i < f.size(); ++i) second += (i ? "\t" : "") + f[i];
    std::ofstream(out / "journal.tsv") << campaign_fingerprint(spec, CampaignRunOptions{}) << "\n" << journal_line(reference[0]) << second;
    CampaignRunSummary s;
    const auto resumed = run(spec_file, out, 1, &s);
    EXPECT_EQ(s.already_done, 1) << field;
    EXPECT_EQ(s.finished, 2) << field;
    expect_same_records(reference, resumed);
  }
}

TEST_F(CampaignRun, ShardsMergedEqualOneRunAndOverlapsAreRefused) {
  const fs::path spec_file = write_tiny(dir_, 3);
  const CampaignSpec spec = load_campaign(spec_file);
  run(spec_file, dir_ / "whole", 2);
  std::ostringstream log;
  for (int k = 1; k <= 2; ++k) {
    CampaignRunOptions o;
    o.out_dir = dir_ / ("shard" + std::to_string(k));
    o.shard = k, o.shards = 2;
    const CampaignRunSummary s = run_campaign(spec, o, log);
    EXPECT_EQ(s.selected, 3);  // indices k-1, k+1, k+3 of 6
  }
  const MergeSummary m = merge_campaign_files({dir_ / "shard1", dir_ / "shard2" / "campaign.h5"}, dir_ / "merged.h5");
  EXPECT_EQ(m.shards, 2);
  EXPECT_EQ(m.trials, 6);
  EXPECT_TRUE(m.complete);
  io::H5Reader whole(dir_ / "whole" / "campaign.h5"), merged(dir_ / "merged.h5");
  for (const char* c : {"index", "cell", "trial", "level_planner", "ran", "outcome", "outcome_time_s", "min_clearance_m",
                        "tracking_rmse_m", "uav_path_m", "ugv_path_m", "controller_failures"}) {
    std::size_t r1 = 0, c1 = 0, r2 = 0, c2 = 0;
    EXPECT_EQ(whole.matrix(std::string("/trials/") + c, &r1, &c1), merged.matrix(std::string("/trials/") + c, &r2, &c2)) << c;
  }
  EXPECT_EQ(whole.strings("/trials/key"), merged.strings("/trials/key"));
  EXPECT_EQ(whole.strings("/trials/seed"), merged.strings("/trials/seed"));
  // The same shard twice, shards of two different cuts (2 and 1), and a single shard (incomplete).
  EXPECT_THROW(merge_campaign_files({dir_ / "shard1", dir_ / "shard1"}, dir_ / "bad.h5"), InputError);
  EXPECT_THROW(merge_campaign_files({dir_ / "shard1", dir_ / "whole"}, dir_ / "bad.h5"), InputError);
  EXPECT_FALSE(fs::exists(dir_ / "bad.h5"));
  EXPECT_FALSE(merge_campaign_files({dir_ / "shard2"}, dir_ / "half.h5").complete);
}

TEST_F(CampaignRun, AReplayedTrialReproducesItsCampaignRecord) {
  const fs::path spec = write_tiny(dir_, 2);
  const auto records = run(spec, dir_ / "out", 2);
  const ReplaySpec r = replay_spec(dir_ / "out" / "campaign.h5", "planner=vo/trial=1");
  EXPECT_EQ(r.record.index, 3);
  // Alone, through the CLI, with the full time series: the same record, bit for bit.
  const fs::path series = dir_ / "replay.h5";
  const std::string cmd = std::string(CONISIM_BINARY) + " run --replay " + (dir_ / "out" / "campaign.h5").string() +
                          " --trial 3 --json --out " + series.string() + " 2>/dev/null";
  FILE* p = ::popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string out;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  ASSERT_EQ(::pclose(p), 0) << out;
  EXPECT_TRUE(fs::exists(series));
  EXPECT_NE(out.find("\"seed\":" + std::to_string(records[3].seed)), std::string::npos) << out;
  char clr[64];
  std::snprintf(clr, sizeof clr, "\"min_clearance_m\":%.10g", records[3].min_clearance_m);
  EXPECT_NE(out.find(clr), std::string::npos) << out << " expected " << clr;
  // In process, every deterministic field.
  const CampaignSpec cs = load_campaign(spec);
  const TrialRecord again = run_campaign_trial(cs, expand_campaign(cs)[3]);
  EXPECT_EQ(without_timings(again), without_timings(records[3]));
  EXPECT_THROW(replay_spec(dir_ / "out" / "campaign.h5", "planner=vo/trial=7"), InputError);
}

TEST_F(CampaignRun, FailuresKeepTheirTimeSeriesInTheCampaignFileAndThroughMerge) {
  // navigation_pillar: `none` flies into the pillar (collision at ~0.9 s), ego_planner arrives
  // (success at ~5.9 s). `failures` keeps only the first's time series, `all` both.
  const fs::path spec_file = dir_ / "series.yaml";
  std::ofstream(spec_file) << "campaign:\n  name: series\n  base: " CONISIM_SOURCE_DIR "/scenarios/navigation_pillar.yaml\n"
                           << "  seed: 3\n  trials: 1\n  time_series: failures\n  matrix:\n"
                           << "    - {axis: planner, paired: true, key: planner.type, values: [none, ego_planner]}\n";
  const CampaignSpec spec = load_campaign(spec_file);
  EXPECT_EQ(spec.time_series, TimeSeriesMode::failures);
  CampaignRunSummary s;
  const auto records = run(spec_file, dir_ / "failures", 1, &s);
  ASSERT_EQ(records.size(), 2u);
  EXPECT_EQ(records[0].outcome, TrialOutcome::collision) << records[0].message;
  EXPECT_EQ(records[1].outcome, TrialOutcome::success) << records[1].message;
  EXPECT_EQ(s.series, 1);
  {
    io::H5Reader h5(dir_ / "failures" / "campaign.h5");
    EXPECT_EQ(h5.children("/series"), std::vector<std::string>{"trial_000000"});
    // The series is a whole run file: its outcome, its time series, its resolved scenario.
    EXPECT_EQ(h5.string_attribute("/series/trial_000000", "outcome"), "collision");
    EXPECT_EQ(h5.string_attribute("/series/trial_000000", "key"), records[0].key);
    std::size_t rows = 0, cols = 0;
    EXPECT_GT(h5.matrix("/series/trial_000000/uav/p_WB_W", &rows, &cols).size(), 30u);
    EXPECT_NE(h5.text("/series/trial_000000/config/resolved_yaml").find("type: none"), std::string::npos);
    // The header: where and when it ran, and what it ran.
    EXPECT_FALSE(h5.string_attribute("/", "host").empty());
    EXPECT_NE(h5.string_attribute("/", "cpu").find("logical CPUs"), std::string::npos);
    EXPECT_EQ(h5.string_attribute("/", "start_time_utc").size(), 20u);
    EXPECT_EQ(h5.string_attribute("/", "end_time_utc").size(), 20u);
    EXPECT_GT(h5.number_attribute("/", "wall_time_s"), 0.0);
    EXPECT_NE(h5.text("/header/campaign_yaml").find("time_series: failures"), std::string::npos);
    EXPECT_NE(h5.text("/header/base_resolved_yaml").find("navigation_pillar"), std::string::npos);
  }
  // `all`, from the command-line override, and two shards merged: both series survive the merge,
  // and the records are those of the single run.
  for (int k = 1; k <= 2; ++k) {
    CampaignRunOptions o;
    o.out_dir = dir_ / ("all" + std::to_string(k));
    o.shard = k, o.shards = 2;
    o.time_series_override = static_cast<int>(TimeSeriesMode::all);
    std::ostringstream log;
    EXPECT_EQ(run_campaign(spec, o, log).series, 1);
  }
  merge_campaign_files({dir_ / "all1", dir_ / "all2"}, dir_ / "merged.h5");
  io::H5Reader merged(dir_ / "merged.h5");
  EXPECT_EQ(merged.children("/series"), (std::vector<std::string>{"trial_000000", "trial_000001"}));
  EXPECT_EQ(merged.string_attribute("/series/trial_000001", "outcome"), "success");
  std::size_t rows = 0, cols = 0;
  EXPECT_EQ(merged.matrix("/trials/min_clearance_m", &rows, &cols),
            (std::vector<double>{records[0].min_clearance_m, records[1].min_clearance_m}));
}

TEST_F(CampaignRun, InjectedFaultsAreCountedInTheRecordsAndTheCampaignGoesOn) {
  const fs::path spec_file = dir_ / "faults.yaml";
  std::ofstream(spec_file) << "campaign:\n  name: faults\n  base: " CONISIM_SOURCE_DIR "/scenarios/leader_following_sparse.yaml\n"
                           << "  seed: 5\n  trials: 1\n  set: [sim.duration_s=3]\n  matrix:\n"
                           << "    - axis: fault\n      levels:\n        none: []\n"
                           << "        points: [faults.point_nonfinite_probability=0.05]\n"
                           << "        imu: [faults.imu_nonfinite_probability=0.1]\n"
                           << "        blackout: [\"faults.lidar_blackouts_s=[[0.5, 2.0]]\"]\n"
                           << "        solver: [uav_controller.mpc.inject_failure_every=5]\n";
  const auto records = run(spec_file, dir_ / "out", 2);
  ASSERT_EQ(records.size(), 5u);
  for (const auto& r : records) EXPECT_TRUE(r.ran) << r.key << ": " << r.message;
  EXPECT_EQ(records[0].faults_injected + records[0].inputs_rejected, 0);
  EXPECT_GT(records[1].faults_injected, 0);
  EXPECT_EQ(records[1].inputs_rejected, records[1].faults_injected);  // every bad point dropped
  EXPECT_GT(records[2].faults_injected, 0);
  EXPECT_EQ(records[2].inputs_rejected, records[2].faults_injected);  // every bad sample replaced
  EXPECT_GE(records[3].faults_injected, 19);                          // frames ending in [0.5, 2.5) s
  EXPECT_EQ(records[3].inputs_rejected, 0);
  EXPECT_GT(records[4].controller_failures, 0);
  io::H5Reader h5(dir_ / "out" / "campaign.h5");
  std::size_t rows = 0, cols = 0;
  EXPECT_EQ(h5.matrix("/trials/faults_injected", &rows, &cols)[1], static_cast<double>(records[1].faults_injected));
}

TEST_F(CampaignRun, JournalsWithoutTheFaultCountersStillResume) {
  // A line as journals before the fault counters wrote it (19 fields) reads with zeros.
  const fs::path spec_file = write_tiny(dir_, 1);
  const CampaignSpec spec = load_campaign(spec_file);
  CampaignRunOptions o;
  o.out_dir = dir_ / "old";
  fs::create_directories(o.out_dir);
  TrialRecord r = run_campaign_trial(spec, expand_campaign(spec)[0]);
  std::string line = journal_line(r);
  const auto tail = line.rfind('\t', line.rfind('\t', line.rfind('\t') - 1) - 1);  // drop the two counters
  line = line.substr(0, tail) + "\tEND\n";
  std::ofstream(o.out_dir / "journal.tsv") << campaign_fingerprint(spec, o) << "\n" << line;
  const auto back = read_journal(o.out_dir / "journal.tsv", campaign_fingerprint(spec, o));
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].faults_injected, 0);
  EXPECT_EQ(back[0].min_clearance_m, r.min_clearance_m);
  std::ostringstream log;
  EXPECT_EQ(run_campaign(spec, o, log).already_done, 1);
}

}  // namespace
}  // namespace conisim
