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
  for (const char* c : {"index", "cell", "trial", "level_planner", "ran", "outcome", "outcome_time_s",
                        "min_clearance_m", "tracking_rmse_m", "uav_path_m", "ugv_path_m", "controller_failures"}) {
    std::size_t r1 = 0, c1 = 0, r2 = 0, c2 = 0;
    EXPECT_EQ(whole.matrix(std::string("/trials/") + c, &r1, &c1), merged.matrix(std::string("/trials/") + c, &r2, &c2))
        << c;
  }
  EXPECT_EQ(whole.strings("/trials/key"), merged.strings("/trials/key"));
  EXPECT_EQ(whole.strings("/trials/seed"), merged.strings("/trials/seed"));
  // The same shard twice, shards of two different cuts (2 and 1), and a single shard (incomplete).
  EXPECT_THROW(merge_campaign_files({dir_ / "shard1", dir_ / "shard1"}, dir_ / "bad.h5"), InputError);
  EXPECT_THROW(merge_campaign_files({dir_ / "shard1", dir_ / "whole"}, dir_ / "bad.h5"), InputError);
  EXPECT_FALSE(fs::exists(dir_ / "bad.h5"));
  EXPECT_FALSE(merge_campaign_files({dir_ / "shard2"}, dir_ / "half.h5").complete);
}

}  // namespace
}  // namespace conisim
