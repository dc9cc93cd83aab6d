#include "conisim/campaign/campaign.hpp"

#include <gtest/gtest.h>

#include <zlib.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <tuple>

#include "campaign_run_fixture.hpp"
#include "conisim/core/fields.hpp"
#include "conisim/io/h5.hpp"

namespace conisim {
namespace {

namespace fs = std::filesystem;
using test::CampaignRun;
using test::write_tiny;

/// A stand-in expansion of `n` trials: trial i has key "t=i" and seed 100 + i.
std::vector<CampaignTrial> fake_expansion(int n) {
  std::vector<CampaignTrial> e(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    e[static_cast<std::size_t>(i)].index = i;
    e[static_cast<std::size_t>(i)].key = "t=" + std::to_string(i);
    e[static_cast<std::size_t>(i)].seed = 100 + static_cast<std::uint64_t>(i);
  }
  return e;
}

TrialRecord fake_record(const CampaignTrial& t) {
  TrialRecord r;
  r.index = t.index, r.key = t.key, r.seed = t.seed, r.outcome = TrialOutcome::collision, r.outcome_time_s = 1.25;
  r.metric("min_clearance_m") = 0.1 * static_cast<double>(t.index + 1);
  r.metric("controller_failures") = 3;
  r.metric("faults_injected") = 5;
  r.metric("inputs_rejected") = 2;
  r.metric("min_centre_clearance_m") = 0.25;
  r.metric("collision_threshold_centre_m") = 0.375;
  r.wall_time_s = 0.5, r.message = "hit\tobstacle 3";
  return r;
}

fs::path journal_path(const std::string& name) {
  return fs::temp_directory_path() / ("conisim_journal_" + name + "_" + std::to_string(::getpid()) + ".tsv");
}

std::string join_tabs(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? "\t" : "") + v[i];
  return s + "\n";
}

constexpr const char* kFingerprint = "conisim-campaign-journal/2\tt\t0\tshard 1/1";
constexpr const char* kFingerprint1 = "conisim-campaign-journal/1\tt\t0\tshard 1/1";

// The line layout without running anything: the first journals' fields in their places, the
// newer metrics after the message, then END and the CRC-32 of everything before it.
TEST(Journal, LinesKeepTheFirstLayoutAndEndInTheChecksumOfTheirText) {
  const auto exp = fake_expansion(5);
  const std::string line = journal_line(fake_record(exp[4]));
  std::vector<std::string> f = split_tabs(line.substr(0, line.size() - 1));
  ASSERT_EQ(f.size(), 42u);  // the five failure counts (planner_calls .. controller_failed) appended
  EXPECT_EQ(f[7], "0.5");
  EXPECT_EQ(f[15], "3");  // counts as integers, as the int64 fields were written
  EXPECT_EQ(f[16], "0.5");
  EXPECT_EQ(f[17], "hit obstacle 3");  // a tab would split the line
  EXPECT_EQ(f[18], "5");
  EXPECT_EQ(f[19], "2");
  EXPECT_EQ(f[20], "0.25");   // min_centre_clearance_m
  EXPECT_EQ(f[21], "0.375");  // collision_threshold_centre_m
  EXPECT_EQ(f[22], "0");      // diagnosed (a record built by hand, not by a trial), the first diagnostic
  EXPECT_EQ(f[35], "0");      // planner_calls: the first of the failure counts
  EXPECT_EQ(f[40], "END");
  ASSERT_EQ(f[41].size(), 8u);
  const std::string body = line.substr(0, line.size() - 10);  // without "\t<crc>\n"
  char crc[16];
  std::snprintf(
      crc, sizeof crc, "%08lx",
      ::crc32(::crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(body.data()), static_cast<uInt>(body.size())));
  EXPECT_EQ(f[41], crc);
  const fs::path j = journal_path("layout");
  std::ofstream(j) << kFingerprint << "\n" << line;
  const JournalRead back = read_journal(j, kFingerprint, exp);
  fs::remove(j);
  ASSERT_EQ(back.records.size(), 1u);
  EXPECT_EQ(journal_line(back.records[0]), line);
  EXPECT_EQ(back.total_discarded(), 0);
}

// A journal of an older conisim (format 1: no checksums) of the same campaign resumes: its lines
// are taken when their trial, key and seed are the expansion's, and a shorter line (before the
// newer metrics existed) reads them as 0. In a format-2 journal the same lines are refused.
TEST(Journal, AFormat1JournalResumesAndItsShorterLinesReadTheNewerMetricsAsZero) {
  const auto exp = fake_expansion(5);
  std::vector<std::string> f = split_tabs(journal_line(fake_record(exp[2])));
  f.pop_back();  // the checksum: format 1 had none
  std::vector<std::string> v19(f.begin(), f.begin() + 18), v20(f.begin(), f.begin() + 19), bad = f;
  v19.push_back("END"), v20.push_back("END"), bad[15] = "1.5";
  std::vector<std::string> v19_3 = v19, v20_4 = v20;
  v19_3[1] = "3", v19_3[2] = "t=3", v19_3[3] = "103";
  v20_4[1] = "4", v20_4[2] = "t=4", v20_4[3] = "104";
  std::vector<std::string> wrong_seed = f;
  wrong_seed[1] = "1", wrong_seed[2] = "t=1", wrong_seed[3] = "999";
  const fs::path j = journal_path("format1");
  std::ofstream(j) << kFingerprint1 << "\n"
                   << join_tabs(f) << join_tabs(v19_3) << join_tabs(v20_4) << join_tabs(bad) << join_tabs(wrong_seed)
                   << journal_line(fake_record(exp[0]));  // appended by this version: with its checksum
  const JournalRead back = read_journal(j, kFingerprint, exp);
  ASSERT_EQ(back.records.size(), 4u);
  EXPECT_TRUE(back.format1);
  EXPECT_EQ(back.legacy, 3);
  EXPECT_EQ(back.records[0].index, 0);
  EXPECT_EQ(back.records[1].index, 2);
  EXPECT_EQ(back.records[1].metric("faults_injected"), 5.0);
  EXPECT_EQ(back.records[2].metric("faults_injected"), 0.0);  // the 19-field line
  EXPECT_EQ(back.records[2].metric("inputs_rejected"), 0.0);
  EXPECT_EQ(back.records[2].metric("controller_failures"), 3.0);
  EXPECT_EQ(back.records[3].metric("faults_injected"), 5.0);  // the 20-field line
  EXPECT_EQ(back.records[3].metric("inputs_rejected"), 0.0);
  EXPECT_EQ(back.discarded[static_cast<std::size_t>(JournalDiscard::malformed)], 1);    // the count 1.5
  EXPECT_EQ(back.discarded[static_cast<std::size_t>(JournalDiscard::key_or_seed)], 1);  // seed 999
  // The same lines under this format's fingerprint prove nothing: only the checksummed one is taken.
  std::string text;
  {
    std::ifstream in(j);
    std::getline(in, text);
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  std::ofstream(j) << kFingerprint << "\n" << text;
  const JournalRead strict = read_journal(j, kFingerprint, exp);
  fs::remove(j);
  ASSERT_EQ(strict.records.size(), 1u);
  EXPECT_EQ(strict.records[0].index, 0);
  EXPECT_EQ(strict.discarded[static_cast<std::size_t>(JournalDiscard::checksum)], 5);
}

// A line is trusted only where it proves itself: each kind of damage is discarded and counted,
// and the records returned are exactly the expansion's.
TEST(Journal, EachKindOfUntrustedLineIsDiscardedAndCounted) {
  const auto exp = fake_expansion(6);
  TrialRecord outside = fake_record(exp[0]), moved = fake_record(exp[1]), other_seed = fake_record(exp[2]);
  outside.index = 6;    // one past the expansion (its key and seed as written: a valid checksum)
  moved.index = 3;      // trial 1's record claiming trial 3
  other_seed.seed = 7;  // trial 2 with another seed
  std::string flipped = journal_line(fake_record(exp[4]));
  flipped[flipped.find("0.5")] = '1';  // a metric digit changed by one byte
  const fs::path j = journal_path("kinds");
  std::ofstream(j) << kFingerprint << "\n"
                   << journal_line(fake_record(exp[0])) << journal_line(outside) << journal_line(moved)
                   << journal_line(other_seed) << flipped << journal_line(fake_record(exp[0]))  // a repeat
                   << "R\tgarbage\n"
                   << std::string(kMaxJournalLine + 10, 'x') << "\n"
                   << journal_line(fake_record(exp[5])).substr(0, 40);  // torn: no newline
  const JournalRead back = read_journal(j, kFingerprint, exp);
  // Shard 2 of 2 holds the odd trials: trial 0's record in its journal is another shard's.
  const std::string fp2 = "conisim-campaign-journal/2\tt\t0\tshard 2/2";
  std::ofstream(j) << fp2 << "\n" << journal_line(fake_record(exp[0])) << journal_line(fake_record(exp[1]));
  const JournalRead shard2 = read_journal(j, fp2, exp, 2, 2);
  fs::remove(j);
  ASSERT_EQ(back.records.size(), 1u);
  EXPECT_EQ(journal_line(back.records[0]), journal_line(fake_record(exp[0])));
  auto count = [&](const JournalRead& r, JournalDiscard d) { return r.discarded[static_cast<std::size_t>(d)]; };
  EXPECT_EQ(count(back, JournalDiscard::unknown_trial), 1);
  EXPECT_EQ(count(back, JournalDiscard::key_or_seed), 2);
  EXPECT_EQ(count(back, JournalDiscard::checksum), 1);
  EXPECT_EQ(count(back, JournalDiscard::duplicate), 1);
  EXPECT_EQ(count(back, JournalDiscard::malformed), 1);
  EXPECT_EQ(count(back, JournalDiscard::too_long), 1);
  EXPECT_EQ(count(back, JournalDiscard::torn), 1);
  EXPECT_EQ(back.total_discarded(), 8);
  EXPECT_EQ(back.summary(),
            "8 journal lines discarded (1 torn, 1 too_long, 1 malformed, 1 checksum, 1 unknown_trial, 2 key_or_seed, 1 "
            "duplicate); their trials run again");
  ASSERT_EQ(shard2.records.size(), 1u);
  EXPECT_EQ(shard2.records[0].index, 1);
  EXPECT_EQ(count(shard2, JournalDiscard::other_shard), 1);
  EXPECT_TRUE(read_journal(j, kFingerprint, exp).records.empty());  // no file: no records
}

// Any single bit flipped anywhere in the records of a valid journal gives back a subset of its
// records, each unchanged: CRC-32 catches every single-bit error. A flip in the first line
// makes it another campaign's journal (InputError) or leaves it readable.
TEST(Journal, NoSingleBitFlipYieldsAWrongRecord) {
  const auto exp = fake_expansion(3);
  std::string text = std::string(kFingerprint) + "\n";
  for (const auto& t : exp) text += journal_line(fake_record(t));
  const fs::path j = journal_path("flips");
  int refused = 0, lost = 0;
  for (std::size_t byte = 0; byte < text.size(); ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      std::string damaged = text;
      damaged[byte] = static_cast<char>(damaged[byte] ^ (1 << bit));
      std::ofstream(j, std::ios::binary | std::ios::trunc) << damaged;
      try {
        const JournalRead r = read_journal(j, kFingerprint, exp);
        lost += static_cast<int>(exp.size() - r.records.size());
        for (const auto& rec : r.records)
          ASSERT_EQ(journal_line(rec), journal_line(fake_record(exp[static_cast<std::size_t>(rec.index)])))
              << "byte " << byte << " bit " << bit;
      } catch (const InputError&) {
        ++refused;
        EXPECT_LT(byte, std::string(kFingerprint).size() + 1) << "only a damaged first line is refused";
      }
    }
  }
  fs::remove(j);
  EXPECT_GT(lost, 0);
  EXPECT_GT(refused, 0);
}

// A journal torn while its first line was written is an empty one, started again.
TEST(Journal, AJournalTornInItsFirstLineStartsAgain) {
  const auto exp = fake_expansion(2);
  const fs::path j = journal_path("torn_start");
  std::ofstream(j) << std::string(kFingerprint).substr(0, 10);
  EXPECT_TRUE(read_journal(j, kFingerprint, exp).records.empty());
  open_journal(j, kFingerprint);
  std::ifstream in(j);
  std::string first;
  std::getline(in, first);
  fs::remove(j);
  EXPECT_EQ(first, kFingerprint);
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
  // A whole line edited by hand (its checksum unchanged), and lines whose index or seed was
  // changed with a fresh checksum (the index moved onto another trial, out of the expansion, the
  // seed): the trial runs again each time, and the record kept is the real one. Every other kind
  // of damage is read in Journal.* without running trials.
  const std::vector<std::tuple<std::size_t, std::string, bool>> damage = {
      {7, "1.5x", false}, {1, "0", true}, {1, "99999", true}, {3, "8", true}};
  {
    for (const auto& [field, garbage, fresh_checksum] : damage) {
      const fs::path out = dir_ / ("damaged_" + std::to_string(field) + garbage + (fresh_checksum ? "_crc" : ""));
      fs::create_directories(out);
      std::vector<std::string> f = split_tabs(journal_line(reference[1]));
      f.back().pop_back();  // the newline
      ASSERT_GT(f.size(), field);
      f[field] = garbage;
      std::string second;
      for (std::size_t i = 0; i + 1 < f.size(); ++i) second += (i ? "\t" : "") + f[i];
      if (fresh_checksum) {
        const uLong crc = ::crc32(::crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(second.data()),
                                  static_cast<uInt>(second.size()));
        char hex[16];
        std::snprintf(hex, sizeof hex, "%08lx", crc);
        second += std::string("\t") + hex + "\n";
      } else {
        second += "\t" + f.back() + "\n";
      }
      std::ofstream(out / "journal.tsv") << campaign_fingerprint(spec, CampaignRunOptions{}) << "\n"
                                         << journal_line(reference[0]) << second;
      CampaignRunSummary s;
      const auto resumed = run(spec_file, out, 1, &s);
      const std::string what = std::to_string(field) + "=" + garbage + (fresh_checksum ? " (fresh checksum)" : "");
      EXPECT_EQ(s.already_done, 1) << what;
      EXPECT_EQ(s.journal_discarded, 1) << what;
      EXPECT_EQ(s.finished, 2) << what;
      expect_same_records(reference, resumed);
    }
  }
}

TEST_F(CampaignRun, AFormat1JournalWithoutTheFaultCountersStillResumes) {
  // A line as journals before the fault counters and the checksums wrote it (19 fields), in a
  // format-1 journal: it reads with zeros, and the resume appends checksummed lines.
  const fs::path spec_file = write_tiny(dir_, 1);
  const CampaignSpec spec = load_campaign(spec_file);
  CampaignRunOptions o;
  o.out_dir = dir_ / "old";
  fs::create_directories(o.out_dir);
  TrialRecord r = run_campaign_trial(spec, expand_campaign(spec)[0]);
  std::string line = journal_line(r);
  line = line.substr(0, line.rfind("\tEND\t"));
  line = line.substr(0, line.rfind('\t', line.rfind('\t') - 1)) + "\tEND\n";  // drop the two counters
  std::string fp = campaign_fingerprint(spec, o);
  fp.replace(0, std::string(kJournalMagic).size(), kJournalMagicFormat1);
  std::ofstream(o.out_dir / "journal.tsv") << fp << "\n" << line;
  const JournalRead back =
      read_journal(o.out_dir / "journal.tsv", campaign_fingerprint(spec, o), expand_campaign(spec));
  ASSERT_EQ(back.records.size(), 1u);
  EXPECT_EQ(back.legacy, 1);
  EXPECT_EQ(back.records[0].metric("faults_injected"), 0);
  EXPECT_EQ(back.records[0].metric("min_clearance_m"), r.metric("min_clearance_m"));
  std::ostringstream log;
  const CampaignRunSummary s = run_campaign(spec, o, log);
  EXPECT_EQ(s.already_done, 1);
  EXPECT_EQ(s.journal_legacy, 1);
  EXPECT_EQ(s.finished, 2);
}

}  // namespace
}  // namespace conisim
