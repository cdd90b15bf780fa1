#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "swarmc/scenario/scenario.hpp"
#include "test_scenario_error_of.hpp"

using namespace swarmc;

TEST_CASE("the packaged paper scenario is docs/model.md#model-paper-scenario", "[scenario]") {
  const Scenario s = load_scenario(SWARMC_PAPER_TOML);
  CHECK(to_toml(s) == to_toml(Scenario::paper()));
  REQUIRE(s.count() == 20);
  REQUIRE(s.field.obstacles.size() == 3);
  // Launch basis for normal x: e1 = unit(z x x) = y, e2 = x cross y = z.
  CHECK(s.positions[0].isApprox(Vec3(0, 4, 0)));
  CHECK((s.positions[5] - Vec3(0, 0, 4)).norm() < 1e-14);
  CHECK(s.constraints.min_separation == 1.0);
  CHECK(s.output_times().size() == 601);
  CHECK(s.output_times().back() == 60.0);
  // The rest of the section's table, value by value (the file and Scenario::paper()
  // agree above, but a default both inherit would slip past that).
  CHECK(s.mass == 1.0);
  CHECK(s.craft_radius == 0.5);
  CHECK(s.launch.center == Vec3(0, 0, 0));
  CHECK(s.launch.radius == 4.0);
  CHECK(s.launch.normal == Vec3(1, 0, 0));
  CHECK(s.field.center == Vec3(0, 0, 0));  // c_0
  CHECK(s.field.velocity == Vec3(1, 0, 0));  // u_c
  const Potential& p = s.field.potential;
  CHECK((std::vector<double>{p.a, p.b, p.c, p.C_h, p.C_e, p.L_e, p.r}) ==
        std::vector<double>{1, 0, 0, 1, 1.5, 1.5, 10});  // the paper's initial set
  CHECK((std::vector<double>{p.mu, p.C_r, p.L_r}) == std::vector<double>{0.1, 2, 1});
  const Vec3 centres[] = {Vec3(10, 0, 9.5), Vec3(18, -9, -3), Vec3(26, 5, -8.5)};
  for (std::size_t m = 0; m < 3; ++m) {
    const Obstacle& o = s.field.obstacles[m];
    CHECK(o.position == centres[m]);
    CHECK(o.velocity == Vec3::Zero());  // static
    CHECK((std::vector<double>{o.C, o.L, o.radius}) == std::vector<double>{10, 2, 1.5});
  }
  CHECK(s.simulation.t_final == 60.0);
  CHECK(s.constraints.min_clearance == 0.0);
  CHECK(s.constraints.formation_tolerance == 0.5);
}

TEST_CASE("launch basis when the normal is along z", "[scenario]") {
  Launch l;
  l.normal = Vec3(0, 0, 2);
  l.radius = 3;
  const auto p = launch_positions(l, 4);
  CHECK((p[0] - Vec3(3, 0, 0)).norm() < 1e-14);   // e1 = x
  CHECK((p[1] - Vec3(0, 3, 0)).norm() < 1e-14);   // e2 = z cross x = y
}

TEST_CASE("to_toml round-trips", "[scenario]") {
  const Scenario s = parse_scenario(R"(
[swarm]
positions = [[0, 0, 0], [1.5, 0.1, -2], [0.1, 0.2, 0.3]]
mass = 2.5
[simulation]
outputs = [0.0, 0.5, 1.25, 3.0]
t_final = 3.0
fuel_metric = "delta_v"
launch_from_rest = true
[[obstacles]]
position = [5.0, 1.0, 0.0]
velocity = [-0.1, 0.0, 0.0]
[optimizer]
method = "paper-ga"
population = 7
[optimizer.bounds]
r = [4, 9]
C_h = [0.5, 1.5]
)");
  const std::string text = to_toml(s);
  CHECK(to_toml(parse_scenario(text)) == text);
  CHECK(s.optimizer.bounds.size() == 2);
  CHECK(s.optimizer.bounds[0].name == "C_h");  // canonical parameter order
  CHECK(s.constraints.min_separation == 1.0);  // twice the default radius
}

TEST_CASE("min_separation defaults to twice the craft radius", "[scenario]") {
  CHECK(parse_scenario("[swarm]\nradius = 0.8\n").constraints.min_separation == 1.6);
}

// Invalid scenarios: the shared list in tests/data/bad_inputs.json (test_bad_inputs.cpp).

TEST_CASE("a wrong type is a ScenarioTypeError", "[scenario]") {
  CHECK_THROWS_AS(parse_scenario("[potential]\nC_h = \"x\"\n"), ScenarioTypeError);
  CHECK_THROWS_AS(parse_scenario("[potential]\nC_h = -1e400\n"), ScenarioError);
}

TEST_CASE("parameters by name", "[scenario]") {
  Scenario s = Scenario::paper();
  set_parameter(s, "C_h", 0.25);
  set_parameter(s, "u_y", 0.5);
  CHECK(s.field.potential.C_h == 0.25);
  CHECK(get_parameter(s, "u_y") == 0.5);
  CHECK_THROWS_WITH(set_parameter(s, "zeta", 1.0), Catch::Contains("zeta"));
  CHECK_THROWS_WITH(set_parameter(s, "L_e", 0.0), Catch::Contains("L_e = 0"));
  CHECK_THROWS_WITH(set_parameter(s, "a", NAN), Catch::Contains("must be finite"));
}
