// How a simulation is integrated: the integrator, BDF's linear solver, the
// inter-craft pair search, tolerances and budgets; their names (one table per
// choice) and their checks.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "swarmc/scenario/scenario.hpp"

namespace swarmc {

enum class Integrator { Auto, BDF, Adams };
enum class LinearSolver { Auto, Dense, SPGMR };
// Inter-craft pairs: all of them, or those within a cutoff found by a cell list.
enum class PairSearch { Auto, AllPairs, Cells };
// Obstacle terms: all of them, or those within each obstacle's cutoff, found
// through an index that follows the obstacles (obstacle_index.hpp).
enum class ObstacleSearch { Auto, All, Cells };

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

// Steps a run may take before it is "too much work".
constexpr long kDefaultMaxSteps = 1'000'000;

// Below this many craft, PairSearch::Auto computes all pairs: exact, and no
// slower there (bench/bench_scale.py; the figures are in BENCHMARKS.md).
constexpr std::size_t kCellListCraft = 96;

// From this many obstacles on, ObstacleSearch::Auto uses the index
// (bench/bench_fields.py; the figures are in BENCHMARKS.md).
constexpr std::size_t kObstacleIndexCount = 200;

// Each obstacle's cutoff among M obstacles: the terms it drops change any
// craft's velocity by at most velocity_bound, as pair_cutoff does for the pairs.
// Proof: obstacle m's term has magnitude (|C_m| / L_m) exp(-d / L_m), which
// falls with d; its cutoff r_m = L_m ln(M |C_m| / (L_m velocity_bound)) makes
// it at most velocity_bound / M wherever it is dropped (d >= r_m). Craft i's
// velocity changes by the sum of its dropped terms, at most their magnitudes'
// sum: at most M of them, so at most velocity_bound, at every craft, time and
// position. (Only an obstacle's own distance enters: the bound holds for any
// arrangement of the obstacles. One from a uniform density n, the tail
// 4 pi n C (r^2 + 2 r L + 2 L^2) exp(-r / L), would shorten r only by
// L ln(M / (4 pi n L (r^2 + 2 r L + 2 L^2))), 14-19 % at the fields of
// BENCHMARKS.md 8a, and would not hold for a clustered field.)
std::vector<double> obstacle_cutoffs(const std::vector<Obstacle>& obstacles, double velocity_bound);

// The repulsion cutoff for n craft: the pairs it drops change any craft's
// velocity by at most velocity_bound (each dropped pair's term is below
// velocity_bound / (n - 1)).
double pair_cutoff(const Potential& p, std::size_t n, double velocity_bound);

struct SolverOptions {
  std::optional<double> rtol, atol;            // default: the scenario's
  std::optional<std::vector<double>> outputs;  // default: the scenario's output times ...
  std::optional<std::int64_t> output_count;    // ... or this many even samples on [0, t_final]
  Integrator integrator = Integrator::Auto;    // Auto: Adams (see BENCHMARKS.md)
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

// What a run uses: each option where given, else the scenario's value, and
// every Auto choice made for the scenario's craft count.
struct RunSettings {
  double rtol = 0, atol = 0;
  std::vector<double> outputs;
  Integrator integrator = Integrator::Adams;          // Adams or BDF
  LinearSolver linear_solver = LinearSolver::Dense;   // Dense or SPGMR, for BDF
  PairSearch pair_search = PairSearch::AllPairs;      // AllPairs or Cells
  double pair_tolerance = 0;
  ObstacleSearch obstacle_search = ObstacleSearch::All;  // All or Cells
  double obstacle_tolerance = 0;
  long max_steps = kDefaultMaxSteps;
};

// The validated settings (validate() throws first).
RunSettings resolve(const SolverOptions& options, const Scenario& scenario);

}  // namespace swarmc
