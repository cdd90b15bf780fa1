// Step bounds that keep the integrator from stepping over an encounter with a
// moving obstacle.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "swarmc/model/model.hpp"
#include "swarmc/model/obstacle_index.hpp"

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
//
// With index_obstacles the craft near each moving obstacle come from an
// ObstacleIndex (within reach plus the largest length scale): a pair it does
// not list cannot give a bound below what the nearest unlisted distance
// allows, so when the listed pairs give a bound below that, it is the bound a
// scan of every pair gives (the same bits); otherwise the guard scans every pair.
class EncounterGuard {
 public:
  EncounterGuard(const Field& field, double velocity_tolerance, bool index_obstacles = false);

  // Whether there is any moving obstacle to guard against.
  bool active() const { return !moving_.empty(); }

  // The longest step from t, given the n craft's positions x and velocities v
  // at t (infinity when no moving obstacle is near or approaching).
  double step_bound(double t, const double* x, const double* v, std::size_t n);

 private:
  struct Moving {
    Vec3 position, velocity;  // at t = 0
    double speed;             // |velocity|
    double reach;             // beyond this distance its term is below the tolerance
    double length;            // its length scale L
  };
  static double resolve_time(const Moving& m, double craft_speed);
  // The bound one craft at xi gives for obstacle m at p.
  static double pair_bound(const Moving& m, const Vec3& p, const double* xi, double craft_speed);
  // The bound over the index's pairs, or infinity where a scan of every pair is needed.
  double indexed_bound(double t, const double* x, std::size_t n, double craft_speed);

  std::vector<Moving> moving_;
  std::optional<ObstacleIndex> index_;  // over moving_, reach: each one's reach
  double margin_ = 0.0;                 // the index's margin beyond the reach: the largest L
  double fastest_ = 0.0;                // the fastest obstacle's speed
};

}  // namespace swarmc
