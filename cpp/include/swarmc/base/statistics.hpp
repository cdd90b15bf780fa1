// Statistics over an ensemble's samples (docs/model.md#model-uncertainty): the one home of
// every ensemble statistic, for the ensembles and the robust optimiser.
//
// Non-finite values (a failed sample's fuel is NaN or infinite) are left
// out: every statistic is over the finite values, and NaN when there are
// none. Callers count failed samples as violating (wilson_interval's k).
#pragma once

#include <cstdint>
#include <vector>

namespace swarmc {

// The finite values, in their order.
std::vector<double> finite_values(const std::vector<double>& values);

double mean(const std::vector<double>& values);
// The sample standard deviation (ddof = 1); 0 for one value.
double standard_deviation(const std::vector<double>& values);
// The q-quantile, q in [0, 1]: linear interpolation between the order
// statistics at (n - 1) q (numpy's default "linear" method).
double quantile(const std::vector<double>& values, double q);
// CVaR_alpha, alpha in [0, 1): the mean of the worst (largest) (1 - alpha)
// fraction of the values, the boundary order statistic weighted by the
// fraction of it that falls in the tail (Rockafellar-Uryasev on the empirical
// distribution). The plain mean of the largest (1 - alpha) n values when that
// is an integer (to within 1e-9 of one); the mean for alpha = 0.
double cvar(const std::vector<double>& values, double alpha);

// A binomial proportion k / n with its Wilson score interval at z standard
// normal deviates (the default: 95 %).
struct Proportion {
  double p, lower, upper;
};
// Throws std::invalid_argument unless 0 <= k <= n and n >= 1.
Proportion wilson_interval(std::int64_t k, std::int64_t n, double z = 1.959963984540054);

}  // namespace swarmc
