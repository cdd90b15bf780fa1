// Forward-mode dual numbers with K tangent directions at once:
// x = value + sum_k d[k] eps_k, eps_j eps_k = 0. One evaluation of the
// templated field on them gives its derivatives by K parameters, sharing the
// value (and every exp and sqrt) that K separate Dual evaluations would repeat.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>

namespace swarmc {

template <int K>
struct MultiDual {
  double value = 0.0;
  std::array<double, K> d{};
  MultiDual() = default;
  MultiDual(double v) : value(v) {}  // NOLINT: implicit from constants, like a real number

  MultiDual& operator+=(const MultiDual& o) {
    value += o.value;
    for (int k = 0; k < K; ++k) d[k] += o.d[k];
    return *this;
  }
  MultiDual& operator-=(const MultiDual& o) {
    value -= o.value;
    for (int k = 0; k < K; ++k) d[k] -= o.d[k];
    return *this;
  }
  MultiDual& operator*=(const MultiDual& o) { return *this = *this * o; }
  MultiDual& operator/=(const MultiDual& o) { return *this = *this / o; }

  friend MultiDual operator+(MultiDual a, const MultiDual& b) { return a += b; }
  friend MultiDual operator-(MultiDual a, const MultiDual& b) { return a -= b; }
  friend MultiDual operator-(const MultiDual& a) { return a.scaled(-a.value, -1.0); }
  friend MultiDual operator*(const MultiDual& a, const MultiDual& b) {
    MultiDual r;
    r.value = a.value * b.value;
    for (int k = 0; k < K; ++k) r.d[k] = a.d[k] * b.value + a.value * b.d[k];
    return r;
  }
  friend MultiDual operator/(const MultiDual& a, const MultiDual& b) {
    MultiDual r;
    r.value = a.value / b.value;
    const double inv = 1.0 / b.value;
    for (int k = 0; k < K; ++k) r.d[k] = (a.d[k] - r.value * b.d[k]) * inv;
    return r;
  }
  friend bool operator==(const MultiDual& a, const MultiDual& b) { return a.value == b.value; }
  friend bool operator!=(const MultiDual& a, const MultiDual& b) { return a.value != b.value; }
  friend bool operator<(const MultiDual& a, const MultiDual& b) { return a.value < b.value; }
  friend bool operator>(const MultiDual& a, const MultiDual& b) { return a.value > b.value; }
  friend bool operator<=(const MultiDual& a, const MultiDual& b) { return a.value <= b.value; }
  friend bool operator>=(const MultiDual& a, const MultiDual& b) { return a.value >= b.value; }

  friend MultiDual exp(const MultiDual& a) {
    const double e = std::exp(a.value);
    return a.scaled(e, e);
  }
  friend MultiDual sqrt(const MultiDual& a) {
    const double s = std::sqrt(a.value);
    return a.scaled(s, 0.5 / s);
  }

 private:
  // f(a) for a scalar function f with f(a.value) = value and f'(a.value) = slope.
  MultiDual scaled(double v, double slope) const {
    MultiDual r;
    r.value = v;
    for (int k = 0; k < K; ++k) r.d[k] = slope * d[k];
    return r;
  }
};

template <int K>
double primal(const MultiDual<K>& x) {
  return x.value;
}

}  // namespace swarmc

namespace Eigen {
// Lets Eigen's fixed-size vectors hold them.
template <int K>
struct NumTraits<swarmc::MultiDual<K>> : NumTraits<double> {
  using Real = swarmc::MultiDual<K>;
  using NonInteger = swarmc::MultiDual<K>;
  using Nested = swarmc::MultiDual<K>;
  using Literal = swarmc::MultiDual<K>;
  enum { IsComplex = 0, IsInteger = 0, IsSigned = 1, RequireInitialization = 1,
         ReadCost = K + 1, AddCost = K + 1, MulCost = 2 * K + 1 };
};
}  // namespace Eigen
