// --scheduler ADDRESS: a command that runs on a Dask cluster. The C++ CLI
// cannot speak Dask, so it hands the whole command line to the Python package
// it was built with (python -m swarmc.cluster ARGS...), which keeps the CLI's
// output, exit codes and one-line errors. A command takes the flag with one
// add_scheduler_flag() call; main() hands it over when the flag was given.
#pragma once

#include <CLI/CLI.hpp>

namespace swarmc_cli {

void add_scheduler_flag(CLI::App& cmd);
// True when the parsed command was given --scheduler.
bool on_cluster(const CLI::App& cmd);
// Replaces this process with the Python package's runner of the same
// arguments; returns only on failure (exit 2 when built without Python).
int run_on_cluster(int argc, char** argv);

}  // namespace swarmc_cli
