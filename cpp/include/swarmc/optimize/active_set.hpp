// Where an optimum stands against its limits (docs/model.md#model-optimisation): the free
// parameters at a bound of the search box, and the constraints it meets with
// no room. An optimum at a bound may be held there by the box, not the
// physics (widen the bound); one on a constraint has no margin for what was
// not modelled (a dispersion, a tighter tolerance).
#pragma once

#include <string>
#include <vector>

#include "swarmc/analysis/evaluation.hpp"
#include "swarmc/scenario/scenario.hpp"
#include "swarmc/simulate/observables.hpp"

namespace swarmc {

// A parameter counts as at its bound within this fraction of the bound's width.
constexpr double kActiveBoundFraction = 1e-6;
// A constraint counts as active when its margin is within this fraction of
// its bound (or of kActiveMarginFloor where the bound is 0: metres, m/s or craft).
constexpr double kActiveMarginFraction = 1e-3;
constexpr double kActiveMarginFloor = 1e-6;

struct ActiveBound {
  std::string name;  // the free parameter
  bool upper;        // at its upper bound (else the lower)
  double value;
};

// The free parameters of x at a bound of `space`, in its order (a parameter
// whose bounds are equal, pinned on purpose, is left out).
std::vector<ActiveBound> active_bounds(const SearchSpace& space, const std::vector<double>& x);

struct ActiveConstraint {
  std::string name;  // the constraint_rules() entry (its [constraints] key)
  double margin;     // >= 0 holds; within the tolerance above of 0
};

// The set constraints that can bind in the scenario (a bound on what it does
// not measure cannot) whose margin (observed against the bound) is within the
// tolerance of 0, held or violated, in constraint_rules() order. A count (craft
// lost) is whole: it is at its limit when as many as allowed, and at least one,
// are lost.
std::vector<ActiveConstraint> active_constraints(const Observables& observed, const Scenario& scenario);

}  // namespace swarmc
