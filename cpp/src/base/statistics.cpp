#include "swarmc/base/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace swarmc {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<double> sorted_finite(const std::vector<double>& values) {
  std::vector<double> v = finite_values(values);
  std::sort(v.begin(), v.end());
  return v;
}

double sum(const std::vector<double>& v) {
  double total = 0;
  for (double x : v) total += x;
  return total;
}

}  // namespace

std::vector<double> finite_values(const std::vector<double>& values) {
  std::vector<double> v;
  v.reserve(values.size());
  for (double x : values)
    if (std::isfinite(x)) v.push_back(x);
  return v;
}

double mean(const std::vector<double>& values) {
  const std::vector<double> v = finite_values(values);
  return v.empty() ? kNaN : sum(v) / static_cast<double>(v.size());
}

double standard_deviation(const std::vector<double>& values) {
  const std::vector<double> v = finite_values(values);
  if (v.empty()) return kNaN;
  if (v.size() == 1) return 0.0;
  const double m = sum(v) / static_cast<double>(v.size());
  double squares = 0;
  for (double x : v) squares += (x - m) * (x - m);
  return std::sqrt(squares / static_cast<double>(v.size() - 1));
}

double quantile(const std::vector<double>& values, double q) {
  if (!(q >= 0.0 && q <= 1.0)) throw std::invalid_argument("quantile q = " + std::to_string(q) + ": must be in [0, 1]");
  const std::vector<double> v = sorted_finite(values);
  if (v.empty()) return kNaN;
  const double h = static_cast<double>(v.size() - 1) * q;
  const std::size_t below = static_cast<std::size_t>(std::floor(h));
  if (below + 1 >= v.size()) return v.back();
  const double fraction = h - static_cast<double>(below);
  return v[below] + fraction * (v[below + 1] - v[below]);
}

double cvar(const std::vector<double>& values, double alpha) {
  if (!(alpha >= 0.0 && alpha < 1.0))
    throw std::invalid_argument("cvar alpha = " + std::to_string(alpha) + ": must be in [0, 1)");
  const std::vector<double> v = sorted_finite(values);
  if (v.empty()) return kNaN;
  // The tail's mass in samples; snapped to an integer it misses by rounding only.
  double tail = (1.0 - alpha) * static_cast<double>(v.size());
  if (std::round(tail) >= 1.0 && std::abs(tail - std::round(tail)) <= 1e-9 * tail) tail = std::round(tail);
  const std::size_t whole = std::min(v.size(), static_cast<std::size_t>(std::floor(tail)));
  double total = 0;
  for (std::size_t k = 0; k < whole; ++k) total += v[v.size() - 1 - k];
  const double fraction = tail - static_cast<double>(whole);
  if (fraction > 0.0 && whole < v.size()) total += fraction * v[v.size() - 1 - whole];
  return total / tail;
}

Proportion wilson_interval(std::int64_t k, std::int64_t n, double z) {
  if (n < 1 || k < 0 || k > n)
    throw std::invalid_argument("wilson_interval(k = " + std::to_string(k) + ", n = " + std::to_string(n) +
                                "): needs 0 <= k <= n and n >= 1");
  const double nn = static_cast<double>(n), p = static_cast<double>(k) / nn, z2 = z * z;
  const double scale = 1.0 + z2 / nn;
  const double center = (p + z2 / (2.0 * nn)) / scale;
  const double half = z / scale * std::sqrt(p * (1.0 - p) / nn + z2 / (4.0 * nn * nn));
  // The interval's ends at k = 0 and k = n are 0 and 1 exactly (not rounded neighbours).
  const double lower = k == 0 ? 0.0 : std::max(0.0, center - half);
  const double upper = k == n ? 1.0 : std::min(1.0, center + half);
  return {p, lower, upper};
}

}  // namespace swarmc
