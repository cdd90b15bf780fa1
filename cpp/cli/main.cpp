// swarmc_cli: the engine from the shell.
//   swarmc_cli simulate FILE [--set KEY=VALUE]... [--summary-json] [--csv PATH] [--outputs N] [--rtol X] ...
//   swarmc_cli optimize FILE [--set KEY=VALUE]... [--bounds NAME=LO:HI]... [--method M] [--seed N]
//                            [--json PATH] [--csv PATH] [--save-scenario PATH] [method options]
//   swarmc_cli ensemble FILE [--samples S] [--seed K] [--threads T] [--json PATH] [--export-sample S --out PATH]
//   swarmc_cli gradient FILE [--set KEY=VALUE]... [--wrt a,b,C_h] [--json PATH]
// Bad input: exit code 2 and one line on stderr; a failed integration: exit code 1.
#include <CLI/CLI.hpp>
#include <iostream>
#include <vector>

#include "commands.hpp"
#include "common.hpp"

int main(int argc, char** argv) {
  using namespace swarmc_cli;
  CLI::App app{"swarmc: spacecraft swarms in bifurcating potential fields", "swarmc_cli"};
  app.require_subcommand(0, 1);
  app.set_version_flag("--version", SWARMC_VERSION);
  const std::vector<Command> commands = {
      add_simulate_command(app),
      add_optimize_command(app),
      add_ensemble_command(app),
      add_expand_command(app),
      add_gradient_command(app),
  };
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    return fail(kBadInputExit, e.what());
  }
  install_signal_handlers();
  for (const Command& c : commands)
    if (c.app->parsed()) return c.run();
  std::cout << app.help();
  return 0;
}
