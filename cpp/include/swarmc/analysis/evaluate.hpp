// Candidate evaluation for the optimisers (docs/model.md#model-optimisation): a parameter
// vector becomes the scenario's total fuel and constraint violation; a batch
// is evaluated in parallel with OpenMP, one CVODES instance per simulation.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "swarmc/analysis/evaluation.hpp"
#include "swarmc/scenario/scenario.hpp"
#include "swarmc/simulate/batch.hpp"
#include "swarmc/simulate/simulate.hpp"

namespace swarmc {

// The optimisation problem of a scenario: its [optimizer] bounds are the free
// parameters. Evaluation integrates at the scenario's tolerances without
// output samples (the observables are tracked step by step, so the fuel and
// the margins are those a full simulate() of the same parameters reports).
// With an [optimizer.robust] table a candidate is its training samples
// (robust.hpp): `samples` simulations, judged by their statistics.
class Problem {
 public:
  // Throws ScenarioError if the scenario's initial set lies outside the bounds.
  explicit Problem(Scenario scenario, SolverOptions options = {});

  const Scenario& scenario() const { return scenario_; }
  const SearchSpace& space() const { return space_; }
  // How every candidate is integrated (no output samples).
  const SolverOptions& options() const { return options_; }
  // The scenario with the free parameters set to x (throws on a bad x).
  // Its obstacle fields stay fields; candidates are integrated on the fields
  // drawn once, when the problem is made (the draw does not depend on x).
  Scenario scenario_at(const std::vector<double>& x) const;
  // Never throws: a failure is reported in the Evaluation. A robust
  // problem's samples run in parallel (OpenMP's default thread count).
  Evaluation evaluate(const std::vector<double>& x) const;
  // The [optimizer.robust] table, or nullptr for a nominal problem.
  const RobustSettings* robust() const;

 private:
  // With the free parameters set to x, on `base`.
  Scenario at(const Scenario& base, const std::vector<double>& x) const;
  Scenario scenario_;
  Scenario expanded_;  // scenario_.expanded(), what candidates integrate
  SolverOptions options_;
  SearchSpace space_;
};

// Evaluates every candidate, in parallel over `threads` OpenMP threads
// (0: OpenMP's default, OMP_NUM_THREADS). Results are in the candidates'
// order and do not depend on the thread count.
// A robust problem's candidates x training samples are one parallel batch.
std::vector<Evaluation> evaluate_batch(const Problem& problem, const std::vector<std::vector<double>>& candidates,
                                       int threads = 0);

// Each candidate simulated on samples 0..count-1 of the scenario's
// [uncertainty] (under `seed`, default the table's), the candidates x
// samples in one parallel batch: out[c][s], the same bits at any thread
// count. Throws ScenarioError when the scenario has no [uncertainty].
std::vector<std::vector<Evaluation>> evaluate_samples(const Problem& problem,
                                                      const std::vector<std::vector<double>>& candidates,
                                                      std::int64_t count, std::optional<std::int64_t> seed = {},
                                                      int threads = 0);

// x re-evaluated on an independent ensemble: robust.validation_samples
// samples under validation_seed(uncertainty.seed), in one parallel batch,
// reduced as robust.hpp's sample_statistics(). None for a nominal problem or
// validation_samples = 0.
std::optional<SampleStatistics> validate_optimum(const Problem& problem, const std::vector<double>& x,
                                                 int threads = 0);

}  // namespace swarmc
