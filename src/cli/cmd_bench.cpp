// `conisim bench TARGET`: look the target up in the registry (bench/registry.cpp), run it, print its result.
#include "bench/bench.hpp"
#include "subcommands.hpp"

namespace conisim::cli {
namespace {

struct BenchArgs {
  std::string target;
  bool json = false;
  BenchOptions options;
};

int cmd_bench(const BenchArgs& a, CliContext& ctx) {
  const BenchTarget* t = find_bench_target(a.target);
  if (!t) {
    ctx.log << "error: unknown bench target '" << a.target << "' (expected one of: " << bench_target_names() << ")\n";
    return kExitBadInput;
  }
  const BenchResult r = t->run(a.options, ctx.log);
  return print_bench(r, a.json ? BenchFormat::json : BenchFormat::text, ctx.out);
}

}  // namespace

void add_bench_command(CLI::App& app, CliContext& ctx) {
  BenchArgs& a = ctx.hold<BenchArgs>();
  BenchOptions& o = a.options;
  auto* bench = app.add_subcommand("bench", "Benchmarks users quote. Targets: " + bench_target_names());
  bench->add_option("target", a.target, "What to measure")->required();
  bench->add_option("--repeats", o.repeats, "Repetitions; the median is reported")->check(CLI::PositiveNumber);
  bench->add_option("--seconds", o.seconds, "Simulated seconds per repetition")->check(CLI::PositiveNumber);
  bench->add_flag("--json", a.json, "Machine-readable output");
  bench->add_option("--method", o.method,
                    "Planner for `bench planner` (coni_oa, foa_pointmass, none, ego_planner, vo, avo)");
  bench
      ->add_option("--set", o.overrides,
                   "Override for `bench mpc` and `bench trial`, key.path=value (repeatable), e.g. "
                   "uav_controller.mpc.hessian=exact")
      ->type_name("KEY=VALUE");
  bench->add_option("--campaign", o.campaign_file, "Campaign for `bench campaign` (default scenarios/table1.yaml)");
  bench->add_option("--shard", o.shard,
                    "Slice of it for `bench campaign` (default 1/100: trial 0 of each of Table I's 48 cells)");
  bench->add_option("--jobs-list", o.jobs_list, "Worker counts for `bench campaign` (default 1,2)")->delimiter(',');
  bench->callback([&ctx, &a] { ctx.exit_status = cmd_bench(a, ctx); });
}

}  // namespace conisim::cli
