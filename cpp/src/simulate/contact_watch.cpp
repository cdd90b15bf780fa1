#include "contact_watch.hpp"

#include <cvodes/cvodes.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "obstacle_index_of.hpp"
#include "swarmc/simulate/step_geometry.hpp"
#include "swarmc/simulate/step_polynomial.hpp"

namespace swarmc {

namespace {
int root_fn(sunrealtype t, N_Vector y, sunrealtype* g, void* data) {
  static_cast<OdeSystem*>(data)->watch->gaps(t, N_VGetArrayPointer(y), g);
  return 0;
}
}  // namespace

void watch_contacts(Sundials& sun, OdeSystem& system, ContactWatch& watch) {
  system.watch = &watch;
  check(CVodeRootInit(sun.cvode, ContactWatch::kRootFunctions, root_fn), "CVodeRootInit", system);
}

ContactWatch::ContactWatch(const Field& field, double craft_radius, std::size_t n, bool index_obstacles)
    : obstacles_(field.obstacles),
      contact_(2.0 * craft_radius),
      rho_(craft_radius),
      // Any positive ceiling keeps g continuous; the repulsion length is the
      // scale craft keep apart at, so the list stays short.
      cap_(std::max(2.0 * craft_radius, field.potential.L_r)),
      n_(n),
      x_prev_(3 * n),
      v_prev_(3 * n) {
  for (const Obstacle& o : obstacles_) obstacle_speed_ = std::max(obstacle_speed_, o.velocity.norm());
  if (!index_obstacles || obstacles_.empty()) return;
  obstacle_index_.emplace(obstacle_index_of(obstacles_, [&](const Obstacle& o) { return o.radius + rho_; }));
}

template <class F>
void ContactWatch::for_obstacle_candidates(double t, const double* x, double margin, F&& f) {
  if (!obstacle_index_) {
    for (std::size_t m = 0; m < obstacles_.size(); ++m)
      for (std::size_t i = 0; i < n_; ++i) f(i, m);
    return;
  }
  ObstacleIndex& index = *obstacle_index_;
  index.update(t, x, n_, margin, std::max({margin, cap_, 1.0}));
  for (std::size_t i = 0; i < n_; ++i)
    for (std::size_t e = index.begin()[i]; e < index.begin()[i + 1]; ++e) f(i, std::size_t{index.obstacle()[e]});
}

void ContactWatch::start(const double* x, const double* v) {
  std::copy(x, x + 3 * n_, x_prev_.begin());
  std::copy(v, v + 3 * n_, v_prev_.begin());
}

double ContactWatch::obstacle_gap(const double* x, std::size_t i, std::size_t m, double t) const {
  const Obstacle& o = obstacles_[m];
  return (Vec3(x[3 * i], x[3 * i + 1], x[3 * i + 2]) - o.position_at(t)).norm() - o.radius - rho_;
}

// d/dt |x_im|^2 / 2 = x_im . (v_i - w_m).
double ContactWatch::obstacle_rate(const double* x, const double* v, std::size_t i, std::size_t m, double t) const {
  const Obstacle& o = obstacles_[m];
  const Vec3 p = o.position_at(t);
  double r = 0.0;
  for (int a = 0; a < 3; ++a) r += (x[3 * i + a] - p[a]) * (v[3 * i + a] - o.velocity[a]);
  return r;
}

void ContactWatch::gaps(double t, const double* x, double* g) {
  g[0] = cap_;
  if (n_ > 1) {
    near_.update(x, n_, contact_ + cap_, cap_);
    for (std::size_t k = 0; k < near_.size(); ++k)
      g[0] = std::min(g[0], pair_distance(x, near_.first()[k], near_.second()[k]) - contact_);
  }
  g[1] = cap_;  // no obstacles: never a root
  for_obstacle_candidates(t, x, cap_,
                          [&](std::size_t i, std::size_t m) { g[1] = std::min(g[1], obstacle_gap(x, i, m, t)); });
}

std::vector<Contact> ContactWatch::contacts(double t, const double* x, bool at_root) {
  std::vector<Contact> found;
  Contact closest{0, LossCause::Craft, 0, std::numeric_limits<double>::infinity()};
  auto consider = [&](const Contact& c, double distance) {
    if (c.gap <= kContactSlack * std::max(distance, 1.0)) found.push_back(c);
    if (c.gap < closest.gap) closest = c;
  };
  cells_.for_pairs_within(x, n_, contact_ + cap_, [&](std::uint32_t i, std::uint32_t j, double d) {
    consider({i, LossCause::Craft, j, d - contact_}, contact_);
    consider({j, LossCause::Craft, i, d - contact_}, contact_);
  });
  for_obstacle_candidates(t, x, cap_, [&](std::size_t i, std::size_t m) {
    consider({i, LossCause::Obstacle, m, obstacle_gap(x, i, m, t)}, obstacles_[m].radius + rho_);
  });
  if (at_root && found.empty() && std::isfinite(closest.gap)) {
    found.push_back(closest);
    if (closest.cause == LossCause::Craft) found.push_back({closest.other, LossCause::Craft, closest.craft, closest.gap});
  }
  std::sort(found.begin(), found.end(), [](const Contact& a, const Contact& b) {
    return a.craft != b.craft ? a.craft < b.craft : a.gap < b.gap;
  });
  return found;
}

template <class RateGap>
double ContactWatch::dip_time(double lo, double hi, RateGap&& rate_gap) const {
  // The minimum: where the rate turns from - to +.
  double t_min = hi, gap_min = std::numeric_limits<double>::infinity();
  refine(lo, hi, [&](double s) {
    const auto [rate, gap] = rate_gap(s);
    if (gap < gap_min) gap_min = gap, t_min = s;
    return rate;
  });
  if (!(gap_min <= 0.0)) return INFINITY;
  // The crossing before it: -gap turns from - to +; the earliest point found in contact.
  double first = t_min;
  refine(lo, t_min, [&](double s) {
    const double gap = rate_gap(s).second;
    if (gap <= 0.0) first = std::min(first, s);
    return -gap;
  });
  return first;
}

double ContactWatch::first_dip(double t_begin, double t, const double* x, const double* v, StepPolynomial& poly) {
  double first = t;
  const double h = t - t_begin;
  // Over the step a distance falls at most h times the relative speed, here
  // bounded by twice the larger of the fastest speeds at the two ends (the tracker's margin).
  const double speed = std::max(max_craft_speed(v, n_), max_craft_speed(v_prev_.data(), n_));
  if (n_ > 1) {
    const double radius = contact_ + 4.0 * h * speed;
    dip_near_.update(x, n_, radius, radius);
    for (std::size_t k = 0; k < dip_near_.size(); ++k) {
      const std::uint32_t i = dip_near_.first()[k], j = dip_near_.second()[k];
      if (!(pair_distance_squared(x, i, j) < radius * radius)) continue;
      if (!(pair_rate(x_prev_.data(), v_prev_.data(), i, j) < 0.0 && pair_rate(x, v, i, j) >= 0.0)) continue;
      first = std::min(first, dip_time(t_begin, t, [&](double s) {
        double xs[6], vs[6];  // craft i, then craft j
        poly.craft(i, s, xs, vs);
        poly.craft(j, s, xs + 3, vs + 3);
        return std::pair<double, double>{pair_rate(xs, vs, 0, 1), pair_distance(xs, 0, 1) - contact_};
      }));
    }
  }
  for_obstacle_candidates(t, x, 2.0 * h * (speed + obstacle_speed_), [&](std::size_t i, std::size_t m) {
    const double reach = 2.0 * h * (speed + obstacles_[m].velocity.norm());
    if (!(obstacle_gap(x, i, m, t) < reach)) return;
    if (!(obstacle_rate(x_prev_.data(), v_prev_.data(), i, m, t_begin) < 0.0 && obstacle_rate(x, v, i, m, t) >= 0.0))
      return;
    first = std::min(first, dip_time(t_begin, t, [&](double s) {
      double xi[3], vi[3];
      poly.craft(i, s, xi, vi);
      return std::pair<double, double>{obstacle_rate(xi, vi, 0, m, s), obstacle_gap(xi, 0, m, s)};
    }));
  });
  start(x, v);
  return first;
}

}  // namespace swarmc
