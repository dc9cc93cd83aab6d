#include "conisim/campaign/table.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <sstream>

#include "conisim/core/fields.hpp"
#include "conisim/io/h5.hpp"
#include "conisim/campaign/campaign.hpp"
#include "conisim/sim/simulation.hpp"

namespace conisim {
namespace {

namespace fs = std::filesystem;

/// A campaign.h5 as `conisim campaign` writes it: planner x task x obstacles x speed, 10 trials.
/// coni_oa succeeds in trials 0-7 of every cell, vo in trials 2-9 of every slow cell and none
/// of the fast ones, so per slow cell b = 2 (coni only), c = 2 (vo only); per fast cell b = 8.
fs::path write_fake_campaign(const fs::path& path, int drop_last = 0, bool trial9_without_goal = false,
                             const std::string& corrupt = "", int coni_successes = 8, const std::string& seed = "1") {
  io::H5Writer w(path);
  w.text("/header/fingerprint", "test");
  w.attribute("/", "trials_per_cell", static_cast<std::int64_t>(10));
  w.strings("/header/axis_order", {"planner", "task", "obstacles", "speed"});
  w.strings("/header/axes/planner", {"coni_oa", "vo"});
  w.strings("/header/axes/task", {"leader_following"});
  w.strings("/header/axes/obstacles", {"100"});
  w.strings("/header/axes/speed", {"slow", "fast"});
  std::vector<std::string> labels;
  for (const auto& e : enum_labels(TrialOutcome{})) labels.push_back(e.label);
  w.strings("/enums/trial_outcome", labels);
  std::vector<double> planner, task, obstacles, speed, trial, ran, outcome, index;
  for (int p = 0; p < 2; ++p)
    for (int s = 0; s < 2; ++s)
      for (int k = 0; k < 10; ++k) {
        if (p == 1 && s == 1 && k >= 10 - drop_last) continue;  // trials missing from the file
        const bool ok = p == 0 ? k < coni_successes : (s == 0 && k >= 2);
        planner.push_back(p), task.push_back(0), obstacles.push_back(0), speed.push_back(s), trial.push_back(k),
            ran.push_back(1);
        const TrialOutcome o = trial9_without_goal && k == 9 ? TrialOutcome::no_ugv_goal
                               : ok                          ? TrialOutcome::success
                                                             : TrialOutcome::collision;
        outcome.push_back(static_cast<double>(o));
        index.push_back(static_cast<double>(index.size()));
      }
  if (corrupt == "level_out_of_range") planner[3] = 2;  // only two planners
  if (corrupt == "nan_outcome") outcome[5] = std::nan("");
  if (corrupt == "short_column") trial.pop_back();
  auto col = [&](const char* name, const std::vector<double>& v) {
    w.matrix(std::string("/trials/") + name, v.data(), v.size(), 1, {});
  };
  col("index", index), col("level_planner", planner), col("level_task", task), col("level_obstacles", obstacles);
  col("level_speed", speed), col("trial", trial), col("ran", ran), col("outcome", outcome);
  // The rest of a real file's columns (the reader checks every one is there).
  const std::vector<double> zeros(index.size(), 0.0);
  for (const auto& c : campaign_numeric_columns())
    if (c != "index" && c != "trial" && c != "ran" && c != "outcome") col(c.c_str(), zeros);
  std::vector<std::string> keys, seeds(index.size(), seed), messages(index.size());
  for (std::size_t i = 0; i < index.size(); ++i) keys.push_back("trial " + std::to_string(i));
  w.strings("/trials/key", keys), w.strings("/trials/seed", seeds), w.strings("/trials/message", messages);
  w.attribute("/", "complete", static_cast<std::int64_t>(1));
  w.commit();
  return path;
}

// A damaged file is an InputError naming the file and the dataset, never an out-of-range read.
TEST(CampaignTable, CorruptFilesAreInputErrorsNamingTheDataset) {
  const std::pair<const char*, const char*> cases[] = {{"level_out_of_range", "/trials/level_planner[3] = 2"},
                                                       {"nan_outcome", "/trials/outcome[5]"},
                                                       {"short_column", "/trials/trial is 39 x 1, expected 40 x 1"}};
  for (const auto& [corrupt, message] : cases) {
    const fs::path p = write_fake_campaign(
        fs::temp_directory_path() / ("conisim_table_bad_" + std::to_string(::getpid()) + ".h5"), 0, false, corrupt);
    try {
      build_campaign_table(p);
      ADD_FAILURE() << corrupt << ": read";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(p.string() + ": " + message), std::string::npos)
          << corrupt << ": " << e.what();
    }
    fs::remove(p);
  }
}

TEST(CampaignTable, CellsCarryWilsonIntervalsPaperValuesAndPairedMcNemarTests) {
  const fs::path p =
      write_fake_campaign(fs::temp_directory_path() / ("conisim_table_" + std::to_string(::getpid()) + ".h5"));
  const CampaignTable t = build_campaign_table(p);
  ASSERT_EQ(t.cells.size(), 4u);
  EXPECT_EQ(t.row_axes, (std::vector<std::string>{"task", "obstacles"}));
  const TableCell& coni_slow = t.at(0, 0, 0);
  EXPECT_EQ(coni_slow.successes, 8);
  EXPECT_EQ(coni_slow.trials, 10);
  EXPECT_EQ(coni_slow.paper_percent, 94.0);  // Table I: LF sparse, slow
  EXPECT_LT(coni_slow.mcnemar_p, 0.0);       // no test against itself
  EXPECT_NEAR(coni_slow.ci.low, wilson_interval(8, 10).low, 1e-15);
  const TableCell& vo_slow = t.at(0, 0, 1);
  EXPECT_EQ(vo_slow.paper_percent, 62.0);
  EXPECT_EQ(vo_slow.discordant_coni_only, 2);
  EXPECT_EQ(vo_slow.discordant_other_only, 2);
  EXPECT_EQ(vo_slow.mcnemar_p, 1.0);
  const TableCell& vo_fast = t.at(0, 1, 1);
  EXPECT_EQ(vo_fast.paper_percent, 51.0);
  EXPECT_EQ(vo_fast.discordant_coni_only, 8);
  EXPECT_NEAR(vo_fast.mcnemar_p, mcnemar_exact_p(8, 0), 1e-15);
  EXPECT_EQ(vo_fast.outcomes.at("collision"), 10);
  fs::remove(p);
}

TEST(CampaignTable, TrialsWithoutAReachableUgvGoalAreLeftOutOfNAndShown) {
  // Trial 9 of every cell: the map leaves the UGV no goal (the same map for both planners).
  const fs::path p = write_fake_campaign(
      fs::temp_directory_path() / ("conisim_table3_" + std::to_string(::getpid()) + ".h5"), 0, true);
  const CampaignTable t = build_campaign_table(p);
  const TableCell& coni_slow = t.at(0, 0, 0);
  EXPECT_EQ(coni_slow.trials, 9);
  EXPECT_EQ(coni_slow.excluded, 1);
  EXPECT_EQ(coni_slow.missing, 0);
  EXPECT_EQ(coni_slow.successes, 8);
  EXPECT_EQ(coni_slow.outcomes.at("no_ugv_goal"), 1);
  // vo succeeded in trial 9 of the slow cells before; now that pair is gone: b = 2, c = 1.
  const TableCell& vo_slow = t.at(0, 0, 1);
  EXPECT_EQ(vo_slow.successes, 7);
  EXPECT_EQ(vo_slow.discordant_coni_only, 2);
  EXPECT_EQ(vo_slow.discordant_other_only, 1);
  std::ostringstream md;
  print_table_markdown(t, md);
  EXPECT_NE(md.str().find("n=9 (1 without a UGV goal)"), std::string::npos) << md.str();
  fs::remove(p);
}

// Two runs of one campaign, paired trial by trial: B is A with coni_oa failing trials 5-7 it
// passed (3 pairs A only, none B only) and vo's last two fast trials missing.
TEST(CampaignComparison, PairsTheSameTrialsOfTwoRunsAndTestsEachCell) {
  const std::string id = std::to_string(::getpid());
  const fs::path a = write_fake_campaign(fs::temp_directory_path() / ("conisim_cmp_a_" + id + ".h5"));
  const fs::path b = write_fake_campaign(fs::temp_directory_path() / ("conisim_cmp_b_" + id + ".h5"), 2, false, "", 5);
  const CampaignComparison c = compare_campaigns(a, b);
  ASSERT_EQ(c.cells.size(), 4u);  // rows x speeds x planners
  const ComparisonCell& coni_slow = c.cells[0];
  EXPECT_EQ(coni_slow.planner, "coni_oa");
  EXPECT_EQ(coni_slow.speed, "slow");
  EXPECT_EQ(coni_slow.successes_a, 8);
  EXPECT_EQ(coni_slow.successes_b, 5);
  EXPECT_EQ(coni_slow.pairs, 10);
  EXPECT_EQ(coni_slow.a_only, 3);
  EXPECT_EQ(coni_slow.b_only, 0);
  EXPECT_NEAR(coni_slow.mcnemar_p, mcnemar_exact_p(3, 0), 1e-15);
  const ComparisonCell& vo_fast = c.cells[3];
  EXPECT_EQ(vo_fast.planner, "vo");
  EXPECT_EQ(vo_fast.trials_b, 8);
  EXPECT_EQ(vo_fast.pairs, 8);  // only complete pairs
  EXPECT_EQ(vo_fast.mcnemar_p, 1.0);
  std::ostringstream md, csv;
  print_comparison_markdown(c, md);
  EXPECT_NE(md.str().find(
                "| leader_following | 100 | slow | coni_oa | 80.0 (8/10) | 50.0 (5/10) | -30.0 | 10 | 3 | 0 | 0.250 |"),
            std::string::npos)
      << md.str();
  print_comparison_csv(c, csv);
  EXPECT_NE(csv.str().find("leader_following,100,slow,coni_oa,8,10,5,10,10,3,0,0.250"), std::string::npos) << csv.str();
  // Other seeds: not the same trials, so no pairing.
  const fs::path other =
      write_fake_campaign(fs::temp_directory_path() / ("conisim_cmp_c_" + id + ".h5"), 0, false, "", 8, "2");
  try {
    compare_campaigns(a, other);
    ADD_FAILURE() << "compared runs of other seeds";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("the runs are not paired"), std::string::npos) << e.what();
  }
  for (const fs::path& f : {a, b, other}) fs::remove(f);
}

TEST(CampaignTable, PrintersUseThePapersLayoutAndTheLongCsv) {
  const fs::path p =
      write_fake_campaign(fs::temp_directory_path() / ("conisim_table2_" + std::to_string(::getpid()) + ".h5"), 3);
  const CampaignTable t = build_campaign_table(p);
  std::ostringstream md, csv, json;
  print_table_markdown(t, md);
  print_table_csv(t, csv);
  print_table_json(t, json);
  // Rows task x obstacles; columns speed x planner.
  EXPECT_NE(md.str().find("| task | obstacles | slow: coni_oa | slow: vo | fast: coni_oa | fast: vo |"),
            std::string::npos)
      << md.str();
  EXPECT_NE(md.str().find("| leader_following | 100 | 80.0 [49.0, 94.3] n=10 (paper 94.0) |"), std::string::npos)
      << md.str();
  EXPECT_NE(md.str().find("n=7 (3 missing)"), std::string::npos)
      << md.str();  // never a rate without its missing trials
  EXPECT_NE(md.str().find("| planner | collision | success | missing |"), std::string::npos) << md.str();
  std::istringstream lines(csv.str());
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line, "task,obstacles,speed,planner,successes,trials,success_rate,ci_low,ci_high,paper_success_rate");
  std::getline(lines, line);
  EXPECT_EQ(line, "leader_following,100,slow,coni_oa,8,10,80.0,49.0,94.3,94.0");
  int rows = 1;
  while (std::getline(lines, line)) ++rows;
  EXPECT_EQ(rows, 4);
  EXPECT_NE(json.str().find("\"missing\":3"), std::string::npos) << json.str();
  fs::remove(p);
}

}  // namespace
}  // namespace conisim
