// `conisim export RUN.h5 --out trial.mcap`: a run as an MCAP recording of ROS 2 messages
// (docs/visualisation.md).
#include "conisim/export/run_mcap.hpp"
#include "conisim/io/h5.hpp"
#include "subcommands.hpp"

namespace conisim::cli {
namespace fs = std::filesystem;

RunMcapSummary export_run_file(const fs::path& run, const fs::path& out, McapCompression compression,
                               std::string* bytes_out) {
  std::unique_ptr<io::H5Reader> h5;
  try {
    h5 = std::make_unique<io::H5Reader>(run);
  } catch (const std::exception& e) {
    throw InputError(std::string(e.what()) + " (conisim export reads a run file of `conisim run`)");
  }
  RunMcapOptions o;
  o.mcap.compression = compression;
  if (h5->exists("/config/resolved_yaml")) {
    // The mount and the reference spacing as the run had them.
    const LoadedScenario sc = load_text(h5->text("/config/resolved_yaml"), run.string(), CommonOptions{});
    o.T_BS = sc.scenario.lidar.T_BS();
    o.reference_dt_s = sc.scenario.uav_controller.mpc.dt_s;
  }
  RunMcapSummary s;
  std::string bytes;
  try {
    bytes = export_run_mcap(*h5, o, &s);
  } catch (const InputError& e) {
    throw InputError(run.string() + ": " + e.what());
  }
  if (!out.empty()) write_file_atomically(out, bytes);
  if (bytes_out) *bytes_out = std::move(bytes);
  return s;
}

void print_export_summary(const RunMcapSummary& s, const std::string& out, bool json, CliContext& ctx) {
  if (!s.message.empty()) ctx.log << "conisim export: " << s.message << "\n";
  if (json) {
    io::JsonWriter w(ctx.out, kSummaryNumbers);
    w.begin_object().field("output", out).field("status", std::string(to_string(s.status)));
    w.field("bytes", static_cast<std::int64_t>(s.bytes))
        .field("messages", static_cast<std::int64_t>(s.statistics.message_count));
    w.field("chunks", static_cast<std::int64_t>(s.statistics.chunk_count));
    w.field("lidar_frames_exported", s.lidar_frames_exported).field("lidar_frames_received", s.lidar_frames_received);
    w.key("topics").begin_object();
    for (const auto& [topic, n] : s.messages_per_topic) w.field(topic, static_cast<std::int64_t>(n));
    w.end_object().end_object();
    ctx.out << "\n";
    return;
  }
  ctx.out << "wrote " << out << ": " << s.bytes << " bytes, " << s.statistics.message_count << " messages in "
          << s.statistics.chunk_count << " chunks, " << s.lidar_frames_exported << " of " << s.lidar_frames_received
          << " LiDAR frames\n";
  for (const auto& [topic, n] : s.messages_per_topic) ctx.out << "  " << topic << ": " << n << "\n";
}

namespace {

struct ExportArgs {
  std::string run, out;
  std::string compression = "zstd";
  bool json = false;
};

int cmd_export(const ExportArgs& a, CliContext& ctx) {
  if (fs::path(a.out).extension() != ".mcap") throw InputError("--out: an MCAP file's name ends in .mcap");
  check_out(a.out, {a.run});
  const McapCompression c = a.compression == "none" ? McapCompression::none : McapCompression::zstd;
  const RunMcapSummary s = export_run_file(a.run, a.out, c, nullptr);
  print_export_summary(s, a.out, a.json, ctx);
  return kExitOk;
}

}  // namespace

void add_export_command(CLI::App& app, CliContext& ctx) {
  ExportArgs& a = ctx.hold<ExportArgs>();
  auto* cmd = app.add_subcommand(
      "export",
      "Write a run's HDF5 file as an MCAP recording of ROS 2 messages (Foxglove, Lichtblick, rerun, ros2 bag; "
      "docs/visualisation.md)");
  cmd->add_option("run", a.run, "The run's .h5 file (conisim run)")->required();
  cmd->add_option("--out,-o", a.out, "The MCAP file to write")->required()->type_name("FILE.mcap");
  cmd->add_option("--compression", a.compression, "Chunk compression: zstd (default) or none")
      ->check(CLI::IsMember({"zstd", "none"}));
  cmd->add_flag("--json", a.json, "Print a machine-readable summary");
  cmd->callback([&ctx, &a] { ctx.exit_status = cmd_export(a, ctx); });
}

}  // namespace conisim::cli
