// `conisim world`: build a scenario's obstacle world and export it as OctoMap and/or primitives YAML.
#include <octomap/OcTree.h>

#include "conisim/world/world.hpp"
#include "subcommands.hpp"

namespace conisim::cli {
namespace {
namespace fs = std::filesystem;

struct WorldArgs {
  std::string scenario, out, dump;
  double resolution_m = 0.1;
  CommonOptions common;
};

int cmd_world(const WorldArgs& a, CliContext& ctx) {
  const std::string& out = a.out;
  const std::string& dump = a.dump;
  const LoadedScenario loaded = load_any(a.scenario, a.common);
  if (out.empty() && dump.empty())
    throw InputError("nothing to write: give --out MAP.bt|MAP.ot and/or --dump FILE.yaml");
  const auto inputs = scenario_inputs(loaded, {a.scenario});
  if (!out.empty()) check_out(out, inputs);
  if (!dump.empty()) check_out(dump, inputs, "--dump");
  if (!out.empty() && !dump.empty() && fs::weakly_canonical(out) == fs::weakly_canonical(dump))
    throw InputError("--out and --dump name the same file " + out);
  Rng map_rng(loaded.scenario.sim.seed, "map");
  const World world = build_world(loaded.scenario.world, map_rng);
  std::size_t voxels = 0;
  if (!out.empty()) {
    const fs::path p(out);
    if (p.extension() != ".bt" && p.extension() != ".ot")
      throw InputError(out + ": the map file must end in .bt or .ot");
    std::unique_ptr<octomap::OcTree> owned;
    const octomap::OcTree* tree = world.octree().get();
    if (!tree || !world.primitives().empty()) {
      owned = voxelize(world, a.resolution_m);
      tree = owned.get();
    }
    voxels = tree->getNumLeafNodes();
    write_file_atomically(p, [&](std::ostream& f) {
      const bool ok = p.extension() == ".bt" ? const_cast<octomap::OcTree*>(tree)->writeBinary(f) : tree->write(f);
      if (!ok) f.setstate(std::ios::failbit);
    });
  }
  if (!dump.empty()) write_file_atomically(dump, [&](std::ostream& f) { f << primitives_yaml(world); });
  const Aabb& b = world.bounds();
  if (a.common.json) {
    io::JsonWriter w(ctx.out, kSummaryNumbers);
    w.begin_object().field("obstacles", world.obstacles().size()).field("primitives", world.primitives().size());
    w.field("voxels", voxels).field("resolution_m", a.resolution_m).field("map", out).field("dump", dump).end_object();
    ctx.out << "\n";
  } else {
    ctx.out << "world: " << world.obstacles().size() << " obstacles (" << world.primitives().size() << " pieces)";
    if (!b.empty()) ctx.out << " within [" << b.lo.transpose() << "] .. [" << b.hi.transpose() << "] m";
    ctx.out << "\n";
    if (!out.empty()) ctx.out << "map: " << out << " (" << voxels << " leaves at " << a.resolution_m << " m)\n";
    if (!dump.empty()) ctx.out << "primitives: " << dump << "\n";
  }
  return kExitOk;
}

}  // namespace

void add_world_command(CLI::App& app, CliContext& ctx) {
  WorldArgs& a = ctx.hold<WorldArgs>();
  auto* cmd = app.add_subcommand("world",
                                 "Build a scenario's obstacle world and export it: OctoMap (.bt/.ot, "
                                 "viewable in octovis) and/or the primitives as YAML");
  cmd->add_option("scenario", a.scenario, "Scenario YAML (default: the embedded default)");
  cmd->add_option("--out,-o", a.out, "OctoMap file to write (.bt binary or .ot full)")->type_name("MAP.bt");
  cmd->add_option("--dump", a.dump, "Write the primitives as a loadable parameter set")->type_name("FILE.yaml");
  cmd->add_option("--resolution", a.resolution_m, "Voxel size of the OctoMap (m)")->check(CLI::PositiveNumber);
  add_common(cmd, a.common);
  cmd->callback([&ctx, &a] { ctx.exit_status = cmd_world(a, ctx); });
}

}  // namespace conisim::cli
