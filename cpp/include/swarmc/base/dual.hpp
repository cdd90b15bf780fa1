// Forward-mode dual numbers: x = value + deriv * eps with eps^2 = 0.
// Evaluating the velocity field on Dual<double> gives its exact directional
// derivative, which is the reference for the hand-derived kernel.
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace swarmc {

template <class T>
struct Dual {
  T value{};
  T deriv{};
  Dual() = default;
  Dual(T v) : value(v) {}  // NOLINT: implicit from constants, like a real number
  Dual(T v, T d) : value(v), deriv(d) {}

  Dual& operator+=(const Dual& o) { value += o.value; deriv += o.deriv; return *this; }
  Dual& operator-=(const Dual& o) { value -= o.value; deriv -= o.deriv; return *this; }
  Dual& operator*=(const Dual& o) { *this = *this * o; return *this; }
  Dual& operator/=(const Dual& o) { *this = *this / o; return *this; }

  friend Dual operator+(Dual a, const Dual& b) { return a += b; }
  friend Dual operator-(Dual a, const Dual& b) { return a -= b; }
  friend Dual operator-(const Dual& a) { return {-a.value, -a.deriv}; }
  friend Dual operator*(const Dual& a, const Dual& b) {
    return {a.value * b.value, a.deriv * b.value + a.value * b.deriv};
  }
  friend Dual operator/(const Dual& a, const Dual& b) {
    return {a.value / b.value, (a.deriv * b.value - a.value * b.deriv) / (b.value * b.value)};
  }
  friend bool operator==(const Dual& a, const Dual& b) { return a.value == b.value; }
  friend bool operator!=(const Dual& a, const Dual& b) { return a.value != b.value; }
  friend bool operator<(const Dual& a, const Dual& b) { return a.value < b.value; }
  friend bool operator>(const Dual& a, const Dual& b) { return a.value > b.value; }
  friend bool operator<=(const Dual& a, const Dual& b) { return a.value <= b.value; }
  friend bool operator>=(const Dual& a, const Dual& b) { return a.value >= b.value; }

  // Unqualified calls, so that a dual of duals (second derivatives) finds its own.
  friend Dual exp(const Dual& a) {
    using std::exp;
    const T e = exp(a.value);
    return {e, e * a.deriv};
  }
  friend Dual sqrt(const Dual& a) {
    using std::sqrt;
    const T s = sqrt(a.value);
    return {s, a.deriv / (T(2) * s)};
  }
};

// The value of a scalar, whether it is a double or a dual number.
inline double value_of(double x) { return x; }
template <class T>
T value_of(const Dual<T>& x) { return x.value; }

// The real part of a scalar, through any nesting of dual numbers.
inline double primal(double x) { return x; }
template <class T>
double primal(const Dual<T>& x) { return primal(x.value); }

}  // namespace swarmc

namespace Eigen {
// Lets Eigen's fixed-size vectors hold dual numbers.
template <class T>
struct NumTraits<swarmc::Dual<T>> : NumTraits<T> {
  using Real = swarmc::Dual<T>;
  using NonInteger = swarmc::Dual<T>;
  using Nested = swarmc::Dual<T>;
  using Literal = swarmc::Dual<T>;
  enum { IsComplex = 0, IsInteger = 0, IsSigned = 1, RequireInitialization = 1,
         ReadCost = 2, AddCost = 2, MulCost = 4 };
};
}  // namespace Eigen
