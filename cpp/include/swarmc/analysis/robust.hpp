// Robust candidates (docs/model.md#model-uncertainty): a parameter set's samples reduced
// to the statistics the feasibility rules compare (the optimum's
// out-of-sample validation, evaluate.hpp's validate_optimum, reduces its
// ensemble the same way).
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "swarmc/analysis/evaluation.hpp"
#include "swarmc/scenario/scenario.hpp"

namespace swarmc {

// The statistics of one parameter set's sample evaluations (in sample order;
// at least one), its fuel quantile and CVaR at `alpha`.
SampleStatistics sample_statistics(const std::vector<Evaluation>& samples, double alpha, const Constraints& c);

// The samples' worst observables, each by its own sense (observable_table():
// the smallest separation, the largest craft loss ...), over the samples that
// ran; defaults when none did.
Observables worst_observables(const std::vector<Evaluation>& samples);

// The objective's value over the statistics: their mean, quantile or CVaR.
double robust_fitness(const SampleStatistics& stats, RobustObjective objective);

// A robust candidate from its training samples: fitness the objective over
// them; violation 0 when the fraction p of violating samples is <= chance,
// else (p - chance) + mean_violation (a failed sample is violating, so p >
// chance keeps the violation positive even when it is the only one); the
// observables the worst ones. Failed (infinite) when every sample failed.
Evaluation robust_evaluation(const std::vector<Evaluation>& samples, const RobustSettings& robust,
                             const Constraints& c);

}  // namespace swarmc
