// `conisim table`: the success-rate table of a campaign.h5.
#include "conisim/campaign/table.hpp"
#include "subcommands.hpp"

namespace conisim::cli {

void ScoringArgs::add_to(CLI::App* cmd) {
  cmd->add_option("--collision", collision,
                  "Re-score collisions from the records, measured from the UAV's sphere or its centre (only to a "
                  "rule at least as strict as the run's; docs/campaign.md)")
      ->check(CLI::IsMember({"sphere", "centre"}));
  cmd->add_option("--margin", margin_m, "With --collision: the clearance that counts as a collision (m)")
      ->check(CLI::NonNegativeNumber)
      ->each([this](const std::string&) { margin_given = true; });
  cmd->add_option("--tracking-rmse-below", tracking_rmse_below_m,
                  "Re-score: a success also needs the tracking RMSE below this (m)")
      ->check(CLI::PositiveNumber);
}

ScoringRule ScoringArgs::rule() const {
  ScoringRule rule;
  if (margin_given && collision.empty()) throw InputError("--margin re-scores collisions: give --collision too");
  if (!collision.empty()) {
    rule.rescore_collision = true;
    rule.collision = collision == "centre" ? CollisionReference::centre : CollisionReference::sphere;
    rule.margin_m = margin_m;
  }
  rule.tracking_rmse_below_m = tracking_rmse_below_m;
  return rule;
}

namespace {

struct TableArgs {
  std::string file, format = "md", against, paired_axis, reference;
  ScoringArgs scoring;
};

/// Prints `x` with the printer of the chosen format.
template <class T> void print_in(const std::string& format, const T& x, std::ostream& out,
                                 void (*md)(const T&, std::ostream&), void (*csv)(const T&, std::ostream&),
                                 void (*json)(const T&, std::ostream&)) {
  (format == "csv" ? csv : format == "json" ? json : md)(x, out);
}

int cmd_table(const TableArgs& a, CliContext& ctx) {
  const ScoringRule rule = a.scoring.rule();
  if (!a.reference.empty() && a.paired_axis.empty()) throw InputError("--reference needs --paired-axis");
  if (!a.paired_axis.empty() && !a.against.empty()) throw InputError("--paired-axis and --against are exclusive");
  if (!a.paired_axis.empty())
    print_in(a.format, compare_axis_levels(a.file, a.paired_axis, a.reference, rule), ctx.out,
             print_axis_comparison_markdown, print_axis_comparison_csv, print_axis_comparison_json);
  else if (!a.against.empty())
    print_in(a.format, compare_campaigns(a.against, a.file, rule), ctx.out, print_comparison_markdown,
             print_comparison_csv, print_comparison_json);
  else
    print_in(a.format, build_campaign_table(a.file, rule), ctx.out, print_table_markdown, print_table_csv,
             print_table_json);
  return kExitOk;
}

}  // namespace

void add_table_command(CLI::App& app, CliContext& ctx) {
  TableArgs& a = ctx.hold<TableArgs>();
  auto* cmd = app.add_subcommand(
      "table", "Success-rate table of a campaign.h5 (Wilson intervals, McNemar tests, the paper's values)");
  cmd->add_option("file", a.file, "campaign.h5 written by `conisim campaign`")->required();
  cmd->add_option("--format", a.format, "md | csv | json")->check(CLI::IsMember({"md", "csv", "json"}));
  a.scoring.add_to(cmd);
  cmd->add_option("--against", a.against,
                  "An earlier run of the same campaign (A; `file` is B): every cell of both, paired by trial, with "
                  "exact McNemar p-values");
  cmd->add_option("--paired-axis", a.paired_axis,
                  "McNemar tests between the levels of this paired axis (any axis, e.g. a sensitivity variant), "
                  "within every combination of the other axes, Holm-corrected");
  cmd->add_option("--reference", a.reference,
                  "With --paired-axis: the level the others are tested against "
                  "(default: the axis' first level)");
  cmd->callback([&ctx, &a] { ctx.exit_status = cmd_table(a, ctx); });
}

}  // namespace conisim::cli
