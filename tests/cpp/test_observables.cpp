// The observable table (observables.hpp): every entry complete and read back
// as it was written; robust margins, ensemble columns, reports, constraint
// rules and gradients all loop over it, shown by a throwaway observable that
// is added through the table alone; the worst case over samples holds the
// lost craft as much as the geometry.
#include <catch2/catch.hpp>
#include <cmath>
#include <set>
#include <string>

#include "swarmc/analysis/ensemble.hpp"
#include "swarmc/analysis/gradient_evaluation.hpp"
#include "swarmc/analysis/robust.hpp"
#include "swarmc/analysis/sensitivity.hpp"
#include "swarmc/io/report.hpp"
#include "swarmc/optimize/registry.hpp"
#include "swarmc/simulate/observables.hpp"
#include "swarmc/simulate/simulate.hpp"

using namespace swarmc;

namespace {

Evaluation ran(const Observables& o, const Constraints& c, double fuel = 1.0) {
  Evaluation e;
  e.failed = false;
  e.fitness = fuel;
  e.observables = o;
  e.violation = constraint_violation(c, o);
  return e;
}

// A throwaway observable with no storage of its own: the closest approach
// of two craft squared (it is as much worse as the separation is), bounded
// below by kThrowawayBound under the [constraints] key "throwaway".
constexpr double kThrowawayBound = 4.0;
ObservableInfo throwaway() {
  return {"separation_squared", "m^2", "the minimum separation squared", "separation squared", false,
          [](const Observables& o) {
            Approach a = o.min_separation;
            a.value *= a.value;
            return a;
          },
          [](Observables& o, const Approach& a) {
            o.min_separation = a;
            o.min_separation.value = std::sqrt(a.value);
          },
          nullptr, true, false, "throwaway", [](const Constraints&) -> std::optional<double> { return kThrowawayBound; },
          nullptr};
}

Scenario small_swarm() {
  Scenario s = Scenario::paper();
  s.positions.resize(4);
  s.simulation.t_final = 6.0;
  s.simulation.output_count = 3;
  return s;
}

}  // namespace

TEST_CASE("observables: every entry complete, read back as written, and a rule each bound", "[observables]") {
  std::set<std::string> names, keys;
  for (const ObservableInfo& o : observable_table()) {
    INFO(o.name);
    CHECK(std::string(o.name).size() > 0);
    CHECK(std::string(o.description).size() > 10);
    CHECK(std::string(o.label).size() > 0);
    CHECK(names.insert(o.name).second);  // one name a quantity
    Observables obs;
    o.set(obs, Approach{3.0, 1.5, 2, 7});
    CHECK(o.get(obs).value == 3.0);
    if (o.where_key) {  // what carries its time and pair keeps them
      CHECK(o.get(obs).time == 1.5);
      CHECK(o.get(obs).i == 2);
      CHECK(o.get(obs).j == 7);
    }
    if (o.bound_key) CHECK(keys.insert(o.bound_key).second);
  }
  // The rules are the table's bounded entries, in its order.
  std::size_t k = 0;
  for (const ConstraintRule& rule : constraint_rules()) {
    REQUIRE(rule.index < observable_table().size());
    CHECK(rule.observable == &observable_table()[rule.index]);
    CHECK(std::string(rule.name) == rule.observable->bound_key);
    CHECK(rule.at_most == rule.observable->larger_is_worse);
    CHECK(rule.index >= k);
    k = rule.index;
  }
  CHECK(constraint_rules().size() == keys.size());
  CHECK_THROWS_WITH(observable_index("nope"), "observable nope: no such observable");
}

TEST_CASE("observables: a differentiable one has its gradient, the others none", "[observables][sensitivity]") {
  Scenario s = small_swarm();
  s.constraints.max_craft_delta_v = 50.0;  // delta-v measured, so its gradient is integrated
  const SensitivityResult r = sensitivity(s, {"C_h", "r"});
  REQUIRE(r.observable_gradients.size() == observable_table().size());
  for (const ObservableInfo& o : observable_table()) {
    INFO(o.name);
    const std::vector<double>& g = r.gradient_of(o.name);
    CHECK(g.size() == (o.differentiable ? 2u : 0u));
    for (double d : g) CHECK(std::isfinite(d));
  }
}

TEST_CASE("observables: a robust candidate's worst case is each observable's own, the lost craft too", "[observables][robust]") {
  Constraints c;
  c.max_lost = 30;
  std::vector<Evaluation> samples;
  const int lost[] = {3, 3, 1, 7, 3, 3, 0, 4};
  for (int k = 0; k < 8; ++k) {
    Observables o;
    o.min_separation = {1.5 + 0.1 * k, 2.0, 0, 1};
    o.min_clearance = {0.5 - 0.01 * k, 3.0, 1, 0};
    o.formation_error = 0.1 * (k % 3);
    o.max_craft_delta_v = 1.0 + k;
    o.craft_lost = static_cast<std::size_t>(lost[k]);
    samples.push_back(ran(o, c));
  }
  const Observables worst = worst_observables(samples);
  CHECK(worst.craft_lost == 7);  // it was left at the first sample's 3
  CHECK(worst.min_separation.value == 1.5);
  CHECK(worst.min_clearance.value == Approx(0.43).epsilon(1e-15));
  CHECK(worst.formation_error == Approx(0.2).epsilon(1e-15));
  CHECK(worst.max_craft_delta_v == 8.0);
  RobustSettings robust;
  robust.chance = 1.0;
  const Evaluation e = robust_evaluation(samples, robust, c);
  CHECK(margins_json(e.observables, c)["max_lost"] == 23.0);  // 30 - 7: the worst training sample's
}

TEST_CASE("observables: one added through the table alone reaches every consumer", "[observables]") {
  const Scenario s = small_swarm();
  const std::size_t rules_before = constraint_rules().size();
  const testing::ScopedObservable added(throwaway());
  REQUIRE(constraint_rules().size() == rules_before + 1);
  const SimulationResult r = simulate(s);
  const double squared = r.min_separation.value * r.min_separation.value;
  // The run's summary and margins, and its violation (the bound is above the square: violated).
  const auto summary = summary_json(r);
  CHECK(summary["separation_squared"] == squared);
  CHECK(summary.find("separation_squared_time") == summary.end());  // no pair key: none
  CHECK(margins_json(r, s.constraints)["throwaway"] == Approx(squared - kThrowawayBound).epsilon(1e-15));
  REQUIRE(squared < kThrowawayBound);
  CHECK(constraint_violation(s.constraints, r) >= kThrowawayBound - squared);
  // An ensemble's column, its margins and its violation counts.
  Scenario uncertain = s;
  uncertain.uncertainty = Uncertainty{};
  uncertain.uncertainty->samples = 3;
  uncertain.uncertainty->launch_position = 0.05;
  const EnsembleResult e = run_ensemble(uncertain, std::nullopt, std::nullopt, {}, {});
  const auto j = ensemble_json(e);
  REQUIRE(j["separation_squared"].size() == 3);
  REQUIRE(j["margins"]["throwaway"].size() == 3);
  CHECK(e.observed("separation_squared").size() == 3);
  bool counted = false;
  for (const auto& [name, count] : e.violations_by_constraint()) counted = counted || (name == "throwaway" && count == 3);
  CHECK(counted);
  // The worst case over samples, by its own sense.
  std::vector<Evaluation> samples;
  for (const EnsembleSample& sample : e.samples) samples.push_back(ran(sample.observables, s.constraints));
  double smallest = INFINITY;
  for (double v : e.observed("separation_squared")) smallest = std::min(smallest, v);
  CHECK(throwaway().get(worst_observables(samples)).value == Approx(smallest).epsilon(1e-15));
  // A gradient-based optimiser is told it has none, and hybrid refuses a
  // scenario where it can bind rather than treat it as inactive.
  CHECK_FALSE(observable_table().back().differentiable);
  Scenario hybrid = s;
  hybrid.optimizer.method = "hybrid";
  const Problem problem(hybrid);
  CHECK_THROWS_WITH(make_optimizer(problem.space(), hybrid.optimizer)->check_problem(problem),
                    "optimizer.method = \"hybrid\": cannot run with constraints.throwaway = 4.0 (separation_squared "
                    "has no gradient, and its local phase would ignore the constraint); use \"ga\"");
}

TEST_CASE("observables: hybrid runs where a constraint without a gradient cannot bind", "[observables][hybrid]") {
  Scenario s = small_swarm();
  s.optimizer.method = "hybrid";
  REQUIRE_FALSE(observable_table()[observable_index("lost")].differentiable);
  REQUIRE_FALSE(observable_table()[observable_index("lost")].can_bind(s));  // nothing is lost without "lose"
  const Problem problem(s);
  CHECK_NOTHROW(make_optimizer(problem.space(), s.optimizer)->check_problem(problem));
}
