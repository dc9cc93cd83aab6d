// `conisim table`: the success-rate table of a campaign.h5.
#include "conisim/campaign/table.hpp"
#include "subcommands.hpp"

namespace conisim::cli {
namespace {

struct TableArgs {
  std::string file, format = "md";
};

int cmd_table(const TableArgs& a, CliContext& ctx) {
  const CampaignTable t = build_campaign_table(a.file);
  if (a.format == "csv")
    print_table_csv(t, ctx.out);
  else if (a.format == "json")
    print_table_json(t, ctx.out);
  else
    print_table_markdown(t, ctx.out);
  return kExitOk;
}

}  // namespace

void add_table_command(CLI::App& app, CliContext& ctx) {
  TableArgs& a = ctx.hold<TableArgs>();
  auto* cmd = app.add_subcommand(
      "table", "Success-rate table of a campaign.h5 (Wilson intervals, McNemar tests, the paper's values)");
  cmd->add_option("file", a.file, "campaign.h5 written by `conisim campaign`")->required();
  cmd->add_option("--format", a.format, "md | csv | json")->check(CLI::IsMember({"md", "csv", "json"}));
  cmd->callback([&ctx, &a] { ctx.exit_status = cmd_table(a, ctx); });
}

}  // namespace conisim::cli
