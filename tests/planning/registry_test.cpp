// The planner registry: every planner is made by its name, sections keep their order and types,
// and the registry refuses what would make a name or a section mean two things.
#include <gtest/gtest.h>

#include <algorithm>

#include "conisim/planning/coni_oa.hpp"
#include "conisim/planning/factory.hpp"
#include "conisim/planning/grid_map.hpp"

namespace conisim {
namespace {

TEST(PlannerRegistry, EveryBuiltInPlannerIsMadeByItsName) {
  const std::vector<std::string> expected = {"coni_oa", "foa_pointmass", "coni_oa_dynamic", "none",  "ego_planner",
                                             "vo",      "avo",           "python",          "plugin"};
  EXPECT_EQ(planner_registry().names(), expected);
  for (const auto& name : expected) {
    PlannerConfig c;
    c.type = name;
    if (name == "python" && !python_planner_factory()) {
      EXPECT_THROW(make_planner(c), InputError) << "without the bridge, python says so";
      continue;
    }
    if (name == "plugin") {
      EXPECT_THROW(make_planner(c), InputError) << "without a library, plugin says so";
      continue;
    }
    const auto planner = make_planner(c);
    ASSERT_NE(planner, nullptr) << name;
    EXPECT_EQ(planner->name(), name);
  }
}

TEST(PlannerRegistry, SectionsKeepTheResolvedConfigurationsOrder) {
  // The order planner.<section>s had when they were members of one struct: resolved
  // configurations written before the registry read back the same.
  std::vector<std::string> names;
  for (const auto& s : planner_registry().sections()) names.push_back(s.name);
  const std::vector<std::string> expected = {"coni_oa", "coni_oa_dynamic", "reference", "grid_map", "ego_planner", "vo",
                                             "avo",     "python",          "plugin"};
  EXPECT_EQ(names, expected);
}

TEST(PlannerRegistry, TraitsSayWhichPlannersAreBaselinesAndWhoseGridIsWhich) {
  PlannerConfig c;
  for (const auto& e : planner_registry().entries()) {
    const bool baseline = e.name == "ego_planner" || e.name == "vo" || e.name == "avo";
    EXPECT_EQ(e.traits.baseline, baseline) << e.name;
    c.type = e.name;
    EXPECT_EQ(c.output_dt_key(), e.name.rfind("coni_oa", 0) == 0 || e.name == "foa_pointmass"
                                     ? "planner.coni_oa.dt_s"
                                     : "planner.reference.dt_s")
        << e.name;
  }
  c.type = "none";
  EXPECT_TRUE(c.entry().traits.task_passthrough);
  c.params<ConiOaParams>("coni_oa").horizon = 7;
  c.type = "coni_oa";
  EXPECT_EQ(c.output().horizon, 7);
  c.type = "vo";
  EXPECT_EQ(c.output().horizon, 20);
}

TEST(PlannerRegistry, RefusesATakenNameAnUndeclaredSectionAndASectionOfTwoTypes) {
  PlannerRegistry r;
  r.section<ReferenceParams>("reference");
  PlannerEntry e;
  e.name = "mine";
  e.sections = {"reference"};
  e.make = [](const PlannerConfig&) -> std::unique_ptr<LocalPlanner> { return nullptr; };
  r.add(e);
  EXPECT_THROW(r.add(e), std::logic_error);
  e.name = "other";
  e.sections = {"nowhere"};
  EXPECT_THROW(r.add(e), std::logic_error);
  EXPECT_NO_THROW(r.section<ReferenceParams>("reference"));  // a second reader, same type
  EXPECT_THROW(r.section<GridMapParams>("reference"), std::logic_error);
}

TEST(PlannerRegistry, SectionsAreTypedAndValidatedWithTheirKeys) {
  PlannerConfig c;
  EXPECT_THROW(c.params<GridMapParams>("coni_oa"), std::bad_any_cast);
  EXPECT_THROW(c.params<ConiOaParams>("no_such_section"), std::logic_error);
  c.params<GridMapParams>("grid_map").z_max_m = c.params<GridMapParams>("grid_map").z_min_m;
  try {
    c.validate();
    FAIL() << "an empty z range passed";
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.key, "grid_map.z_max_m");
  }
  PlannerConfig p;
  p.type = "python";
  try {
    p.validate();
    FAIL() << "python without a module passed";
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.key, "python.module");
  }
}

TEST(PlannerRegistry, NonePlannerHoldsTheGoalWithoutATaskTrajectory) {
  PlannerConfig c;
  c.type = "none";
  Observation obs;
  PlannerInput in;
  in.observation = &obs;
  in.goal_N = Eigen::Vector3d(1.0, 0.0, 0.5);
  ReferenceTrajectory t;
  EXPECT_EQ(make_planner(c)->plan(in, &t).status, PlanStatus::unmodulated);
  ASSERT_EQ(t.points.size(), 20u);
  for (const auto& rp : t.points) EXPECT_EQ(rp.p_NB_N, in.goal_N);
}

}  // namespace
}  // namespace conisim
