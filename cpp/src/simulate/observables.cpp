#include "swarmc/simulate/observables.hpp"

#include <algorithm>
#include <cmath>

namespace swarmc {

double formation_distance(const Potential& p, const Vec3& y) { return formation_distance(p.a, p.b, p.c, p.r, y); }

double formation_error(const Field& field, double t, const double* x, std::size_t n) {
  const Vec3 c = field.center_at(t);
  double error = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 yi = Vec3(x[3 * i], x[3 * i + 1], x[3 * i + 2]) - c;
    error = std::max(error, formation_distance(field.potential, yi));
  }
  return error;
}

double ConstraintRule::violation(const Constraints& c, const Observables& o) const {
  const std::optional<double> b = bound(c);
  if (!b) return 0.0;
  const double gap = at_most ? observed(o) - *b : *b - observed(o);
  return std::max(0.0, gap);
}

const std::vector<ConstraintRule>& constraint_rules() {
  static const std::vector<ConstraintRule> rules = {
      {"min_separation", [](const Constraints& c) -> std::optional<double> { return c.min_separation; },
       [](const Observables& o) { return o.min_separation.value; }, false},
      {"min_clearance", [](const Constraints& c) -> std::optional<double> { return c.min_clearance; },
       [](const Observables& o) { return o.min_clearance.value; }, false},
      {"formation_tolerance", [](const Constraints& c) -> std::optional<double> { return c.formation_tolerance; },
       [](const Observables& o) { return o.formation_error; }, true},
      {"max_craft_delta_v", [](const Constraints& c) { return c.max_craft_delta_v; },
       [](const Observables& o) { return o.max_craft_delta_v; }, true},
      {"max_lost", [](const Constraints& c) -> std::optional<double> { return static_cast<double>(c.max_lost); },
       [](const Observables& o) { return static_cast<double>(o.craft_lost); }, true},
  };
  return rules;
}

double constraint_violation(const Constraints& c, const Observables& o) {
  double total = 0.0;
  for (const ConstraintRule& rule : constraint_rules()) total += rule.violation(c, o);
  return total;
}

}  // namespace swarmc
