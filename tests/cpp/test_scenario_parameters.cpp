// The parameter table: every parameter is get/set-able by name, and messages
// about it name its scenario key.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "swarmc/analysis/evaluate.hpp"
#include "swarmc/scenario/parameters.hpp"
#include "swarmc/scenario/scenario.hpp"

using namespace swarmc;

TEST_CASE("parameter names come from the table, in its order", "[scenario][parameters]") {
  const std::vector<std::string> expected = {"a", "b", "c", "C_h", "C_e", "L_e", "r",
                                             "mu", "C_r", "L_r", "u_x", "u_y", "u_z"};
  CHECK(parameter_names() == expected);
  REQUIRE(parameter_table().size() == expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) CHECK(parameter_table()[i].name == expected[i]);
}

TEST_CASE("the default bounds are the paper's seven", "[scenario][parameters]") {
  const std::vector<Bound> b = default_bounds();
  REQUIRE(b.size() == 7);
  const std::vector<std::tuple<std::string, double, double>> expected = {
      {"a", -1, 1}, {"b", -1, 1}, {"c", -1, 1}, {"C_h", 0.1, 3}, {"C_e", 0, 3}, {"L_e", 0.1, 3}, {"r", 5, 15}};
  for (std::size_t i = 0; i < b.size(); ++i) {
    CHECK(b[i].name == std::get<0>(expected[i]));
    CHECK(b[i].lower == std::get<1>(expected[i]));
    CHECK(b[i].upper == std::get<2>(expected[i]));
  }
}

TEST_CASE("every parameter is get/set-able and its key is in the messages", "[scenario][parameters]") {
  for (const ParameterInfo& p : parameter_table()) {
    INFO(p.name);
    CHECK(&parameter_info(p.name) == &p);
    CHECK((p.name.rfind("u_", 0) == 0 ? p.key == "motion.velocity" : p.key == "potential." + p.name));

    Scenario s = Scenario::paper();
    const double x = get_parameter(s, p.name) + 0.25;
    set_parameter(s, p.name, x);
    CHECK(get_parameter(s, p.name) == x);
    CHECK(p.get(s) == x);
    CHECK_NOTHROW(s.validate());
    if (p.key != "motion.velocity")
      CHECK_THAT(to_toml(s), Catch::Contains("\n" + p.name + " = " + show_number(x) + "\n"));

    CHECK_THROWS_WITH(set_parameter(s, p.name, NAN), "parameter " + p.name + " = nan: must be finite");

    Scenario bad = Scenario::paper();
    p.field(bad) = NAN;
    CHECK_THROWS_WITH(bad.validate(), p.key + " = nan: must be finite");
    if (p.domain.sign == NumberDomain::Sign::Positive) {
      p.field(bad) = 0.0;
      CHECK_THROWS_WITH(bad.validate(), p.key + " = 0.0: must be positive");
      CHECK_THROWS_WITH(set_parameter(s, p.name, 0.0), "parameter " + p.name + " = 0.0: " + p.name + " must be positive");
    }

    // The optimiser's initial set outside the bounds: the message names the key.
    Scenario outside = Scenario::paper();
    const double x0 = get_parameter(outside, p.name);
    outside.optimizer.bounds = {{p.name, x0 + 1.0, x0 + 2.0}};
    CHECK_THROWS_WITH(Problem(outside), Catch::StartsWith(p.key + " = " + show_number(x0) +
                                                          ": the initial set lies outside optimizer.bounds." + p.name));
  }
}

TEST_CASE("unknown parameter names list the known ones", "[scenario][parameters]") {
  const std::string list = "unknown parameter (expected one of a, b, c, C_h, C_e, L_e, r, mu, C_r, L_r, u_x, u_y, u_z)";
  CHECK_THROWS_WITH(parameter_info("zeta"), "parameter zeta = ?: " + list);
  CHECK_THROWS_AS(parameter_info("zeta"), ScenarioError);
  CHECK(find_parameter("zeta") == nullptr);
  Scenario s = Scenario::paper();
  CHECK_THROWS_WITH(get_parameter(s, "zeta"), "parameter zeta = ?: " + list);
  CHECK_THROWS_WITH(set_parameter(s, "zeta", 1.5), "parameter zeta = 1.5: " + list);
  CHECK_THROWS_WITH(parse_scenario("[optimizer.bounds]\nzeta = [0.0, 1.0]\n"),
                    "optimizer.bounds.zeta = [0.0, 1.0]: " + list);
}
