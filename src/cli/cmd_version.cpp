// `conisim version`: the version, commit and the libraries linked, each exercised once.
#include "conisim/core/simd.hpp"
#include "conisim/deps/libraries.hpp"
#include "conisim/io/build_info.hpp"
#include "subcommands.hpp"

namespace conisim::cli {
namespace {

int cmd_version(bool json, CliContext& ctx) {
  const BuildInfo& b = build_info();
  const auto libs = check_libraries();
  bool all_ok = true;
  for (const auto& l : libs) all_ok = all_ok && l.ok;
  const std::string commit = std::string(b.git_commit) + (b.git_dirty ? "-dirty" : "");
  if (json) {
    io::JsonWriter w(ctx.out, kSummaryNumbers);
    w.begin_object().field("version", b.version).field("git_commit", commit).field("build_type", b.build_type);
    w.field("compiler", b.compiler).field("arch", b.arch).field("simd", std::string(to_string(simd_level())));
    w.field("cpu_simd", std::string(to_string(cpu_simd_level()))).key("libraries").begin_array();
    for (const auto& l : libs)
      w.begin_object().field("name", l.name).field("version", l.version).field("ok", l.ok).end_object();
    w.end_array().end_object();
    ctx.out << "\n";
  } else {
    ctx.out << "conisim " << b.version << " (commit " << commit << ", " << b.build_type << ", " << b.compiler << ", "
            << build_target_description() << ")\n";
    for (const auto& l : libs)
      ctx.out << "  " << l.name << " " << l.version << (l.ok ? "  ok: " : "  FAILED: ") << l.detail << "\n";
  }
  return all_ok ? kExitOk : kExitFailed;
}

}  // namespace

void add_version_command(CLI::App& app, CliContext& ctx) {
  bool& json = ctx.hold<bool>();
  auto* cmd = app.add_subcommand("version", "Print the version, commit and the libraries linked (each exercised once)");
  cmd->add_flag("--json", json, "Machine-readable output");
  cmd->callback([&ctx, &json] { ctx.exit_status = cmd_version(json, ctx); });
}

}  // namespace conisim::cli
