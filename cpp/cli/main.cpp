// swarmc_cli: the engine from the shell.
//   swarmc_cli simulate FILE [--summary-json] [--csv PATH] [--method M] [--rtol X] [--atol X]
// Bad input: exit code 2 and one line on stderr; a failed integration: exit code 1.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>

#include "swarmc/report.hpp"
#include "swarmc/scenario.hpp"
#include "swarmc/simulate.hpp"

namespace {

int fail(int code, const std::string& message) {
  std::string line = message;
  for (char& c : line)
    if (c == '\n' || c == '\r') c = ' ';
  std::cerr << "swarmc_cli: error: " << line << "\n";
  return code;
}

void print_summary(const swarmc::SimulationResult& r) {
  auto num = [](double x) { return std::isfinite(x) ? std::to_string(x) : std::string("inf (nothing to measure)"); };
  std::printf("craft            %zu\n", r.craft);
  std::printf("total fuel       %.10g %s\n", r.total_fuel,
              r.fuel_metric == swarmc::FuelMetric::Work ? "J (work)" : "kg m/s (m * delta-v)");
  std::printf("total work       %.10g J\n", r.total_work);
  std::printf("total delta-v    %.10g m/s\n", r.total_delta_v);
  std::printf("min separation   %s m", num(r.min_separation.value).c_str());
  if (r.min_separation.i >= 0)
    std::printf("  (craft %d and %d at t = %.4g s)", r.min_separation.i, r.min_separation.j, r.min_separation.time);
  std::printf("\nmin clearance    %s m", num(r.min_clearance.value).c_str());
  if (r.min_clearance.i >= 0)
    std::printf("  (craft %d, obstacle %d at t = %.4g s)", r.min_clearance.i, r.min_clearance.j, r.min_clearance.time);
  std::printf("\nformation error  %.6g m\n", r.formation_error);
  std::printf("feasible         %s (violation %.3g)\n", r.feasible ? "yes" : "no", r.violation);
  const swarmc::SolverStats& s = r.stats;
  std::printf("solver           %s, %s: %ld steps, %ld rhs, %ld quadrature, %ld Jacobian evaluations, %.3f s\n",
              s.method.c_str(), s.linear_solver.c_str(), s.steps, s.rhs_evals, s.quad_evals, s.jac_evals,
              s.total_seconds);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"swarmc: spacecraft swarms in bifurcating potential fields"};
  app.require_subcommand(1);
  std::string file, csv, method = "auto", linear_solver = "auto";
  bool summary_json = false;
  std::optional<double> rtol, atol;
  CLI::App* sim = app.add_subcommand("simulate", "simulate a scenario file and report its fuel");
  sim->add_option("FILE", file, "scenario TOML file")->required();
  sim->add_flag("--summary-json", summary_json, "print the summary as one JSON object");
  sim->add_option("--csv", csv, "write one row per sample and craft to this file");
  sim->add_option("--method", method, "integrator: auto, bdf or adams");
  sim->add_option("--linear-solver", linear_solver, "BDF's linear solver: auto, dense or spgmr");
  sim->add_option("--rtol", rtol, "relative tolerance (default: the scenario's)");
  sim->add_option("--atol", atol, "absolute tolerance (default: the scenario's)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    return fail(2, e.what());
  }

  swarmc::SolverOptions options;
  swarmc::Scenario scenario;
  try {
    options.method = swarmc::parse_method(method);
    options.linear_solver = swarmc::parse_linear_solver(linear_solver);
    options.rtol = rtol;
    options.atol = atol;
    scenario = swarmc::load_scenario(file);
  } catch (const std::exception& e) {
    return fail(2, e.what());
  }
  try {
    const swarmc::SimulationResult r = swarmc::simulate(scenario, options);
    if (!csv.empty()) swarmc::write_csv(r, csv);
    if (summary_json)
      std::cout << swarmc::summary_json(r).dump() << "\n";
    else
      print_summary(r);
  } catch (const std::invalid_argument& e) {
    return fail(2, e.what());
  } catch (const std::exception& e) {
    return fail(1, e.what());
  }
  return 0;
}
