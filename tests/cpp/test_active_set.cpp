#include <catch2/catch.hpp>

#include "swarmc/optimize/active_set.hpp"

using namespace swarmc;

TEST_CASE("a parameter within 1e-6 of its bound's width is at the bound", "[optimize][active]") {
  SearchSpace s;
  s.names = {"a", "r", "C_h"};
  s.lower = {-1.0, 5.0, 0.1};
  s.upper = {1.0, 15.0, 3.0};
  // a: 2e-6 of a width of 2 from its upper bound (inside the 1e-6 fraction: 2e-6); r: 1e-4 off; C_h at its lower bound.
  const std::vector<ActiveBound> at = active_bounds(s, {1.0 - 2e-6, 15.0 - 1e-4, 0.1});
  REQUIRE(at.size() == 2);
  CHECK((at[0].name == "a" && at[0].upper && at[0].value == 1.0 - 2e-6));
  CHECK((at[1].name == "C_h" && !at[1].upper));
  CHECK(active_bounds(s, {1.0 - 2.1e-6, 10.0, 0.1 + 3e-6}).empty());  // just past each bound's room (2e-6, 2.9e-6)
}

TEST_CASE("a constraint within 1e-3 of its bound (1e-6 where it is 0) is active, held or not", "[optimize][active]") {
  Scenario s = Scenario::paper();  // min_separation >= 1, min_clearance >= 0, formation_error <= 0.5
  s.collision_model = CollisionModel::Lose;
  s.constraints.max_lost = 2;
  Observables o;
  o.min_separation.value = 1.0 + 0.9e-3;  // within 1e-3 of 1
  o.min_clearance.value = -0.5e-6;        // a bound of 0: within 1e-6, violated
  o.formation_error = 0.5 - 0.6e-3;       // 0.6e-3 of room: past 1e-3 * 0.5
  o.craft_lost = 2;                       // as many lost as allowed: no room
  const std::vector<ActiveConstraint> active = active_constraints(o, s);
  std::vector<std::string> names;
  for (const ActiveConstraint& a : active) names.push_back(a.name);
  CHECK(names == std::vector<std::string>{"min_separation", "min_clearance", "max_lost"});
  CHECK(active[0].margin == Approx(0.9e-3).epsilon(1e-9));
  CHECK(active[1].margin == -0.5e-6);
  o.formation_error = 0.5 - 0.4e-3;  // now inside
  CHECK(active_constraints(o, s).size() == 4);
  // A count is whole: none of none allowed lost is no limit reached; nor is any under collisions "none".
  s.constraints.max_lost = 0;
  o.craft_lost = 0;
  CHECK(active_constraints(o, s).size() == 3);
  s.collision_model = CollisionModel::None;
  s.constraints.max_lost = 2;
  o.craft_lost = 2;
  CHECK(active_constraints(o, s).size() == 3);
}
