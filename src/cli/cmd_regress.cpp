// `conisim regress`: a campaign's success counts per planner against stored floors.
#include "conisim/io/build_info.hpp"
#include "conisim/campaign/table.hpp"
#include "conisim/campaign/regression.hpp"
#include "subcommands.hpp"

namespace conisim::cli {
namespace {

struct RegressArgs {
  std::string file, floors;
  bool write = false;
  int slack = 2;
};

int cmd_regress(const RegressArgs& a, CliContext& ctx) {
  if (a.write) check_out(a.floors, {a.file}, "--floors");
  const CampaignTable t = build_campaign_table(a.file);
  if (a.write) {
    const FloorsFile f = floors_from(t, "", a.slack);
    save_floors(f, a.floors,
                "Set by `conisim regress " + std::filesystem::path(a.file).filename().string() + " --floors " +
                    std::filesystem::path(a.floors).filename().string() + " --write` at commit " +
                    build_info().git_commit + (build_info().git_dirty ? "-dirty" : "") + ", " + utc_now_iso8601() +
                    ".");
    RegressionReport r = check_floors(t, f);
    print_regression(r, ctx.out);
    ctx.out << "floors written to " << a.floors << "\n";
    return kExitOk;
  }
  const RegressionReport r = check_floors(t, load_floors(a.floors));
  print_regression(r, ctx.out);
  return r.passed() ? kExitOk : kExitFailed;
}

}  // namespace

void add_regress_command(CLI::App& app, CliContext& ctx) {
  RegressArgs& a = ctx.hold<RegressArgs>();
  auto* cmd = app.add_subcommand("regress",
                                 "Check a campaign's success counts per planner against stored floors "
                                 "(exit 1 below a floor; tests/regression/README.md)");
  cmd->add_option("file", a.file, "campaign.h5 of the regression campaign")->required();
  cmd->add_option("--floors", a.floors, "floors.yaml")->required();
  cmd->add_flag("--write", a.write, "Refresh: write floors = measured - slack from this campaign");
  cmd->add_option("--slack", a.slack, "With --write: successes a planner may lose before it fails")
      ->check(CLI::NonNegativeNumber);
  cmd->callback([&ctx, &a] { ctx.exit_status = cmd_regress(a, ctx); });
}

}  // namespace conisim::cli
