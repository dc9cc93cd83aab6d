// `conisim merge`: join the campaign.h5 files of `campaign --shard K/N` runs into one.
#include "conisim/campaign/campaign.hpp"
#include "subcommands.hpp"

namespace conisim::cli {
namespace {

struct MergeArgs {
  std::vector<std::string> inputs;
  std::string out, join;
};

int cmd_merge(const MergeArgs& a, CliContext& ctx) {
  const std::vector<std::filesystem::path> in(a.inputs.begin(), a.inputs.end());
  std::vector<std::filesystem::path> files;
  for (const auto& p : in) files.push_back(std::filesystem::is_directory(p) ? p / "campaign.h5" : p);
  check_out(a.out, files);
  const MergeSummary m = a.join.empty() ? merge_campaign_files(in, a.out) : join_campaign_files(in, a.join, a.out);
  io::JsonWriter w(ctx.out, kStreamNumbers);
  w.begin_object();
  if (a.join.empty())
    w.field("merged_shards", m.shards).field("of", m.of);
  else
    w.field("joined_campaigns", m.shards).field("axis", a.join);
  w.field("trials", m.trials);
  w.field("complete", m.complete).field("output", a.out).end_object();
  ctx.out << "\n";
  return kExitOk;
}

}  // namespace

void add_merge_command(CLI::App& app, CliContext& ctx) {
  MergeArgs& a = ctx.hold<MergeArgs>();
  auto* cmd = app.add_subcommand("merge", "Join the campaign.h5 files of `campaign --shard K/N` runs into one");
  cmd->add_option("shards", a.inputs, "campaign.h5 files (or their directories)")->required();
  cmd->add_option("--out", a.out, "Merged campaign.h5")->required();
  cmd->add_option("--join", a.join,
                  "Instead of shards: campaigns that differ only in the levels of this paired axis (e.g. planner), "
                  "joined into one file with every input's levels, trial by trial (the same seeds required)");
  cmd->callback([&ctx, &a] { ctx.exit_status = cmd_merge(a, ctx); });
}

}  // namespace conisim::cli
