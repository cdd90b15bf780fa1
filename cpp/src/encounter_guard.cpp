#include "encounter_guard.hpp"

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

EncounterGuard::EncounterGuard(const Field& field, double velocity_tolerance) {
  for (const Obstacle& o : field.obstacles) {
    const double speed = o.velocity.norm();
    if (speed > 0.0) moving_.push_back({o.position, o.velocity, speed, exponential_reach(o.C, o.L, velocity_tolerance), o.L});
  }
}

double EncounterGuard::step_bound(double t, const double* x, const double* v, std::size_t n) const {
  const double craft_speed = 2.0 * max_speed(v, n);
  double bound = std::numeric_limits<double>::infinity();
  for (const Moving& m : moving_) bound = std::min(bound, obstacle_bound(m, t, x, n, craft_speed));
  return bound;
}

// Craft i at distance d from the obstacle at t: its distance from the
// obstacle's straight path is convex in time, so after a further time s it is
// at least d + (u.w - craft_speed) s (u the unit vector from the craft to the
// obstacle, w the obstacle's velocity). Hence no craft comes within reach
// before the earliest (d - reach) / (craft_speed - u.w); the step may go on
// for the time that resolves the term, there still below e^kRangeFraction
// times the tolerance.
double EncounterGuard::obstacle_bound(const Moving& m, double t, const double* x, std::size_t n,
                                      double craft_speed) const {
  const Vec3 p = m.position + m.velocity * t;
  const double resolve = kRangeFraction * m.length / (m.speed + craft_speed);
  double arrival = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    const double r[3] = {p[0] - x[3 * i], p[1] - x[3 * i + 1], p[2] - x[3 * i + 2]};
    const double d = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    if (d <= m.reach) return resolve;
    const double closing = craft_speed - (r[0] * m.velocity[0] + r[1] * m.velocity[1] + r[2] * m.velocity[2]) / d;
    if (closing > 0.0) arrival = std::min(arrival, (d - m.reach) / closing);
  }
  return arrival + resolve;
}

}  // namespace swarmc
