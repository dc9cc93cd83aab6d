// Success-rate floors (conisim regress): pooling per planner, missing trials as failures, the
// floors file's errors and its round trip, refusal of another campaign's floors, and the paired
// check against a reference planner with the smallest loss each check catches.
#include "conisim/campaign/regression.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

#include "conisim/core/error.hpp"
#include "conisim/core/fields.hpp"

namespace conisim {
namespace {

namespace fs = std::filesystem;

/// Two rows x one speed x two planners; trials per cell 10. a: 8 + 7 successes, b: 3 + 2 with
/// three trials of its second cell missing.
CampaignTable two_planner_table() {
  CampaignTable t;
  t.campaign = "conisim-campaign-journal/1\tregression\t00ff00ff00ff00ff\tshard 1/1";
  t.row_axes = {"cell"};
  t.rows = {{"lf"}, {"orbit"}};
  t.speeds = {""};
  t.planners = {"a", "b"};
  t.trials_per_cell = 10;
  auto cell = [](const char* row, const char* planner, std::int64_t s, std::int64_t n) {
    TableCell c;
    c.row = {row};
    c.planner = planner;
    c.successes = s, c.trials = n, c.missing = 10 - n;
    return c;
  };
  t.cells = {cell("lf", "a", 8, 10), cell("lf", "b", 3, 10), cell("orbit", "a", 7, 10), cell("orbit", "b", 2, 7)};
  return t;
}

TEST(Regression, TotalsPoolCellsAndCountMissingTrialsAsFailures) {
  const auto totals = planner_totals(two_planner_table());
  ASSERT_EQ(totals.size(), 2u);
  EXPECT_EQ(totals[0].successes, 15);
  EXPECT_EQ(totals[0].expected_trials, 20);
  EXPECT_EQ(totals[1].successes, 5);
  EXPECT_EQ(totals[1].trials, 17);
  EXPECT_EQ(totals[1].expected_trials, 20);  // the 3 missing count against it
  // Wilson 95 % of 15/20 (Newcombe's method 3): [53.1 %, 88.8 %], to the printed digits.
  EXPECT_NEAR(totals[0].ci.low, 0.5313, 5e-4);
  EXPECT_NEAR(totals[0].ci.high, 0.8881, 5e-4);
}

TEST(Regression, APlannerBelowItsFloorFailsAndAnAbsentOneIsReported) {
  const CampaignTable t = two_planner_table();
  FloorsFile f;
  f.campaign = "regression 00ff00ff00ff00ff";
  f.floors = {{"a", 15, 15, 20}, {"b", 5, 5, 20}};
  EXPECT_TRUE(check_floors(t, f).passed());
  f.floors[1].floor = 6;
  RegressionReport r = check_floors(t, f);
  EXPECT_FALSE(r.passed());
  EXPECT_EQ(r.checks[0].status, FloorStatus::pass);
  EXPECT_EQ(r.checks[1].status, FloorStatus::below_floor);
  f.floors = {{"c", 0, 0, 20}};
  r = check_floors(t, f);
  EXPECT_EQ(r.checks[0].status, FloorStatus::missing_planner);
  EXPECT_FALSE(r.passed());
  // Floors set under another scoring rule are refused: their counts mean something else.
  f.floors = {{"a", 15, 15, 20}};
  ScoringRule sphere;
  sphere.rescore_collision = true;
  f.scoring = sphere.describe();
  EXPECT_THROW(check_floors(t, f), InputError);
  CampaignTable rescored = t;
  rescored.scoring = sphere.describe();
  EXPECT_TRUE(check_floors(rescored, f).passed());
  f.scoring.clear();  // as run
  EXPECT_THROW(check_floors(rescored, f), InputError);
  // Floors set on another expansion of the campaign are refused, not silently compared.
  f.campaign = "regression 1111111111111111";
  EXPECT_THROW(check_floors(t, f), InputError);
}

TEST(Regression, LossUntilNotBetterIsTheLeastLossThatEndsTheWin) {
  // b wins, 0 losses: p = 2^(1-b), below 0.05 from b = 6 on, so 14 wins survive 8 losses.
  EXPECT_EQ(loss_until_not_better(14, 0, 0.05), 9);
  EXPECT_EQ(loss_until_not_better(6, 0, 0.05), 1);
  EXPECT_EQ(loss_until_not_better(5, 0, 0.05), 0);  // p = 0.0625: no win to lose
  // 12 against 1: p(12, 1) = 0.0034 ... p(8, 1) = 0.039, p(7, 1) = 0.070.
  EXPECT_EQ(loss_until_not_better(12, 1, 0.05), 5);
  EXPECT_EQ(loss_until_not_better(3, 5, 0.05), 0);    // more losses than wins
  EXPECT_EQ(loss_until_not_better(12, 1, 0.001), 0);  // 0.0034 is not below 0.001
}

TEST(Regression, APlannerThatNoLongerBeatsTheReferenceFailsAboveItsFloor) {
  CampaignTable t = two_planner_table();
  FloorsFile f;
  f.campaign = "regression 00ff00ff00ff00ff";
  f.reference = "b";
  f.alpha = 0.05;
  f.floors = {{"a", 10, 15, 20}, {"b", 0, 5, 20}};
  EXPECT_THROW(check_floors(t, f), InputError);  // the floors name a reference: its tests are required
  // a against b per cell: 6 / 0 and 5 / 0 discordant pairs, pooled 11 / 0 (p = 9.8e-4).
  std::vector<AxisPairTest> tests(2);
  tests[0].level = tests[1].level = "a";
  tests[0].pairs = 10, tests[0].level_only = 6;
  tests[1].pairs = 7, tests[1].level_only = 5;
  RegressionReport r = check_floors(t, f, tests);
  ASSERT_TRUE(r.passed());
  EXPECT_TRUE(r.checks[0].has_reference);
  EXPECT_FALSE(r.checks[1].has_reference);  // the reference is not tested against itself
  EXPECT_EQ(r.checks[0].pairs, 17);
  EXPECT_EQ(r.checks[0].planner_only, 11);
  EXPECT_NEAR(r.checks[0].mcnemar_p, 2.0 / 2048.0, 1e-12);
  EXPECT_EQ(r.checks[0].loss_caught_by_floor, 6);      // 15 successes, floor 10
  EXPECT_EQ(r.checks[0].loss_caught_by_reference, 6);  // 11 wins down to 5: p = 0.0625
  // The reference got as good in one cell (the cell became easy): a is still above its floor,
  // but its win over the reference is gone, and the check says so.
  tests[1].level_only = 1, tests[1].reference_only = 2;
  r = check_floors(t, f, tests);
  EXPECT_FALSE(r.passed());
  EXPECT_EQ(r.checks[0].status, FloorStatus::not_better_than_reference);
  EXPECT_EQ(r.checks[0].loss_caught_by_reference, 0);
  // A planner the floors do not require to beat the reference is tested and reported only.
  f.floors[0].must_beat_reference = false;
  r = check_floors(t, f, tests);
  EXPECT_TRUE(r.passed());
  EXPECT_TRUE(r.checks[0].has_reference);
  EXPECT_FALSE(r.checks[0].must_beat_reference);
  EXPECT_EQ(r.checks[0].planner_only, 7);
}

TEST(Regression, RefreshingRequiresExactlyThePlannersThatBeatTheReferenceNow) {
  // a wins 11 / 0 against b (p = 9.8e-4): required; with 3 / 1 (p = 0.63) it is not.
  std::vector<AxisPairTest> tests(1);
  tests[0].level = "a", tests[0].pairs = 17, tests[0].level_only = 11;
  FloorsFile f = floors_from(two_planner_table(), "", 2, "b", 0.05, tests);
  ASSERT_EQ(f.floors.size(), 2u);
  EXPECT_TRUE(f.floors[0].must_beat_reference);
  tests[0].level_only = 3, tests[0].reference_only = 1;
  f = floors_from(two_planner_table(), "", 2, "b", 0.05, tests);
  EXPECT_FALSE(f.floors[0].must_beat_reference);
  EXPECT_TRUE(check_floors(two_planner_table(), f, tests).passed());
}

class FloorsFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("conisim_floors_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& text) {
    const fs::path p = dir_ / "floors.yaml";
    std::ofstream(p) << text;
    return p;
  }
  fs::path dir_;
};

TEST_F(FloorsFileTest, RefreshedFloorsAreMeasuredMinusSlackAndRoundTrip) {
  const FloorsFile f = floors_from(two_planner_table(), "", 2);
  EXPECT_EQ(f.campaign, "regression 00ff00ff00ff00ff");
  ASSERT_EQ(f.floors.size(), 2u);
  EXPECT_EQ(f.floors[0].floor, 13);
  EXPECT_EQ(f.floors[1].floor, 3);
  EXPECT_EQ(floors_from(two_planner_table(), "", 9).floors[1].floor, 0);  // never negative
  const fs::path p = dir_ / "out.yaml";
  save_floors(f, p, "made by a test");
  const FloorsFile back = load_floors(p);
  EXPECT_EQ(back.campaign, f.campaign);
  EXPECT_EQ(back.slack, 2);
  ASSERT_EQ(back.floors.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(back.floors[i].planner, f.floors[i].planner);
    EXPECT_EQ(back.floors[i].floor, f.floors[i].floor);
    EXPECT_EQ(back.floors[i].measured, f.floors[i].measured);
    EXPECT_EQ(back.floors[i].trials, f.floors[i].trials);
  }
  EXPECT_FALSE(fs::exists(dir_ / "out.yaml.tmp"));
  // The reference planner and its level round-trip too.
  save_floors(floors_from(two_planner_table(), "", 2, "b", 0.01), p, "made by a test");
  const FloorsFile with_reference = load_floors(p);
  EXPECT_EQ(with_reference.reference, "b");
  EXPECT_EQ(with_reference.scoring, "");  // the hand-made table has no scoring line: as run
  EXPECT_DOUBLE_EQ(with_reference.alpha, 0.01);
  EXPECT_FALSE(with_reference.floors[0].must_beat_reference);  // no tests given: nobody was shown to beat b
  FloorsFile required = with_reference;
  required.floors[0].must_beat_reference = true;
  save_floors(required, p, "made by a test");
  EXPECT_TRUE(load_floors(p).floors[0].must_beat_reference);
  EXPECT_TRUE(load_floors(write("campaign: \"r h\"\nfloors:\n  vo: {floor: 3}\n")).reference.empty());
}

TEST_F(FloorsFileTest, BadFloorsFilesNameTheLineAndKey) {
  auto error_of = [&](const std::string& text) -> std::string {
    try {
      load_floors(write(text));
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_NE(error_of("campaign: \"r h\"\nfloors:\n  vo: {floor: -1}\n").find(":3:"), std::string::npos);
  EXPECT_NE(error_of("campaign: \"r h\"\nfloors:\n  vo: {floor: -1}\n").find("floors.vo.floor"), std::string::npos);
  EXPECT_NE(error_of("campaign: \"r h\"\nfloors:\n  vo: {floor: 3, trials: 2}\n").find("exceeds"), std::string::npos);
  EXPECT_NE(error_of("campaign: \"r h\"\nfloor:\n  vo: {floor: 3}\n").find("unknown key"), std::string::npos);
  EXPECT_NE(error_of("floors:\n  vo: {floor: 3}\n").find("campaign"), std::string::npos);
  EXPECT_NE(error_of("campaign: \"r h\"\nfloors:\n  vo: {measured: 3}\n").find("floors.vo.floor"), std::string::npos);
  EXPECT_NE(error_of("campaign: [\n").find("malformed"), std::string::npos);
  // Read as scenarios are: a duplicate key is refused at its line, a misspelt one gets a suggestion.
  EXPECT_NE(error_of("campaign: \"r h\"\nfloors:\n  vo: {floor: 3, floor: 4}\n").find(":3:"), std::string::npos);
  EXPECT_NE(error_of("campaign: \"r h\"\nfloors:\n  vo: {floor: 3, floor: 4}\n").find("duplicate key"),
            std::string::npos);
  EXPECT_NE(error_of("campaign: \"r h\"\nfloors:\n  vo: {flor: 3}\n").find("did you mean 'floor'?"), std::string::npos);
  // The reference must be one of the planners, the level a probability.
  EXPECT_NE(error_of("campaign: \"r h\"\nreference: none\nfloors:\n  vo: {floor: 3}\n").find("reference"),
            std::string::npos);
  EXPECT_NE(error_of("campaign: \"r h\"\nreference: none\nfloors:\n  vo: {floor: 3}\n").find(":2:"), std::string::npos);
  EXPECT_NE(error_of("campaign: \"r h\"\nalpha: 1.5\nfloors:\n  vo: {floor: 3}\n").find("alpha"), std::string::npos);
}

}  // namespace
}  // namespace conisim
