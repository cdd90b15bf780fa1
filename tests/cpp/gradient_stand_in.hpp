// The gradients of test_checkpoint.cpp's analytic stand-in (f = sum (u - 0.3)^2,
// held to u_0 <= 0.6 as formation_tolerance's rule), for a method that wants them.
#pragma once

#include <cmath>
#include <vector>

#include "swarmc/analysis/gradient_evaluation.hpp"
#include "swarmc/simulate/observables.hpp"

template <class F>
inline std::vector<swarmc::GradientEvaluation> analytic_gradients(const swarmc::SearchSpace& space,
                                                                 const std::vector<std::vector<double>>& xs, F analytic) {
  std::vector<swarmc::GradientEvaluation> out;
  for (const std::vector<double>& x : xs) {
    swarmc::GradientEvaluation g;
    const auto [f, v] = analytic(space, x);
    g.evaluation.fitness = f;
    g.evaluation.violation = v;
    g.evaluation.failed = std::isnan(f);
    g.constraint_excess.assign(swarmc::constraint_rules().size(), -INFINITY);
    g.constraint_gradients.assign(swarmc::constraint_rules().size(), {});
    for (std::size_t j = 0; j < x.size(); ++j) {
      const double w = space.upper[j] - space.lower[j];
      g.fuel_gradient.push_back(2.0 * ((x[j] - space.lower[j]) / w - 0.3) / w);
    }
    const double w0 = space.upper[0] - space.lower[0];
    g.constraint_excess[2] = (x[0] - space.lower[0]) / w0 - 0.6;  // formation_tolerance, an upper bound
    g.constraint_gradients[2].assign(x.size(), 0.0);
    g.constraint_gradients[2][0] = 1.0 / w0;
    out.push_back(std::move(g));
  }
  return out;
}

