#include "conisim/cli/commands.hpp"

#include <CLI/CLI.hpp>
#include <iostream>

#include "conisim/core/error.hpp"
#include "conisim/core/fields.hpp"
#include "conisim/core/simd.hpp"
#include "conisim/io/build_info.hpp"
#include "conisim/io/output_file.hpp"
#include "subcommands.hpp"
#ifdef CONISIM_WITH_PYTHON
#include "conisim/pybridge/python_planner.hpp"
#endif

namespace conisim {

int cli_main(int argc, char** argv) {
  using namespace cli;
#ifdef CONISIM_WITH_PYTHON
  install_python_planner(true);  // planner.type python: an interpreter embedded on first use
#endif
  CLI::App app{
      "conisim: closed-loop simulation of quadrotor obstacle avoidance in UAV-UGV cooperation "
      "(CoNi-OA + CoNi-MPC, with baselines), headless."};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("conisim ") + build_info().version);

  // Every subcommand, in the order `conisim --help` lists them. Each adds its options and a
  // callback that runs it and leaves its exit status in ctx; nothing registers itself elsewhere.
  using AddCommand = void (*)(CLI::App&, CliContext&);
  constexpr AddCommand kCommands[] = {add_version_command, add_run_command,       add_world_command,
                                      add_lidar_command,   add_calibrate_command, add_campaign_command,
                                      add_regress_command, add_merge_command,     add_table_command,
                                      add_plan_command,    add_bench_command,     add_export_command};
  CliContext ctx(std::cout, std::cerr);
  for (const AddCommand add : kCommands) add(app, ctx);
  // The environment's SIMD cap is read once, here, so a bad value stops every command at start.
  try {
    simd_level();
  } catch (const std::invalid_argument& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitBadInput;
  }

  // CLI11 runs the chosen subcommand's callback at the end of parse(), after every option is
  // checked: a ParseError is a bad command line, anything else came from the command itself.
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitBadInput;
  } catch (const ConfigError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const io::WriteError& e) {  // the input was fine; the system refused the output
    std::cerr << "error: " << e.what() << "\n";
    return kExitFailed;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << "\n";
    return kExitFailed;
  } catch (...) {  // a library's own exception type (HDF5's is no std::exception)
    std::cerr << "internal error: an exception of a third-party type\n";
    return kExitFailed;
  }
  return ctx.exit_status;
}

}  // namespace conisim
