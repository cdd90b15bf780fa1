#include "encounter_guard.hpp"

#include "obstacle_index_of.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace swarmc {
namespace {

// While an obstacle is within reach, a step lets it move at most this
// fraction of its length scale L relative to any craft, so that its term
// changes by a factor of at most e^kRangeFraction within the step.
constexpr double kRangeFraction = 1.0;

double max_speed(const double* v, std::size_t n) {
  double s2 = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    s2 = std::max(s2, v[3 * i] * v[3 * i] + v[3 * i + 1] * v[3 * i + 1] + v[3 * i + 2] * v[3 * i + 2]);
  return std::sqrt(s2);
}

}  // namespace

EncounterGuard::EncounterGuard(const Field& field, double velocity_tolerance, bool index_obstacles) {
  for (const Obstacle& o : field.obstacles) {
    const double speed = o.velocity.norm();
    if (speed > 0.0) moving_.push_back({o.position, o.velocity, speed, exponential_reach(o.C, o.L, velocity_tolerance), o.L});
  }
  if (!index_obstacles || moving_.empty()) return;
  for (const Moving& m : moving_) {
    margin_ = std::max(margin_, m.length);
    fastest_ = std::max(fastest_, m.speed);
  }
  index_.emplace(obstacle_index_of(moving_, [](const Moving& m) { return m.reach; }));
}

double EncounterGuard::step_bound(double t, const double* x, const double* v, std::size_t n) {
  const double craft_speed = 2.0 * max_speed(v, n);
  double bound = index_ ? indexed_bound(t, x, n, craft_speed) : std::numeric_limits<double>::infinity();
  if (bound < std::numeric_limits<double>::infinity()) return bound;
  for (const Moving& m : moving_) {
    const Vec3 p = m.position + m.velocity * t;
    for (std::size_t i = 0; i < n; ++i) bound = std::min(bound, pair_bound(m, p, x + 3 * i, craft_speed));
  }
  return bound;
}

// An unlisted pair is at least reach + margin_ apart: it arrives no sooner
// than margin_ / (craft_speed + fastest_), and its bound adds at least the
// smallest resolve time. Below that floor the listed pairs decide, as they
// would in the scan of every pair (the minimum of the same pair bounds).
double EncounterGuard::indexed_bound(double t, const double* x, std::size_t n, double craft_speed) {
  ObstacleIndex& index = *index_;
  index.update(t, x, n, margin_, margin_);
  double quickest = std::numeric_limits<double>::infinity();
  for (const Moving& m : moving_) quickest = std::min(quickest, resolve_time(m, craft_speed));
  const double floor = margin_ / (craft_speed + fastest_) + quickest;
  double bound = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t e = index.begin()[i]; e < index.begin()[i + 1]; ++e) {
      const Moving& m = moving_[index.obstacle()[e]];
      bound = std::min(bound, pair_bound(m, m.position + m.velocity * t, x + 3 * i, craft_speed));
    }
  return bound < floor ? bound : std::numeric_limits<double>::infinity();
}

// While the obstacle is within reach, the step it allows.
double EncounterGuard::resolve_time(const Moving& m, double craft_speed) {
  return kRangeFraction * m.length / (m.speed + craft_speed);
}

// A craft at xi at distance d from the obstacle at p (its position at t): its
// distance from the obstacle's straight path is convex in time, so after a
// further time s it is at least d + (u.w - craft_speed) s (u the unit vector
// from the craft to the obstacle, w the obstacle's velocity). Hence it does
// not come within reach before (d - reach) / (craft_speed - u.w); the step may
// go on for the time that resolves the term, there still below
// e^kRangeFraction times the tolerance. Within reach: the resolve time alone.
// (The guard's bound is the minimum over every craft and moving obstacle.)
double EncounterGuard::pair_bound(const Moving& m, const Vec3& p, const double* xi, double craft_speed) {
  const double resolve = resolve_time(m, craft_speed);
  const double r[3] = {p[0] - xi[0], p[1] - xi[1], p[2] - xi[2]};
  const double d = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
  if (d <= m.reach) return resolve;
  const double closing = craft_speed - (r[0] * m.velocity[0] + r[1] * m.velocity[1] + r[2] * m.velocity[2]) / d;
  return closing > 0.0 ? (d - m.reach) / closing + resolve : std::numeric_limits<double>::infinity();
}

}  // namespace swarmc
