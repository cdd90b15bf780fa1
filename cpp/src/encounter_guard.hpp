// Step bounds that keep the integrator from stepping over an encounter with a
// moving obstacle.
#pragma once

#include <cstddef>
#include <vector>

#include "swarmc/model.hpp"

namespace swarmc {

// An adaptive step grows long where the field is quiet; a fast obstacle can
// then arrive, push the craft and leave within one step, unseen. Before each
// step the guard gives the longest step that cannot jump past the first time
// a moving obstacle comes within reach of a craft, and, while one is within
// reach, a step short enough to resolve its term. Static obstacles are always
// in the field the integrator sees: they add no bound.
//
// Reach: beyond it an obstacle's term is below the velocity tolerance (the
// one the pair cutoff drops pairs at). Over a step the craft are taken to be
// slower than twice their fastest speed at its start (the margin the
// closest-approach tracker uses).
class EncounterGuard {
 public:
  EncounterGuard(const Field& field, double velocity_tolerance);

  // Whether there is any moving obstacle to guard against.
  bool active() const { return !moving_.empty(); }

  // The longest step from t, given the n craft's positions x and velocities v
  // at t (infinity when no moving obstacle is near or approaching).
  double step_bound(double t, const double* x, const double* v, std::size_t n) const;

 private:
  struct Moving {
    Vec3 position, velocity;  // at t = 0
    double speed;             // |velocity|
    double reach;             // beyond this distance its term is below the tolerance
    double length;            // its length scale L
  };
  double obstacle_bound(const Moving& m, double t, const double* x, std::size_t n, double craft_speed) const;

  std::vector<Moving> moving_;
};

}  // namespace swarmc
