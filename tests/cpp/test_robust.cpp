// Robust optimisation (docs/model.md#model-uncertainty): the candidate's statistics and
// violation rule on synthetic samples, the budget in simulations, determinism
// at any thread count, and the validation against sample_scenario + simulate.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <numeric>

#include "swarmc/analysis/evaluate.hpp"
#include "swarmc/optimize/driver.hpp"
#include "swarmc/optimize/registry.hpp"
#include "swarmc/io/report.hpp"
#include "swarmc/analysis/robust.hpp"
#include "swarmc/scenario/uncertainty.hpp"
#include "wilson_table.hpp"

using namespace swarmc;

namespace {

// Five craft for 8 s at loose tolerances, no obstacles: the launch dispersion
// (0.3 m) spreads the final formation error about its 0.2 m tolerance, so
// some samples violate it (the initial set's among them).
constexpr const char* kTiny = R"(
[swarm]
count = 5
[simulation]
t_final = 8.0
rtol = 1e-6
atol = 1e-8
outputs = 2
[constraints]
formation_tolerance = 0.2
[uncertainty]
launch_position = 0.3
obstacle_position = 0.5
obstacle_velocity = 0.05
[optimizer]
method = "ga"
seed = 3
max_evaluations = 120
population = 4
[optimizer.bounds]
C_h = [0.1, 3.0]
r = [5.0, 15.0]
[optimizer.robust]
samples = 5
chance = 0.2
validation_samples = 12
)";

Evaluation sample(double fuel, double violation, const Constraints& c) {
  Evaluation e;
  e.failed = false;
  e.fitness = fuel;
  e.violation = violation;
  e.observables.min_separation.value = 10.0;
  e.observables.min_clearance.value = 10.0;
  // The violation put on the formation error alone, so that the rules see it.
  e.observables.formation_error = c.formation_tolerance + violation;
  return e;
}

std::vector<GenerationRecord> run_history(const Scenario& s, int threads) {
  const Problem problem(s);
  auto opt = make_optimizer(problem.space(), s.optimizer);
  run(*opt, problem, {}, threads);
  return opt->history();
}

}  // namespace

TEST_CASE("a robust candidate's fitness is its objective and its violation the chance rule", "[robust]") {
  const Constraints c;
  // Fuels 1..10; samples 8 and 9 violate by 0.4 and 0.2.
  std::vector<Evaluation> samples;
  for (int k = 1; k <= 10; ++k) samples.push_back(sample(k, k == 8 ? 0.4 : k == 9 ? 0.2 : 0.0, c));
  RobustSettings r;
  r.chance = 0.2;  // p = 0.2: feasible, exactly at the chance
  Evaluation e = robust_evaluation(samples, r, c);
  REQUIRE_FALSE(e.failed);
  CHECK(e.fitness == 5.5);
  CHECK(e.violation == 0.0);
  REQUIRE(e.statistics);
  CHECK(e.statistics->violating == 2);
  CHECK(e.statistics->by_constraint[2] == 2);  // formation_tolerance, the third rule
  CHECK(e.statistics->by_constraint[0] == 0);
  CHECK(e.observables.formation_error == Approx(c.formation_tolerance + 0.4));  // the worst sample's
  r.chance = 0.1;  // p - chance + mean sample violation = 0.1 + 0.6 / 10
  CHECK(robust_evaluation(samples, r, c).violation == Approx(0.1 + 0.06).epsilon(1e-14));
  r.objective = RobustObjective::Quantile;  // alpha 0.9: position 8.1 of 0..9, between 9 and 10
  CHECK(robust_evaluation(samples, r, c).fitness == Approx(9.1).epsilon(1e-14));
  r.objective = RobustObjective::Cvar;  // the worst tenth: 10
  CHECK(robust_evaluation(samples, r, c).fitness == Approx(10.0).epsilon(1e-14));
}

TEST_CASE("a failed sample violates; a candidate whose samples all fail fails", "[robust]") {
  const Constraints c;
  std::vector<Evaluation> samples = {sample(2.0, 0.0, c), sample(4.0, 0.0, c), Evaluation{}};
  samples[2].error = "too many steps";
  RobustSettings r;
  r.chance = 0.0;
  const Evaluation e = robust_evaluation(samples, r, c);
  REQUIRE_FALSE(e.failed);
  CHECK(e.fitness == 3.0);                         // the fuel of the samples that ran
  CHECK(e.violation == Approx(1.0 / 3.0));         // p = 1/3, the failed sample adds no violation value
  CHECK(e.statistics->failed == 1);
  CHECK(e.statistics->first_error == "too many steps");
  r.chance = 0.5;
  CHECK(robust_evaluation(samples, r, c).violation == 0.0);
  const Evaluation all_failed = robust_evaluation({Evaluation{}, Evaluation{}}, r, c);
  CHECK(all_failed.failed);
  CHECK(std::isinf(all_failed.violation));
}

TEST_CASE("the robust budget counts simulations: a candidate costs its samples", "[robust]") {
  const Scenario s = parse_scenario(kTiny);
  const Problem problem(s);
  auto opt = make_optimizer(problem.space(), s.optimizer);
  CHECK(opt->simulations_per_candidate() == 5);
  long asked = 0;
  while (!opt->done()) {
    const auto xs = opt->ask();
    asked += static_cast<long>(xs.size());
    std::vector<double> f(xs.size(), 1.0), v(xs.size(), 0.0);
    for (std::size_t k = 0; k < xs.size(); ++k) f[k] = xs[k][0] + xs[k][1];
    opt->tell(f, v);
    CHECK(opt->evaluations() == 5 * asked);
    CHECK(opt->history().back().evaluations == opt->evaluations());
  }
  CHECK(opt->evaluations() <= 120);
  CHECK(opt->evaluations() + 5 * 4 > 120);  // stopped because the next generation did not fit

  Scenario small = s;
  small.optimizer.max_evaluations = 19;  // one generation is 4 x 5 = 20
  CHECK_THROWS_WITH(make_optimizer(Problem(small).space(), small.optimizer),
                    Catch::Contains("max_evaluations = 19: smaller than one generation") &&
                        Catch::Contains("optimizer.robust.samples = 5"));
}

TEST_CASE("robust optimisation is deterministic at any thread count and honours chance", "[robust]") {
  const Scenario s = parse_scenario(kTiny);
  const std::vector<GenerationRecord> a = run_history(s, 1), b = run_history(s, 2), again = run_history(s, 2);
  REQUIRE(a.size() == b.size());
  REQUIRE(a.size() == again.size());
  for (std::size_t g = 0; g < a.size(); ++g) {
    CHECK(a[g].best == b[g].best);
    CHECK(a[g].best_x == b[g].best_x);
    CHECK(a[g].best_violation == b[g].best_violation);
    CHECK(a[g].evaluations == b[g].evaluations);
    CHECK(b[g].best_x == again[g].best_x);
  }
  const Problem problem(s);
  const Evaluation best = problem.evaluate(a.back().best_x);
  REQUIRE(best.statistics);
  CHECK(best.fitness == a.back().best);
  // The incumbent is feasible on this scenario, so its training p must be within chance.
  REQUIRE(a.back().best_violation == 0.0);
  CHECK(static_cast<double>(best.statistics->violating) / 5.0 <= 0.2);
  // And the initial set is not: the optimiser had something to avoid.
  CHECK(problem.evaluate(problem.space().initial).statistics->violating > 0);
}

TEST_CASE("the validation statistics are those of sample_scenario + simulate on the validation seed", "[robust]") {
  const Scenario s = parse_scenario(kTiny);
  const Problem problem(s);
  const std::vector<double> x = {1.7, 8.0};
  const std::optional<SampleStatistics> v = validate_optimum(problem, x, 2);
  REQUIRE(v);
  REQUIRE(v->samples == 12);
  const std::int64_t seed = validation_seed(s.uncertainty->seed);
  std::vector<double> fuel;
  long violating = 0;
  for (std::int64_t k = 0; k < 12; ++k) {
    const SimulationResult r = simulate(sample_scenario(problem.scenario_at(x), k, seed), problem.options());
    fuel.push_back(r.total_fuel);
    violating += r.violation > 0.0;
  }
  CHECK(v->fuel == fuel);  // bit for bit
  CHECK(v->mean == Approx(std::accumulate(fuel.begin(), fuel.end(), 0.0) / 12.0).epsilon(1e-14));
  std::vector<double> sorted = fuel;
  std::sort(sorted.begin(), sorted.end());
  const double h = 11 * 0.9;  // numpy's linear quantile at 0.9 of 12 values
  CHECK(v->quantile == Approx(sorted[9] + (h - 9) * (sorted[10] - sorted[9])).epsilon(1e-14));
  CHECK(v->violating == violating);
  CHECK(v->p_violation.p == static_cast<double>(violating) / 12.0);
  const WilsonBounds& w = kWilsonOf12[static_cast<std::size_t>(violating)];  // scipy's interval
  CHECK(v->p_violation.lower == Approx(w.lower).epsilon(1e-13).margin(1e-16));
  CHECK(v->p_violation.upper == Approx(w.upper).epsilon(1e-13));
  // The validation ensemble is not the training one.
  CHECK(v->fuel[0] != problem.evaluate(x).statistics->fuel[0]);
  // Validation happens only for a robust problem with validation samples.
  Scenario none = s;
  none.optimizer.robust->validation_samples = 0;
  CHECK_FALSE(validate_optimum(Problem(none), x));
}

TEST_CASE("the robust record holds the settings, the training and the validation statistics", "[robust]") {
  Scenario s = parse_scenario(kTiny);
  s.optimizer.max_evaluations = 40;
  const Problem problem(s);
  auto opt = make_optimizer(problem.space(), s.optimizer);
  run(*opt, problem);
  const nlohmann::ordered_json j = optimize_json(*opt, problem, evaluate_report(*opt, problem, "", 1.0));
  CHECK(j["nfev"] == 40);
  CHECK(j["robust"]["objective"] == "mean");
  CHECK(j["robust"]["training"]["samples"] == 5);
  CHECK(j["robust"]["training"]["mean"].get<double>() == j["fun"].get<double>());
  CHECK(j["validation"]["samples"] == 12);
  CHECK(j["validation"]["seed"] == validation_seed(1));
  CHECK(j["validation"]["p_violation_interval"].size() == 2);
  Scenario nominal = s;
  nominal.optimizer.robust.reset();
  const Problem p2(nominal);
  auto opt2 = make_optimizer(p2.space(), nominal.optimizer);
  run(*opt2, p2);
  const nlohmann::ordered_json n = optimize_json(*opt2, p2, evaluate_report(*opt2, p2, "", 1.0));
  CHECK(n["robust"].is_null());
  CHECK(n["validation"].is_null());
}
