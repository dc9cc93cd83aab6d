// Success-rate floors (conisim regress): pooling per planner, missing trials as failures, the
// floors file's errors and its round trip, and refusal of another campaign's floors.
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
  // Floors set on another expansion of the campaign are refused, not silently compared.
  f.campaign = "regression 1111111111111111";
  EXPECT_THROW(check_floors(t, f), InputError);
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
}

}  // namespace
}  // namespace conisim
