#include "swarmc/simulate/observables.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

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

bool ObservableInfo::can_bind(const Scenario& s) const {
  return bound_key && bound(s.constraints) && (!measured || measured(s));
}

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
Approach plain(double value) { return Approach{value, kNaN, -1, -1}; }

// Fields in ObservableInfo's order: name, unit, description, label,
// larger_is_worse, get, set, where_key, in_summary, differentiable,
// bound_key, bound, measured.
std::vector<ObservableInfo>& table_storage() {
  static std::vector<ObservableInfo> table = {
      {"min_separation", "m", "the closest approach of any two craft over the run", "minimum separation", false,
       [](const Observables& o) { return o.min_separation; },
       [](Observables& o, const Approach& a) { o.min_separation = a; }, "min_separation_pair", true, true,
       "min_separation", [](const Constraints& c) -> std::optional<double> { return c.min_separation; }, nullptr},
      {"min_clearance", "m", "the closest approach of a craft's surface to an obstacle's (inf without obstacles)",
       "minimum clearance", false, [](const Observables& o) { return o.min_clearance; },
       [](Observables& o, const Approach& a) { o.min_clearance = a; }, "min_clearance_craft_obstacle", true, true,
       "min_clearance", [](const Constraints& c) -> std::optional<double> { return c.min_clearance; }, nullptr},
      {"formation_error", "m", "the largest distance of a craft from the formation's target set at t_final",
       "formation error", true, [](const Observables& o) { return plain(o.formation_error); },
       [](Observables& o, const Approach& a) { o.formation_error = a.value; }, nullptr, true, true,
       "formation_tolerance", [](const Constraints& c) -> std::optional<double> { return c.formation_tolerance; },
       nullptr},
      {"max_craft_delta_v", "m/s", "the largest delta-v any one craft spent", "largest craft delta-v", true,
       [](const Observables& o) { return plain(o.max_craft_delta_v); },
       [](Observables& o, const Approach& a) { o.max_craft_delta_v = a.value; }, nullptr, true, true,
       "max_craft_delta_v", [](const Constraints& c) { return c.max_craft_delta_v; }, nullptr},
      {"lost", "", "the craft lost to contacts (collisions model \"lose\"; 0 otherwise)", "craft lost", true,
       [](const Observables& o) { return plain(static_cast<double>(o.craft_lost)); },
       [](Observables& o, const Approach& a) { o.craft_lost = static_cast<std::size_t>(a.value); }, nullptr, false,
       false, "max_lost",
       [](const Constraints& c) -> std::optional<double> { return static_cast<double>(c.max_lost); },
       [](const Scenario& s) { return s.collision_model == CollisionModel::Lose; }},
  };
  return table;
}

std::vector<ConstraintRule> rules_of(const std::vector<ObservableInfo>& table) {
  std::vector<ConstraintRule> rules;
  for (std::size_t k = 0; k < table.size(); ++k)
    if (table[k].bound_key) rules.push_back({table[k].bound_key, &table[k], k, table[k].larger_is_worse});
  return rules;
}

std::vector<ConstraintRule>& rules_storage() {
  static std::vector<ConstraintRule> rules = rules_of(table_storage());
  return rules;
}

}  // namespace

const std::vector<ObservableInfo>& observable_table() { return table_storage(); }

const std::vector<ConstraintRule>& constraint_rules() { return rules_storage(); }

std::size_t observable_index(const std::string& name) {
  const std::vector<ObservableInfo>& table = observable_table();
  for (std::size_t k = 0; k < table.size(); ++k)
    if (name == table[k].name) return k;
  throw std::invalid_argument("observable " + name + ": no such observable");
}

bool worse(const ObservableInfo& o, double a, double than_b) { return o.larger_is_worse ? a > than_b : a < than_b; }

namespace testing {
ScopedObservable::ScopedObservable(const ObservableInfo& info) {
  rules_storage();  // built before the table grows
  table_storage().push_back(info);
  rules_storage() = rules_of(table_storage());
}
ScopedObservable::~ScopedObservable() {
  table_storage().pop_back();
  rules_storage() = rules_of(table_storage());
}
}  // namespace testing

double constraint_violation(const Constraints& c, const Observables& o) {
  double total = 0.0;
  for (const ConstraintRule& rule : constraint_rules()) total += rule.violation(c, o);
  return total;
}

}  // namespace swarmc
