#include "conisim/cli/commands.hpp"

int main(int argc, char** argv) { return conisim::cli_main(argc, argv); }
