#include "conisim/campaign/table.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <map>
#include <sstream>

#include "conisim/core/fields.hpp"
#include "conisim/io/h5.hpp"
#include "conisim/campaign/campaign.hpp"
#include "conisim/sim/simulation.hpp"
#include "campaign_run_fixture.hpp"

namespace conisim {
namespace {

namespace fs = std::filesystem;
using test::CampaignRun;

/// A campaign.h5 as `conisim campaign` writes it: planner x task x obstacles x speed, 10 trials.
/// coni_oa succeeds in trials 0-7 of every cell, vo in trials 2-9 of every slow cell and none
/// of the fast ones, so per slow cell b = 2 (coni only), c = 2 (vo only); per fast cell b = 8.
fs::path write_fake_campaign(const fs::path& path, int drop_last = 0, bool trial9_without_goal = false,
                             const std::string& corrupt = "", int coni_successes = 8, const std::string& seed = "1",
                             const std::map<std::string, std::vector<double>>& columns = {}, bool vo_only = false,
                             bool slow_only = false) {
  io::H5Writer w(path);
  w.text("/header/fingerprint", "test");
  w.attribute("/", "trials_per_cell", static_cast<std::int64_t>(10));
  w.strings("/header/axis_order", {"planner", "task", "obstacles", "speed"});
  w.strings("/header/axes/planner",
            vo_only ? std::vector<std::string>{"vo"} : std::vector<std::string>{"coni_oa", "vo"});
  w.strings("/header/axes/task", {"leader_following"});
  w.strings("/header/axes/obstacles", {"100"});
  w.strings("/header/axes/speed",
            slow_only ? std::vector<std::string>{"slow"} : std::vector<std::string>{"slow", "fast"});
  std::vector<std::string> labels;
  for (const auto& e : enum_labels(TrialOutcome{})) labels.push_back(e.label);
  w.strings("/enums/trial_outcome", labels);
  std::vector<double> planner, task, obstacles, speed, trial, ran, outcome, index;
  for (int p = vo_only ? 1 : 0; p < 2; ++p)
    for (int s = 0; s < (slow_only ? 1 : 2); ++s)
      for (int k = 0; k < 10; ++k) {
        if (p == 1 && s == 1 && k >= 10 - drop_last) continue;  // trials missing from the file
        const bool ok = p == 0 ? k < coni_successes : (s == 0 && k >= 2);
        planner.push_back(vo_only ? 0 : p), task.push_back(0), obstacles.push_back(0), speed.push_back(s),
            trial.push_back(k), ran.push_back(1);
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
    if (c != "index" && c != "trial" && c != "ran" && c != "outcome")
      col(c.c_str(), columns.count(c) ? columns.at(c) : zeros);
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

// A run of one planner against a run of two: the shared planner's cells are compared (vo is the
// second planner of A and the only one of B), the other is listed as left out.
TEST(CampaignComparison, ARunOfSomePlannersIsComparedOnThePlannersBothFlew) {
  const std::string id = std::to_string(::getpid());
  const fs::path all = write_fake_campaign(fs::temp_directory_path() / ("conisim_cmp_all_" + id + ".h5"));
  const fs::path vo =
      write_fake_campaign(fs::temp_directory_path() / ("conisim_cmp_vo_" + id + ".h5"), 2, false, "", 8, "1", {}, true);
  for (const bool vo_first : {true, false}) {
    const CampaignComparison c = vo_first ? compare_campaigns(vo, all) : compare_campaigns(all, vo);
    EXPECT_EQ(c.planners, (std::vector<std::string>{"vo"}));
    EXPECT_EQ(c.planners_left_out, (std::vector<std::string>{"coni_oa"}));
    ASSERT_EQ(c.cells.size(), 2u);  // rows x speeds x the one shared planner
    const ComparisonCell& fast = c.cells[1];
    EXPECT_EQ(fast.planner, "vo");
    EXPECT_EQ(fast.speed, "fast");
    EXPECT_EQ(fast.pairs, 8);  // vo's last two fast trials are missing from the one-planner run
    EXPECT_EQ(c.cells[0].successes_a, 8);
    EXPECT_EQ(c.cells[0].successes_b, 8);
    EXPECT_EQ(c.cells[0].a_only + c.cells[0].b_only, 0);
    std::ostringstream md;
    print_comparison_markdown(c, md);
    EXPECT_NE(md.str().find("Planners flown in one run only, left out: coni_oa"), std::string::npos) << md.str();
  }
  for (const fs::path& f : {all, vo}) fs::remove(f);
}

// A run of some cells (the slow one) against a run of all, as a user's campaign over a few of
// Table I's cells against results/table1: matched by level names, the rest named and left out.
TEST(CampaignComparison, ARunOfSomeCellsIsComparedOnTheCellsBothHave) {
  const std::string id = std::to_string(::getpid());
  const fs::path all = write_fake_campaign(fs::temp_directory_path() / ("conisim_cmp_cells_all_" + id + ".h5"));
  const fs::path slow = write_fake_campaign(fs::temp_directory_path() / ("conisim_cmp_cells_slow_" + id + ".h5"), 0,
                                            false, "", 5, "1", {}, false, true);
  const CampaignComparison some = compare_campaigns(slow, all);
  EXPECT_EQ(some.cells_compared, 1);
  EXPECT_EQ(some.cells_in_b, 2);
  EXPECT_TRUE(some.cells_left_out.empty());
  ASSERT_EQ(some.cells.size(), 2u);  // the slow cell, both planners
  EXPECT_EQ(some.cells[0].speed, "slow");
  EXPECT_EQ(some.cells[0].pairs, 10);
  EXPECT_EQ(some.cells[0].a_only, 0);
  EXPECT_EQ(some.cells[0].b_only, 3);  // coni_oa: trials 5-7 succeeded in the full run only
  const CampaignComparison every = compare_campaigns(all, slow);
  EXPECT_EQ(every.cells_compared, 1);
  EXPECT_EQ(every.cells_left_out, (std::vector<std::string>{"task=leader_following/obstacles=100/speed=fast"}));
  std::ostringstream md;
  print_comparison_markdown(every, md);
  EXPECT_NE(md.str().find("Cells compared: 1 of A's (B has 1); A's cells B lacks, left out: "
                          "task=leader_following/obstacles=100/speed=fast"),
            std::string::npos)
      << md.str();
  for (const fs::path& f : {all, slow}) fs::remove(f);
}

// Re-scoring from the records. The fake run used the centre rule with a 0.1 m margin; the sphere
// has a 0.2 m radius. Trial k's centre came within 0.15 + 0.02 k m; its tracking RMSE is 0.5 m for
// even k, 1.5 m for odd k. coni_oa succeeded in trials 0-7 of every cell as run.
TEST(CampaignTable, ReScoringAppliesAStricterCollisionRuleOrATrackingCriterionToTheRecords) {
  std::map<std::string, std::vector<double>> columns;
  for (int p = 0; p < 2; ++p)
    for (int s = 0; s < 2; ++s)
      for (int k = 0; k < 10; ++k) {
        const double centre = 0.15 + 0.02 * k;
        columns["min_centre_clearance_m"].push_back(centre);
        columns["min_clearance_m"].push_back(centre - 0.2);
        columns["collision_threshold_centre_m"].push_back(0.1);
        columns["tracking_rmse_m"].push_back(k % 2 == 0 ? 0.5 : 1.5);
      }
  const fs::path p =
      write_fake_campaign(fs::temp_directory_path() / ("conisim_table_rescore_" + std::to_string(::getpid()) + ".h5"),
                          0, false, "", 8, "1", columns);
  EXPECT_EQ(build_campaign_table(p).at(0, 0, 0).successes, 8);  // as run
  ScoringRule centre;
  centre.rescore_collision = true, centre.collision = CollisionReference::centre, centre.margin_m = 0.2;
  const CampaignTable c = build_campaign_table(p, centre);
  EXPECT_EQ(c.at(0, 0, 0).successes, 5);  // trials 0-2 came within 0.2 m: now collisions
  EXPECT_EQ(c.at(0, 0, 0).outcomes.at("collision"), 5);
  EXPECT_EQ(c.scoring,
            "Scoring: re-scored from the records: a collision when the UAV's centre came within 0.2 m of an "
            "obstacle.");
  ScoringRule sphere;  // 0.1 m from the sphere: the centre within 0.3 m, trials 0-7
  sphere.rescore_collision = true, sphere.collision = CollisionReference::sphere, sphere.margin_m = 0.1;
  EXPECT_EQ(build_campaign_table(p, sphere).at(0, 0, 0).successes, 0);
  ScoringRule tracking;
  tracking.tracking_rmse_below_m = 1.0;
  const CampaignTable t = build_campaign_table(p, tracking);
  EXPECT_EQ(t.at(0, 0, 0).successes, 4);  // trials 0, 2, 4, 6
  EXPECT_EQ(t.at(0, 0, 0).outcomes.at("tracking_failed"), 4);
  std::ostringstream md;
  print_table_markdown(t, md);
  EXPECT_EQ(md.str().rfind("Scoring: re-scored from the records: a success needs the tracking RMSE below 1 m.", 0), 0u)
      << md.str();
  // A looser rule than the run's cannot be scored (the run stopped at its own), nor can records
  // without their rule (a campaign file from before it was recorded).
  auto refused = [](const fs::path& file, const ScoringRule& rule, const std::string& why) {
    try {
      build_campaign_table(file, rule);
      ADD_FAILURE() << "re-scored: " << why;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
  };
  ScoringRule looser = centre;
  looser.margin_m = 0.05;
  refused(p, looser, "a looser rule");
  fs::remove(p);
  const fs::path old = write_fake_campaign(fs::temp_directory_path() /
                                           ("conisim_table_rescore_old_" + std::to_string(::getpid()) + ".h5"));
  refused(old, centre, "recorded without its collision rule");
  fs::remove(old);
}

// Against real runs: the same trials flown under each rule. Without avoidance (planner none) in
// the dense forest behind a fast UGV the UAV meets pillars; the centre rule lets a trial fly on
// after its sphere came within 0.1 m, so re-scoring the centre run to the sphere rule must give
// the sphere run's outcome, trial by trial. Ten trials of 6 s.
TEST_F(CampaignRun, ACentreRuleRunReScoredToTheSphereRuleIsTheSphereRun) {
  auto write = [&](const std::string& name, const std::string& reference) {
    const fs::path p = dir_ / (name + ".yaml");
    std::ofstream(p)
        << "campaign:\n  name: rules\n  base: " CONISIM_SOURCE_DIR "/scenarios/leader_following_dense.yaml\n"
        << "  seed: 5\n  trials: 10\n  set: [sim.duration_s=6, ugv.v_max_mps=1.5, ugv.omega_max_radps=1.5,\n"
        << "        sim.collision_reference=" << reference << "]\n  matrix:\n"
        << "    - {axis: planner, paired: true, key: planner.type, values: [none]}\n";
    return p;
  };
  run(write("sphere", "sphere"), dir_ / "sphere", 2);
  run(write("centre", "centre"), dir_ / "centre", 2);
  const CampaignFileData s = read_campaign_file(dir_ / "sphere" / "campaign.h5");
  const CampaignFileData c = read_campaign_file(dir_ / "centre" / "campaign.h5");
  ASSERT_EQ(s.rows, 10u);
  ASSERT_EQ(c.rows, 10u);
  ScoringRule to_sphere;
  to_sphere.rescore_collision = true, to_sphere.collision = CollisionReference::sphere, to_sphere.margin_m = 0.1;
  const CampaignTable as_sphere = build_campaign_table(dir_ / "sphere" / "campaign.h5");
  const CampaignTable centre_rescored = build_campaign_table(dir_ / "centre" / "campaign.h5", to_sphere);
  const CampaignTable centre_as_run = build_campaign_table(dir_ / "centre" / "campaign.h5");
  EXPECT_EQ(centre_rescored.at(0, 0, 0).outcomes, as_sphere.at(0, 0, 0).outcomes);
  EXPECT_EQ(centre_rescored.at(0, 0, 0).successes, as_sphere.at(0, 0, 0).successes);
  // Trial by trial: the same seed, and a sphere collision exactly where the centre run came within
  // 0.3 m of a pillar.
  int differ_as_run = 0;
  for (std::size_t k = 0; k < 10; ++k) {
    EXPECT_EQ(s.strings.at("seed")[k], c.strings.at("seed")[k]);
    const bool sphere_collided = s.outcome_labels[static_cast<std::size_t>(s.column("outcome")[k])] == "collision";
    const std::string centre_label = c.outcome_labels[static_cast<std::size_t>(c.column("outcome")[k])];
    EXPECT_EQ(sphere_collided, c.column("min_centre_clearance_m")[k] < 0.3 || centre_label == "collision") << k;
    EXPECT_NEAR(c.column("collision_threshold_centre_m")[k], 0.1, 1e-12);
    EXPECT_NEAR(s.column("collision_threshold_centre_m")[k], 0.3, 1e-12);
    differ_as_run += sphere_collided != (centre_label == "collision");
  }
  // The rules do differ on these trials (else the comparison above proves nothing).
  EXPECT_GT(differ_as_run, 0);
  EXPECT_GE(centre_as_run.at(0, 0, 0).successes, as_sphere.at(0, 0, 0).successes);
  // The sphere run cannot be re-scored to the looser centre rule.
  ScoringRule to_centre = to_sphere;
  to_centre.collision = CollisionReference::centre;
  EXPECT_THROW(build_campaign_table(dir_ / "sphere" / "campaign.h5", to_centre), InputError);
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

TEST(CampaignTable, FailureCausesSplitCollisionsByThePlanTheApproachAndTheInputs) {
  // The pure rule: a plan that breaks the rule blames the planner; a free plan with the obstacle
  // approaching faster than kApproachSpeedMps is an approach; otherwise the UAV left its plan.
  EXPECT_EQ(failure_cause("timeout", true, 0.0, 0.2, 0.3, 0.0, 0), "timeout");
  EXPECT_EQ(failure_cause("collision", false, 0.0, 0.2, 0.3, 0.0, 0), "collision_undiagnosed");
  EXPECT_EQ(failure_cause("collision", true, 0.05, 0.2, 0.3, 2.0, 0), "collision_planner");
  EXPECT_EQ(failure_cause("collision", true, 0.15, 0.2, 0.3, 1.0, 0), "collision_approach");
  EXPECT_EQ(failure_cause("collision", true, 0.15, 0.2, 0.3, 1.0, 2), "collision_approach_saturated");
  EXPECT_EQ(failure_cause("collision", true, 0.15, 0.2, 0.3, 0.0, 0), "collision_tracking");
  EXPECT_EQ(failure_cause("collision", true, std::nan(""), 0.2, 0.3, 0.0, 1), "collision_tracking_saturated");
  // From the records: trial k's plan broke the rule for even k, and for odd k the obstacle
  // approached (k % 4 == 1) or not (k % 4 == 3, trial 3 with an input at its bound).
  std::map<std::string, std::vector<double>> cols;
  for (int p = 0; p < 2; ++p)
    for (int s = 0; s < 2; ++s)
      for (int k = 0; k < 10; ++k) {
        cols["diagnosed"].push_back(1.0);
        cols["min_clearance_m"].push_back(0.05);
        cols["min_centre_clearance_m"].push_back(0.25);
        cols["collision_threshold_centre_m"].push_back(0.3);
        cols["min_clearance_plan_clearance_m"].push_back(k % 2 == 0 ? 0.05 : 0.5);
        cols["min_clearance_closing_speed_mps"].push_back(k % 2 == 0 ? 0.5 : (k % 4 == 1 ? 1.0 : 0.0));
        cols["min_clearance_saturated_inputs"].push_back(k == 3 ? 1.0 : 0.0);
        cols["ugv_at_v_max_frac"].push_back(0.1 * k);
      }
  const fs::path path =
      write_fake_campaign(fs::temp_directory_path() / ("conisim_table_causes_" + std::to_string(::getpid()) + ".h5"), 0,
                          false, "", 8, "1", cols);
  const CampaignTable t = build_campaign_table(path);
  const TableCell& vo_fast = t.at(0, 1, 1);  // every trial a collision
  EXPECT_EQ(vo_fast.causes, (std::map<std::string, std::int64_t>{{"collision_approach", 3},
                                                                 {"collision_planner", 5},
                                                                 {"collision_tracking", 1},
                                                                 {"collision_tracking_saturated", 1}}));
  EXPECT_EQ(vo_fast.collision_closing_speed_median_mps, 0.5);
  const TableCell& coni_slow = t.at(0, 0, 0);  // trials 8 and 9 fail
  EXPECT_EQ(coni_slow.causes,
            (std::map<std::string, std::int64_t>{{"collision_planner", 1}, {"collision_approach", 1}}));
  std::ostringstream md;
  print_table_markdown(t, md);
  EXPECT_NE(md.str().find("Failure causes per cell"), std::string::npos);
  fs::remove(path);
}

TEST(CampaignTable, AnyPairedAxisIsTestedLevelAgainstLevelWithHolmsCorrection) {
  const fs::path path =
      write_fake_campaign(fs::temp_directory_path() / ("conisim_table_axis_" + std::to_string(::getpid()) + ".h5"));
  // The planner axis, the default reference (its first level, coni_oa): one test per speed.
  const PairedAxisComparison c = compare_axis_levels(path, "planner", "");
  EXPECT_EQ(c.reference, "coni_oa");
  EXPECT_EQ(c.other_axes, (std::vector<std::string>{"task", "obstacles", "speed"}));
  ASSERT_EQ(c.tests.size(), 2u);
  const AxisPairTest& slow = c.tests[0].others[2] == "slow" ? c.tests[0] : c.tests[1];
  const AxisPairTest& fast = c.tests[0].others[2] == "slow" ? c.tests[1] : c.tests[0];
  EXPECT_EQ(slow.reference_only, 2);
  EXPECT_EQ(slow.level_only, 2);
  EXPECT_EQ(fast.reference_only, 8);
  EXPECT_EQ(fast.level_only, 0);
  EXPECT_EQ(fast.pairs, 10);
  EXPECT_NEAR(fast.holm_p, 2.0 * mcnemar_exact_p(8, 0), 1e-15);  // the smaller of two p, times 2
  EXPECT_EQ(slow.holm_p, 1.0);
  // Another axis: speed, fast against slow, within each planner.
  const PairedAxisComparison sp = compare_axis_levels(path, "speed", "slow");
  ASSERT_EQ(sp.tests.size(), 2u);
  for (const AxisPairTest& x : sp.tests) {
    EXPECT_EQ(x.level, "fast");
    EXPECT_EQ(x.reference_only, x.others[0] == "coni_oa" ? 0 : 8) << x.others[0];
  }
  EXPECT_THROW(compare_axis_levels(path, "weather", ""), InputError);
  EXPECT_THROW(compare_axis_levels(path, "planner", "ego_planner"), InputError);
  fs::remove(path);
}

}  // namespace
}  // namespace conisim
