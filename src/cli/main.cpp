#include "conisim/cli/commands.hpp"
#include "conisim/core/foreign_code.hpp"

int main(int argc, char** argv) {
  // A fatal signal names the plugin or Python function that was running, then kills as before.
  conisim::install_fatal_signal_report();
  return conisim::cli_main(argc, argv);
}
