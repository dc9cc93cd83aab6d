#include "conisim/campaign/campaign.hpp"

#include <gtest/gtest.h>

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

// The line layout without running anything: the first journals' fields in their places, the
// newer metrics after the message, and older (shorter) lines read with zeros.
TEST(Journal, LinesKeepTheFirstLayoutAndOlderLinesReadTheNewerMetricsAsZero) {
  TrialRecord r;
  r.index = 4, r.key = "planner=vo/trial=1", r.seed = 77, r.outcome = TrialOutcome::collision, r.outcome_time_s = 1.25;
  r.metric("min_clearance_m") = 0.1;
  r.metric("controller_failures") = 3;
  r.metric("faults_injected") = 5;
  r.metric("inputs_rejected") = 2;
  r.wall_time_s = 0.5, r.message = "hit\tobstacle 3";
  const std::string line = journal_line(r);
  std::vector<std::string> f = split_tabs(line.substr(0, line.size() - 1));
  ASSERT_EQ(f.size(), 21u);
  EXPECT_EQ(f[7], "0.10000000000000001");
  EXPECT_EQ(f[15], "3");  // counts as integers, as the int64 fields were written
  EXPECT_EQ(f[16], "0.5");
  EXPECT_EQ(f[17], "hit obstacle 3");  // a tab would split the line
  EXPECT_EQ(f[18], "5");
  EXPECT_EQ(f[19], "2");
  const std::string fp = "conisim-campaign-journal/1\tt\t0\tshard 1/1";
  const fs::path j = fs::temp_directory_path() / ("conisim_journal_layout_" + std::to_string(::getpid()) + ".tsv");
  auto join = [](const std::vector<std::string>& v) {
    std::string s;
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? "\t" : "") + v[i];
    return s + "\n";
  };
  std::vector<std::string> v19(f.begin(), f.begin() + 18), v20(f.begin(), f.begin() + 19), bad = f;
  v19.push_back("END"), v20.push_back("END"), bad[15] = "1.5";
  std::ofstream(j) << fp << "\n" << line << join(v19) << join(v20) << join(bad);
  const auto back = read_journal(j, fp);
  fs::remove(j);
  ASSERT_EQ(back.size(), 3u);  // the count written as 1.5 is a damaged line: its trial runs again
  EXPECT_EQ(journal_line(back[0]), line);
  EXPECT_EQ(back[1].metric("faults_injected"), 0.0);
  EXPECT_EQ(back[1].metric("inputs_rejected"), 0.0);
  EXPECT_EQ(back[1].metric("controller_failures"), 3.0);
  EXPECT_EQ(back[2].metric("faults_injected"), 5.0);
  EXPECT_EQ(back[2].metric("inputs_rejected"), 0.0);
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
    j << campaign_fingerprint(spec, CampaignRunOptions{}) << "\n"
      << journal_line(reference[0]) << second.substr(0, second.size() / 2);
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
    std::ofstream(out / "journal.tsv") << campaign_fingerprint(spec, CampaignRunOptions{}) << "\n"
                                       << journal_line(reference[0]) << second;
    CampaignRunSummary s;
    const auto resumed = run(spec_file, out, 1, &s);
    EXPECT_EQ(s.already_done, 1) << field;
    EXPECT_EQ(s.finished, 2) << field;
    expect_same_records(reference, resumed);
  }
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
  EXPECT_EQ(back[0].metric("faults_injected"), 0);
  EXPECT_EQ(back[0].metric("min_clearance_m"), r.metric("min_clearance_m"));
  std::ostringstream log;
  EXPECT_EQ(run_campaign(spec, o, log).already_done, 1);
}

}  // namespace
}  // namespace conisim
