#include "conisim/campaign/campaign_file.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>

#include "campaign_run_fixture.hpp"
#include "conisim/campaign/journal.hpp"
#include "conisim/core/fields.hpp"
#include "conisim/io/h5.hpp"

namespace conisim {
namespace {

namespace fs = std::filesystem;

// A scratch directory per test (the runner tests' fixture; these run no campaign).
class CampaignFile : public test::CampaignRun {
 protected:
  /// Two levels x 2 trials, no files behind it (the header notes that the base does not load).
  CampaignSpec spec() const {
    CampaignSpec s;
    s.name = "file";
    s.file = dir_ / "file.yaml";
    s.base = dir_ / "no_base.yaml";
    s.trials = 2;
    s.axes = {{"planner", true, {{"coni_oa", {"planner.type=coni_oa"}, {}}, {"vo", {"planner.type=vo"}, {}}}}};
    return s;
  }
};

TEST_F(CampaignFile, RecordsRoundTripBitForBit) {
  const CampaignSpec s = spec();
  const auto trials = expand_campaign(s);
  std::vector<TrialRecord> records;
  for (const auto& t : trials) {
    TrialRecord r;
    r.index = t.index, r.key = t.key, r.seed = t.seed;
    r.outcome = t.index % 2 ? TrialOutcome::collision : TrialOutcome::success;
    r.outcome_time_s = 0.1 * static_cast<double>(t.index);
    for (std::size_t m = 0; m < r.metrics.size(); ++m)
      r.metrics[m] = static_cast<double>(t.index * 100 + static_cast<int>(m));
    r.metrics[0] = t.index == 1 ? std::numeric_limits<double>::infinity() : 1.0 / 3.0;  // no obstacle: inf
    r.wall_time_s = 2.5;
    r.message = "trial " + std::to_string(t.index);
    records.push_back(r);
  }
  const fs::path h5 = dir_ / "campaign.h5";
  write_campaign_file(h5, s, trials, {records.rbegin(), records.rend()}, campaign_fingerprint(s, 1, 1), true, {});
  const CampaignFileData d = read_campaign_file(h5);
  ASSERT_EQ(d.rows, records.size());
  for (std::size_t i = 0; i < d.rows; ++i) EXPECT_EQ(journal_line(d.record(i)), journal_line(records[i])) << i;
  EXPECT_EQ(d.column("level_planner"), (std::vector<double>{0, 0, 1, 1}));
  io::H5Reader r(h5);
  EXPECT_EQ(r.string_attribute("/trials/min_clearance_m", "units"), "m");
}

// A file from before a record metric existed reads it as zero (docs/campaign.md).
TEST_F(CampaignFile, AFileWithoutTheNewestColumnsReadsThemAsZero) {
  const fs::path h5 = dir_ / "old.h5";
  {
    io::H5Writer w(h5);
    w.text("/header/fingerprint", "old");
    w.attribute("/", "trials_per_cell", static_cast<std::int64_t>(1));
    w.attribute("/", "complete", static_cast<std::int64_t>(1));
    w.strings("/header/axis_order", {"planner"});
    w.strings("/header/axes/planner", {"coni_oa"});
    std::vector<std::string> labels;
    for (const auto& e : enum_labels(TrialOutcome{})) labels.push_back(e.label);
    w.strings("/enums/trial_outcome", labels);
    const std::vector<double> zero{0.0}, three{3.0};
    for (const RecordColumn& c : record_columns())
      if (c.required) w.matrix("/trials/" + c.name, (c.name == "controller_failures" ? three : zero).data(), 1, 1, {});
    for (const char* c : {"cell", "trial", "level_planner"})
      w.matrix(std::string("/trials/") + c, zero.data(), 1, 1, {});
    w.strings("/trials/key", {"planner=coni_oa/trial=0"}), w.strings("/trials/seed", {"1"}),
        w.strings("/trials/message", {""});
    w.commit();
  }
  const CampaignFileData d = read_campaign_file(h5);
  EXPECT_EQ(d.column("faults_injected"), std::vector<double>{0.0});
  EXPECT_EQ(d.record(0).metric("inputs_rejected"), 0.0);
  EXPECT_EQ(d.record(0).metric("controller_failures"), 3.0);
}

TEST_F(CampaignFile, TheKeptCorpusFileStillReads) {
  const CampaignFileData d =
      read_campaign_file(CONISIM_SOURCE_DIR "/tests/fuzz/corpus/campaign_h5_bytes/two_planners.h5");
  EXPECT_EQ(d.rows, 4u);
  EXPECT_EQ(d.axes, (std::vector<std::string>{"planner", "speed"}));
  for (std::size_t i = 0; i < d.rows; ++i) EXPECT_EQ(d.record(i).index, static_cast<std::int64_t>(i));
}

}  // namespace
}  // namespace conisim
