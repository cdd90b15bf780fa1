// The search space's box mapped onto [0, 1]^n, where the real-coded methods
// work: each parameter by its own width, so every axis counts alike.
#pragma once

#include <algorithm>
#include <vector>

#include "swarmc/analysis/evaluate.hpp"

namespace swarmc {

// x's unit coordinates, clamped into [0, 1] (0 on an axis of no width).
inline std::vector<double> to_unit(const SearchSpace& space, const std::vector<double>& x) {
  std::vector<double> u(x.size());
  for (std::size_t j = 0; j < x.size(); ++j) {
    const double w = space.upper[j] - space.lower[j];
    u[j] = w > 0 ? std::clamp((x[j] - space.lower[j]) / w, 0.0, 1.0) : 0.0;
  }
  return u;
}

// The point at unit coordinates u, the box's own bounds at its faces.
inline std::vector<double> from_unit(const SearchSpace& space, const std::vector<double>& u) {
  std::vector<double> x(u.size());
  for (std::size_t j = 0; j < u.size(); ++j)
    x[j] = u[j] <= 0.0 ? space.lower[j]
           : u[j] >= 1.0 ? space.upper[j]
                         : space.lower[j] + u[j] * (space.upper[j] - space.lower[j]);
  return x;
}

}  // namespace swarmc
