// Samples of [uncertainty] (their dispersion, determinism and redraws), the
// ensemble statistics, and batches of samples.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "swarmc/analysis/ensemble.hpp"
#include "swarmc/analysis/evaluate.hpp"
#include "swarmc/base/statistics.hpp"
#include "swarmc/scenario/uncertainty.hpp"
#include "test_scenario_error_of.hpp"
#include "wilson_table.hpp"

using namespace swarmc;

namespace {

Scenario dispersed_paper() {
  Scenario s = Scenario::paper();
  s.uncertainty = Uncertainty{64, 1, 0.02, 0.5, 0.02};
  return s;
}

// A small, quick scenario: four craft passing one moving obstacle.
Scenario small_dispersed() {
  Scenario s = parse_scenario(R"(
[swarm]
count = 4
[[obstacles]]
position = [8.0, 0.5, 0.0]
velocity = [-0.1, 0.0, 0.0]
[simulation]
t_final = 10.0
outputs = 11
[uncertainty]
samples = 6
seed = 3
launch_position = 0.05
obstacle_position = 0.5
obstacle_velocity = 0.02
)");
  return s;
}

struct Moments {
  double mean, sd;
};
Moments moments_of(const std::vector<double>& v) { return {mean(v), standard_deviation(v)}; }

// Mean within 5 standard errors (sigma / sqrt(N)) of 0, and the sample
// standard deviation within 5 of its standard errors (about sigma / sqrt(2N)
// for normal data) of sigma: a false failure has odds below 1e-6 per check.
void check_dispersion(const std::vector<double>& offsets, double sigma) {
  const double n = static_cast<double>(offsets.size());
  const Moments m = moments_of(offsets);
  INFO("N = " << n << " sigma = " << sigma << " mean = " << m.mean << " sd = " << m.sd);
  CHECK(std::abs(m.mean) < 5.0 * sigma / std::sqrt(n));
  CHECK(std::abs(m.sd - sigma) < 5.0 * sigma / std::sqrt(2.0 * n));
}

// The conditional-value-at-risk identity of Rockafellar and Uryasev on the
// empirical distribution: VaR + E[(X - VaR)+] / (1 - alpha), VaR the smallest
// value whose empirical distribution function reaches alpha.
double rockafellar_uryasev(std::vector<double> v, double alpha) {
  std::sort(v.begin(), v.end());
  const double n = static_cast<double>(v.size());
  std::size_t k = 0;
  while (static_cast<double>(k + 1) / n < alpha) ++k;
  const double var = v[k];
  double excess = 0;
  for (double x : v) excess += std::max(0.0, x - var);
  return var + excess / n / (1.0 - alpha);
}

}  // namespace

TEST_CASE("the offsets of 1,000 samples have the requested means and standard deviations", "[uncertainty]") {
  const Scenario s = dispersed_paper();
  std::vector<double> launch, obstacle_position, obstacle_velocity, launch_x, launch_y;
  for (std::int64_t i = 0; i < 1000; ++i) {
    const Scenario d = sample_scenario(s, i);
    REQUIRE(d.positions.size() == s.positions.size());
    for (std::size_t c = 0; c < d.positions.size(); ++c) {
      const Vec3 offset = d.positions[c] - s.positions[c];
      for (int a = 0; a < 3; ++a) launch.push_back(offset[a]);
      launch_x.push_back(offset.x());
      launch_y.push_back(offset.y());
    }
    for (std::size_t m = 0; m < d.field.obstacles.size(); ++m)
      for (int a = 0; a < 3; ++a) {
        obstacle_position.push_back(d.field.obstacles[m].position[a] - s.field.obstacles[m].position[a]);
        obstacle_velocity.push_back(d.field.obstacles[m].velocity[a] - s.field.obstacles[m].velocity[a]);
      }
  }
  check_dispersion(launch, 0.02);
  check_dispersion(obstacle_position, 0.5);
  check_dispersion(obstacle_velocity, 0.02);
  // The axes are independent: their correlation within 5 standard errors (1 / sqrt(N)) of 0.
  const Moments x = moments_of(launch_x), y = moments_of(launch_y);
  double covariance = 0;
  for (std::size_t k = 0; k < launch_x.size(); ++k) covariance += (launch_x[k] - x.mean) * (launch_y[k] - y.mean);
  covariance /= static_cast<double>(launch_x.size() - 1);
  CHECK(std::abs(covariance / (x.sd * y.sd)) < 5.0 / std::sqrt(static_cast<double>(launch_x.size())));
}

TEST_CASE("a sample is a deterministic scenario and a pure function of (seed, index)", "[uncertainty]") {
  const Scenario s = dispersed_paper();
  std::vector<std::string> in_order;
  for (std::int64_t i = 0; i < 40; ++i) in_order.push_back(to_toml(sample_scenario(s, i)));
  std::vector<std::int64_t> shuffled(40);
  std::iota(shuffled.begin(), shuffled.end(), 0);
  std::shuffle(shuffled.begin(), shuffled.end(), std::mt19937(5));
  for (std::int64_t i : shuffled) CHECK(to_toml(sample_scenario(s, i)) == in_order[static_cast<std::size_t>(i)]);

  const Scenario d = sample_scenario(s, 7);
  CHECK_FALSE(d.uncertainty);
  CHECK(d.explicit_positions);
  CHECK(to_toml(parse_scenario(to_toml(d))) == to_toml(d));  // it exports as an ordinary scenario file
  CHECK(to_toml(d).find("[uncertainty]") == std::string::npos);
  CHECK(in_order[7] != in_order[8]);

  // The seed argument stands for the table's seed.
  Scenario reseeded = s;
  reseeded.uncertainty->seed = 99;
  CHECK(to_toml(sample_scenario(s, 7, 99)) == to_toml(sample_scenario(reseeded, 7)));
  CHECK(to_toml(sample_scenario(s, 7, 99)) != in_order[7]);
  // The validation seed is another stream.
  CHECK(validation_seed(1) >= 0);
  CHECK(validation_seed(1) != 1);
  CHECK(validation_seed(1) != validation_seed(2));
}

TEST_CASE("zero sigmas give the nominal scenario", "[uncertainty]") {
  Scenario s = Scenario::paper();
  s.uncertainty = Uncertainty{};
  const Scenario d = sample_scenario(s, 3);
  CHECK(d.positions == s.positions);
  REQUIRE(d.field.obstacles.size() == s.field.obstacles.size());
  for (std::size_t m = 0; m < d.field.obstacles.size(); ++m) {
    CHECK(d.field.obstacles[m].position == s.field.obstacles[m].position);
    CHECK(d.field.obstacles[m].velocity == s.field.obstacles[m].velocity);
  }
}

TEST_CASE("an invalid draw is redrawn, so that every sample is valid", "[uncertainty]") {
  // Craft 1 (radius 0.5) starts 2 m from an obstacle of radius 1 and moves by
  // 0.5 m per axis: a first draw makes the two overlap in roughly one sample
  // of ten, so 300 samples without an overlap prove the redraw.
  Scenario s = parse_scenario(R"(
[swarm]
positions = [[0.0, 0.0, 0.0], [3.0, 0.0, 0.0]]
[[obstacles]]
position = [5.0, 0.0, 0.0]
radius = 1.0
[uncertainty]
launch_position = 0.5
)");
  std::int64_t near = 0;
  for (std::int64_t i = 0; i < 300; ++i) {
    const Scenario d = sample_scenario(s, i);
    INFO("sample " << i);
    const double distance = (d.positions[1] - d.field.obstacles[0].position).norm();
    CHECK(distance >= 1.5);
    near += distance < 1.7;
    CHECK(invalid_draw(d).empty());
  }
  CHECK(near > 0);  // draws close to the obstacle were kept: only the overlapping ones were redrawn
  // A scenario that starts so is refused before any draw, naming the craft and the obstacle.
  s.positions[1] = Vec3(4.0, 0.0, 0.0);
  CHECK_THROWS_WITH(sample_scenario(s, 3), Catch::StartsWith("obstacles[0].position = [5.0, 0.0, 0.0]: craft 1 "
                                                             "starts inside the obstacle (clearance -0.5 m at t = 0)"));
  CHECK_THROWS_AS(sample_scenario(Scenario::paper(), 0), ScenarioError);
}

TEST_CASE("the [uncertainty] table is optional and validated", "[uncertainty][scenario]") {
  CHECK_FALSE(parse_scenario("").uncertainty);
  const Scenario empty_table = parse_scenario("[uncertainty]\n");
  REQUIRE(empty_table.uncertainty);
  CHECK(empty_table.uncertainty->samples == 64);
  CHECK(empty_table.uncertainty->seed == 1);
  CHECK(to_toml(parse_scenario(to_toml(empty_table))) == to_toml(empty_table));
  CHECK_THAT(error_of("[uncertainty]\nlaunch_position = -1.0\n"),
             Catch::StartsWith("uncertainty.launch_position = -1.0: must not be negative"));
  CHECK_THAT(error_of("[uncertainty]\nsamples = 0\n"), Catch::StartsWith("uncertainty.samples = 0: must be at least 1"));
  CHECK_THAT(error_of("[uncertainty]\nsigma = 1.0\n"), Catch::Contains("uncertainty.sigma = 1.0: unknown key"));
}

TEST_CASE("mean, standard deviation and quantiles of small cases", "[statistics]") {
  CHECK(mean({1.0, 2.0, 6.0}) == 3.0);
  CHECK(standard_deviation({2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0}) == Approx(std::sqrt(32.0 / 7.0)).epsilon(1e-15));
  CHECK(standard_deviation({4.0}) == 0.0);
  // numpy.quantile([3, 1, 4, 1, 5], q): order statistics 1 1 3 4 5 at (n - 1) q.
  const std::vector<double> v = {3.0, 1.0, 4.0, 1.0, 5.0};
  CHECK(quantile(v, 0.0) == 1.0);
  CHECK(quantile(v, 0.5) == 3.0);
  CHECK(quantile(v, 0.3) == Approx(1.4).epsilon(1e-15));
  CHECK(quantile(v, 0.9) == Approx(4.6).epsilon(1e-15));
  CHECK(quantile(v, 1.0) == 5.0);
  CHECK_THROWS_AS(quantile(v, 1.5), std::invalid_argument);
  // Non-finite values (failed samples) are left out.
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  CHECK(mean({1.0, nan, inf, 3.0}) == 2.0);
  CHECK(quantile({1.0, nan, 3.0}, 0.5) == 2.0);
  CHECK(std::isnan(mean({nan})));
}

TEST_CASE("CVaR is the mean of the worst tail, its boundary weighted fractionally", "[statistics]") {
  std::vector<double> ten(10);
  std::iota(ten.begin(), ten.end(), 1.0);
  CHECK(cvar(ten, 0.0) == 5.5);
  CHECK(cvar(ten, 0.9) == 10.0);  // (1 - alpha) n = 1: the worst value
  CHECK(cvar(ten, 0.8) == 9.5);
  CHECK(cvar(ten, 0.75) == Approx(23.0 / 2.5).epsilon(1e-15));  // (10 + 9 + 0.5 * 8) / 2.5
  CHECK(cvar(ten, 0.99) == 10.0);
  CHECK_THROWS_AS(cvar(ten, 1.0), std::invalid_argument);
  std::mt19937_64 rng(11);
  std::lognormal_distribution<double> fuel(2.0, 0.4);
  for (std::size_t n : {1, 7, 64, 101})
    for (double alpha : {0.0, 0.1, 0.5, 0.9, 0.95, 0.97}) {
      std::vector<double> values(n);
      for (double& x : values) x = fuel(rng);
      INFO("n = " << n << " alpha = " << alpha);
      CHECK(cvar(values, alpha) == Approx(rockafellar_uryasev(values, alpha)).epsilon(1e-12));
    }
}

TEST_CASE("the Wilson interval of hand-computed cases", "[statistics]") {
  // 3 of 10: Newcombe (1998), Table I's Wilson interval 0.1078 to 0.6032.
  const Proportion three = wilson_interval(3, 10);
  CHECK(three.p == 0.3);
  CHECK(three.lower == Approx(0.10779126740630099).epsilon(1e-12));
  CHECK(three.upper == Approx(0.6032218525388546).epsilon(1e-12));
  // k = 0: the interval is [0, z^2 / (n + z^2)]; k = n mirrors it.
  const double z2 = 1.959963984540054 * 1.959963984540054;
  const Proportion none = wilson_interval(0, 20);
  CHECK(none.lower == 0.0);
  CHECK(none.upper == Approx(z2 / (20.0 + z2)).epsilon(1e-14));
  const Proportion all = wilson_interval(20, 20);
  CHECK(all.upper == 1.0);
  CHECK(all.lower == Approx(1.0 - z2 / (20.0 + z2)).epsilon(1e-14));
  // Every count of 12 against scipy's.
  for (const WilsonBounds& w : kWilsonOf12) {
    INFO(w.k << " of 12");
    const Proportion p = wilson_interval(w.k, 12);
    CHECK(p.lower == Approx(w.lower).epsilon(1e-13).margin(1e-16));
    CHECK(p.upper == Approx(w.upper).epsilon(1e-13));
  }
  CHECK_THROWS_AS(wilson_interval(3, 2), std::invalid_argument);
  CHECK_THROWS_AS(wilson_interval(0, 0), std::invalid_argument);
}

TEST_CASE("a batch of samples gives simulate(sample_scenario) bit for bit, at any thread count", "[uncertainty][batch]") {
  const Scenario s = small_dispersed();
  SimulationChunk plain{s, {}, std::vector<std::vector<double>>(6), {0, 1, 2, 3, 4, 5}, std::nullopt};
  SimulationChunk with_parameter{s, {"C_h"}, {{0.8}, {1.2}}, {2, 9}, std::int64_t{41}};
  const std::vector<SimulationChunk> chunks = {plain, with_parameter};
  const std::vector<BatchOutcome> one = simulate_batch(chunks, {}, 1), two = simulate_batch(chunks, {}, 2);
  REQUIRE(one.size() == 8);
  for (std::size_t k = 0; k < one.size(); ++k) {
    INFO("row " << k);
    REQUIRE(one[k].result);
    REQUIRE(two[k].result);
    Scenario expected_scenario;
    if (k < 6) {
      expected_scenario = sample_scenario(s, static_cast<std::int64_t>(k));
    } else {
      Scenario p = s;
      set_parameter(p, "C_h", with_parameter.rows[k - 6][0]);
      expected_scenario = sample_scenario(p, with_parameter.samples[k - 6], 41);
    }
    const SimulationResult expected = simulate(expected_scenario);
    CHECK(to_toml(*one[k].scenario) == to_toml(expected_scenario));
    for (const auto* r : {&*one[k].result, &*two[k].result}) {
      CHECK(r->total_fuel == expected.total_fuel);
      CHECK(r->min_separation.value == expected.min_separation.value);
      CHECK(r->min_clearance.value == expected.min_clearance.value);
      CHECK(r->formation_error == expected.formation_error);
      CHECK(r->positions == expected.positions);
    }
  }
  CHECK(one[0].result->total_fuel != one[1].result->total_fuel);  // the samples differ
  SimulationChunk mismatched = plain;
  mismatched.samples.pop_back();
  CHECK_THROWS_AS(simulate_batch({mismatched}, {}, 1), std::invalid_argument);
  SimulationChunk deterministic = plain;
  deterministic.scenario.uncertainty.reset();
  CHECK_THROWS_AS(simulate_batch({deterministic}, {}, 1), std::invalid_argument);
}

TEST_CASE("an ensemble's rows are its samples' simulations and its statistics theirs", "[uncertainty][ensemble]") {
  Scenario s = small_dispersed();
  const EnsembleResult first = run_ensemble(s, 12, std::nullopt, {{"C_h", 0.9}}, {}, 2);
  // The median formation error as the tolerance: some samples violate it, some do not.
  std::vector<double> errors;
  for (const EnsembleSample& row : first.samples) errors.push_back(row.observables.formation_error);
  s.constraints.formation_tolerance = quantile(errors, 0.5);
  std::int64_t calls = 0;
  const EnsembleResult e = run_ensemble(s, 12, std::nullopt, {{"C_h", 0.9}}, {}, 1,
                                        [&](std::int64_t done, std::int64_t total) {
                                          ++calls;
                                          CHECK(done <= total);
                                        });
  CHECK(calls >= 1);
  REQUIRE(e.samples.size() == 12);
  CHECK(get_parameter(e.scenario, "C_h") == 0.9);
  CHECK(e.scenario.uncertainty->samples == 12);
  std::int64_t formation = 0;
  for (std::size_t k = 0; k < e.samples.size(); ++k) {
    const SimulationResult r = simulate(sample_scenario(e.scenario, static_cast<std::int64_t>(k)));
    CHECK(e.samples[k].fuel == r.total_fuel);
    CHECK(e.samples[k].observables.formation_error == r.formation_error);
    CHECK(e.samples[k].feasible == r.feasible);
    if (r.formation_error > s.constraints.formation_tolerance) ++formation;
  }
  CHECK(formation > 0);
  CHECK(formation < 12);
  CHECK(e.violations_by_constraint()[2] == std::make_pair(std::string("formation_tolerance"), formation));
  CHECK(e.p_violation().p == static_cast<double>(e.violating()) / 12.0);
  // The interval of the ensemble's own count against scipy's (the same closed form, in another order).
  const WilsonBounds& w = kWilsonOf12[static_cast<std::size_t>(e.violating())];
  CHECK(e.p_violation().lower == Approx(w.lower).epsilon(1e-13).margin(1e-16));
  CHECK(e.p_violation().upper == Approx(w.upper).epsilon(1e-13));
  CHECK_THROWS_AS(run_ensemble(Scenario::paper(), 4, std::nullopt, {}, {}), ScenarioError);
  CHECK_THROWS_WITH(run_ensemble(s, 0, std::nullopt, {}, {}), Catch::StartsWith("uncertainty.samples = 0"));
}

TEST_CASE("a sample draws its obstacle fields afresh, by the documented seed rule", "[uncertainty][fields]") {
  Scenario s = dispersed_paper();
  s.uncertainty->launch_position = 0.0;  // the particles then avoid the nominal launch positions
  ObstacleFieldSpec spec;
  spec.count = 12;
  s.obstacle_fields = {spec, spec};
  const std::size_t own = s.field.obstacles.size();
  const Scenario a = sample_scenario(s, 3), b = sample_scenario(s, 4);
  REQUIRE(a.obstacle_fields.empty());
  REQUIRE(a.field.obstacles.size() == own + 24);
  for (std::size_t f = 0; f < 2; ++f) {
    ObstacleFieldSpec reseeded = spec;
    reseeded.seed = sample_field_seed(s.uncertainty->seed, 3, f);
    const std::vector<Obstacle> drawn = draw_obstacle_field(reseeded, s.positions, s.craft_radius);
    for (std::size_t k = 0; k < drawn.size(); ++k) {  // the draw itself: not moved by the dispersions
      CHECK(a.field.obstacles[own + 12 * f + k].position == drawn[k].position);
      CHECK(a.field.obstacles[own + 12 * f + k].velocity == drawn[k].velocity);
    }
  }
  CHECK(a.field.obstacles[own].position != b.field.obstacles[own].position);           // another sample
  CHECK(a.field.obstacles[own].position != a.field.obstacles[own + 12].position);      // another field
  CHECK(sample_field_seed(1, 3, 0) != sample_field_seed(2, 3, 0));
  CHECK(sample_field_seed(1, 3, 0) >= 0);
}

TEST_CASE("an ensemble run in chunks of ensemble_rows is run_ensemble's, row by row", "[uncertainty]") {
  const Scenario s = small_dispersed();
  const std::vector<std::pair<std::string, double>> params = {{"C_h", 0.6}};
  const EnsembleResult whole = run_ensemble(s, 5, 3, params, {}, 2);
  const EnsembleResult prepared = prepare_ensemble(s, 5, 3, params, {});
  CHECK(prepared.samples.empty());
  std::vector<EnsembleSample> rows;
  for (std::int64_t start : {0, 2, 4}) {  // chunks as an executor ships them: the nominal, params as rows
    SimulationChunk chunk{s, {"C_h"}, {}, {}, 3};
    for (std::int64_t k = start; k < std::min<std::int64_t>(start + 2, 5); ++k) {
      chunk.rows.push_back({0.6});
      chunk.samples.push_back(k);
    }
    const std::vector<EnsembleSample> part = ensemble_rows(chunk, SolverOptions{}, 1);
    rows.insert(rows.end(), part.begin(), part.end());
  }
  REQUIRE(rows.size() == whole.samples.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    CHECK(rows[k].fuel == whole.samples[k].fuel);
    CHECK(rows[k].observables.min_clearance.value == whole.samples[k].observables.min_clearance.value);
  }
}
