// What a run uses, every choice made: the integrator, BDF's linear solver,
// the pair and obstacle searches, tolerances and the step budget. Data only,
// so that what reads the settings (the run's memory budget, the run itself)
// need not know how options become settings (solver_options.hpp).
#pragma once

#include <cstddef>
#include <vector>

namespace swarmc {

enum class Integrator { Auto, BDF, Adams };
enum class LinearSolver { Auto, Dense, SPGMR };
// Inter-craft pairs: all of them, or those within a cutoff found by a cell list.
enum class PairSearch { Auto, AllPairs, Cells };
// Obstacle terms: all of them, or those within each obstacle's cutoff, found
// through an index that follows the obstacles (obstacle_index.hpp).
enum class ObstacleSearch { Auto, All, Cells };

// Steps a run may take before it is "too much work".
constexpr long kDefaultMaxSteps = 1'000'000;

// Below this many craft, PairSearch::Auto computes all pairs: exact, and no
// slower there (bench/bench_scale.py; BENCHMARKS.md#bench-scale).
constexpr std::size_t kCellListCraft = 96;

// From this many obstacles on, ObstacleSearch::Auto uses the index
// (bench/bench_fields.py; BENCHMARKS.md#bench-fields).
constexpr std::size_t kObstacleIndexCount = 200;

// What a run uses: each option where given, else the scenario's value, and
// every Auto choice made for the scenario's craft count (resolve(), in
// solver_options.hpp).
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

}  // namespace swarmc
