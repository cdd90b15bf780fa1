#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "swarmc/scenario.hpp"
#include "test_scenario_error_of.hpp"

using namespace swarmc;

TEST_CASE("the packaged paper scenario is MODEL.md section 4", "[scenario]") {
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

TEST_CASE("invalid scenarios name the key and the value", "[scenario]") {
  struct Case {
    const char* text;
    const char* expected;
  };
  const Case cases[] = {
      {"[swarm]\nmass = -1.0\n", "swarm.mass = -1"},
      {"[swarm]\nmass = 0\n", "swarm.mass = 0"},
      {"[potential]\nL_e = 0.0\n", "potential.L_e = 0"},
      {"[potential]\nL_r = -2.0\n", "potential.L_r = -2"},
      {"[[obstacles]]\nposition = [1.0, 2.0, 3.0]\nL = 0.0\n", "obstacles[0].L = 0"},
      {"[simulation]\nt_final = 0.0\n", "simulation.t_final = 0"},
      {"[simulation]\nrtol = -1e-6\n", "simulation.rtol = -1e-06"},
      {"[simulation]\natol = 0.0\n", "simulation.atol = 0"},
      {"[potential]\nC_h = nan\n", "potential.C_h = nan"},
      {"[potential]\nC_e = inf\n", "potential.C_e = inf"},
      {"[potential]\nfoo = 1.0\n", "potential.foo = 1.0: unknown key"},
      {"[nonsense]\n", "nonsense = {}: unknown key"},
      {"[potential]\nC_h = \"big\"\n", "potential.C_h = \"big\": expected a number"},
      {"[swarm]\ncount = 2.5\n", "swarm.count = 2.5: expected an integer"},
      {"[swarm]\npositions = [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]\n", "swarm.positions[1] = [0.0, 0.0, 0.0]"},
      {"[swarm]\ncount = 3\n[swarm.launch]\nradius = 0.0\n", "swarm.launch.radius = 0"},
      {"[swarm]\npositions = [[1.0, 2.0, 3.0]]\n[[obstacles]]\nposition = [1.0, 2.0, 3.0]\n",
       "obstacles[0].position = [1.0, 2.0, 3.0]"},
      {"[optimizer.bounds]\nr = [5.0, 1.0]\n", "optimizer.bounds.r = [5.0, 1.0]: empty"},
      {"[optimizer.bounds]\nzeta = [0.0, 1.0]\n", "optimizer.bounds.zeta"},
      {"[swarm]\npositions = [[1.0, 2.0]]\n", "swarm.positions[0] = [1.0, 2.0]"},
      {"[swarm]\npositions = [1.0, 2.0, 3.0]\n", "swarm.positions[0] = 1.0"},
      {"[motion]\nvelocity = [1.0, 0.0]\n", "motion.velocity = [1.0, 0.0]"},
      {"[simulation]\noutputs = [0.0, 2.0, 1.0]\n", "simulation.outputs[2] = 1.0"},
      {"[simulation]\noutputs = [0.0, 61.0]\n", "simulation.outputs[1] = 61"},
      {"[simulation]\noutputs = [-1.0, 1.0]\n", "simulation.outputs[0] = -1"},
      {"[simulation]\noutputs = 1\n", "simulation.outputs = 1"},
      {"[simulation]\nfuel_metric = \"joules\"\n", "simulation.fuel_metric = \"joules\""},
      {"[optimizer]\nmethod = \"annealing\"\n", "optimizer.method = \"annealing\""},
      {"[swarm]\ncount = 0\n", "swarm.count = 0"},
      {"[swarm]\ncount = 4\npositions = [[0.0, 0.0, 1.0]]\n", "swarm.positions"},
      {"[swarm]\nmass = true\n", "swarm.mass = true: expected a number"},
      {"[swarm]\nmass = 1.0\nmass = 2.0\n", "test.toml:3"},
      {"[swarm\n", "test.toml:1"},
      {"[swarm.launch]\nnormal = [0.0, 0.0, 0.0]\n", "swarm.launch.normal = [0.0, 0.0, 0.0]"},
  };
  for (const Case& c : cases) {
    INFO(c.text);
    const std::string err = error_of(c.text);
    REQUIRE(!err.empty());
    CHECK_THAT(err, Catch::Contains(c.expected));
  }
}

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
