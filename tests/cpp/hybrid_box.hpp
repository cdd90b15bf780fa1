// The analytic problem of the hybrid tests: f = |u - u*|^2 over the unit box of
// three parameters, u* = (0.3, 0.6, 0.5), held to u_0 <= 0.2 through the
// formation_tolerance rule (an upper bound): the constrained minimum is
// u = (0.2, 0.6, 0.5), f = 0.01, found by hand.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "swarmc/analysis/gradient_evaluation.hpp"
#include "swarmc/simulate/observables.hpp"
#include "swarmc/optimize/optimizer.hpp"

inline swarmc::SearchSpace hybrid_box() {
  swarmc::SearchSpace s;
  s.names = {"a", "C_h", "r"};
  s.lower = {-1.0, 0.1, 5.0};
  s.upper = {1.0, 3.0, 15.0};
  s.initial = {0.0, 1.0, 10.0};
  return s;
}

// The problem's exact gradients; the fuel told is f - fuel_bias (a sensitivity
// run's integration may land a little off a plain simulation's).
inline swarmc::GradientEvaluation hybrid_box_gradients(const swarmc::SearchSpace& space, const std::vector<double>& x,
                                                       double fuel_bias = 0.0) {
  const double target[3] = {0.3, 0.6, 0.5};
  swarmc::GradientEvaluation g;
  g.evaluation.failed = false;
  g.evaluation.fitness = 0.0;
  g.fuel_gradient.assign(3, 0.0);
  for (std::size_t j = 0; j < 3; ++j) {
    const double w = space.upper[j] - space.lower[j], d = (x[j] - space.lower[j]) / w - target[j];
    g.evaluation.fitness += d * d;
    g.fuel_gradient[j] = 2.0 * d / w;
  }
  g.evaluation.fitness -= fuel_bias;
  const std::size_t rules = swarmc::constraint_rules().size();
  g.constraint_excess.assign(rules, -INFINITY);
  g.constraint_gradients.assign(rules, {});
  const double w0 = space.upper[0] - space.lower[0];
  const double excess = (x[0] - space.lower[0]) / w0 - 0.2;
  for (std::size_t k = 0; k < rules; ++k)
    if (std::string(swarmc::constraint_rules()[k].name) == "formation_tolerance") {
      g.constraint_excess[k] = excess;
      g.constraint_gradients[k] = {1.0 / w0, 0.0, 0.0};
    }
  g.evaluation.violation = std::max(0.0, excess);
  return g;
}

inline swarmc::OptimizerSettings hybrid_box_settings() {
  swarmc::OptimizerSettings s;
  s.method = "hybrid";
  s.seed = 5;
  s.max_evaluations = 400;
  s.ga_fraction = 0.2;
  return s;
}
