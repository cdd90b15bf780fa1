// What evaluating a candidate gives (docs/model.md#model-optimisation and #model-uncertainty): the search
// space of the free parameters, one candidate's outcome, and the statistics
// of one parameter set over samples. evaluate.hpp evaluates; robust.hpp
// reduces samples.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "swarmc/base/statistics.hpp"
#include "swarmc/simulate/simulate.hpp"

namespace swarmc {

// The free parameters: names, bounds and the scenario's own values (the initial set).
struct SearchSpace {
  std::vector<std::string> names;
  std::vector<double> lower, upper, initial;
  std::size_t dimension() const { return names.size(); }
};

// One parameter set over an ensemble of samples (docs/model.md#model-uncertainty; the
// aggregation: robust.hpp). A failed sample counts as violating; its fuel
// and violation are unknown, so the fuel statistics and mean_violation are
// over the samples that ran.
struct SampleStatistics {
  std::int64_t samples = 0;    // simulations
  std::int64_t violating = 0;  // samples that violate a constraint, the failed ones included
  std::int64_t failed = 0;
  double mean = 0, quantile = 0, cvar = 0;  // of the fuel; quantile and CVaR at the robust alpha
  double alpha = 0;
  double mean_violation = 0;  // a sample's violation, averaged over the samples that ran
  Proportion p_violation{};   // violating / samples with its 95 % Wilson interval
  std::vector<std::int64_t> by_constraint;  // samples that ran and violate each constraint_rules() entry
  std::vector<double> fuel, violation;      // per sample, in sample order (inf when failed)
  std::string first_error;                  // the first failed sample's message
};

// One candidate's outcome. A failed simulation is infeasible with infinite
// violation (and infinite fitness); `error` says why it failed. A robust
// candidate (docs/model.md#model-uncertainty) fails when every one of its samples fails.
struct Evaluation {
  double fitness = std::numeric_limits<double>::infinity();
  double violation = std::numeric_limits<double>::infinity();
  bool failed = true;
  std::string error;
  // What the constraints read (the margins); defaults when failed. A robust
  // candidate's: the worst over its samples, constraint by constraint.
  Observables observables;
  std::optional<SampleStatistics> statistics;  // a robust candidate's training statistics
};

}  // namespace swarmc
