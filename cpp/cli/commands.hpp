// The swarmc_cli subcommands, one file each. A command adds itself to the
// app with its flags (its output files through outputs.hpp) and returns what
// runs it once the command line parsed.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

#include "outputs.hpp"

namespace swarmc_cli {

struct Command {
  CLI::App* app;             // the subcommand, to ask whether it was parsed
  std::function<int()> run;  // its exit code
};

Command add_simulate_command(CLI::App& app);
Command add_optimize_command(CLI::App& app);
Command add_ensemble_command(CLI::App& app);
Command add_expand_command(CLI::App& app);
Command add_gradient_command(CLI::App& app);

}  // namespace swarmc_cli
