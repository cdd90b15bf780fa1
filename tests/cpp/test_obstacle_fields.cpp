// Drawn obstacle fields (docs/model.md#model-obstacle-fields): the key table, the draw against
// its distributions, the launch exclusion, determinism, and the expanded
// scenario simulating to the same bits.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>

#include "swarmc/scenario/obstacle_field.hpp"
#include "swarmc/scenario/scenario.hpp"
#include "swarmc/scenario/obstacle_keys.hpp"
#include "swarmc/scenario/scenario_keys.hpp"
#include "swarmc/scenario/search_cutoffs.hpp"
#include "swarmc/simulate/simulate.hpp"
#include "swarmc/scenario/solver_options.hpp"
#include "test_scenario_error_of.hpp"

using namespace swarmc;

namespace {

constexpr const char* kField = "[[obstacle_fields]]\ncount = 3\n";

std::string field_text_with(const ObstacleFieldKey& k, const std::string& value) {
  const std::string line = k.path + " = " + value + "\n";
  return k.presence == Presence::Required ? "[[obstacle_fields]]\n" + line : kField + line;
}

// The truncated power law's CDF on [a, b], the analytic form (log-uniform at q = 1).
double power_law_cdf(double r, double a, double b, double q) {
  if (q == 1.0) return std::log(r / a) / std::log(b / a);
  const double s = 1.0 - q;
  return (std::pow(r, s) - std::pow(a, s)) / (std::pow(b, s) - std::pow(a, s));
}

// The Kolmogorov-Smirnov statistic of the sample against a CDF.
template <class Cdf>
double ks_statistic(std::vector<double> x, Cdf cdf) {
  std::sort(x.begin(), x.end());
  const double n = static_cast<double>(x.size());
  double d = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double f = cdf(x[i]);
    d = std::max({d, f - static_cast<double>(i) / n, static_cast<double>(i + 1) / n - f});
  }
  return d;
}

ObstacleFieldSpec spec_of(std::int64_t count, double q, std::int64_t seed = 1) {
  ObstacleFieldSpec f;
  f.count = count;
  f.q = q;
  f.seed = seed;
  return f;
}

}  // namespace

TEST_CASE("every obstacle-field key round-trips and rejects invalid values", "[fields][keys]") {
  const std::string plain = to_toml(parse_scenario(kField));
  for (const ObstacleFieldKey& k : obstacle_field_keys()) {
    INFO(k.path << " = " << k.example);
    const std::string text = to_toml(parse_scenario(field_text_with(k, k.example)));
    CHECK(text != plain);
    CHECK(to_toml(parse_scenario(text)) == text);
    CHECK(!k.invalid_examples.empty());
    for (const std::string& bad : k.invalid_examples) {
      INFO(k.path << " = " << bad);
      CHECK_THAT(error_of(field_text_with(k, bad)), Catch::Contains("obstacle_fields[0]." + k.path + " = "));
    }
  }
  CHECK_THAT(error_of("[[obstacle_fields]]\nseed = 2\n"), Catch::Contains("obstacle_fields[0].count = (missing)"));
  CHECK_THAT(error_of("[[obstacle_fields]]\ncount = 2\nbox_max = [80.0, -30.0, 30.0]\n"),
             Catch::Contains("obstacle_fields[0].box_max = [80.0, -30.0, 30.0]: empty box"));
  CHECK_THAT(error_of("[[obstacle_fields]]\ncount = 2\nradius_min = 0.5\nradius_max = 0.25\n"),
             Catch::Contains("obstacle_fields[0].radius_max = 0.25: must be at least radius_min = 0.5"));
  CHECK_THAT(error_of("[[obstacle_fields]]\ncount = 600000\n[[obstacle_fields]]\ncount = 600000\n"),
             Catch::Contains("obstacle_fields[1].count = 600000: too many obstacles in all"));
}

TEST_CASE("field radii follow the truncated power law (Kolmogorov-Smirnov)", "[fields]") {
  const std::size_t n = 20000;
  // Critical value at the 0.1 % level: sqrt(ln(2 / 0.001) / 2) / sqrt(n).
  const double critical = std::sqrt(std::log(2.0 / 0.001) / 2.0) / std::sqrt(static_cast<double>(n));
  for (double q : {3.0, 1.0, 0.5, -1.0}) {
    INFO("q = " << q);
    const ObstacleFieldSpec f = spec_of(static_cast<std::int64_t>(n), q, 3);
    std::vector<double> radii;
    for (const Obstacle& o : draw_obstacle_field(f, {}, 0.5)) radii.push_back(o.radius);
    REQUIRE(radii.size() == n);
    for (double r : radii) CHECK((r >= f.radius_min && r <= f.radius_max));
    auto cdf = [&](double qq) { return [&, qq](double r) { return power_law_cdf(r, f.radius_min, f.radius_max, qq); }; };
    CHECK(ks_statistic(radii, cdf(q)) < critical);
    // The test can tell a neighbouring exponent apart at this sample size.
    CHECK(ks_statistic(radii, cdf(q + 0.3)) > critical);
  }
  // q = 1 is the limit of q -> 1 (no 0/0 near it).
  CHECK(power_law_radius(0.05, 1.0, 1.0 + 1e-12, 0.3) == Approx(power_law_radius(0.05, 1.0, 1.0, 0.3)).epsilon(1e-9));
  // No overflow at large q: (hi / lo)^(1 - q) underflows to 0, leaving lo (1 - u)^(1 / (1 - q)).
  CHECK(power_law_radius(0.05, 1.0, 400.0, 0.999) == Approx(0.05 * std::pow(0.001, -1.0 / 399.0)).epsilon(1e-12));
  CHECK(std::isfinite(power_law_radius(0.05, 1.0, -400.0, 0.001)));
}

TEST_CASE("a field: count, box, velocities, clear of every launch position, deterministic", "[fields]") {
  const Scenario paper = Scenario::paper();
  ObstacleFieldSpec f = spec_of(4000, 3.0, 5);
  // A box around the launch circle, so that the exclusion matters.
  f.box_min = Vec3(-3.0, -6.0, -6.0);
  f.box_max = Vec3(3.0, 6.0, 6.0);
  f.velocity = Vec3(0.5, 0.0, -0.25);
  f.velocity_sigma = 0.2;
  const std::vector<Obstacle> drawn = draw_obstacle_field(f, paper.positions, paper.craft_radius);
  REQUIRE(drawn.size() == 4000);
  Vec3 mean = Vec3::Zero();
  for (const Obstacle& o : drawn) {
    CHECK(((o.position.array() >= f.box_min.array()).all() && (o.position.array() <= f.box_max.array()).all()));
    for (const Vec3& x : paper.positions) CHECK((x - o.position).norm() > o.radius + paper.craft_radius);
    CHECK(o.C == f.C);
    CHECK(o.L == f.L);
    mean += o.velocity / 4000.0;
  }
  // Mean velocity within 5 standard errors (sigma / sqrt(n) = 0.0032).
  CHECK((mean - f.velocity).cwiseAbs().maxCoeff() < 5 * 0.2 / std::sqrt(4000.0));
  // The same spec, the same bits; another seed, another field.
  const std::vector<Obstacle> again = draw_obstacle_field(f, paper.positions, paper.craft_radius);
  CHECK(std::equal(drawn.begin(), drawn.end(), again.begin(), [](const Obstacle& a, const Obstacle& b) {
    return a.position == b.position && a.velocity == b.velocity && a.radius == b.radius;
  }));
  f.seed = 6;
  CHECK(draw_obstacle_field(f, paper.positions, paper.craft_radius)[0].position != drawn[0].position);
  // A box inside a craft's reach cannot be filled.
  f.box_min = paper.positions[0] - Vec3::Constant(0.1);
  f.box_max = paper.positions[0] + Vec3::Constant(0.1);
  CHECK_THROWS_WITH(draw_obstacle_field(f, paper.positions, paper.craft_radius),
                    Catch::Contains("obstacle_fields[0].count = 4000: particle 0 could not be placed"));
}

TEST_CASE("the expanded scenario lists the scenario's obstacles, then the fields', and simulates to the same bits",
          "[fields][simulate]") {
  Scenario s = parse_scenario(R"(
[simulation]
t_final = 20.0
outputs = 5
[[obstacles]]
position = [10.0, 0.0, 9.5]
[[obstacle_fields]]
count = 40
velocity = [-0.2, 0.0, 0.0]
velocity_sigma = 0.05
seed = 3
[[obstacle_fields]]
count = 10
q = 1.0
seed = 4
)");
  const Scenario e = s.expanded();
  REQUIRE(e.field.obstacles.size() == 51);
  CHECK(e.obstacle_fields.empty());
  CHECK(e.field.obstacles[0].position == Vec3(10.0, 0.0, 9.5));
  CHECK(e.field.obstacles[1].position == draw_obstacle_field(s.obstacle_fields[0], s.positions, 0.5)[0].position);
  CHECK(e.field.obstacles[41].position == draw_obstacle_field(s.obstacle_fields[1], s.positions, 0.5)[0].position);
  const Scenario reread = parse_scenario(to_toml(e));
  CHECK(to_toml(reread) == to_toml(e));
  const SimulationResult a = simulate(s), b = simulate(reread);
  CHECK(a.total_fuel == b.total_fuel);
  CHECK(a.min_clearance.value == b.min_clearance.value);
  CHECK(a.positions == b.positions);
  CHECK(a.stats.steps == b.stats.steps);
}

TEST_CASE("indexed obstacle terms: within the tolerance of all of them; exact derivative and Jacobian of the same set",
          "[fields][model]") {
  const Scenario paper = Scenario::paper();
  ObstacleFieldSpec f = spec_of(300, 3.0, 9);
  f.box_min = Vec3(-8.0, -8.0, -8.0);
  f.box_max = Vec3(8.0, 8.0, 8.0);
  f.velocity_sigma = 0.3;  // moving: the explicit time dependence counts
  Field field = paper.field;
  field.obstacles = draw_obstacle_field(f, paper.positions, paper.craft_radius);
  const std::size_t n = paper.count(), dim = 3 * n;
  const double tolerance = 0.1, t = 0.7;
  const std::vector<double> cutoffs = obstacle_cutoffs(field.obstacles, tolerance);
  REQUIRE(cutoffs[0] == Approx(std::log(300 * 2.0 / tolerance)));  // L ln(M C / (L tol)), L = 1
  FieldKernel every(field, n), indexed(field, n, INFINITY, cutoffs);
  std::vector<double> x(dim), v_all(dim), v(dim);
  for (std::size_t i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) x[3 * i + a] = paper.positions[i][a];
  every.velocity(t, x.data(), v_all.data());
  indexed.velocity(t, x.data(), v.data());
  CHECK(indexed.obstacle_terms() > 0);
  CHECK(indexed.obstacle_terms() < 300 * n);  // some are cut ...
  double worst = 0.0, largest_cut = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    worst = std::max(worst, (Eigen::Map<const Vec3>(&v[3 * i]) - Eigen::Map<const Vec3>(&v_all[3 * i])).norm());
    for (const Obstacle& o : field.obstacles) {
      const double d = (paper.positions[i] - o.position_at(t)).norm();
      if (d >= cutoffs[0]) largest_cut = std::max(largest_cut, o.C / o.L * std::exp(-d / o.L));
    }
  }
  CHECK(largest_cut > 0.0);         // ... with terms that matter,
  CHECK(worst <= tolerance);        // within the bound,
  CHECK(worst > 1e-3 * tolerance);  // and not exactly all of them.
  // The Jacobian times w is the derivative along w (dt = 0).
  std::vector<double> J(dim * dim), w(dim), jw(dim, 0.0), dw(dim);
  for (std::size_t k = 0; k < dim; ++k) w[k] = std::sin(1.0 + 0.37 * static_cast<double>(k));
  indexed.jacobian(J.data(), dim);
  for (std::size_t c = 0; c < dim; ++c)
    for (std::size_t r = 0; r < dim; ++r) jw[r] += J[c * dim + r] * w[c];
  indexed.derivative(w.data(), 0.0, dw.data());
  for (std::size_t k = 0; k < dim; ++k) CHECK(jw[k] == Approx(dw[k]).epsilon(0).margin(1e-12));
  // Several directions at once: each the derivative along it.
  std::vector<double> ws(5 * dim), outs(5 * dim);  // five directions, one after another
  std::vector<const double*> w_rows;
  std::vector<double*> out_rows;
  for (std::size_t d = 0; d < 5; ++d) {
    for (std::size_t k = 0; k < dim; ++k) ws[d * dim + k] = w[k] * (1.0 + 0.1 * static_cast<double>(d * k % 7));
    w_rows.push_back(&ws[d * dim]), out_rows.push_back(&outs[d * dim]);
  }
  indexed.derivatives(w_rows.data(), 5, out_rows.data());
  for (std::size_t d = 0; d < 5; ++d) {
    indexed.derivative(w_rows[d], 0.0, dw.data());
    for (std::size_t k = 0; k < dim; ++k) CHECK(out_rows[d][k] == Approx(dw[k]).epsilon(0).margin(1e-12));
  }
  indexed.derivative(w.data(), 0.0, dw.data());
  // The acceleration along the flow against central differences of the same field.
  std::vector<double> a(dim), xp(dim), xm(dim), vp(dim), vm(dim);
  indexed.derivative(v.data(), 1.0, a.data());
  const double h = 1e-6;
  for (std::size_t k = 0; k < dim; ++k) xp[k] = x[k] + h * v[k], xm[k] = x[k] - h * v[k];
  FieldKernel probe(field, n, INFINITY, cutoffs);
  probe.velocity(t + h, xp.data(), vp.data());
  probe.velocity(t - h, xm.data(), vm.data());
  for (std::size_t k = 0; k < dim; ++k) CHECK(a[k] == Approx((vp[k] - vm[k]) / (2 * h)).epsilon(0).margin(1e-6));
}
