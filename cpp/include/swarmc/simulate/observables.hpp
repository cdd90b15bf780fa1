// The observables of a run (docs/model.md#model-observables) and the constraints on them
// (docs/model.md#model-optimisation).
#pragma once

#include <cstddef>
#include <limits>
#include <optional>
#include <string>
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

// One observable (docs/model.md#model-observables) and the constraint on it (section 5):
// the one description of it that results, ensembles, robust margins,
// reports, gradients, the bindings and the plots loop over. Adding an
// observable is its computation, an entry here and, if it has one, its
// gradient (docs/architecture.md: recipes).
struct ObservableInfo {
  const char* name;         // the result field, ensemble column, JSON key and Python attribute
  const char* unit;         // "m", "m/s"; "" for a count
  const char* description;  // one line: what it measures
  const char* label;        // a plot's axis label
  // Which side is worse: the largest value (the constraint is an upper bound)
  // or the smallest (a lower bound). Samples combine to their worst case so.
  bool larger_is_worse;
  // Its value, and when and between which craft (or craft and obstacle) it
  // was measured where it has those (else time NaN, i = j = -1).
  Approach (*get)(const Observables&);
  void (*set)(Observables&, const Approach&);
  const char* where_key;  // the summary's key for its pair, nullptr where there is none
  // A number in a run's summary under its name; else the summary's entry of
  // that name lists what it counts ("lost": the losses themselves).
  bool in_summary;
  bool differentiable;    // a sensitivity run gives its gradient (sensitivity.hpp)
  // The constraint on it: the [constraints] key (nullptr: none) and its bound
  // (none: not set).
  const char* bound_key;
  std::optional<double> (*bound)(const Constraints&);
  // Whether a scenario measures it at all (nullptr: every scenario does); a
  // bound on what a scenario does not measure cannot be violated.
  bool (*measured)(const Scenario&);

  // Whether the constraint on it can be violated in this scenario.
  bool can_bind(const Scenario& s) const;
};

// Every observable, in the order of every report and column.
const std::vector<ObservableInfo>& observable_table();
// Its position in the table; throws std::invalid_argument for an unknown name.
std::size_t observable_index(const std::string& name);
// The smaller or larger (by o.larger_is_worse) of two values: the worse one.
bool worse(const ObservableInfo& o, double a, double than_b);

// One constraint: an observable held at least, or at most, a [constraints] bound.
struct ConstraintRule {
  const char* name;  // the bound's [constraints] key
  const ObservableInfo* observable;
  std::size_t index;  // the observable's position in observable_table()
  bool at_most;       // observed <= bound; else observed >= bound
  std::optional<double> bound(const Constraints& c) const { return observable->bound(c); }
  double observed(const Observables& o) const { return observable->get(o).value; }
  // How far the observable is on the wrong side of the bound; 0 when it holds or is not set.
  double violation(const Constraints& c, const Observables& o) const;
};

// Every constraint: the table's observables that have one, in its order.
const std::vector<ConstraintRule>& constraint_rules();

// The constraint violation of docs/model.md#model-optimisation: the sum over the rules, in
// their order; 0 when feasible.
double constraint_violation(const Constraints& c, const Observables& o);

namespace testing {
// Adds an entry to observable_table() (its constraint, if it has one, to
// constraint_rules()) until it is destroyed: for the tests that show that
// every consumer loops over the table. Not thread-safe: only while no run is going.
class ScopedObservable {
 public:
  explicit ScopedObservable(const ObservableInfo& info);
  ~ScopedObservable();
  ScopedObservable(const ScopedObservable&) = delete;
  ScopedObservable& operator=(const ScopedObservable&) = delete;
};
}  // namespace testing

}  // namespace swarmc
