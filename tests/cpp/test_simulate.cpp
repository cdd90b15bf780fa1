#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "swarmc/scenario/scenario.hpp"
#include "swarmc/simulate/simulate.hpp"

using namespace swarmc;

namespace {

Scenario small_paper(double t_final = 20.0) {
  Scenario s = Scenario::paper();
  s.simulation.t_final = t_final;
  s.simulation.output_count = 201;
  return s;
}

SolverOptions tolerances(double rtol, double atol, Integrator m = Integrator::Auto) {
  SolverOptions o;
  o.rtol = rtol;
  o.atol = atol;
  o.integrator = m;
  return o;
}

// docs/model.md#model-observables's formation error, written out apart from the engine:
// with y = x - c(t_f), the distance to the ring sqrt((k.y)^2 + (|yn| - r)^2)
// (k the unit axis, yn = y - (k.y) k), or to the sphere | |y| - r | when
// k = 0; the largest over the craft.
double formation_error_at(const Scenario& s, const double* x, double t) {
  const Potential& p = s.field.potential;
  const Vec3 k(p.a, p.b, p.c), centre = s.field.center + s.field.velocity * t;
  double largest = 0.0;
  for (std::size_t i = 0; i < s.count(); ++i) {
    const Vec3 y = Vec3(x[3 * i], x[3 * i + 1], x[3 * i + 2]) - centre;
    double d = std::fabs(y.norm() - p.r);
    if (k.norm() > 0.0) {
      const Vec3 axis = k / k.norm();
      const double along = axis.dot(y);
      d = std::hypot(along, (y - along * axis).norm() - p.r);
    }
    largest = std::max(largest, d);
  }
  return largest;
}

}  // namespace

TEST_CASE("the formation error is the model's, recomputed from the final positions", "[simulate]") {
  // The paper's axis, a tilted one and the sphere, each short of formed (an error of centimetres to metres).
  for (const Vec3& k : {Vec3(1, 0, 0), Vec3(0.8, 0.3, -0.2), Vec3(0, 0, 0)}) {
    INFO("k = " << k.transpose());
    Scenario s = small_paper(12.0);
    s.field.potential.a = k.x();
    s.field.potential.b = k.y();
    s.field.potential.c = k.z();
    const SimulationResult r = simulate(s);
    REQUIRE(r.t.back() == 12.0);
    const double expected = formation_error_at(s, &r.positions[(r.t.size() - 1) * 3 * s.count()], 12.0);
    CHECK(expected > 1e-2);
    // The same quantities summed in another order: roundoff of 10 m distances.
    CHECK(r.formation_error == Approx(expected).epsilon(0).margin(1e-12));
  }
}

TEST_CASE("work equals m times the total variation of |v|^2/2", "[simulate][slow]") {
  Scenario s = small_paper(30.0);
  s.simulation.output_count = 30001;  // dense samples: |v|^2 is piecewise monotone between them
  s.mass = 1.7;
  const SimulationResult r = simulate(s, tolerances(1e-10, 1e-12));
  const std::size_t n = r.craft, T = r.t.size();
  const std::vector<double> velocities = r.velocities();
  for (std::size_t i = 0; i < n; ++i) {
    double tv = 0.0, previous = 0.0;
    for (std::size_t k = 0; k < T; ++k) {
      const double* v = &velocities[(k * n + i) * 3];
      const double e = 0.5 * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
      if (k > 0) tv += std::fabs(e - previous);
      previous = e;
    }
    INFO("craft " << i);
    CHECK(r.final_work[i] == Approx(s.mass * tv).epsilon(1e-6));
    CHECK(r.work[(T - 1) * n + i] == Approx(r.final_work[i]).epsilon(1e-12));
  }
}

TEST_CASE("total fuel converges as rtol tightens, and BDF agrees with Adams", "[simulate][slow]") {
  const Scenario s = small_paper();
  const double reference = simulate(s, tolerances(1e-12, 1e-14)).total_fuel;
  // The global error is C rtol with C of tens to hundreds here, and where in
  // that band a run lands depends on its step sequence (the work integrand's
  // kinks): so each error is held to its own bound, and the two ends apart.
  double first_error = 0.0, last_error = 0.0;
  for (double rtol : {1e-6, 1e-8, 1e-10}) {
    const double err = std::fabs(simulate(s, tolerances(rtol, rtol * 1e-2)).total_fuel - reference);
    INFO("rtol " << rtol << " error " << err);
    CHECK(err <= 1e3 * rtol * reference);
    if (rtol == 1e-6) first_error = err;
    last_error = err;
  }
  CHECK(last_error < 1e-2 * first_error);
  const SimulationResult bdf = simulate(s, tolerances(1e-10, 1e-12, Integrator::BDF));
  CHECK(bdf.total_fuel == Approx(reference).epsilon(1e-7));
  CHECK(bdf.stats.jac_evals > 0);
  SolverOptions spgmr = tolerances(1e-10, 1e-12, Integrator::BDF);
  spgmr.linear_solver = LinearSolver::SPGMR;
  const SimulationResult krylov = simulate(s, spgmr);
  CHECK(krylov.total_fuel == Approx(reference).epsilon(1e-7));
  CHECK(krylov.stats.jtimes_evals > 0);
}

TEST_CASE("a symmetric ring launch gives every craft the same fuel", "[simulate]") {
  // Launch circle centred on c_0 with k and u_c along its normal, no obstacles:
  // the craft are images of each other under rotation about the axis.
  Scenario s = Scenario::paper();
  s.field.obstacles.clear();
  s.launch.normal = Vec3(1, 1, 0).normalized();
  s.launch.center = Vec3(1, 2, 3);
  s.field.center = s.launch.center;
  s.field.velocity = 0.8 * s.launch.normal;
  s.field.potential.a = 1.3 * s.launch.normal.x();
  s.field.potential.b = 1.3 * s.launch.normal.y();
  s.field.potential.c = 0.0;
  s.positions = launch_positions(s.launch, 12);
  s.simulation.t_final = 30.0;
  const SimulationResult r = simulate(s, tolerances(1e-11, 1e-13));
  for (std::size_t i = 1; i < r.craft; ++i) {
    CHECK(r.final_work[i] == Approx(r.final_work[0]).epsilon(1e-8));
    CHECK(r.final_delta_v[i] == Approx(r.final_delta_v[0]).epsilon(1e-8));
  }
}

TEST_CASE("closest approaches between output samples are found", "[simulate]") {
  // A moving obstacle sweeps through two craft on the ring, pushes them
  // together and passes: both minima fall strictly inside (0, t_final), and
  // with only two outputs, between the samples.
  Scenario s = Scenario::paper();
  s.explicit_positions = true;
  s.positions = {Vec3(0, 10, 0), Vec3(0, 9.6, 2.9)};
  s.field.obstacles = {{Vec3(0, 10, -8), Vec3(1, 0, 0.5), 10, 2, 1.5}};
  s.simulation.t_final = 30.0;
  s.simulation.output_count = 2;
  const SimulationResult coarse = simulate(s, tolerances(1e-10, 1e-12));
  s.simulation.output_count = 60001;
  const SimulationResult dense = simulate(s, tolerances(1e-10, 1e-12));
  double sampled = INFINITY, sampled_clear = INFINITY;
  for (std::size_t k = 0; k < dense.t.size(); ++k) {
    const double* x = &dense.positions[k * 6];
    sampled = std::min(sampled, std::hypot(x[0] - x[3], x[1] - x[4], x[2] - x[5]));
    const Vec3 p = s.field.obstacles[0].position_at(dense.t[k]);
    for (int i = 0; i < 2; ++i)
      sampled_clear = std::min(sampled_clear,
                               (Vec3(x[3 * i], x[3 * i + 1], x[3 * i + 2]) - p).norm() - 1.5 - 0.5);
  }
  const double at_start = (s.positions[0] - s.positions[1]).norm();
  const double at_end = std::hypot(coarse.positions[6] - coarse.positions[9], coarse.positions[7] - coarse.positions[10],
                                   coarse.positions[8] - coarse.positions[11]);
  CHECK(coarse.min_separation.value < std::min(at_start, at_end) - 0.1);  // not at a sample
  // The located minimum is at most the densely sampled one, and close to it.
  CHECK(coarse.min_separation.value <= sampled + 1e-9);
  CHECK(coarse.min_separation.value == Approx(sampled).epsilon(1e-6));
  CHECK(coarse.min_separation.value == Approx(dense.min_separation.value).epsilon(1e-8));
  CHECK(coarse.min_clearance.value <= sampled_clear + 1e-9);
  CHECK(coarse.min_clearance.value == Approx(sampled_clear).epsilon(0).margin(1e-6));
  CHECK(coarse.min_separation.time > 0.0);
  CHECK(coarse.min_separation.time < 30.0);
}

TEST_CASE("one craft without obstacles has nothing to measure", "[simulate]") {
  Scenario s = Scenario::paper();
  s.field.obstacles.clear();
  s.explicit_positions = true;
  s.positions = {Vec3(0, 4, 0)};
  s.simulation.t_final = 10.0;
  const SimulationResult r = simulate(s);
  CHECK(std::isinf(r.min_separation.value));
  CHECK(std::isinf(r.min_clearance.value));
  CHECK(r.violation == std::max(0.0, r.formation_error - 0.5));
}

TEST_CASE("launch from rest charges m |v(0)|^2 / 2", "[simulate]") {
  Scenario s = small_paper(5.0);
  const SimulationResult a = simulate(s);
  s.simulation.launch_from_rest = true;
  const SimulationResult b = simulate(s);
  const std::vector<double> velocities = a.velocities();
  for (std::size_t i = 0; i < a.craft; ++i) {
    const double* v = &velocities[i * 3];  // the sample at t = 0
    const double speed2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    CHECK(b.final_work[i] - a.final_work[i] == Approx(0.5 * s.mass * speed2).epsilon(1e-12));
    CHECK(b.final_delta_v[i] - a.final_delta_v[i] == Approx(std::sqrt(speed2)).epsilon(1e-12));
    CHECK(b.work[i] == Approx(0.5 * s.mass * speed2).epsilon(1e-12));
  }
}

TEST_CASE("the delta_v metric is m times the total delta-v", "[simulate]") {
  Scenario s = small_paper(5.0);
  s.simulation.fuel_metric = FuelMetric::DeltaV;
  s.mass = 3.0;
  const SimulationResult r = simulate(s);
  CHECK(r.total_fuel == Approx(3.0 * r.total_delta_v).epsilon(1e-15));
}

TEST_CASE("a run past its step budget is a SimulationError", "[simulate]") {
  SolverOptions o;
  o.max_steps = 10;
  CHECK_THROWS_AS(simulate(small_paper(), o), SimulationError);
  o.max_steps = 0;
  CHECK_THROWS_AS(simulate(small_paper(), o), std::invalid_argument);
}

TEST_CASE("each choice's names parse back to it, and unknown names list the choices", "[simulate]") {
  for (const std::string& name : integrator_names()) CHECK(to_string(parse_integrator(name)) == name);
  for (const std::string& name : linear_solver_names()) CHECK(to_string(parse_linear_solver(name)) == name);
  for (const std::string& name : pair_search_names()) CHECK(to_string(parse_pair_search(name)) == name);
  CHECK(parse_integrator("bdf") == Integrator::BDF);
  CHECK(parse_linear_solver("spgmr") == LinearSolver::SPGMR);
  CHECK(parse_pair_search("all-pairs") == PairSearch::AllPairs);
  CHECK_THROWS_WITH(parse_integrator("rk4"), "integrator = \"rk4\": expected \"auto\", \"bdf\" or \"adams\"");
  CHECK_THROWS_WITH(parse_linear_solver("lu"), "linear_solver = \"lu\": expected \"auto\", \"dense\" or \"spgmr\"");
  CHECK_THROWS_WITH(parse_pair_search("near"), "pair_search = \"near\": expected \"auto\", \"all-pairs\" or \"cells\"");
}

TEST_CASE("invalid solver options name the key and the value", "[simulate]") {
  const Scenario s = small_paper();
  SolverOptions o;
  CHECK_NOTHROW(validate(o, s));
  o.rtol = -1.0;
  CHECK_THROWS_WITH(validate(o, s), "rtol = -1.0: must be in (0, 1)");
  o = SolverOptions{};
  o.atol = 0.0;
  CHECK_THROWS_WITH(simulate(s, o), "atol = 0.0: must be positive");
  o = SolverOptions{};
  o.pair_tolerance = -0.5;
  CHECK_THROWS_WITH(validate(o, s), "pair_tolerance = -0.5: must be positive");
  o = SolverOptions{};
  o.max_steps = 0;
  CHECK_THROWS_WITH(validate(o, s), "max_steps = 0: must be at least 1");
}

TEST_CASE("the settings resolve Auto by the craft count", "[simulate]") {
  Scenario s = small_paper();
  SolverOptions o;
  RunSettings r = resolve(o, s);
  CHECK(r.integrator == Integrator::Adams);
  CHECK(r.pair_search == PairSearch::AllPairs);
  CHECK(r.rtol == s.simulation.rtol);
  CHECK(r.pair_tolerance == 1e-3 * s.simulation.atol);
  CHECK(r.max_steps == kDefaultMaxSteps);
  o.integrator = Integrator::BDF;
  CHECK(resolve(o, s).linear_solver == LinearSolver::Dense);
  s.positions = launch_positions(s.launch, kCellListCraft);
  r = resolve(o, s);
  CHECK(r.linear_solver == LinearSolver::Dense);
  CHECK(r.pair_search == PairSearch::Cells);
  s.positions = launch_positions(s.launch, 101);
  CHECK(resolve(o, s).linear_solver == LinearSolver::SPGMR);
}

TEST_CASE("each constraint adds how far its observable is past its bound", "[simulate]") {
  Constraints c;
  c.min_separation = 1.0;
  c.min_clearance = 0.25;
  c.formation_tolerance = 0.5;
  Observables o;
  o.min_separation.value = 2.0;
  o.min_clearance.value = 1.0;
  o.formation_error = 0.1;
  CHECK(constraint_violation(c, o) == 0.0);
  o.min_separation.value = 0.75;
  o.min_clearance.value = -0.25;
  o.formation_error = 0.625;
  CHECK(constraint_violation(c, o) == 0.25 + 0.5 + 0.125);
  std::vector<std::string> names;
  for (const ConstraintRule& rule : constraint_rules()) names.push_back(rule.name);
  CHECK(names ==
        std::vector<std::string>{"min_separation", "min_clearance", "formation_tolerance", "max_craft_delta_v",
                                 "max_lost"});
  // A budget that is not set never adds; once set, it adds what the hungriest craft spent beyond it.
  o.max_craft_delta_v = 1.5;
  CHECK(constraint_violation(c, o) == 0.25 + 0.5 + 0.125);
  c.max_craft_delta_v = 1.0;
  CHECK(constraint_violation(c, o) == 0.25 + 0.5 + 0.125 + 0.5);
}
