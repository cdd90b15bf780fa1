#include "swarmc/analysis/gradient_evaluation.hpp"

#include <cmath>
#include <limits>

#include "swarmc/analysis/sensitivity.hpp"
#include "swarmc/simulate/batch.hpp"

namespace swarmc {
namespace {

// The constraints in the g <= 0 form, rule by rule.
void set_constraints(GradientEvaluation& g, const SensitivityResult& s, const Constraints& c) {
  const std::vector<ConstraintRule>& rules = constraint_rules();
  g.constraint_excess.assign(rules.size(), -std::numeric_limits<double>::infinity());
  g.constraint_gradients.assign(rules.size(), {});
  for (std::size_t k = 0; k < rules.size(); ++k) {
    const std::optional<double> bound = rules[k].bound(c);
    const double observed = rules[k].observed(s.result);
    if (!bound || !std::isfinite(observed)) continue;
    const double sign = rules[k].at_most ? 1.0 : -1.0;
    g.constraint_excess[k] = sign * (observed - *bound);
    for (double d : s.gradient_of(rules[k].observable->name)) g.constraint_gradients[k].push_back(sign * d);
  }
}

// One sensitivity run; never throws (a bad candidate is a failure too).
GradientEvaluation gradient_evaluation(const Problem& problem, const std::vector<double>& x) {
  GradientEvaluation g;
  g.constraint_excess.assign(constraint_rules().size(), -std::numeric_limits<double>::infinity());
  g.constraint_gradients.resize(constraint_rules().size());
  try {
    const SensitivityResult s = sensitivity(problem.scenario_at(x), problem.space().names, problem.options());
    g.evaluation.fitness = s.total_fuel;
    g.evaluation.violation = s.result.violation;
    g.evaluation.observables = s.result;
    g.evaluation.failed = false;
    g.fuel_gradient = s.gradient;
    set_constraints(g, s, problem.scenario().constraints);
    g.seconds = s.seconds;
  } catch (const std::exception& err) {
    g.evaluation.error = err.what();
  }
  return g;
}

}  // namespace

std::vector<GradientEvaluation> evaluate_gradients(const Problem& problem,
                                                   const std::vector<std::vector<double>>& candidates, int threads) {
  if (problem.robust())
    throw ScenarioError("optimizer.robust = {...}: gradients of a robust candidate (a chance constraint over "
                        "samples) are not defined");
  std::vector<GradientEvaluation> out(candidates.size());
  // The batch of every other evaluation: its stop (Ctrl-C) reaches the sensitivity runs.
  parallel_for(candidates.size(), threads, [&](std::size_t k) { out[k] = gradient_evaluation(problem, candidates[k]); });
  return out;
}

}  // namespace swarmc
