// build/cddr: run scenarios of the planar CDDR simulator (the subcommands
// are in commands.hpp; `cddr --help` lists them).
#include "commands.hpp"

int main(int argc, char** argv) { return cddr::cli::main(argc, argv); }
