#pragma once
// The fixture of the campaign tests that run campaigns (runner, journal, merge, replay): a tiny
// campaign file, a scratch directory per test, and the CLI spawned in its own process group.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "conisim/campaign/campaign.hpp"

namespace conisim::test {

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

  std::vector<TrialRecord> run(const fs::path& spec_file, const fs::path& out, int jobs,
                               CampaignRunSummary* summary = nullptr) {
    const CampaignSpec spec = load_campaign(spec_file);
    CampaignRunOptions o;
    o.out_dir = out;
    o.jobs = jobs;
    std::ostringstream log;
    const CampaignRunSummary s = run_campaign(spec, o, log);
    if (summary) *summary = s;
    return read_journal(out / "journal.tsv", campaign_fingerprint(spec, o), expand_campaign(spec)).records;
  }
  /// Every field but the measured compute times (wall clock), in the journal's exact text form.
  static std::string without_timings(const TrialRecord& r) { return journal_line(without_wall_clock(r)); }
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
      if (line.rfind("R\t", 0) == 0 && line.find("\tEND\t") != std::string::npos) ++n;
    return n;
  }
  static void wait_for_records(const fs::path& journal, int n) {
    const auto t0 = std::chrono::steady_clock::now();
    while (records_in(journal) < n && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120))
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  fs::path dir_;
};

}  // namespace conisim::test
