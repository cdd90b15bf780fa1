// How a simulation is to be integrated, as asked: the integrator, BDF's
// linear solver, the pair and obstacle searches, tolerances and budgets;
// their names (one table per choice), their checks, and the run's settings
// they resolve to (run_settings.hpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "swarmc/scenario/run_settings.hpp"
#include "swarmc/scenario/scenario.hpp"

namespace swarmc {

// Each choice's names, in the enum's order: to_string, parse_* and their
// error messages all read these lists.
const std::vector<std::string>& integrator_names();     // "auto", "bdf", "adams"
const std::vector<std::string>& linear_solver_names();  // "auto", "dense", "spgmr"
const std::vector<std::string>& pair_search_names();    // "auto", "all-pairs", "cells"
const std::vector<std::string>& obstacle_search_names();  // "auto", "all", "cells"

const char* to_string(Integrator integrator);
const char* to_string(LinearSolver solver);
const char* to_string(PairSearch search);
const char* to_string(ObstacleSearch search);
// Throw std::invalid_argument("integrator = \"x\": expected ...") for an unknown name.
Integrator parse_integrator(const std::string& name);
LinearSolver parse_linear_solver(const std::string& name);
PairSearch parse_pair_search(const std::string& name);
ObstacleSearch parse_obstacle_search(const std::string& name);

struct SolverOptions {
  std::optional<double> rtol, atol;            // default: the scenario's
  std::optional<std::vector<double>> outputs;  // default: the scenario's output times ...
  std::optional<std::int64_t> output_count;    // ... or this many even samples on [0, t_final]
  Integrator integrator = Integrator::Auto;    // Auto: Adams (BENCHMARKS.md#bench-integrators)
  LinearSolver linear_solver = LinearSolver::Auto;  // BDF only; Auto: dense up to 100 craft
  long max_steps = kDefaultMaxSteps;           // then "too much work"
  PairSearch pair_search = PairSearch::Auto;   // Auto: cells from kCellListCraft craft on
  std::optional<double> pair_tolerance;        // velocity bound of the cutoff; default 1e-3 atol
  ObstacleSearch obstacle_search = ObstacleSearch::Auto;  // Auto: cells from kObstacleIndexCount obstacles on
  std::optional<double> obstacle_tolerance;    // velocity bound of the obstacle cutoffs; default 1e-3 atol
  // Asked between steps, at most every kInterruptCheckSeconds of wall time:
  // true stops the run with SimulationInterrupted. Unset: never asked. It is
  // called on the simulating thread (the Python bindings take the GIL in it).
  std::function<bool()> interrupted;
};

// How often (wall time) a run asks SolverOptions::interrupted.
constexpr double kInterruptCheckSeconds = 0.02;

// Throws std::invalid_argument ("key = value: why") unless the settings a run
// of the scenario with these options would use are valid: rtol in (0, 1),
// atol > 0, the output times and their count, max_steps >= 1, pair_tolerance > 0, obstacle_tolerance > 0.
void validate(const SolverOptions& options, const Scenario& scenario);

// The validated settings (validate() throws first).
RunSettings resolve(const SolverOptions& options, const Scenario& scenario);

}  // namespace swarmc
