#include "conisim/config/loader.hpp"

#include <gtest/gtest.h>

#include <fstream>

namespace conisim {
namespace {
namespace fs = std::filesystem;

class Loader : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("conisim_loader_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "configs");
    fs::create_directories(dir_ / "scenarios");
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& rel, const std::string& text) {
    const fs::path p = dir_ / rel;
    std::ofstream(p) << text;
    return p;
  }
  /// Loads and expects a ConfigError of `kind`; returns it for further checks.
  ConfigError expect_error(const fs::path& file, ConfigError::Kind kind, const LoadOptions& o = {}) {
    try {
      load_scenario(file, o);
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.kind(), kind) << e.what();
      return e;
    }
    ADD_FAILURE() << "no error for " << file;
    return ConfigError(kind, {}, "", "");
  }
  fs::path dir_;
};

TEST_F(Loader, DefaultsWhenSectionsAreAbsent) {
  const LoadedScenario l = load_scenario(write("scenarios/a.yaml", "name: a\n"));
  EXPECT_EQ(l.scenario.name, "a");
  EXPECT_DOUBLE_EQ(l.scenario.uav.mass_kg, 0.974);
  EXPECT_DOUBLE_EQ(l.scenario.uav.thrust_to_weight, 2.78);
  EXPECT_DOUBLE_EQ(l.scenario.sim.physics_rate_hz, 1000.0);
}

TEST_F(Loader, IncludesMergeInOrderAndFileOverrides) {
  write("configs/base.yaml", "uav:\n  mass_kg: 1.5\n  arm_length_m: 0.2\n");
  write("configs/heavier.yaml", "include: [base]\nuav:\n  mass_kg: 2.0\n");
  const LoadedScenario l = load_scenario(write("scenarios/s.yaml", "include: [heavier]\nuav:\n  arm_length_m: 0.3\n"));
  EXPECT_DOUBLE_EQ(l.scenario.uav.mass_kg, 2.0);
  EXPECT_DOUBLE_EQ(l.scenario.uav.arm_length_m, 0.3);
  ASSERT_EQ(l.sources.size(), 3u);
  EXPECT_EQ(l.scenario.name, "s");  // no name key: the file stem
}

TEST_F(Loader, OverridesApplyLastAndParseYamlValues) {
  LoadOptions o;
  o.overrides = {"uav.mass_kg=1.25", "uav.inertia_kgm2=[0.01, 0.01, 0.02]", "ugv.imu.beta_mode=finite_difference"};
  const LoadedScenario l = load_scenario(write("scenarios/s.yaml", "uav:\n  mass_kg: 3.0\n"), o);
  EXPECT_DOUBLE_EQ(l.scenario.uav.mass_kg, 1.25);
  EXPECT_DOUBLE_EQ(l.scenario.uav.inertia_kgm2.z(), 0.02);
  EXPECT_EQ(l.scenario.ugv.imu.beta_mode, BetaMode::finite_difference);
}

TEST_F(Loader, ResolvedYamlRoundTripsExactly) {
  LoadOptions o;
  o.overrides = {"uav.mass_kg=0.1234567890123", "sim.seed=18446744073709551615"};
  const LoadedScenario a = load_scenario(CONISIM_SOURCE_DIR "/scenarios/open_loop_aggressive.yaml", o);
  const LoadedScenario b = load_scenario(write("scenarios/resolved.yaml", a.resolved_yaml));
  EXPECT_EQ(a.resolved_yaml, b.resolved_yaml);
  EXPECT_EQ(b.scenario.uav.mass_kg, 0.1234567890123);
  EXPECT_EQ(b.scenario.sim.seed, 18446744073709551615ull);
  EXPECT_EQ(b.scenario.uav_controller.open_loop.commands, a.scenario.uav_controller.open_loop.commands);
}

TEST_F(Loader, EmbeddedDefaultEqualsTheFileInTheTree) {
  const LoadedScenario embedded = load_default_scenario();
  const LoadedScenario file = load_scenario(CONISIM_SOURCE_DIR "/scenarios/default.yaml");
  EXPECT_EQ(embedded.resolved_yaml, file.resolved_yaml);
  EXPECT_EQ(embedded.sources.front(), "<embedded>/scenarios/default.yaml");
}

// ---- Every class of bad input: kind, file, line, column, key path, and what was expected. ----

TEST_F(Loader, MalformedYamlNamesFileLineAndColumn) {
  const fs::path f = write("scenarios/bad.yaml", "uav:\n  mass_kg: [1, 2\n  arm_length_m: 0.2\n");
  const ConfigError e = expect_error(f, ConfigError::Kind::malformed_yaml);
  EXPECT_EQ(e.mark().file, f.string());
  EXPECT_GT(e.mark().line, 1);
  EXPECT_NE(std::string(e.what()).find("malformed YAML"), std::string::npos);
}

// yaml-cpp 0.7's LoadAll loops without end on these (found by the scenario fuzzer): each must be
// one bounded refusal at the token, and a real second document stays one too.
TEST_F(Loader, AStrayTokenWhereNoValueCanStartIsRefusedAtItsPlace) {
  const struct {
    const char* text;
    int line, column;
  } cases[] = {{", a]\nuav:\n  mass_kg: 1\n", 1, 1}, {",", 1, 1}, {"--- ,\n", 1, 5}, {"\n\n  , x\n", 3, 3}};
  for (const auto& c : cases) {
    const ConfigError e = expect_error(write("scenarios/stray.yaml", c.text), ConfigError::Kind::malformed_yaml);
    EXPECT_EQ(e.mark().line, c.line) << c.text;
    EXPECT_EQ(e.mark().column, c.column) << c.text;
    EXPECT_NE(std::string(e.what()).find("',' where no value can start"), std::string::npos) << e.what();
  }
  const ConfigError two = expect_error(write("scenarios/two.yaml", "name: a\n---\nname: b\n---\nname: c\n"),
                                       ConfigError::Kind::malformed_yaml);
  EXPECT_EQ(two.mark().line, 2);
  EXPECT_NE(std::string(two.what()).find("a second YAML document"), std::string::npos) << two.what();
}

TEST_F(Loader, DuplicateKeyIsMalformed) {
  const ConfigError e = expect_error(write("scenarios/dup.yaml", "uav:\n  mass_kg: 1\n  mass_kg: 2\n"),
                                     ConfigError::Kind::malformed_yaml);
  EXPECT_EQ(e.mark().line, 3);
  EXPECT_EQ(e.mark().column, 3);
}

TEST_F(Loader, UnknownKeySuggestsTheClosestName) {
  const fs::path f = write("scenarios/typo.yaml", "uav:\n  mas_kg: 1.0\n");
  const ConfigError e = expect_error(f, ConfigError::Kind::unknown_key);
  EXPECT_EQ(e.key_path(), "uav.mas_kg");
  EXPECT_EQ(e.mark().line, 2);
  EXPECT_EQ(e.mark().column, 3);
  EXPECT_NE(e.message().find("did you mean 'mass_kg'"), std::string::npos) << e.what();
  EXPECT_EQ(std::string(e.what()).rfind(f.string() + ":2:3: uav.mas_kg: unknown key", 0), 0u) << e.what();
}

TEST_F(Loader, UnknownTopLevelSection) {
  const ConfigError e =
      expect_error(write("scenarios/sec.yaml", "uva:\n  mass_kg: 1.0\n"), ConfigError::Kind::unknown_key);
  EXPECT_EQ(e.key_path(), "uva");
  EXPECT_NE(e.message().find("did you mean 'uav'"), std::string::npos);
}

TEST_F(Loader, WrongTypeSaysWhatWasExpected) {
  const ConfigError e =
      expect_error(write("scenarios/t.yaml", "uav:\n  mass_kg: heavy\n"), ConfigError::Kind::wrong_type);
  EXPECT_EQ(e.key_path(), "uav.mass_kg");
  EXPECT_EQ(e.mark().line, 2);
  EXPECT_EQ(e.mark().column, 12);
  EXPECT_NE(e.message().find("expected a number > 0 (kg), got 'heavy'"), std::string::npos) << e.what();
  // A vector of the wrong length, a bool, a section given a scalar.
  expect_error(write("scenarios/t2.yaml", "uav:\n  inertia_kgm2: [1, 2]\n"), ConfigError::Kind::wrong_type);
  expect_error(write("scenarios/t3.yaml", "initial:\n  uav_rotors_at_hover: maybe\n"), ConfigError::Kind::wrong_type);
  expect_error(write("scenarios/t4.yaml", "uav: 3\n"), ConfigError::Kind::wrong_type);
  expect_error(write("scenarios/t5.yaml", "sim:\n  seed: -4\n"), ConfigError::Kind::wrong_type);
}

TEST_F(Loader, OutOfRangeNamesTheBound) {
  const ConfigError e =
      expect_error(write("scenarios/r.yaml", "uav:\n  mass_kg: -1\n"), ConfigError::Kind::out_of_range);
  EXPECT_EQ(e.key_path(), "uav.mass_kg");
  EXPECT_NE(e.message().find("out of range: expected a number > 0 (kg)"), std::string::npos) << e.what();
  const ConfigError r = expect_error(write("scenarios/r2.yaml", "uav:\n  rate_loop:\n    rate_hz: 200\n"),
                                     ConfigError::Kind::out_of_range);
  EXPECT_EQ(r.key_path(), "uav.rate_loop.rate_hz");
  EXPECT_EQ(r.mark().line, 3);
  const ConfigError en = expect_error(write("scenarios/r3.yaml", "ugv:\n  imu:\n    beta_mode: finite\n"),
                                      ConfigError::Kind::out_of_range);
  EXPECT_NE(en.message().find("did you mean 'finite_difference'"), std::string::npos) << en.what();
}

TEST_F(Loader, CrossFieldViolationPointsAtTheKey) {
  const ConfigError e = expect_error(
      write("scenarios/v.yaml", "sim:\n  physics_rate_hz: 1000\n  control_rate_hz: 300\n"), ConfigError::Kind::invalid);
  EXPECT_EQ(e.key_path(), "sim.control_rate_hz");
  EXPECT_EQ(e.mark().line, 3);
  const ConfigError c = expect_error(
      write("scenarios/v2.yaml", "uav_controller:\n  open_loop:\n    commands:\n      - [0, 9.81, 0, 0]\n"),
      ConfigError::Kind::invalid);
  EXPECT_EQ(c.key_path(), "uav_controller.open_loop.commands[0]");
  EXPECT_EQ(c.mark().line, 4);  // the offending row itself
  EXPECT_EQ(c.mark().column, 9);
}

TEST_F(Loader, MissingFiles) {
  const ConfigError e = expect_error(dir_ / "scenarios/none.yaml", ConfigError::Kind::missing_file);
  EXPECT_NE(std::string(e.what()).find("none.yaml"), std::string::npos);
  const ConfigError inc =
      expect_error(write("scenarios/i.yaml", "include: [sim, no_such_set]\n"), ConfigError::Kind::missing_file);
  EXPECT_EQ(inc.mark().line, 1);
  EXPECT_EQ(inc.mark().column, 16);
  EXPECT_NE(inc.message().find("'no_such_set' not found"), std::string::npos) << inc.what();
}

TEST_F(Loader, IncludeCycleIsRejected) {
  write("configs/a.yaml", "include: [b]\n");
  write("configs/b.yaml", "include: [a]\n");
  expect_error(write("scenarios/c.yaml", "include: [a]\n"), ConfigError::Kind::invalid);
}

TEST_F(Loader, BadOverrides) {
  LoadOptions o;
  o.overrides = {"uav.mas_kg=2"};
  const ConfigError e = expect_error(write("scenarios/o.yaml", "name: o\n"), ConfigError::Kind::unknown_key, o);
  EXPECT_NE(e.mark().file.find("--set #1"), std::string::npos);
  o.overrides = {"uav.mass_kg"};
  expect_error(dir_ / "scenarios/o.yaml", ConfigError::Kind::invalid, o);
  o.overrides = {"uav.mass_kg=[1,"};
  expect_error(dir_ / "scenarios/o.yaml", ConfigError::Kind::malformed_yaml, o);
  o.overrides = {"uav.mass_kg.x=1"};
  write("scenarios/o2.yaml", "uav:\n  mass_kg: 1\n");
  expect_error(dir_ / "scenarios/o2.yaml", ConfigError::Kind::wrong_type, o);
}

}  // namespace
}  // namespace conisim

namespace conisim {
namespace {

TEST(ConfigFiles, RestateTheStructDefaults) {
  // configs/*.yaml document every default with its unit; they must say what the code does.
  LoadOptions o;
  o.overrides = {"name=\"unnamed\""};
  const LoadedScenario l = load_scenario_text(
      "include: [sim, uav, ugv, estimate, world, lidar, perception, planners, task, mpc, ugv_driver, faults]\n",
      CONISIM_SOURCE_DIR "/scenarios/defaults_check.yaml", o);
  const Scenario defaults;  // a named object: GCC 12 warns (maybe-uninitialized) on the temporary's destructor
  EXPECT_EQ(l.resolved_yaml, dump_yaml(defaults));
}

}  // namespace
}  // namespace conisim
