// Distances and their rates between craft in a state of N x 3 doubles, and the
// sign-change search both the closest-approach tracker and the contact watch
// run on a step's interpolating polynomial. Internal to the driver.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace swarmc {

inline double pair_distance_squared(const double* x, std::size_t i, std::size_t j) {
  const double w[3] = {x[3 * i] - x[3 * j], x[3 * i + 1] - x[3 * j + 1], x[3 * i + 2] - x[3 * j + 2]};
  return w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
}
inline double pair_distance(const double* x, std::size_t i, std::size_t j) {
  return std::sqrt(pair_distance_squared(x, i, j));
}
inline double pair_speed(const double* v, std::size_t i, std::size_t j) { return pair_distance(v, i, j); }

// d/dt |x_ij|^2 / 2 = x_ij . v_ij.
inline double pair_rate(const double* x, const double* v, std::size_t i, std::size_t j) {
  double r = 0.0;
  for (int a = 0; a < 3; ++a) r += (x[3 * i + a] - x[3 * j + a]) * (v[3 * i + a] - v[3 * j + a]);
  return r;
}

// The largest speed of n craft with velocities v.
inline double max_craft_speed(const double* v, std::size_t n) {
  double s2 = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    s2 = std::max(s2, v[3 * i] * v[3 * i] + v[3 * i + 1] * v[3 * i + 1] + v[3 * i + 2] * v[3 * i + 2]);
  return std::sqrt(s2);
}

// The rate's sign change in [lo, hi] (rate(lo) < 0 <= rate(hi)) by the
// Illinois variant of regula falsi; rate_at records each point it visits.
template <class RateAt>
void refine(double lo, double hi, RateAt&& rate_at) {
  double f_lo = rate_at(lo), f_hi = rate_at(hi);
  int side = 0;
  for (int it = 0; it < 100 && f_lo < 0.0 && f_hi > 0.0 && hi - lo > 1e-13 * std::max(1.0, std::fabs(hi));
       ++it) {
    double mid = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
    if (!(mid > lo && mid < hi)) mid = 0.5 * (lo + hi);
    const double f = rate_at(mid);
    if (f < 0.0) {
      lo = mid, f_lo = f;
      if (side == -1) f_hi *= 0.5;
      side = -1;
    } else {
      hi = mid, f_hi = f;
      if (side == 1) f_lo *= 0.5;
      side = 1;
    }
  }
}

}  // namespace swarmc
