#pragma once
// The `conisim` command line: thin wrappers that parse, call a library function and print.
// Exit status: 0 done (a failed trial is data, still 0), 2 bad input or a capability that is not
// there yet, 1 an internal error (or, for `regress` and `bench scale|campaign`, a broken floor,
// limit or agreement). The subcommands live one per file in src/cli/cmd_*.cpp, the benchmark
// targets one per file in src/cli/bench/.
namespace conisim {

int cli_main(int argc, char** argv);

}  // namespace conisim
