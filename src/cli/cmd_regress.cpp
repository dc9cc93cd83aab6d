// `conisim regress`: a campaign's success counts per planner against stored floors.
#include "conisim/io/build_info.hpp"
#include "conisim/campaign/table.hpp"
#include "conisim/campaign/regression.hpp"
#include "subcommands.hpp"

namespace conisim::cli {
namespace {

struct RegressArgs {
  std::string file, floors, reference;
  bool write = false;
  int slack = 2;
  double alpha = -1.0;  // < 0: the floors file's (0.05 when it has none)
  ScoringArgs scoring;
};

std::vector<AxisPairTest> reference_tests(const std::string& file, const std::string& reference,
                                          const ScoringRule& rule) {
  if (reference.empty()) return {};
  return compare_axis_levels(file, "planner", reference, rule).tests;
}

int cmd_regress(const RegressArgs& a, CliContext& ctx) {
  if (a.write) check_out(a.floors, {a.file}, "--floors");
  const ScoringRule rule = a.scoring.rule();
  const CampaignTable t = build_campaign_table(a.file, rule);
  if (a.write) {
    // The reference and its level carry over from the floors being refreshed unless given.
    // A file that does not load (not floors at all) is overwritten without carrying anything over.
    FloorsFile previous;
    if (std::filesystem::exists(a.floors)) try {
        previous = load_floors(a.floors);
      } catch (const std::exception& e) {
        ctx.log << "note: " << e.what() << ": no reference or alpha carried over from it\n";
      }
    const std::string reference = a.reference.empty() ? previous.reference : (a.reference == "-" ? "" : a.reference);
    const double alpha = a.alpha >= 0.0 ? a.alpha : previous.alpha;
    const FloorsFile f = floors_from(t, "", a.slack, reference, alpha, reference_tests(a.file, reference, rule));
    save_floors(f, a.floors,
                "Set by `conisim regress " + std::filesystem::path(a.file).filename().string() + " --floors " +
                    std::filesystem::path(a.floors).filename().string() + " --write` at commit " +
                    build_info().git_commit + (build_info().git_dirty ? "-dirty" : "") + ", " + utc_now_iso8601() +
                    ".");
    RegressionReport r = check_floors(t, f, reference_tests(a.file, f.reference, rule));
    print_regression(r, ctx.out);
    ctx.out << "floors written to " << a.floors << "\n";
    return kExitOk;
  }
  if (!a.reference.empty() || a.alpha >= 0.0)
    throw InputError("--reference and --alpha set what --write stores; a check reads them from the floors file");
  const FloorsFile f = load_floors(a.floors);
  const RegressionReport r = check_floors(t, f, reference_tests(a.file, f.reference, rule));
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
  cmd->add_option("--reference", a.reference,
                  "With --write: the planner every other one must beat, paired (exact McNemar); `-` for none "
                  "(default: the refreshed file's)");
  cmd->add_option("--alpha", a.alpha, "With --write: the McNemar p every planner must stay below against the reference")
      ->check(CLI::Range(0.0, 1.0));
  a.scoring.add_to(cmd);
  cmd->callback([&ctx, &a] { ctx.exit_status = cmd_regress(a, ctx); });
}

}  // namespace conisim::cli
