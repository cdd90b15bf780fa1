#include "swarmc/simulate/approach_tracker.hpp"

#include <algorithm>
#include <cmath>

#include "obstacle_index_of.hpp"
#include "swarmc/simulate/step_geometry.hpp"
#include "swarmc/simulate/step_polynomial.hpp"

namespace swarmc {
namespace {

// Whether a minimum inside a step of length h can beat the best so far:
// within the step the distance falls at most h times the relative speed,
// bounded here by twice the larger of the speeds at the step's two ends.
bool may_beat(const Approach& best, double value_end, double speed_end, double speed_begin, double h) {
  return value_end - 2.0 * h * std::max(speed_end, speed_begin) < best.value;
}

void record(Approach& best, double value, double t, std::size_t i, std::size_t j) {
  if (value < best.value) best = {value, t, static_cast<int>(i), static_cast<int>(j)};
}

}  // namespace

ApproachTracker::ApproachTracker(const Scenario& s, std::size_t n, bool index_obstacles)
    : n_(n), obstacles_(s.field.obstacles), rho_(s.craft_radius), x_prev_(3 * n), v_prev_(3 * n) {
  if (!index_obstacles || obstacles_.empty()) {
    obstacle_rate_.resize(n * obstacles_.size());
    return;
  }
  for (const Obstacle& o : obstacles_) obstacle_speed_ = std::max(obstacle_speed_, o.velocity.norm());
  obstacle_index_.emplace(obstacle_index_of(obstacles_, [&](const Obstacle& o) { return o.radius + rho_; }));
}

void ApproachTracker::observe(double t_begin, double t, const double* x, const double* v, StepPolynomial* poly) {
  const bool first = t == t_begin;
  const double speed = max_craft_speed(v, n_);
  if (first)
    initial_separation(t, x);
  else if (n_ > 1)
    observe_pairs(t_begin, t, x, v, speed, poly);
  if (obstacle_index_) observe_indexed_obstacles(t_begin, t, x, v, speed, first, poly);
  std::copy(x, x + 3 * n_, x_prev_.begin());
  std::copy(v, v + 3 * n_, v_prev_.begin());
  if (!obstacle_index_) observe_obstacles(t_begin, t, x, v, speed, first, poly);
  speed_prev_ = speed;
  t_prev_ = t;
}

void ApproachTracker::observe_pairs(double t_begin, double t, const double* x, const double* v, double speed,
                                    StepPolynomial* poly) {
  const double h = t - t_begin;
  const double radius = separation.value + 4.0 * h * std::max(speed, speed_prev_);
  // A neighbour list with a skin as wide again: rebuilt only every so often.
  near_.update(x, n_, radius, radius);
  for (std::size_t k = 0; k < near_.size(); ++k) {
    const std::uint32_t i = near_.first()[k], j = near_.second()[k];
    const double d2 = pair_distance_squared(x, i, j);
    if (!(d2 < radius * radius)) continue;
    const double d = std::sqrt(d2);
    record(separation, d, t, i, j);
    const double rate = pair_rate(x, v, i, j);
    const double rate_begin = pair_rate(x_prev_.data(), v_prev_.data(), i, j);
    if (rate_begin < 0.0 && rate >= 0.0 &&
        may_beat(separation, d, pair_speed(v, i, j), pair_speed(v_prev_.data(), i, j), h))
      refine(t_begin, t, [&](double s) {
        double xs[6], vs[6];  // craft i, then craft j
        poly->craft(i, s, xs, vs);
        poly->craft(j, s, xs + 3, vs + 3);
        record(separation, pair_distance(xs, 0, 1), s, i, j);
        return pair_rate(xs, vs, 0, 1);
      });
  }
}

void ApproachTracker::observe_obstacles(double t_begin, double t, const double* x, const double* v, double speed,
                                        bool first, StepPolynomial* poly) {
  // |v_i - w_m| <= |v_i| + |w_m| bounds a craft's speed relative to an obstacle.
  for (std::size_t m = 0; m < obstacles_.size(); ++m) {
    const Obstacle& o = obstacles_[m];
    const Vec3 p = o.position_at(t);
    const double w_speed = o.velocity.norm();
    for (std::size_t i = 0; i < n_; ++i) {
      const double rate = obstacle_rate(x, v, i, m, p, t, i);
      double& previous = obstacle_rate_[m * n_ + i];
      if (!first && previous < 0.0 && rate >= 0.0 &&
          may_beat(clearance, obstacle_clearance(x, i, m, t), speed + w_speed, speed_prev_ + w_speed, t - t_begin))
        refine_obstacle(t_begin, t, i, m, poly);
      previous = rate;
    }
  }
}

void ApproachTracker::refine_obstacle(double t_begin, double t, std::size_t i, std::size_t m, StepPolynomial* poly) {
  const Obstacle& o = obstacles_[m];
  refine(t_begin, t, [&](double s) {
    double xi[3], vi[3];
    poly->craft(i, s, xi, vi);
    return obstacle_rate(xi, vi, 0, m, o.position_at(s), s, i);
  });
}

void ApproachTracker::observe_indexed_obstacles(double t_begin, double t, const double* x, const double* v,
                                                double speed, bool first, StepPolynomial* poly) {
  if (first) {  // at launch every craft-obstacle pair once; afterwards only those that can beat the best
    for (std::size_t m = 0; m < obstacles_.size(); ++m)
      for (std::size_t i = 0; i < n_; ++i) obstacle_rate(x, v, i, m, obstacles_[m].position_at(t), t, i);
    return;
  }
  // A clearance below the best within the step: at most 2 h (craft speed + obstacle speed) below it at the end.
  const double h = t - t_prev_;
  const double margin = std::max(clearance.value, 0.0) + 2.0 * h * (std::max(speed, speed_prev_) + obstacle_speed_);
  ObstacleIndex& index = *obstacle_index_;
  index.update(t, x, n_, margin, std::max(margin, 1.0));
  for (std::size_t i = 0; i < n_; ++i)
    for (std::size_t e = index.begin()[i]; e < index.begin()[i + 1]; ++e) {
      const std::size_t m = index.obstacle()[e];
      const Obstacle& o = obstacles_[m];
      const double before = obstacle_rate(x_prev_.data(), v_prev_.data(), i, m, o.position_at(t_prev_), t_prev_, i);
      const double rate = obstacle_rate(x, v, i, m, o.position_at(t), t, i);
      const double w_speed = o.velocity.norm();
      if (before < 0.0 && rate >= 0.0 &&
          may_beat(clearance, obstacle_clearance(x, i, m, t), speed + w_speed, speed_prev_ + w_speed, t - t_begin))
        refine_obstacle(t_begin, t, i, m, poly);
    }
}

void ApproachTracker::initial_separation(double t, const double* x) {
  if (n_ < 2) return;
  double lo = INFINITY, hi = -INFINITY;
  for (std::size_t k = 0; k < 3 * n_; ++k) lo = std::min(lo, x[k]), hi = std::max(hi, x[k]);
  // The smallest start whose square is still a normal number: a radius whose
  // square underflows to 0 would find nothing, not even coincident craft.
  double radius = std::max(1e-150, (hi - lo) / std::cbrt(static_cast<double>(n_)));
  // Doubling finds the closest pair while radius^2 is finite; beyond that the
  // squared distances overflow too, and only a direct search can compare them.
  for (; std::isfinite(radius * radius); radius *= 2.0) {
    bool found = false;
    cells_.for_pairs_within(x, n_, radius, [&](std::uint32_t i, std::uint32_t j, double d) {
      found = true;
      record(separation, d, t, i, j);
    });
    if (found) return;
  }
  for (std::size_t i = 0; i < n_; ++i)
    for (std::size_t j = i + 1; j < n_; ++j)
      record(separation, std::hypot(x[3 * i] - x[3 * j], x[3 * i + 1] - x[3 * j + 1], x[3 * i + 2] - x[3 * j + 2]),
             t, i, j);
}

double ApproachTracker::obstacle_clearance(const double* x, std::size_t i, std::size_t m, double t) const {
  const Obstacle& o = obstacles_[m];
  return (Vec3(x[3 * i], x[3 * i + 1], x[3 * i + 2]) - o.position_at(t)).norm() - o.radius - rho_;
}

double ApproachTracker::obstacle_rate(const double* x, const double* v, std::size_t i, std::size_t m, const Vec3& p,
                                      double t, std::size_t who) {
  const Obstacle& o = obstacles_[m];
  double w[3], dw[3];
  for (int a = 0; a < 3; ++a) {
    w[a] = x[3 * i + a] - p[a];
    dw[a] = v[3 * i + a] - o.velocity[a];
  }
  // The square root only where the clearance can beat the best so far.
  const double reach = clearance.value + o.radius + rho_;
  const double d2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
  if (reach > 0.0 && d2 < reach * reach) record(clearance, std::sqrt(d2) - o.radius - rho_, t, who, m);
  return w[0] * dw[0] + w[1] * dw[1] + w[2] * dw[2];
}

}  // namespace swarmc
