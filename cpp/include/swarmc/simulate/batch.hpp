// Simulations in parallel (docs/model.md#model-optimisation's batches): OpenMP over
// independent runs, one CVODES instance each, results in the callers' order
// whatever the thread count. The optimisers' evaluations and the ensembles
// are built on it (analysis/evaluate.hpp). The parallel loop and its stop,
// which every run asks: parallel_jobs.hpp.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "swarmc/scenario/scenario.hpp"
#include "swarmc/scenario/solver_options.hpp"
#include "swarmc/simulate/parallel_jobs.hpp"
#include "swarmc/simulate/simulate.hpp"

namespace swarmc {

// One chunk of a simulation batch: a scenario and parameter rows over
// `names` (each row one simulation; no names and one empty row: the scenario
// itself). A batch travels as such chunks so that a chunk can be shipped
// elsewhere as its scenario's TOML and a matrix.
struct SimulationChunk {
  Scenario scenario;
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
  // Empty: each row runs the scenario itself. Else one entry per row: the row
  // runs sample samples[r] (sample_scenario, uncertainty.hpp) of the scenario
  // with the row's parameters set, under sample_seed (default: the table's).
  std::vector<std::int64_t> samples;
  std::optional<std::int64_t> sample_seed;
};

// One simulation of a batch: its result and the scenario it ran, or why it
// failed (a bad parameter value or a failed integration: never thrown).
struct BatchOutcome {
  std::optional<SimulationResult> result;
  std::optional<Scenario> scenario;
  std::string error;
};

// Every row of every chunk, in parallel over `threads` OpenMP threads (0:
// OpenMP's default); outcomes in the chunks' and rows' order, each the same
// bits whatever the thread count. Throws std::invalid_argument for a bad
// thread count, a row whose length differs from its chunk's names, or a
// chunk's samples that are not one per row or need an [uncertainty] it lacks.
std::vector<BatchOutcome> simulate_batch(const std::vector<SimulationChunk>& chunks, const SolverOptions& options,
                                         int threads = 0, const BatchProgress& progress = {});

}  // namespace swarmc
