#include "conisim/campaign/campaign.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

#include "campaign_run_fixture.hpp"
#include "conisim/core/fields.hpp"
#include "conisim/campaign/table.hpp"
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

/// A tiny campaign flying `planners`, with its name, seed and trials.
fs::path write_planners(const fs::path& dir, const std::string& name, const std::string& planners, int seed = 7,
                        int trials = 2) {
  fs::create_directories(dir);
  const fs::path p = dir / (name + ".yaml");
  std::ofstream(p) << "campaign:\n  name: " << name
                   << "\n  base: " CONISIM_SOURCE_DIR "/scenarios/leader_following_sparse.yaml\n"
                   << "  seed: " << seed << "\n  trials: " << trials << "\n  set: [sim.duration_s=2.5]\n  matrix:\n"
                   << "    - {axis: planner, paired: true, key: planner.type, values: [" << planners << "]}\n"
                   << "    - {axis: speed, levels: {slow: [ugv.v_max_mps=0.5], fast: [ugv.v_max_mps=1.5]}}\n";
  return p;
}

TEST_F(CampaignRun, CampaignsJoinedAlongThePlannerAxisEqualOneCampaignOfAllItsPlanners) {
  // A new planner flown later on the same seeds (here vo beside coni_oa): the joined file holds
  // the records one campaign of both planners would, row for row, and its levels pair.
  const auto both = run(write_planners(dir_, "both", "coni_oa, vo"), dir_ / "both", 2);
  run(write_planners(dir_, "first", "coni_oa"), dir_ / "first", 2);
  run(write_planners(dir_, "second", "vo"), dir_ / "second", 2);
  const MergeSummary m =
      join_campaign_files({dir_ / "first", dir_ / "second" / "campaign.h5"}, "planner", dir_ / "joined.h5");
  EXPECT_EQ(m.trials, 8);
  EXPECT_TRUE(m.complete);
  const CampaignFileData joined = read_campaign_file(dir_ / "joined.h5");
  EXPECT_EQ(joined.levels.at("planner"), (std::vector<std::string>{"coni_oa", "vo"}));
  EXPECT_TRUE(is_joined_fingerprint(joined.fingerprint));
  ASSERT_EQ(joined.rows, both.size());
  for (std::size_t i = 0; i < joined.rows; ++i)
    EXPECT_EQ(without_timings(joined.record(i)), without_timings(both[i])) << i;
  for (const char* c : {"cell", "trial", "level_planner", "level_speed"})
    EXPECT_EQ(joined.column(c), read_campaign_file(dir_ / "both" / "campaign.h5").column(c)) << c;
  const PairedAxisComparison pc = compare_axis_levels(dir_ / "joined.h5", "planner", "coni_oa");
  ASSERT_EQ(pc.tests.size(), 2u);  // vo against coni_oa, slow and fast
  EXPECT_EQ(pc.tests[0].pairs, 2);
  io::H5Reader h5(dir_ / "joined.h5");
  EXPECT_EQ(h5.strings("/header/joined/campaign_file").size(), 2u);
  // A joined file joins again: a third planner flown later still, its inputs' facts flattened.
  const auto third = run(write_planners(dir_, "third", "avo"), dir_ / "third", 2);
  const MergeSummary m3 = join_campaign_files({dir_ / "joined.h5", dir_ / "third"}, "planner", dir_ / "joined3.h5");
  EXPECT_EQ(m3.trials, 12);
  const CampaignFileData joined3 = read_campaign_file(dir_ / "joined3.h5");
  EXPECT_EQ(joined3.levels.at("planner"), (std::vector<std::string>{"coni_oa", "vo", "avo"}));
  io::H5Reader h3(dir_ / "joined3.h5");
  for (const char* list : {"/header/joined/campaign_file", "/header/joined/host", "/header/joined/fingerprint"})
    EXPECT_EQ(h3.strings(list).size(), 3u) << list;
  // Refused: other seeds (not the same trials), a level in both, an axis that is not there, and
  // other trials per cell. Nothing is written then.
  run(write_planners(dir_ / "s", "seeded", "vo", 8), dir_ / "seeded", 1);
  run(write_planners(dir_ / "t", "longer", "vo", 7, 1), dir_ / "longer", 1);
  for (const auto& [inputs, axis] :
       std::vector<std::pair<std::vector<fs::path>, std::string>>{{{dir_ / "first", dir_ / "seeded"}, "planner"},
                                                                  {{dir_ / "first", dir_ / "both"}, "planner"},
                                                                  {{dir_ / "first", dir_ / "second"}, "density"},
                                                                  {{dir_ / "first", dir_ / "longer"}, "planner"},
                                                                  {{dir_ / "first"}, "planner"}})
    EXPECT_THROW(join_campaign_files(inputs, axis, dir_ / "bad.h5"), InputError) << inputs.back() << " " << axis;
  EXPECT_FALSE(fs::exists(dir_ / "bad.h5"));
  EXPECT_THROW(replay_spec(dir_ / "joined.h5", "0"), InputError);
}

}  // namespace
}  // namespace conisim
