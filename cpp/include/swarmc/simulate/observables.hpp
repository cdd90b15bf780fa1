// The observables of a run (MODEL.md section 3) and the constraints on them
// (MODEL.md section 5).
#pragma once

#include <cstddef>
#include <limits>
#include <optional>
#include <vector>

#include "swarmc/scenario/scenario.hpp"

namespace swarmc {

// A closest approach: its value, when, and between which craft i and j
// (j is an obstacle index for the clearance). value = inf when there is nothing to measure.
struct Approach {
  double value = std::numeric_limits<double>::infinity();
  double time = std::numeric_limits<double>::quiet_NaN();
  int i = -1, j = -1;
};

// What the constraints read.
struct Observables {
  Approach min_separation, min_clearance;
  double formation_error = 0;
  double max_craft_delta_v = 0;  // the largest delta-v any one craft spent [m/s]
  std::size_t craft_lost = 0;    // craft lost to contacts (collisions model "lose")
};

// Distance from a craft's relative position y to the formation's target set
// (ring or sphere) of axis k = (a, b, c) and radius r; on dual numbers it
// carries derivatives (sensitivity.hpp).
template <class S>
S formation_distance(const S& a, const S& b, const S& c, const S& r, const Eigen::Matrix<S, 3, 1>& y) {
  using std::sqrt;
  const Eigen::Matrix<S, 3, 1> k(a, b, c);
  const S k_norm2 = k.dot(k);
  if (primal(k_norm2) == 0.0) {
    const S off = sqrt(y.dot(y)) - r;
    return off < S(0.0) ? S(-off) : off;
  }
  const Eigen::Matrix<S, 3, 1> kh = k / sqrt(k_norm2);
  const S axial = kh.dot(y);
  const Eigen::Matrix<S, 3, 1> normal = y - axial * kh;
  const S radial = sqrt(normal.dot(normal)) - r;
  return sqrt(axial * axial + radial * radial);
}
double formation_distance(const Potential& p, const Vec3& y);
// The largest formation distance of n craft at positions x (N x 3) from the field's centre at t.
double formation_error(const Field& field, double t, const double* x, std::size_t n);

// One constraint: an observable held at least, or at most, a [constraints] bound.
struct ConstraintRule {
  const char* name;                                     // the bound's [constraints] key
  std::optional<double> (*bound)(const Constraints&);  // none: the constraint is not set
  double (*observed)(const Observables&);
  bool at_most;                                         // observed <= bound; else observed >= bound
  // How far the observable is on the wrong side of the bound; 0 when it holds or is not set.
  double violation(const Constraints& c, const Observables& o) const;
};

// Every constraint: adding one is adding an entry here.
const std::vector<ConstraintRule>& constraint_rules();

// The constraint violation of MODEL.md section 5: the sum over the rules, in
// their order; 0 when feasible.
double constraint_violation(const Constraints& c, const Observables& o);

}  // namespace swarmc
