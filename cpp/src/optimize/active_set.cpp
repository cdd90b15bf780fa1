#include "swarmc/optimize/active_set.hpp"

#include <cmath>

namespace swarmc {

std::vector<ActiveBound> active_bounds(const SearchSpace& space, const std::vector<double>& x) {
  std::vector<ActiveBound> out;
  for (std::size_t j = 0; j < x.size() && j < space.dimension(); ++j) {
    if (!(space.upper[j] > space.lower[j])) continue;  // a parameter pinned by its bounds is not held by them
    const double room = kActiveBoundFraction * (space.upper[j] - space.lower[j]);
    if (x[j] >= space.upper[j] - room)
      out.push_back({space.names[j], true, x[j]});
    else if (x[j] <= space.lower[j] + room)
      out.push_back({space.names[j], false, x[j]});
  }
  return out;
}

std::vector<ActiveConstraint> active_constraints(const Observables& observed, const Scenario& scenario) {
  std::vector<ActiveConstraint> out;
  for (const ConstraintRule& rule : constraint_rules()) {
    const std::optional<double> bound = rule.bound(scenario.constraints);
    if (!bound || !rule.observable->can_bind(scenario)) continue;
    const double value = rule.observed(observed);
    const double margin = rule.at_most ? *bound - value : value - *bound;
    const bool count = rule.observable->unit[0] == '\0';  // whole numbers: no room but none
    const bool active = count ? margin == 0.0 && *bound > 0.0
                              : std::fabs(margin) <= (*bound != 0.0 ? kActiveMarginFraction * std::fabs(*bound)
                                                                    : kActiveMarginFloor);
    if (std::isfinite(margin) && active) out.push_back({rule.name, margin});
  }
  return out;
}

}  // namespace swarmc
