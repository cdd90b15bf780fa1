// An ensemble (docs/model.md#model-uncertainty): samples 0..S-1 of a scenario's
// [uncertainty], simulated as one parallel batch, and their statistics.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "swarmc/analysis/evaluate.hpp"
#include "swarmc/simulate/observables.hpp"
#include "swarmc/scenario/scenario.hpp"
#include "swarmc/scenario/solver_options.hpp"
#include "swarmc/base/statistics.hpp"

namespace swarmc {

// One sample's outcome. A failed sample (its draw or its integration) has
// NaN fuel and delta-v, infinite violation, default observables, and counts
// as violating.
struct EnsembleSample {
  double fuel = std::numeric_limits<double>::quiet_NaN();
  double delta_v = std::numeric_limits<double>::quiet_NaN();
  double violation = std::numeric_limits<double>::infinity();
  bool feasible = false;
  bool failed = true;
  std::string error;  // why it failed ("" otherwise)
  Observables observables;
};

struct EnsembleResult {
  // What ran: the scenario with the parameters set and [uncertainty] holding
  // the ensemble's samples and seed (sample_scenario(scenario, s) is row s).
  Scenario scenario;
  std::vector<std::pair<std::string, double>> params;
  SolverOptions options;  // as integrated (no output samples)
  std::vector<EnsembleSample> samples;
  double seconds = std::numeric_limits<double>::quiet_NaN();  // wall time of the batch

  std::int64_t seed() const { return scenario.uncertainty->seed; }
  // Per-sample fuel (NaN for a failed sample).
  std::vector<double> fuel() const;
  // Per-sample values of an observable_table() entry (NaN for a failed
  // sample); throws std::invalid_argument for an unknown name.
  std::vector<double> observed(const std::string& observable) const;
  // Per-sample number of craft lost (observables' craft_lost: 0 unless the
  // collisions model is "lose"; NaN for a failed sample, as fuel).
  std::vector<double> lost() const;
  // Failed or infeasible samples.
  std::int64_t violating() const;
  std::int64_t failed() const;
  // k / S with its 95 % Wilson interval, k = violating().
  Proportion p_violation() const;
  // Per constraint rule (observables.hpp), in the rules' order: how many
  // samples that ran violate it (failed samples are in failed() instead).
  std::vector<std::pair<std::string, std::int64_t>> violations_by_constraint() const;
};

// Called with the samples done so far, between parts of the batch and within
// them every kBatchProgressSeconds (batch.hpp); it may throw to stop the
// ensemble (the Python bindings raise KeyboardInterrupt so, the CLI stops on Ctrl-C).
using EnsembleProgress = std::function<void(std::int64_t done, std::int64_t total)>;

// Samples 0..S-1 of the scenario's [uncertainty] (S: `samples`, else the
// table's; seed: `seed`, else the table's), each with `params` set first,
// in parallel over `threads` OpenMP threads (0: OpenMP's default); the same
// bits whatever the thread count. Integrated without output samples (as the
// optimisers' Problem), so each row's fuel and margins are those simulate()
// of sample_scenario(result.scenario, s) reports. Throws ScenarioError when
// the scenario has no [uncertainty] or a value is invalid ("key = value: why"),
// std::invalid_argument for bad options or threads. A failed sample never
// stops the others: it is reported in its row.
EnsembleResult run_ensemble(const Scenario& scenario, std::optional<std::int64_t> samples,
                            std::optional<std::int64_t> seed,
                            const std::vector<std::pair<std::string, double>>& params, SolverOptions options,
                            int threads = 0, const EnsembleProgress& progress = {});

// run_ensemble in pieces, for samples that run elsewhere (Python's executors):
// prepare_ensemble checks the input as run_ensemble does and returns what it
// would run, without samples (nor seconds); ensemble_rows runs one chunk of
// samples (SimulationChunk.samples, its rows the params) as run_ensemble's
// batch does (without output samples: `options`' are dropped); the gathered
// rows, in sample order, go into the prepared result's `samples`, and every
// statistic is the EnsembleResult's own.
EnsembleResult prepare_ensemble(const Scenario& scenario, std::optional<std::int64_t> samples,
                                std::optional<std::int64_t> seed,
                                const std::vector<std::pair<std::string, double>>& params, SolverOptions options);
std::vector<EnsembleSample> ensemble_rows(const SimulationChunk& chunk, SolverOptions options, int threads = 0,
                                          const BatchProgress& progress = {});

}  // namespace swarmc
