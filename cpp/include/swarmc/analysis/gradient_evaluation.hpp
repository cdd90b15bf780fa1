// A candidate evaluated with its derivatives (docs/model.md#model-sensitivities): one
// sensitivity run gives the fuel, the observables and their gradients by the
// problem's free parameters. What a gradient-based optimiser is told.
#pragma once

#include <string>
#include <vector>

#include "swarmc/analysis/evaluate.hpp"

namespace swarmc {

struct GradientEvaluation {
  Evaluation evaluation;              // fitness, violation and observables of the sensitivity run
  std::vector<double> fuel_gradient;  // d fitness / d x, in space().names order; empty when failed
  // One entry per constraint_rules() rule, in its order, in the g <= 0 form:
  // how far the observable lies past its bound (observed - bound for an upper
  // bound, bound - observed for a lower one; -inf for a rule not set or with
  // nothing to measure) and its gradient d g / d x at the active pair, obstacle
  // or craft (empty where there is none, or the rule has no derivative: max_lost).
  std::vector<double> constraint_excess;
  std::vector<std::vector<double>> constraint_gradients;
  double seconds = 0;  // the sensitivity run's wall time
};

// Each candidate by one sensitivity run of problem.scenario_at(x) (an Auto
// integrator is Adams unless delta-v sensitivities need BDF), in parallel
// over `threads` OpenMP threads (0: OpenMP's default), in the candidates'
// order and the same bits at any thread count. Never throws for a failed
// run (it is a failed Evaluation); throws ScenarioError for a robust problem,
// whose chance constraint has no gradient.
std::vector<GradientEvaluation> evaluate_gradients(const Problem& problem,
                                                   const std::vector<std::vector<double>>& candidates, int threads = 0);

}  // namespace swarmc
