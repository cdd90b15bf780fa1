#include "swarmc/optimize/genetic_operators.hpp"

#include <algorithm>
#include <cmath>

namespace swarmc {

namespace {

double sbx_spread(double beta, double eta, double u) {
  const double alpha = 2.0 - std::pow(beta, -(eta + 1.0));
  return u <= 1.0 / alpha ? std::pow(u * alpha, 1.0 / (eta + 1.0))
                          : std::pow(1.0 / (2.0 - u * alpha), 1.0 / (eta + 1.0));
}

}  // namespace

std::vector<double> BinaryCoding::decode(const Chromosome& c) const {
  const std::size_t n = space->dimension();
  const double top = std::ldexp(1.0, bits) - 1.0;  // exact: bits <= 32
  std::vector<double> x(n);
  for (std::size_t j = 0; j < n; ++j) {
    std::uint64_t k = 0;
    for (int b = 0; b < bits; ++b) k = (k << 1) | c[j * static_cast<std::size_t>(bits) + static_cast<std::size_t>(b)];
    const double lo = space->lower[j], hi = space->upper[j];
    x[j] = k == 0 ? lo : static_cast<double>(k) == top ? hi : lo + (hi - lo) * (static_cast<double>(k) / top);
  }
  return x;
}

Chromosome BinaryCoding::encode(const std::vector<double>& x) const {
  const std::size_t n = space->dimension();
  const double top = std::ldexp(1.0, bits) - 1.0;
  Chromosome c(length());
  for (std::size_t j = 0; j < n; ++j) {
    const double lo = space->lower[j], hi = space->upper[j];
    const double u = hi > lo ? std::clamp((x[j] - lo) / (hi - lo), 0.0, 1.0) : 0.0;
    auto k = static_cast<std::uint64_t>(std::llround(u * top));
    for (int b = bits - 1; b >= 0; --b, k >>= 1) c[j * static_cast<std::size_t>(bits) + static_cast<std::size_t>(b)] = k & 1u;
  }
  return c;
}

void single_point_crossover(const Chromosome& p1, const Chromosome& p2, Random& rng, Chromosome& c1, Chromosome& c2) {
  const std::size_t L = p1.size();
  const std::size_t cut = L > 1 ? 1 + static_cast<std::size_t>(rng.below(L - 1)) : 0;
  c1 = p1;
  c2 = p2;
  std::swap_ranges(c1.begin(), c1.begin() + static_cast<std::ptrdiff_t>(cut), c2.begin());
}

void bit_flip_mutation(Chromosome& c, double rate, Random& rng) {
  for (std::uint8_t& bit : c)
    if (rng.bernoulli(rate)) bit ^= 1u;
}

bool equally_fit(const std::vector<Candidate>& population, double tolerance) {
  double lo = INFINITY, hi = -INFINITY, sum = 0.0;
  for (const Candidate& c : population) {
    if (!c.feasible() || !std::isfinite(c.fitness)) return false;
    lo = std::min(lo, c.fitness);
    hi = std::max(hi, c.fitness);
    sum += c.fitness;
  }
  return hi - lo <= tolerance * std::fabs(sum / static_cast<double>(population.size()));
}

void sbx_crossover(const std::vector<double>& p1, const std::vector<double>& p2, double eta, Random& rng,
                   std::vector<double>& c1, std::vector<double>& c2) {
  c1 = p1;
  c2 = p2;
  for (std::size_t i = 0; i < p1.size(); ++i) {
    if (!rng.bernoulli(0.5)) continue;
    const double y1 = std::min(p1[i], p2[i]), y2 = std::max(p1[i], p2[i]);
    if (y2 - y1 < 1e-14) continue;
    const double u = rng.uniform();
    const double b1 = sbx_spread(1.0 + 2.0 * y1 / (y2 - y1), eta, u);
    const double b2 = sbx_spread(1.0 + 2.0 * (1.0 - y2) / (y2 - y1), eta, u);
    double a = std::clamp(0.5 * ((y1 + y2) - b1 * (y2 - y1)), 0.0, 1.0);
    double b = std::clamp(0.5 * ((y1 + y2) + b2 * (y2 - y1)), 0.0, 1.0);
    if (rng.bernoulli(0.5)) std::swap(a, b);
    c1[i] = a;
    c2[i] = b;
  }
}

void polynomial_mutation(std::vector<double>& u, double rate, double eta, Random& rng) {
  const double power = 1.0 / (eta + 1.0);
  for (double& y : u) {
    if (!rng.bernoulli(rate)) continue;
    const double r = rng.uniform();
    double dq;
    if (r < 0.5) {
      const double val = 2.0 * r + (1.0 - 2.0 * r) * std::pow(y, eta + 1.0);
      dq = std::pow(val, power) - 1.0;
    } else {
      const double val = 2.0 * (1.0 - r) + 2.0 * (r - 0.5) * std::pow(1.0 - y, eta + 1.0);
      dq = 1.0 - std::pow(val, power);
    }
    y = std::clamp(y + dq, 0.0, 1.0);
  }
}

}  // namespace swarmc
