// Planners and controllers from shared libraries (planner.type plugin, uav_controller.type
// plugin): loaded by path, their own parameters read with located errors, refused when built
// against another conisim or when their content changed, and guarded so that what a foreign
// method does wrong becomes a typed failure, never a crash of the stack.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "conisim/campaign/campaign.hpp"
#include "conisim/campaign/table.hpp"
#include "conisim/config/loader.hpp"
#include "conisim/core/sha256.hpp"
#include "conisim/mpc/mpc_controller.hpp"
#include "conisim/planning/factory.hpp"
#include "conisim/planning/plugin_api.hpp"
#include "conisim/sim/simulation.hpp"

namespace conisim {
namespace {

const std::string kScenario = std::string(CONISIM_SOURCE_DIR) + "/scenarios/leader_following_sparse.yaml";

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

LoadedScenario load_with(std::vector<std::string> overrides) {
  LoadOptions o;
  o.overrides = std::move(overrides);
  return load_scenario(kScenario, o);
}

std::vector<std::string> apf_planner(std::vector<std::string> more = {}) {
  std::vector<std::string> o = {"planner.type=plugin", std::string("planner.plugin.library=") + APF_PLUGIN,
                                "planner.plugin.name=apf"};
  o.insert(o.end(), more.begin(), more.end());
  return o;
}

std::string config_error(std::vector<std::string> overrides) {
  try {
    load_with(std::move(overrides));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Plugin, APlannersOwnParametersAreReadAndTheLibrarysHashIsRecorded) {
  const LoadedScenario l = load_with(apf_planner({"planner.plugin.params.k_att=2.5"}));
  const auto& p = l.scenario.planner.params<PlannerPluginParams>("plugin");
  ASSERT_NE(p.entry, nullptr);
  EXPECT_STREQ(p.entry->name, "apf");
  EXPECT_EQ(p.sha256, sha256_file(APF_PLUGIN));
  EXPECT_NE(l.resolved_yaml.find("sha256: \"" + p.sha256 + "\""), std::string::npos);
  EXPECT_NE(l.resolved_yaml.find("k_att: 2.5"), std::string::npos);
  EXPECT_NE(l.resolved_yaml.find("influence_m: 1.2"), std::string::npos) << "defaults are dumped too";
  // The resolved configuration runs as it is: the same library, name, hash and parameters.
  const LoadedScenario again = load_scenario_text(l.resolved_yaml, kScenario);
  EXPECT_EQ(again.resolved_yaml, l.resolved_yaml);
}

TEST(Plugin, ABadParameterKeyIsALocatedErrorWithASuggestion) {
  const std::string e = config_error(apf_planner({"planner.plugin.params.k_atx=2"}));
  EXPECT_NE(e.find("planner.plugin.params.k_atx"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'k_att'"), std::string::npos) << e;
  EXPECT_NE(e.find("--set #4"), std::string::npos) << e;
  const std::string r = config_error(apf_planner({"planner.plugin.params.influence_m=-1"}));
  EXPECT_NE(r.find("out of range"), std::string::npos) << r;
  const std::string v = config_error(apf_planner({"planner.plugin.params.min_distance_m=5"}));
  EXPECT_NE(v.find("planner.plugin.params.min_distance_m"), std::string::npos) << v;
}

TEST(Plugin, AMissingLibraryAnUnknownNameAndAnotherVersionAreRefusedAtLoad) {
  const std::string missing =
      config_error({"planner.type=plugin", "planner.plugin.library=/nonexistent/lib.so", "planner.plugin.name=apf"});
  EXPECT_NE(missing.find("planner.plugin.library"), std::string::npos) << missing;
  EXPECT_NE(missing.find("/nonexistent/lib.so"), std::string::npos) << missing;
  const std::string name = config_error(
      {"planner.type=plugin", std::string("planner.plugin.library=") + APF_PLUGIN, "planner.plugin.name=apff"});
  EXPECT_NE(name.find("has no planner 'apff' (it has: apf)"), std::string::npos) << name;
  const std::string version =
      config_error({"planner.type=plugin", std::string("planner.plugin.library=") + OTHER_VERSION_PLUGIN,
                    "planner.plugin.name=never"});
  EXPECT_NE(version.find("built against conisim 0.0.1 (plugin ABI 2"), std::string::npos) << version;
  EXPECT_NE(version.find(std::string("this is conisim ") + CONISIM_VERSION), std::string::npos) << version;
  const std::string none = config_error({"planner.type=plugin"});
  EXPECT_NE(none.find("planner.plugin.library"), std::string::npos) << none;
  const std::string controller =
      config_error({"uav_controller.type=plugin", std::string("uav_controller.plugin.library=") + APF_PLUGIN,
                    "uav_controller.plugin.name=apf"});
  EXPECT_NE(controller.find("has no uav_controller 'apf' (it has: pd_attitude)"), std::string::npos) << controller;
}

TEST(Plugin, ALibraryWhoseContentDiffersFromTheRecordedHashIsRefusedUnlessTheHashIsCleared) {
  const std::string zeros(64, '0');
  const std::string e = config_error(apf_planner({"planner.plugin.sha256=" + zeros}));
  EXPECT_NE(e.find("planner.plugin.sha256"), std::string::npos) << e;
  EXPECT_NE(e.find("another build of the plugin"), std::string::npos) << e;
  const LoadedScenario ok = load_with(apf_planner({"planner.plugin.sha256=\"\""}));
  EXPECT_EQ(ok.scenario.planner.params<PlannerPluginParams>("plugin").sha256, sha256_file(APF_PLUGIN));
}

// One plan of the misbehaving planner in `mode`, after `good` good calls.
PlanSummary misbehaving_plan(const std::string& mode, ReferenceTrajectory* out) {
  const LoadedScenario l =
      load_with({"planner.type=plugin", std::string("planner.plugin.library=") + MISBEHAVING_PLUGIN,
                 "planner.plugin.name=misbehave", "planner.plugin.params.mode=" + mode});
  const auto planner = make_planner(l.scenario.planner);
  Observation obs;
  std::vector<ReferencePoint> task(20);
  for (std::size_t i = 0; i < task.size(); ++i) task[i].p_NB_N = Eigen::Vector3d(1.0, 0.0, 0.5 + 0.01 * i);
  PlannerInput in;
  in.observation = &obs;
  in.task_N = task;
  in.goal_N = Eigen::Vector3d(1.0, 0.0, 0.5);
  return planner->plan(in, out);
}

TEST(Plugin, APlannerThatThrowsOrReturnsNanOrNothingFailsTheTickAndTheTaskIsFollowed) {
  for (const char* mode : {"raise", "nan", "empty"}) {
    ReferenceTrajectory t;
    const PlanSummary s = misbehaving_plan(mode, &t);
    EXPECT_EQ(s.status, PlanStatus::failed) << mode;
    EXPECT_NE(s.message.find("misbehave"), std::string::npos) << mode << ": " << s.message;
    ASSERT_EQ(t.points.size(), 20u) << mode;
    EXPECT_DOUBLE_EQ(t.points[5].p_NB_N.z(), 0.55) << mode << ": the task's own reference";
  }
  ReferenceTrajectory t;
  EXPECT_EQ(misbehaving_plan("ok", &t).status, PlanStatus::ok);
}

TEST(Plugin, AControllerThatThrowsOrReturnsNanFailsTheTickAndHovers) {
  for (const char* mode : {"raise", "nan"}) {
    const LoadedScenario l =
        load_with({"uav_controller.type=plugin", std::string("uav_controller.plugin.library=") + MISBEHAVING_PLUGIN,
                   "uav_controller.plugin.name=misbehave", std::string("uav_controller.plugin.params.mode=") + mode});
    const auto c = make_controller(l.scenario.uav_controller, 9.81);
    Observation obs;
    ReferenceTrajectory ref;
    ControlInput u;
    u.thrust_mps2 = 1.0;
    EXPECT_EQ(c->compute(obs, ref, 0.0, &u), ControlStatus::failed) << mode;
    EXPECT_EQ(c->report().status, ControlStatus::failed) << mode;
    EXPECT_NE(c->report().message.find("misbehave"), std::string::npos) << c->report().message;
    EXPECT_EQ(u.thrust_mps2, 9.81) << mode;
    EXPECT_EQ(u.omega_B, Eigen::Vector3d::Zero()) << mode;
  }
}

TEST(Plugin, TheOutOfTreeExampleFliesALeaderFollowingTrialWithItsOwnPlannerAndController) {
  // The example's APF planner and PD controller (examples/out_of_tree_planner), built in the tree
  // too: 20 s of the paper's leader-following task in the sparse forest, every tick planned and
  // controlled by the plugins, none of them a failure.
  LoadedScenario l =
      load_with(apf_planner({"uav_controller.type=plugin", std::string("uav_controller.plugin.library=") + APF_PLUGIN,
                             "uav_controller.plugin.name=pd_attitude", "sim.duration_s=20", "sim.seed=3"}));
  Simulation sim(l.scenario);
  int failed_plans = 0, plans = 0;
  while (sim.advance()) {
    if (sim.stack().last_tick().planned) {
      ++plans;
      failed_plans += sim.stack().plan_summary().status == PlanStatus::failed;
    }
  }
  EXPECT_GT(plans, 1900);
  EXPECT_EQ(failed_plans, 0);
  EXPECT_EQ(sim.metrics().controller_failures, 0);
  EXPECT_NE(sim.outcome(), TrialOutcome::diverged) << sim.outcome_message();
  EXPECT_LT(sim.metrics().tracking_rmse_m, 1.0) << sim.outcome_message();
}

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("conisim_plugin_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(Plugin, ACrashingPluginKillsOnlyItsTrialsWorkerAndTheTrialIsRecordedCrashed) {
  // coni_oa and the misbehaving planner, which segfaults on its 50th call, 2 paired trials each,
  // two workers: both crashing trials are recorded `crashed` with the signal, coni_oa's run, and
  // a resume keeps the records instead of retrying the crashes.
  const fs::path dir = scratch("crash");
  const fs::path spec_file = dir / "c.yaml";
  std::ofstream(spec_file) << "campaign:\n  name: crash\n  base: " << kScenario << "\n  seed: 7\n  trials: 2\n"
                           << "  set: [sim.duration_s=2.0]\n  matrix:\n    - axis: planner\n      paired: true\n"
                           << "      levels:\n        coni_oa: [planner.type=coni_oa]\n"
                           << "        crash: [planner.type=plugin, planner.plugin.library=" << MISBEHAVING_PLUGIN
                           << ", planner.plugin.name=misbehave, planner.plugin.params.mode=crash,"
                           << " planner.plugin.params.good_calls=50]\n";
  const CampaignSpec spec = load_campaign(spec_file);
  CampaignRunOptions o;
  o.out_dir = dir / "out";
  o.jobs = 2;
  std::ostringstream log;
  const CampaignRunSummary s = run_campaign(spec, o, log);
  EXPECT_EQ(s.pool, PoolStatus::completed) << log.str();
  EXPECT_EQ(s.finished, 4) << log.str();
  const auto records =
      read_journal(o.out_dir / "journal.tsv", campaign_fingerprint(spec, o), expand_campaign(spec)).records;
  ASSERT_EQ(records.size(), 4u);
  int crashed = 0;
  for (const TrialRecord& r : records) {
    if (r.key.find("planner=crash") != std::string::npos) {
      EXPECT_EQ(r.outcome, TrialOutcome::crashed) << r.key;
      // Under AddressSanitizer (scripts/sanitize.sh: abort_on_error) its SEGV report ends in abort().
      EXPECT_NE(r.message.find(kSanitized ? "signal 6 (SIGABRT)" : "signal 11 (SIGSEGV)"), std::string::npos)
          << r.message;
      ++crashed;
    } else {
      EXPECT_NE(r.outcome, TrialOutcome::crashed) << r.key;
    }
  }
  EXPECT_EQ(crashed, 2);
  std::ostringstream again;
  const CampaignRunSummary resumed = run_campaign(spec, o, again);
  EXPECT_EQ(resumed.already_done, 4) << again.str();
  fs::remove_all(dir);
}

TEST(Plugin, AFailingMethodIsCountedFlaggedAndByDefaultEndsItsTrial) {
  // The misbehaving planner throws from its 30th call on. end_trial (the default): the trial ends
  // as planner_failed; task_reference: it flies on, every failure counted; either way the table
  // flags the cell, and coni_oa's cell is not flagged.
  const fs::path dir = scratch("failing");
  const fs::path spec_file = dir / "f.yaml";
  const std::string plugin = std::string("planner.type=plugin, planner.plugin.library=") + MISBEHAVING_PLUGIN +
                             ", planner.plugin.name=misbehave, planner.plugin.params.mode=raise, "
                             "planner.plugin.params.good_calls=30";
  std::ofstream(spec_file) << "campaign:\n  name: failing\n  base: " << kScenario << "\n  seed: 7\n  trials: 2\n"
                           << "  set: [sim.duration_s=2.0]\n  matrix:\n    - axis: planner\n      paired: true\n"
                           << "      levels:\n        coni_oa: [planner.type=coni_oa]\n"
                           << "        ends: [" << plugin << "]\n"
                           << "        flies_on: [" << plugin << ", planner.on_failure=task_reference]\n";
  const CampaignSpec spec = load_campaign(spec_file);
  CampaignRunOptions o;
  o.out_dir = dir / "out";
  o.jobs = 2;
  std::ostringstream log;
  run_campaign(spec, o, log);
  for (const TrialRecord& r :
       read_journal(o.out_dir / "journal.tsv", campaign_fingerprint(spec, o), expand_campaign(spec)).records) {
    if (r.key.find("planner=ends") != std::string::npos) {
      EXPECT_EQ(r.outcome, TrialOutcome::planner_failed) << r.message;
      EXPECT_EQ(r.metric("planner_calls"), 31);
      EXPECT_EQ(r.metric("planner_failed"), 1);
    } else if (r.key.find("planner=flies_on") != std::string::npos) {
      EXPECT_NE(r.outcome, TrialOutcome::planner_failed);
      EXPECT_EQ(r.metric("planner_failed"), r.metric("planner_calls") - 30);
    } else {
      EXPECT_EQ(r.metric("planner_failed"), 0);
    }
  }
  const CampaignTable t = build_campaign_table(o.out_dir / "campaign.h5");
  for (const TableCell& c : t.cells) {
    EXPECT_EQ(c.flagged(), c.planner != "coni_oa") << c.planner;
    EXPECT_EQ(c.method_failure_trials, c.planner == "coni_oa" ? 0 : 2) << c.planner;
  }
  std::ostringstream md;
  print_table_markdown(t, md);
  EXPECT_NE(md.str().find("(! method failed in 2)"), std::string::npos) << md.str();
  fs::remove_all(dir);
}

TEST(Plugin, ACampaignWhosePythonModuleCannotBeImportedIsRefusedByItsDryRun) {
  const fs::path dir = scratch("dry_run");
  std::ofstream(dir / "p.yaml")
      << "campaign:\n  name: p\n  base: " << kScenario << "\n  seed: 7\n  trials: 100\n"
      << "  matrix:\n    - {axis: planner, paired: true, key: planner.type, values: [python]}\n"
      << "  set: [planner.python.module=no_such_module_here]\n";
  const std::string cmd = std::string(CONISIM_BINARY) + " campaign " + (dir / "p.yaml").string() + " --out " +
                          (dir / "out").string() + " --dry-run 2>" + (dir / "err.txt").string() + " >/dev/null";
  const int status = std::system(cmd.c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2) << status;
  std::stringstream err;
  err << std::ifstream(dir / "err.txt").rdbuf();
  // Without the Python bridge (the sanitizer build), the campaign is refused for that reason.
  EXPECT_NE(
      err.str().find(CONISIM_WITH_PYTHON_BRIDGE ? "cannot load no_such_module_here.plan" : "needs the Python bridge"),
      std::string::npos)
      << err.str();
  EXPECT_NE(err.str().find("cell planner=python/"), std::string::npos) << err.str();
  EXPECT_FALSE(fs::exists(dir / "out" / "journal.tsv"));
  fs::remove_all(dir);
}

TEST(Plugin, ConisimRunOfACrashingPluginExitsNonZeroNamingThePlugin) {
  const fs::path dir = scratch("run_crash");
  const std::string cmd =
      std::string(CONISIM_BINARY) + " run " + kScenario +
      " --set sim.duration_s=2 --set planner.type=plugin --set planner.plugin.library=" + MISBEHAVING_PLUGIN +
      " --set planner.plugin.name=misbehave --set planner.plugin.params.mode=crash --out " + (dir / "r.h5").string() +
      " 2>" + (dir / "err.txt").string() + " >/dev/null";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status) || WIFSIGNALED(status));
  EXPECT_FALSE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  std::stringstream err;
  err << std::ifstream(dir / "err.txt").rdbuf();
  EXPECT_NE(err.str().find("fatal signal 11 (SIGSEGV) while running plugin planner 'misbehave'"), std::string::npos)
      << err.str();
  EXPECT_FALSE(fs::exists(dir / "r.h5")) << "no output from a run that died";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace conisim
