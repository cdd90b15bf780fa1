// Collisions model "lose" (docs/model.md#model-collisions): the keys, the constraint,
// losses against a 1-D quadrature, and no effect where nothing touches.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "swarmc/simulate/observables.hpp"
#include "swarmc/scenario/scenario.hpp"
#include "swarmc/simulate/simulate.hpp"

using namespace swarmc;

namespace {

// Two craft on the x axis at +-s0, drawn to a small sphere about the origin
// (no travel, weak repulsion): they meet head-on at the origin.
Scenario head_on(double s0) {
  Scenario s;
  s.explicit_positions = true;
  s.positions = {Vec3(s0, 0, 0), Vec3(-s0, 0, 0)};
  s.field.potential.a = s.field.potential.b = s.field.potential.c = 0.0;
  s.field.potential.r = 0.1;
  s.field.potential.C_r = 0.01;
  s.field.velocity = Vec3::Zero();
  s.field.obstacles.clear();
  s.simulation.t_final = 20.0;
  s.simulation.output_count = 41;
  s.collision_model = CollisionModel::Lose;
  return s;
}

// Velocity of the craft at +s on the axis (the other at -s): the exponential
// and hyperbolic terms of a sphere formation, and the repulsion at 2s.
double axis_velocity(const Potential& p, double s) {
  const double d = s - p.r;
  return 2.0 * p.mu * p.C_e / p.L_e * d * std::exp(-d * d / p.L_e) - p.C_h * d / std::sqrt(d * d + 1.0) +
         p.C_r / p.L_r * std::exp(-2.0 * s / p.L_r);
}

// The contact time: the integral of ds / -v(s) from the contact (s = rho) to s0, by Simpson's rule.
double contact_time(const Potential& p, double rho, double s0) {
  const int n = 20000;
  const double h = (s0 - rho) / n;
  double sum = 0.0;
  for (int k = 0; k <= n; ++k) {
    const double w = (k == 0 || k == n) ? 1.0 : (k % 2 ? 4.0 : 2.0);
    sum += w / -axis_velocity(p, rho + k * h);
  }
  return sum * h / 3.0;
}

}  // namespace

TEST_CASE("collisions.model and constraints.max_lost round trip and are checked", "[scenario][loss]") {
  Scenario s = Scenario::paper();
  CHECK(s.collision_model == CollisionModel::None);
  CHECK(s.constraints.max_lost == 0);
  s.collision_model = CollisionModel::Lose;
  s.constraints.max_lost = 3;
  const std::string text = to_toml(s);
  CHECK(text.find("[collisions]\nmodel = \"lose\"\n") != std::string::npos);
  CHECK(text.find("max_lost = 3\n") != std::string::npos);
  const Scenario back = parse_scenario(text);
  CHECK(back.collision_model == CollisionModel::Lose);
  CHECK(back.constraints.max_lost == 3);
  CHECK(to_toml(back) == text);
  // The defaults are not written: older scenarios keep their text.
  const std::string paper = to_toml(Scenario::paper());
  CHECK(paper.find("collisions") == std::string::npos);
  CHECK(paper.find("max_lost") == std::string::npos);
  CHECK_THROWS_WITH(parse_scenario("[collisions]\nmodel = \"bounce\"\n"),
                    Catch::Contains("collisions.model = \"bounce\": expected \"none\" or \"lose\""));
  CHECK_THROWS_WITH(parse_scenario("[constraints]\nmax_lost = -1\n"),
                    Catch::Contains("constraints.max_lost = -1: must not be negative"));
}

TEST_CASE("each lost craft beyond max_lost adds one to the violation", "[observables][loss]") {
  Constraints c;
  Observables o;
  o.min_separation.value = 2.0;
  o.min_clearance.value = 1.0;
  CHECK(constraint_violation(c, o) == 0.0);
  o.craft_lost = 3;
  CHECK(constraint_violation(c, o) == 3.0);
  c.max_lost = 2;
  CHECK(constraint_violation(c, o) == 1.0);
  c.max_lost = 5;
  CHECK(constraint_violation(c, o) == 0.0);
}

TEST_CASE("craft aimed at each other are lost together at the contact time", "[simulate][loss]") {
  const Scenario s = head_on(3.0);
  SolverOptions o;
  o.rtol = 1e-11;
  o.atol = 1e-13;
  const SimulationResult r = simulate(s, o);
  REQUIRE(r.lost.size() == 2);
  const double expected = contact_time(s.field.potential, s.craft_radius, 3.0);
  for (std::size_t k = 0; k < 2; ++k) {
    CHECK(r.lost[k].craft == k);
    CHECK(r.lost[k].other == 1 - k);
    CHECK(r.lost[k].cause == LossCause::Craft);
    CHECK(r.lost[k].time == r.lost[0].time);
    // The contact is located as the root |x_01| = 2 rho: each craft at rho from the origin, to roundoff.
    CHECK(std::fabs(r.lost[k].position[0]) == Approx(s.craft_radius).epsilon(0).margin(1e-14));
  }
  // Measured 9.3e-13 s against the quadrature (the root on the step
  // interpolant at rtol = 1e-11 of a 2.5 s flight; Simpson's rule with 20,000
  // intervals is far closer): a few times that, so a root found a step late
  // or early fails. epsilon(0): Approx's default relative 1.2e-5 (3e-5 s
  // here) would otherwise stand beside the margin.
  CHECK(r.lost[0].time == Approx(expected).epsilon(0).margin(5e-12));
  CHECK(r.survivors == 0);
  CHECK(r.formation_error == 0.0);
  // The contact is at the bound 2 rho exactly; the two losses are the violation.
  CHECK(r.min_separation.value == Approx(1.0).epsilon(0).margin(1e-12));
  CHECK(r.min_separation.value >= 1.0);
  CHECK(r.violation == 2.0);
  // After the loss: positions where they were lost, fuel frozen, velocity 0.
  const std::size_t last = r.t.size() - 1;
  for (std::size_t i = 0; i < 2; ++i) {
    for (int a = 0; a < 3; ++a) CHECK(r.positions[last * 6 + 3 * i + a] == r.lost[i].position[a]);
    CHECK(r.work[last * 2 + i] == r.final_work[i]);
    CHECK(r.final_velocities[3 * i] == 0.0);
  }
  const std::vector<double> v = r.velocities();
  CHECK(v[last * 6] == 0.0);
  CHECK(v[0] < 0.0);  // flying inwards at launch
  Scenario allowed = s;
  allowed.constraints.max_lost = 2;
  CHECK(simulate(allowed, o).feasible);
}

TEST_CASE("under \"lose\" a run without contacts gives the same bits as under \"none\"", "[simulate][loss]") {
  Scenario s = Scenario::paper();
  const SimulationResult none = simulate(s);
  s.collision_model = CollisionModel::Lose;
  const SimulationResult lose = simulate(s);
  CHECK(lose.lost.empty());
  CHECK(lose.survivors == 20);
  CHECK(lose.total_fuel == none.total_fuel);
  CHECK(lose.stats.steps == none.stats.steps);
  CHECK(lose.min_separation.value == none.min_separation.value);
  CHECK(lose.min_clearance.value == none.min_clearance.value);
  CHECK(lose.formation_error == none.formation_error);
  CHECK(lose.positions == none.positions);
}

TEST_CASE("craft launched in contact are lost at t = 0; launched inside, refused", "[simulate][loss]") {
  // Craft 2 touches the obstacle at launch: |x| = R + rho = 0.75 exactly, a clearance of 0.
  Scenario s = head_on(3.0);
  s.positions.push_back(Vec3(0.0, 5.0, 0.0));
  s.field.obstacles.push_back({Vec3(0.0, 5.75, 0.0), Vec3::Zero(), 1.0, 1.0, 0.25});
  const SimulationResult r = simulate(s);
  REQUIRE(r.lost.size() >= 1);
  CHECK(r.lost[0].craft == 2);
  CHECK(r.lost[0].time == 0.0);
  CHECK(r.lost[0].cause == LossCause::Obstacle);
  CHECK(r.lost[0].other == 0);
  CHECK(r.min_clearance.value == 0.0);  // the true clearance at the touch
  // 0.25 m closer the radii overlap (clearance -0.25 m): the scenario is
  // refused by validation (as every face validates), under either collisions
  // model, rather than reported with a clearance of 0 that max_lost = 1 would accept.
  s.field.obstacles[0].position = Vec3(0.0, 5.5, 0.0);
  s.constraints.max_lost = 1;
  const std::string why = "obstacles[0].position = [0.0, 5.5, 0.0]: craft 2 starts inside the obstacle "
                          "(clearance -0.25 m at t = 0)";
  CHECK_THROWS_WITH(s.validate(), why);
  s.collision_model = CollisionModel::None;
  CHECK_THROWS_WITH(s.validate(), why);
  CHECK_THROWS_WITH(parse_scenario(to_toml(s)), why);
}
