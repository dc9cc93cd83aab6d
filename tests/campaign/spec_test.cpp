#include "conisim/campaign/spec.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <set>

#include "conisim/core/error.hpp"
#include "conisim/config/loader.hpp"
#include "conisim/planning/factory.hpp"

namespace conisim {
namespace {

namespace fs = std::filesystem;

fs::path write_campaign(const std::string& name, const std::string& body) {
  const fs::path p = fs::temp_directory_path() / ("conisim_campaign_test_" + name + ".yaml");
  std::ofstream(p) << body;
  return p;
}

const std::string kBase = std::string("  base: ") + CONISIM_SOURCE_DIR + "/scenarios/leader_following_sparse.yaml\n";

TEST(Campaign, Table1ExpandsToTheFortyEightHundredTrialsOfThePaper) {
  const CampaignSpec spec = load_campaign(CONISIM_SOURCE_DIR "/scenarios/table1.yaml");
  EXPECT_EQ(spec.name, "table1");
  ASSERT_EQ(spec.axes.size(), 4u);
  const auto trials = expand_campaign(spec);
  EXPECT_EQ(trials.size(), 4u * 2u * 3u * 2u * 100u);
  // Row-major, the first axis slowest, trials inner.
  EXPECT_EQ(trials[0].key, "planner=coni_oa/task=leader_following/obstacles=100/speed=slow/trial=0");
  EXPECT_EQ(trials[100].key, "planner=coni_oa/task=leader_following/obstacles=100/speed=fast/trial=0");
  EXPECT_EQ(trials.back().key, "planner=avo/task=orbit/obstacles=200/speed=fast/trial=99");
  std::set<std::string> keys;
  for (std::size_t i = 0; i < trials.size(); ++i) {
    EXPECT_EQ(trials[i].index, static_cast<std::int64_t>(i));
    keys.insert(trials[i].key);
  }
  EXPECT_EQ(keys.size(), trials.size());
}

TEST(Campaign, PairedAxisSharesSeedsWhileEveryOtherCellAndTrialGetsItsOwn) {
  const CampaignSpec spec = load_campaign(CONISIM_SOURCE_DIR "/scenarios/table1.yaml");
  const auto trials = expand_campaign(spec);
  // Group by everything but the planner: every planner of a group has the same seed.
  std::map<std::string, std::set<std::uint64_t>> by_group;
  std::set<std::uint64_t> all;
  for (const auto& t : trials) {
    const std::string group = t.key.substr(t.key.find('/') + 1);
    by_group[group].insert(t.seed);
    all.insert(t.seed);
  }
  EXPECT_EQ(by_group.size(), 2u * 3u * 2u * 100u);
  for (const auto& [g, seeds] : by_group) EXPECT_EQ(seeds.size(), 1u) << g;
  EXPECT_EQ(all.size(), by_group.size());  // no two groups share a seed
  // A different campaign seed changes every trial seed.
  CampaignSpec other = spec;
  other.seed = spec.seed + 1;
  EXPECT_NE(expand_campaign(other)[0].seed, trials[0].seed);
}

// scenarios/table1_mumps.yaml is Table I's twin for a paired comparison of the NMPC's linear
// solvers: every trial has the key and the seed of Table I's, and only the solver differs.
TEST(Campaign, TheMumpsTwinOfTableIFliesTheSameTrialsWithTheOtherSolver) {
  const CampaignSpec dense = load_campaign(CONISIM_SOURCE_DIR "/scenarios/table1.yaml");
  const CampaignSpec mumps = load_campaign(CONISIM_SOURCE_DIR "/scenarios/table1_mumps.yaml");
  const auto a = expand_campaign(dense), b = expand_campaign(mumps);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].key, b[i].key);
    EXPECT_EQ(a[i].seed, b[i].seed) << a[i].key;
  }
  LoadOptions o;
  o.overrides = trial_overrides(mumps, b.back());
  EXPECT_EQ(load_scenario(mumps.base, o).scenario.uav_controller.mpc.linear_solver, LinearSolver::mumps);
  o.overrides = trial_overrides(dense, a.back());
  EXPECT_EQ(load_scenario(dense.base, o).scenario.uav_controller.mpc.linear_solver, LinearSolver::dense);
}

TEST(Campaign, TrialOverridesBuildTheCellsScenario) {
  const CampaignSpec spec = load_campaign(CONISIM_SOURCE_DIR "/scenarios/table1.yaml");
  const auto trials = expand_campaign(spec);
  const CampaignTrial& t = trials.back();  // avo, orbit, 200 pillars, fast, trial 99
  LoadOptions o;
  o.overrides = trial_overrides(spec, t);
  const LoadedScenario s = load_scenario(spec.base, o);
  EXPECT_EQ(s.scenario.planner.type, "avo");
  EXPECT_EQ(s.scenario.task.type, TaskType::orbit);
  EXPECT_EQ(s.scenario.world.random_forest.pillars, 200);
  EXPECT_EQ(s.scenario.ugv.v_max_mps, 1.5);
  EXPECT_EQ(s.scenario.sim.seed, t.seed);
}

TEST(Campaign, BadCampaignFilesFailWithFileLineAndKey) {
  struct Case {
    const char* name;
    std::string body;
    const char* key;
    int line;
  };
  const Case cases[] = {
      {"unknown_key", "campaign:\n  name: x\n" + kBase + "  trails: 3\n", "campaign.trails", 4},
      {"zero_trials", "campaign:\n  name: x\n" + kBase + "  trials: 0\n", "campaign.trials", 4},
      {"values_without_key", "campaign:\n  name: x\n" + kBase + "  matrix:\n    - axis: p\n      values: [a]\n",
       "campaign.matrix[0]", 5},
      {"bad_override", "campaign:\n  name: x\n" + kBase + "  set: [sim.duration_s]\n", "campaign.set", 4},
      {"missing_base", "campaign:\n  name: x\n  base: no_such.yaml\n", "campaign.base", 3},
      {"duplicate_axis",
       "campaign:\n  name: x\n" + kBase +
           "  matrix:\n    - {axis: p, key: a.b, values: [1]}\n    - {axis: p, key: a.c, values: [2]}\n",
       "campaign.matrix[1].axis", 6},
      // Overrides are checked against the base scenario at load time, before any trial runs; the
      // error points at the line of the campaign file where the override is written.
      {"unknown_key_in_values",
       "campaign:\n  name: x\n" + kBase +
           "  matrix:\n    - axis: n\n      key: world.random_forest.pilars\n      values: [100]\n",
       "world.random_forest.pilars", 7},
      {"out_of_range_value",
       "campaign:\n  name: x\n" + kBase +
           "  matrix:\n    - axis: n\n      key: world.random_forest.pillars\n      values: [10, -5]\n",
       "world.random_forest.pillars", 7},
      {"bad_level_override",
       "campaign:\n  name: x\n" + kBase +
           "  matrix:\n    - axis: s\n      levels:\n        slow: [ugv.v_max_mps=0.5]\n        fast: "
           "[ugv.v_max_mps=fast]\n",
       "ugv.v_max_mps", 8},
      {"unknown_key_in_set", "campaign:\n  name: x\n" + kBase + "  set: [sim.duration_s=5, sim.durration_s=5]\n",
       "sim.durration_s", 4},
      // A later axis setting a key an earlier axis sets would override it in every cell.
      {"two_axes_set_one_key",
       "campaign:\n  name: x\n" + kBase +
           "  matrix:\n    - {axis: s, key: ugv.v_max_mps, values: [0.5]}\n    - axis: v\n      levels:\n"
           "        fast: [ugv.v_max_mps=1.5]\n",
       "campaign.matrix[1]", 6},
      {"duplicate_level",
       "campaign:\n  name: x\n" + kBase + "  matrix:\n    - {axis: d, key: sim.duration_s, values: [1, 1]}\n",
       "campaign.matrix[0]", 5},
      {"level_name_with_a_tab",
       "campaign:\n  name: x\n" + kBase +
           "  matrix:\n    - axis: s\n      levels:\n        \"a\\tb\": [sim.duration_s=1]\n",
       "campaign.matrix[0]", 5},
      {"axis_name_with_a_slash",
       "campaign:\n  name: x\n" + kBase + "  matrix:\n    - {axis: a/b, key: sim.duration_s, values: [1]}\n",
       "campaign.matrix[0].axis", 5},
      {"too_many_trials",
       "campaign:\n  name: x\n" + kBase +
           "  trials: 2000000\n  matrix:\n    - {axis: p, key: sim.duration_s, values: [1, 2, 3, 4, 5, 6]}\n",
       "campaign.trials", 4},
  };
  for (const Case& c : cases) {
    const fs::path p = write_campaign(c.name, c.body);
    try {
      load_campaign(p);
      ADD_FAILURE() << c.name << ": loaded";
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.key_path(), c.key) << c.name << ": " << e.what();
      EXPECT_EQ(e.mark().line, c.line) << c.name << ": " << e.what();
      EXPECT_EQ(e.mark().file, p.string()) << c.name;
      EXPECT_EQ(std::string(e.what()).find(p.string() + ":" + std::to_string(c.line)), 0u) << e.what();
    }
    fs::remove(p);
  }
}

// Read as scenarios are: a key given twice is refused (yaml-cpp alone keeps one silently), and an
// unknown key gets the loader's suggestion.
TEST(Campaign, DuplicateKeysAreRefusedAndUnknownKeysGetASuggestion) {
  const fs::path dup = write_campaign("duplicate_key", "campaign:\n  name: x\n" + kBase + "  trials: 2\n  trials: 3\n");
  try {
    load_campaign(dup);
    ADD_FAILURE() << "loaded";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.mark().line, 5) << e.what();
    EXPECT_NE(std::string(e.what()).find("duplicate key"), std::string::npos) << e.what();
  }
  fs::remove(dup);
  const fs::path typo = write_campaign("typo", "campaign:\n  name: x\n" + kBase + "  trails: 3\n");
  try {
    load_campaign(typo);
    ADD_FAILURE() << "loaded";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.kind(), ConfigError::Kind::unknown_key);
    EXPECT_NE(std::string(e.what()).find("did you mean 'trials'?"), std::string::npos) << e.what();
  }
  fs::remove(typo);
}

// Every campaign file committed under scenarios/ loads: load_campaign resolves each of its cells'
// scenarios, so a malformed header or a level value out of range fails here and not at the start
// of a long run.
TEST(Campaign, EveryCommittedCampaignFileLoadsWithEveryCell) {
  int files = 0;
  for (const auto& e : fs::recursive_directory_iterator(CONISIM_SOURCE_DIR "/scenarios")) {
    if (e.path().extension() != ".yaml") continue;
    std::ifstream in(e.path());
    std::string line;
    bool is_campaign = false;
    while (std::getline(in, line))
      if (line.rfind("campaign:", 0) == 0) is_campaign = true;
    if (!is_campaign) continue;
    ++files;
    try {
      const CampaignSpec spec = load_campaign(e.path());
      EXPECT_FALSE(expand_campaign(spec).empty()) << e.path();
    } catch (const std::exception& ex) {
      ADD_FAILURE() << e.path() << ": " << ex.what();
    }
  }
  EXPECT_GE(files, 8);  // table1, its twins, the sensitivity and odometry files, tuning
}

// "task=orbit/obstacles=100/speed=fast/trial=7": a trial's key without its paired axes' levels,
// which is what its seed depends on.
std::string unpaired_key(const CampaignSpec& spec, const CampaignTrial& t) {
  std::string key;
  for (std::size_t a = 0; a < spec.axes.size(); ++a) {
    if (spec.axes[a].paired) continue;
    key += spec.axes[a].name + "=" + spec.axes[a].levels[static_cast<std::size_t>(t.levels[a])].name + "/";
  }
  return key + "trial=" + std::to_string(t.trial);
}

// coni_oa_dynamic's campaigns (issue 21) fly Table I's trials: every trial's seed is the seed of
// the trial of the same cell and index in table1.yaml (or table1_paper_protocol.yaml), so
// `conisim merge --join planner` pairs them, and the odometry sweep's variants are Table I's trial.
TEST(Campaign, CoNiOaDynamicCampaignsFlyTableIsSeeds) {
  const auto seeds_of = [](const char* file) {
    const CampaignSpec spec = load_campaign(std::string(CONISIM_SOURCE_DIR "/scenarios/") + file);
    std::map<std::string, std::uint64_t> seeds;
    for (const CampaignTrial& t : expand_campaign(spec)) seeds[unpaired_key(spec, t)] = t.seed;
    return seeds;
  };
  const auto table1 = seeds_of("table1.yaml");
  ASSERT_EQ(table1.size(), 1200u);  // 12 cells x 100 trials: the planner axis is paired
  EXPECT_EQ(seeds_of("table1_paper_protocol.yaml"), table1);
  for (const char* file :
       {"table1_coni_oa_dynamic.yaml", "table1_paper_protocol_coni_oa_dynamic.yaml",
        "table1_coni_oa_dynamic_approach.yaml", "table1_paper_protocol_coni_oa_dynamic_approach.yaml",
        "coni_oa_dynamic_odometry_lf150fast.yaml", "coni_oa_dynamic_odometry_of100fast.yaml"}) {
    const CampaignSpec spec = load_campaign(std::string(CONISIM_SOURCE_DIR "/scenarios/") + file);
    const std::vector<CampaignTrial> trials = expand_campaign(spec);
    for (const CampaignTrial& t : trials) {
      const auto it = table1.find(unpaired_key(spec, t));
      ASSERT_NE(it, table1.end()) << file << ": " << t.key;
      EXPECT_EQ(t.seed, it->second) << file << ": " << t.key;
    }
    EXPECT_GE(trials.size(), 500u) << file;
    LoadOptions o;
    o.overrides = trial_overrides(spec, trials.front());
    EXPECT_EQ(load_scenario(spec.base, o).scenario.planner.type, "coni_oa_dynamic") << file;
  }
}

}  // namespace
}  // namespace conisim
