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

inline double sign_of(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }

// A sign change of a function in [lo, hi] and its values there, narrowed by
// the Illinois variant of regula falsi: halving the value kept twice in a
// row (superlinear, and bracketed).
struct Bracket {
  double lo, f_lo, hi, f_hi;
  int kept = 0;
  bool holds(double t) const { return t > lo && t < hi; }
  // The next trial point: regula falsi, or the midpoint where that falls outside.
  double falsi() const {
    const double t = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
    return holds(t) ? t : 0.5 * (lo + hi);
  }
  // f at t replaces the end of f's sign (lo where f = 0).
  void narrow(double t, double f) {
    if (sign_of(f) == sign_of(f_hi)) {
      hi = t, f_hi = f;
      if (kept == 1) f_lo *= 0.5;
      kept = 1;
    } else {
      lo = t, f_lo = f;
      if (kept == -1) f_hi *= 0.5;
      kept = -1;
    }
  }
};

// The rate's sign change in [lo, hi] (rate(lo) < 0 <= rate(hi)) by Bracket;
// rate_at records each point it visits.
template <class RateAt>
void refine(double lo, double hi, RateAt&& rate_at) {
  Bracket b{lo, rate_at(lo), hi, rate_at(hi)};
  for (int it = 0; it < 100 && b.f_lo < 0.0 && b.f_hi > 0.0 && b.hi - b.lo > 1e-13 * std::max(1.0, std::fabs(b.hi));
       ++it) {
    const double mid = b.falsi();
    b.narrow(mid, rate_at(mid));
  }
}

}  // namespace swarmc
