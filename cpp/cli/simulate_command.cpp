// swarmc_cli simulate: one scenario file simulated, its summary printed.
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "common.hpp"
#include "swarmc/output_file.hpp"
#include "swarmc/report.hpp"

namespace swarmc_cli {

Command add_simulate_command(CLI::App& app) {
  struct Flags {
    std::string file, csv, integrator = "auto", linear_solver = "auto", pair_search = "auto", obstacle_search = "auto";
    std::optional<double> pair_tolerance, obstacle_tolerance, rtol, atol;
    bool summary_json = false;
    ScenarioEdits edits;
    RunFlags run;
  };
  auto f = std::make_shared<Flags>();
  CLI::App* sim = app.add_subcommand("simulate", "simulate a scenario file and report its fuel");
  sim->add_option("FILE", f->file, "scenario TOML file")->required();
  f->edits.add_flags(*sim);
  f->run.add_flags(*sim);
  sim->add_flag("--summary-json", f->summary_json, "print the summary as one JSON object");
  sim->add_option("--csv", f->csv, "write one row per sample and craft to this file");
  sim->add_option("--integrator", f->integrator, "auto, bdf or adams");
  sim->add_option("--linear-solver", f->linear_solver, "BDF's linear solver: auto, dense or spgmr");
  sim->add_option("--rtol", f->rtol, "relative tolerance (default: the scenario's)");
  sim->add_option("--atol", f->atol, "absolute tolerance (default: the scenario's)");
  sim->add_option("--pair-search", f->pair_search, "inter-craft pairs: auto, all-pairs or cells");
  sim->add_option("--pair-tolerance", f->pair_tolerance, "velocity bound of the repulsion cutoff (default 1e-3 atol)");
  sim->add_option("--obstacle-search", f->obstacle_search, "obstacle terms: auto, all or cells");
  sim->add_option("--obstacle-tolerance", f->obstacle_tolerance,
                  "velocity bound of the obstacle cutoffs (default 1e-3 atol)");
  return {sim, [f] {
            swarmc::SolverOptions options;
            swarmc::Scenario scenario;
            try {
              options.integrator = swarmc::parse_integrator(f->integrator);
              options.linear_solver = swarmc::parse_linear_solver(f->linear_solver);
              options.pair_search = swarmc::parse_pair_search(f->pair_search);
              options.pair_tolerance = f->pair_tolerance;
              options.obstacle_search = swarmc::parse_obstacle_search(f->obstacle_search);
              options.obstacle_tolerance = f->obstacle_tolerance;
              options.rtol = f->rtol;
              options.atol = f->atol;
              f->run.apply(options);
              if (!f->csv.empty()) swarmc::check_output_path("--csv", f->csv);
              scenario = f->edits.load(f->file);
              swarmc::validate(options, scenario);
            } catch (const std::exception& e) {
              return fail(kBadInputExit, e.what());
            }
            return guarded([&] {
              options.interrupted = interrupted;  // Ctrl-C stops the integration itself
              const swarmc::SimulationResult r = swarmc::simulate(scenario, options);
              if (interrupted()) return fail(kInterruptedExit, "interrupted");
              if (!f->csv.empty()) swarmc::write_csv(r, f->csv);
              if (f->summary_json)
                std::cout << swarmc::simulation_json(r, scenario, options).dump() << "\n";
              else
                print_summary(r);
              return 0;
            });
          }};
}

}  // namespace swarmc_cli
