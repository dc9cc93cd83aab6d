#include "conisim/campaign/campaign.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>

#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

#include "campaign_run_fixture.hpp"
#include "conisim/core/fields.hpp"
#include "conisim/io/h5.hpp"

namespace conisim {
namespace {

namespace fs = std::filesystem;
using test::CampaignRun;
using test::write_tiny;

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
  for (std::size_t i = 0; i < rows; ++i) EXPECT_EQ(clr[i], one[i].metric("min_clearance_m"));
  EXPECT_EQ(h5.number_attribute("/", "complete"), 1.0);
}

// Workers take trials in a permutation fixed by the campaign seed and the shard (so the costliest
// cells, adjacent in index order, do not all come last); the file is in index order regardless.
TEST_F(CampaignRun, TrialsAreHandedOutInASeededShuffleAndFiledInIndexOrder) {
  const fs::path spec = write_tiny(dir_, 3);
  auto journal_order = [](const fs::path& dir) {
    std::vector<std::int64_t> order;
    std::ifstream in(dir / "journal.tsv");
    std::string line;
    while (std::getline(in, line)) {
      std::int64_t index = -1;
      if (line.rfind("R\t", 0) != 0 || std::sscanf(line.c_str() + 2, "%ld", &index) != 1) continue;  // records
      order.push_back(index);
    }
    return order;
  };
  const auto a = run(spec, dir_ / "a", 1), b = run(spec, dir_ / "b", 1);
  const auto order_a = journal_order(dir_ / "a"), order_b = journal_order(dir_ / "b");
  ASSERT_EQ(order_a.size(), 6u) << "journal lines";
  EXPECT_EQ(order_a, order_b) << "the hand-out order is a function of the seed";
  std::vector<std::int64_t> sorted = order_a;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(sorted, (std::vector<std::int64_t>{0, 1, 2, 3, 4, 5})) << "each trial once";
  EXPECT_NE(order_a, sorted) << "not index order";
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].index, static_cast<std::int64_t>(i));
  expect_same_records(a, b);
}

// A campaign's trials load the configuration it started with (DIR/base_resolved.yaml), not the
// files as they are when each trial starts: a configuration edited while a campaign runs, or
// before it resumes, must not change a trial (a campaign once lost half its trials that way).
TEST_F(CampaignRun, EditingTheConfigurationDuringACampaignChangesNoTrial) {
  const fs::path base = dir_ / "base.yaml";
  auto write_base = [&](double k_p) {
    // scenarios/leader_following_sparse.yaml with one gain set here (the parameter sets are the
    // binary's embedded copies: the scratch directory has no configs/).
    std::ofstream(base) << "include: [sim, uav, estimate, lidar, perception, planners, task, mpc, ugv_driver, "
                        << "forest_sparse, ugv_slow, trial]\ntask:\n  type: leader_following\n"
                        << "planner:\n  coni_oa:\n    k_p: " << k_p << "\n";
  };
  write_base(5.0);
  const fs::path spec = dir_ / "edit.yaml";
  std::ofstream(spec) << "campaign:\n  name: edit\n  base: base.yaml\n  seed: 3\n  trials: 2\n"
                      << "  set: [sim.duration_s=2.5]\n  matrix:\n"
                      << "    - {axis: planner, paired: true, key: planner.type, values: [coni_oa]}\n";
  const auto reference = run(spec, dir_ / "ref", 1);
  ASSERT_EQ(reference.size(), 2u);
  // The same campaign cut after its first trial: the journal keeps one record, the snapshot stays.
  const fs::path cut = dir_ / "cut";
  run(spec, cut, 1);
  {
    std::ifstream in(cut / "journal.tsv");
    std::string header, first;
    std::getline(in, header), std::getline(in, first);
    in.close();
    std::ofstream(cut / "journal.tsv") << header << "\n" << first << "\n";
  }
  fs::remove(cut / "campaign.h5");
  write_base(0.5);  // a gain that changes every trajectory
  const CampaignSpec s = load_campaign(spec);
  CampaignRunOptions o;
  o.out_dir = cut;
  std::ostringstream log;
  const CampaignRunSummary summary = run_campaign(s, o, log);
  EXPECT_EQ(summary.already_done, 1);
  EXPECT_NE(log.str().find("changed since the campaign started"), std::string::npos) << log.str();
  expect_same_records(reference,
                      read_journal(cut / "journal.tsv", campaign_fingerprint(s, o), expand_campaign(s)).records);
  // The header holds the snapshot, and a fresh campaign takes the files as they are now.
  io::H5Reader h5(cut / "campaign.h5");
  EXPECT_NE(h5.text("/header/base_resolved_yaml").find("k_p: 5"), std::string::npos);
  const auto fresh = run(spec, dir_ / "fresh", 1);
  EXPECT_NE(without_timings(fresh[0]), without_timings(reference[0]));
}

// The determinism contract (docs/robustness.md): one seed, one set of records, whatever the
// run -- again, with another worker count, or cut into shards and merged. All four planners and
// the fault injector draw on their random streams, so any shared or global RNG would show.
TEST_F(CampaignRun, TheSameSeedGivesBitIdenticalRecordsAcrossRunsJobsAndShards) {
  const fs::path spec_file = dir_ / "det.yaml";
  std::ofstream(spec_file)
      << "campaign:\n  name: det\n  base: " CONISIM_SOURCE_DIR "/scenarios/leader_following_sparse.yaml\n"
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
    std::string name = "s";  // not "s" + std::to_string(k): GCC 12's -Wstringop-overflow false positive (bug 105329)
    name += std::to_string(k);
    o.out_dir = dir_ / name;
    o.shard = k, o.shards = 3, o.jobs = 2;
    run_campaign(spec, o, log);
  }
  merge_campaign_files({dir_ / "s3", dir_ / "s1", dir_ / "s2"}, dir_ / "merged.h5");
  const CampaignFileData ref = read_campaign_file(dir_ / "a" / "campaign.h5");
  ASSERT_EQ(ref.rows, 4u);
  std::int64_t faults = 0;
  for (std::size_t i = 0; i < ref.rows; ++i) faults += ref.record(i).metric("faults_injected");
  EXPECT_GT(faults, 0);  // the fault streams did draw
  const std::set<std::string> timings = {"planner_median_ms", "planner_p99_ms", "control_median_ms", "control_p99_ms",
                                         "wall_time_s"};
  for (const fs::path& other : {dir_ / "b" / "campaign.h5", dir_ / "c" / "campaign.h5", dir_ / "merged.h5"}) {
    const CampaignFileData d = read_campaign_file(other);
    ASSERT_EQ(d.rows, ref.rows) << other;
    for (const auto& [name, col] : ref.numeric) {
      if (timings.count(name)) continue;
      const auto& v = d.column(name);
      for (std::size_t i = 0; i < ref.rows; ++i)  // bit for bit: memcmp, so NaN == NaN and -0 != +0
        EXPECT_EQ(std::memcmp(&v[i], &col[i], sizeof(double)), 0)
            << other << " " << name << "[" << i << "]: " << v[i] << " vs " << col[i];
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

TEST_F(CampaignRun, FailuresKeepTheirTimeSeriesInTheCampaignFileAndThroughMerge) {
  // navigation_pillar: `none` flies into the pillar (collision at ~0.9 s), ego_planner arrives
  // (success at ~5.9 s). `failures` keeps only the first's time series, `all` both.
  const fs::path spec_file = dir_ / "series.yaml";
  std::ofstream(spec_file) << "campaign:\n  name: series\n  base: " CONISIM_SOURCE_DIR
                              "/scenarios/navigation_pillar.yaml\n"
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
            (std::vector<double>{records[0].metric("min_clearance_m"), records[1].metric("min_clearance_m")}));
}

TEST_F(CampaignRun, InjectedFaultsAreCountedInTheRecordsAndTheCampaignGoesOn) {
  const fs::path spec_file = dir_ / "faults.yaml";
  std::ofstream(spec_file) << "campaign:\n  name: faults\n  base: " CONISIM_SOURCE_DIR
                              "/scenarios/leader_following_sparse.yaml\n"
                           << "  seed: 5\n  trials: 1\n  set: [sim.duration_s=3]\n  matrix:\n"
                           << "    - axis: fault\n      levels:\n        none: []\n"
                           << "        points: [faults.point_nonfinite_probability=0.05]\n"
                           << "        imu: [faults.imu_nonfinite_probability=0.1]\n"
                           << "        blackout: [\"faults.lidar_blackouts_s=[[0.5, 2.0]]\"]\n"
                           << "        solver: [uav_controller.mpc.inject_failure_every=5]\n";
  const auto records = run(spec_file, dir_ / "out", 2);
  ASSERT_EQ(records.size(), 5u);
  for (const auto& r : records) EXPECT_TRUE(r.ran) << r.key << ": " << r.message;
  EXPECT_EQ(records[0].metric("faults_injected") + records[0].metric("inputs_rejected"), 0);
  EXPECT_GT(records[1].metric("faults_injected"), 0);
  EXPECT_EQ(records[1].metric("inputs_rejected"), records[1].metric("faults_injected"));  // every bad point dropped
  EXPECT_GT(records[2].metric("faults_injected"), 0);
  EXPECT_EQ(records[2].metric("inputs_rejected"), records[2].metric("faults_injected"));  // every bad sample replaced
  EXPECT_GE(records[3].metric("faults_injected"), 19);  // frames ending in [0.5, 2.5) s
  EXPECT_EQ(records[3].metric("inputs_rejected"), 0);
  EXPECT_GT(records[4].metric("controller_failures"), 0);
  io::H5Reader h5(dir_ / "out" / "campaign.h5");
  std::size_t rows = 0, cols = 0;
  EXPECT_EQ(h5.matrix("/trials/faults_injected", &rows, &cols)[1],
            static_cast<double>(records[1].metric("faults_injected")));
}

// One campaign per output directory: while one holds the directory's lock, a second is refused
// before it runs or writes anything, and the message names the holder's PID.
TEST_F(CampaignRun, ASecondCampaignOnTheSameDirectoryIsRefusedWithTheHoldersPid) {
  const fs::path spec_file = write_tiny(dir_, 1);
  const CampaignSpec spec = load_campaign(spec_file);
  const fs::path out = dir_ / "busy";
  fs::create_directories(out);
  // The holder: another open file description with the lock, as another process has it.
  const int fd = ::open((out / "campaign.lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  const std::string holder = "4242\n";
  ASSERT_EQ(::write(fd, holder.data(), holder.size()), static_cast<ssize_t>(holder.size()));
  CampaignRunOptions o;
  o.out_dir = out;
  std::ostringstream log;
  try {
    run_campaign(spec, o, log);
    ADD_FAILURE() << "a locked directory was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("PID 4242"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(out / "journal.tsv"));
  EXPECT_FALSE(fs::exists(out / "campaign.h5"));
  ::close(fd);  // released: the directory is usable again
  EXPECT_EQ(run_campaign(spec, o, log).finished, 2);
}

// A fork that fails stops the pool cleanly: the summary says so (the CLI exits 1), the journal
// keeps the trials finished before, and running again completes the campaign.
TEST_F(CampaignRun, AFailedForkStopsCleanlyAndAResumeCompletesTheCampaign) {
  const fs::path spec_file = write_tiny(dir_, 1);
  const CampaignSpec spec = load_campaign(spec_file);
  const auto reference = run(spec_file, dir_ / "reference", 1);
  CampaignRunOptions o;
  o.out_dir = dir_ / "forkless";
  o.jobs = 2;
  o.fork_process = []() -> pid_t {
    errno = EAGAIN;
    return -1;
  };
  std::ostringstream log;
  const CampaignRunSummary failed = run_campaign(spec, o, log);
  EXPECT_EQ(failed.pool, PoolStatus::fork_failed);
  EXPECT_EQ(failed.finished, 0);
  EXPECT_TRUE(fs::exists(o.out_dir / "campaign.h5"));  // the (empty, incomplete) file of what finished
  EXPECT_NE(log.str().find("resume"), std::string::npos) << log.str();
  o.fork_process = nullptr;
  const CampaignRunSummary resumed = run_campaign(spec, o, log);
  EXPECT_EQ(resumed.pool, PoolStatus::completed);
  EXPECT_EQ(resumed.finished, 2);
  expect_same_records(
      reference, read_journal(o.out_dir / "journal.tsv", campaign_fingerprint(spec, o), expand_campaign(spec)).records);
}

// What the campaign will write is checked before a trial runs: an output directory that is a
// file, and journal.tsv or campaign.h5 that are directories or the campaign's own input.
TEST_F(CampaignRun, AnUnusableOutputIsRefusedBeforeAnyTrialRuns) {
  const fs::path spec_file = write_tiny(dir_, 1);
  const CampaignSpec spec = load_campaign(spec_file);
  CampaignRunOptions o;
  std::ostringstream log;
  std::ofstream(dir_ / "a_file") << "x";
  o.out_dir = dir_ / "a_file";
  EXPECT_THROW(run_campaign(spec, o, log), InputError);
  o.out_dir = dir_ / "h5_is_dir";
  fs::create_directories(o.out_dir / "campaign.h5");
  EXPECT_THROW(run_campaign(spec, o, log), InputError);
  EXPECT_FALSE(fs::exists(o.out_dir / "journal.tsv"));
  // --out the directory holding the campaign file, whose name is journal.tsv.
  const fs::path odd = dir_ / "odd";
  fs::create_directories(odd);
  fs::copy_file(spec_file, odd / "journal.tsv");
  const CampaignSpec odd_spec = load_campaign(odd / "journal.tsv");
  o.out_dir = odd;
  try {
    run_campaign(odd_spec, o, log);
    ADD_FAILURE() << "the campaign file was accepted as its own journal";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is the input"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace conisim
