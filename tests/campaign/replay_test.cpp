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
  std::snprintf(clr, sizeof clr, "\"min_clearance_m\":%.10g", records[3].metric("min_clearance_m"));
  EXPECT_NE(out.find(clr), std::string::npos) << out << " expected " << clr;
  // In process, every deterministic field.
  const CampaignSpec cs = load_campaign(spec);
  const TrialRecord again = run_campaign_trial(cs, expand_campaign(cs)[3]);
  EXPECT_EQ(without_timings(again), without_timings(records[3]));
  EXPECT_THROW(replay_spec(dir_ / "out" / "campaign.h5", "planner=vo/trial=7"), InputError);
}

}  // namespace
}  // namespace conisim
