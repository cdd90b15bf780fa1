// swarmc_cli simulate: one scenario file simulated, its summary printed.
#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "common.hpp"
#include "swarmc/base/output_file.hpp"
#include "swarmc/io/command_text.hpp"
#include "swarmc/io/report.hpp"

namespace swarmc_cli {

Command add_simulate_command(CLI::App& app) {
  struct Flags {
    std::string file;
    OutputFiles outputs;  // --csv
    bool summary_json = false;
    ScenarioEdits edits;
    SolverFlags solver;
  };
  auto f = std::make_shared<Flags>();
  CLI::App* sim = app.add_subcommand("simulate", "simulate a scenario file and report its fuel");
  sim->add_option("FILE", f->file, "scenario TOML file")->required();
  f->edits.add_flags(*sim);
  f->solver.add(*sim, SolverFlags::kAll);
  sim->add_flag("--summary-json", f->summary_json, "print the summary as one JSON object");
  f->outputs.add(*sim, "--csv", "write one row per sample and craft to this file");
  return {sim, [f] {
            swarmc::SolverOptions options;
            swarmc::Scenario scenario;
            try {
              f->solver.apply(options);
              f->outputs.check();
              scenario = f->edits.load(f->file);
              swarmc::validate(options, scenario);
            } catch (const std::exception& e) {
              return fail(kBadInputExit, e.what());
            }
            return guarded([&] {
              options.interrupted = interrupted;  // Ctrl-C stops the integration itself
              const swarmc::SimulationResult r = swarmc::simulate(scenario, options);
              if (interrupted()) return fail(kInterruptedExit, "interrupted");
              f->outputs.write("--csv", [&](const std::string& path) { swarmc::write_csv(r, path); });
              if (f->summary_json)
                std::cout << swarmc::simulation_json(r, scenario, options).dump() << "\n";
              else
                std::fputs(swarmc::simulation_summary(r).c_str(), stdout);
              return f->outputs.status(0);
            });
          }};
}

}  // namespace swarmc_cli
