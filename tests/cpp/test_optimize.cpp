#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <set>

#include "swarmc/analysis/evaluate.hpp"
#include "swarmc/optimize/genetic_operators.hpp"
#include "swarmc/scenario/optimizer_methods.hpp"
#include "swarmc/optimize/optimizer.hpp"
#include "swarmc/optimize/paper_ga.hpp"
#include "swarmc/optimize/driver.hpp"
#include "swarmc/optimize/registry.hpp"

using namespace swarmc;

namespace {

SearchSpace seven() {
  SearchSpace s;
  for (const Bound& b : default_bounds()) {
    s.names.push_back(b.name);
    s.lower.push_back(b.lower);
    s.upper.push_back(b.upper);
    s.initial.push_back(0.5 * (b.lower + b.upper));
  }
  return s;
}

// A short paper scenario (20 s), so that the simulating tests stay short; the formation
// has not settled by then, so its tolerance is loosened to leave feasible candidates.
Scenario short_paper(const std::string& method) {
  Scenario s = Scenario::paper();
  s.simulation.t_final = 20.0;
  s.constraints.formation_tolerance = 5.0;
  s.simulation.rtol = 1e-6;
  s.simulation.atol = 1e-8;
  s.optimizer.method = method;
  return s;
}

// Drives an optimiser with an analytic evaluator (no simulation), by the documented loop.
template <class F>
void drive(Optimizer& opt, F f) {
  while (!opt.done()) {
    const auto xs = opt.ask();
    REQUIRE_FALSE(xs.empty());  // not done: there is a batch
    std::vector<double> fit, vio;
    for (const auto& x : xs) {
      const auto [fx, vx] = f(x);
      fit.push_back(fx);
      vio.push_back(vx);
    }
    opt.tell(fit, vio);
  }
}

}  // namespace

TEST_CASE("binary coding round-trips to the bit resolution", "[optimize]") {
  const SearchSpace space = seven();
  Random rng(7);
  for (int bits : {1, 5, 16, 32}) {
    const BinaryCoding coding{&space, bits};
    REQUIRE(coding.length() == 7u * static_cast<std::size_t>(bits));
    for (int trial = 0; trial < 200; ++trial) {
      std::vector<double> x(7);
      for (std::size_t j = 0; j < 7; ++j) x[j] = space.lower[j] + rng.uniform() * (space.upper[j] - space.lower[j]);
      const Chromosome c = coding.encode(x);
      const std::vector<double> y = coding.decode(c);
      for (std::size_t j = 0; j < 7; ++j) {
        // Half a quantum, plus rounding of the affine map.
        const double quantum = (space.upper[j] - space.lower[j]) / (std::ldexp(1.0, bits) - 1.0);
        CHECK(std::fabs(y[j] - x[j]) <= 0.5 * quantum + 1e-15 * (1 + std::fabs(x[j])));
        CHECK(y[j] >= space.lower[j]);
        CHECK(y[j] <= space.upper[j]);
      }
      CHECK(coding.encode(y) == c);
    }
    // The extreme genes are the bounds exactly.
    CHECK(coding.decode(Chromosome(coding.length(), 0)) == space.lower);
    CHECK(coding.decode(Chromosome(coding.length(), 1)) == space.upper);
  }
}

TEST_CASE("single-point crossover swaps a prefix and keeps every position's bits", "[optimize]") {
  Random rng(3);
  std::set<std::size_t> cuts;
  for (int trial = 0; trial < 2000; ++trial) {
    Chromosome p1(40), p2(40), c1, c2;
    for (auto& b : p1) b = rng.bernoulli(0.5);
    for (auto& b : p2) b = rng.bernoulli(0.5);
    single_point_crossover(p1, p2, rng, c1, c2);
    REQUIRE(c1.size() == 40u);
    // The multiset {c1[i], c2[i]} equals {p1[i], p2[i]} at every position ...
    std::size_t cut = 40;
    for (std::size_t i = 0; i < 40; ++i) {
      CHECK(std::multiset<int>{c1[i], c2[i]} == std::multiset<int>{p1[i], p2[i]});
      if (cut == 40 && c1[i] == p1[i] && c2[i] == p2[i] && p1[i] != p2[i]) cut = i;
    }
    // ... and c1 is p2 up to the cut, p1 after it.
    for (std::size_t i = 0; i < 40; ++i) {
      if (p1[i] == p2[i]) continue;
      CHECK(c1[i] == (i < cut ? p2[i] : p1[i]));
    }
    cuts.insert(cut);
  }
  // Cuts fall inside the chromosome, never before position 1 (which would be no crossover).
  CHECK(cuts.count(0) == 0);
}

TEST_CASE("bit-flip mutation flips bits at the rate asked", "[optimize]") {
  Random rng(11);
  const double rate = 0.01;
  const std::size_t bits = 112, trials = 2000;  // 7 genes x 16 bits
  long flipped = 0;
  for (std::size_t t = 0; t < trials; ++t) {
    Chromosome c(bits, 0);
    bit_flip_mutation(c, rate, rng);
    for (auto b : c) flipped += b;
  }
  const double n = static_cast<double>(bits * trials);
  const double sd = std::sqrt(n * rate * (1 - rate));
  // Binomial(224000, 0.01): 2240 +- 47; five standard deviations.
  CHECK(std::fabs(static_cast<double>(flipped) - n * rate) < 5 * sd);
}

TEST_CASE("the feasibility rules order candidates", "[optimize]") {
  const Candidate feasible_cheap{{}, 1.0, 0.0}, feasible_dear{{}, 2.0, 0.0};
  const Candidate slightly_off{{}, 0.1, 0.01}, far_off{{}, 0.01, 5.0}, failed{{}, INFINITY, INFINITY};
  CHECK(better(feasible_cheap, feasible_dear));
  CHECK_FALSE(better(feasible_dear, feasible_cheap));
  CHECK(better(feasible_dear, slightly_off));  // feasible beats infeasible whatever the fuel
  CHECK(better(slightly_off, far_off));        // infeasible ones by violation
  CHECK(better(far_off, failed));
  CHECK_FALSE(better(failed, failed));
}

TEST_CASE("SBX keeps the parents' mean and the unit box; polynomial mutation keeps the box", "[optimize]") {
  Random rng(5);
  std::vector<double> c1, c2;
  for (int trial = 0; trial < 1000; ++trial) {
    // Parents symmetric about the centre: both children's spreads are equal, so their mean is kept.
    const double d = 0.4 * rng.uniform();
    const std::vector<double> p1(4, 0.5 - d), p2(4, 0.5 + d);
    sbx_crossover(p1, p2, 15.0, rng, c1, c2);
    for (std::size_t i = 0; i < 4; ++i) {
      CHECK(c1[i] + c2[i] == Approx(1.0).epsilon(0).margin(1e-14));
      CHECK(c1[i] >= 0.0);
      CHECK(c2[i] <= 1.0);
    }
    std::vector<double> u{0.0, 1.0, rng.uniform(), 1e-9};
    polynomial_mutation(u, 1.0, 20.0, rng);
    for (double y : u) {
      CHECK(y >= 0.0);
      CHECK(y <= 1.0);
    }
  }
}

TEST_CASE("ask/tell refuses out-of-order and mis-sized calls", "[optimize]") {
  OptimizerSettings s;
  s.method = "paper-ga";
  auto opt = make_optimizer(seven(), s);
  CHECK_THROWS_AS(opt->tell({1.0}, {0.0}), std::logic_error);
  const auto xs = opt->ask();
  REQUIRE(xs.size() == 5u);
  CHECK_THROWS_AS(opt->ask(), std::logic_error);
  CHECK_THROWS_AS(opt->tell({1, 2, 3}, {0, 0, 0}), std::invalid_argument);
  CHECK_THROWS_AS(opt->tell({1, 2, 3, 4, 5}, {0, 0, -1, 0, 0}), std::invalid_argument);
  opt->tell({5, 4, 3, NAN, 1}, {0, 0, 0, 0, 0.5});
  CHECK(opt->failures() == 1);
  CHECK(opt->best().fitness == 3.0);  // 1.0 is infeasible
  // Generation 0 starts from the initial set (to the bit resolution).
  for (std::size_t j = 0; j < 7; ++j) CHECK(xs[0][j] == Approx(seven().initial[j]).epsilon(0).margin(1e-4));
}

TEST_CASE("both GAs minimise an analytic constrained function through ask/tell", "[optimize]") {
  // f = |x - x*|^2 in the normalised box, infeasible where x_0 > 0.5 (x* has x_0 = 0.3).
  const SearchSpace space = seven();
  std::vector<double> target(7);
  for (std::size_t j = 0; j < 7; ++j) target[j] = space.lower[j] + 0.3 * (space.upper[j] - space.lower[j]);
  auto f = [&](const std::vector<double>& x) {
    double s = 0;
    for (std::size_t j = 0; j < 7; ++j) {
      const double d = (x[j] - target[j]) / (space.upper[j] - space.lower[j]);
      s += d * d;
    }
    return std::pair<double, double>{s, std::max(0.0, x[0] - 0.5)};
  };
  OptimizerSettings s;
  s.seed = 4;
  auto ga = make_optimizer(space, s);
  drive(*ga, f);
  CHECK(ga->best().feasible());
  CHECK(ga->best().fitness < 1e-4);
  CHECK(ga->evaluations() <= 2000);
  s.method = "paper-ga";
  auto pga = make_optimizer(space, s);
  drive(*pga, f);
  CHECK(pga->best().feasible());
  CHECK(pga->best().fitness < f(space.initial).first);
  // The incumbent never gets worse.
  for (std::size_t g = 1; g < pga->history().size(); ++g)
    CHECK(pga->history()[g].best <= pga->history()[g - 1].best);
}

TEST_CASE("a seed gives the same history on 1 and 2 threads", "[optimize][simulate][slow]") {
  for (const std::string method : {"paper-ga", "ga"}) {
    Scenario s = short_paper(method);
    s.optimizer.max_evaluations = 40;
    const Problem problem(s);
    std::vector<std::vector<GenerationRecord>> runs;
    for (int threads : {1, 2}) {
      auto opt = make_optimizer(problem.space(), s.optimizer);
      run(*opt, problem, {}, threads);
      runs.push_back(opt->history());
    }
    INFO(method);
    REQUIRE(runs[0].size() == runs[1].size());
    REQUIRE(runs[0].size() >= 2u);
    for (std::size_t g = 0; g < runs[0].size(); ++g) {
      CHECK(runs[0][g].best == runs[1][g].best);  // bit for bit
      CHECK(runs[0][g].mean == runs[1][g].mean);
      CHECK(runs[0][g].best_x == runs[1][g].best_x);
    }
  }
}

TEST_CASE("a candidate whose simulation fails is infeasible and the run completes", "[optimize][simulate]") {
  // C_h up to 1e4 with a small step budget: the stiff candidates exceed it.
  Scenario s = short_paper("paper-ga");
  s.optimizer.bounds = {{"C_h", 0.1, 1e4}};
  s.optimizer.max_generations = 6;
  SolverOptions o;
  o.max_steps = 3000;
  const Problem problem(s, o);
  auto opt = make_optimizer(problem.space(), s.optimizer);
  const std::string first_failure = run(*opt, problem);
  CHECK(opt->done());
  CHECK(opt->failures() > 0);
  CHECK(first_failure.find("too much work") != std::string::npos);
  CHECK(opt->best().feasible());
  CHECK(std::isfinite(opt->best().fitness));
  // The reported fuel is the fuel of the reported parameters.
  Scenario at_best = problem.scenario_at(opt->best().x);
  CHECK(simulate(at_best, o).total_fuel == opt->best().fitness);
}

TEST_CASE("an initial set outside the bounds is rejected with the key", "[optimize]") {
  Scenario s = Scenario::paper();
  s.optimizer.bounds = {{"r", 11.0, 15.0}};
  try {
    Problem p(s);
    FAIL("no error");
  } catch (const ScenarioError& e) {
    CHECK(std::string(e.what()) == "potential.r = 10.0: the initial set lies outside optimizer.bounds.r = [11.0, 15.0]");
  }
  OptimizerSettings o;
  o.max_evaluations = 3;
  CHECK_THROWS_WITH(make_optimizer(seven(), o), Catch::Contains("optimizer.max_evaluations = 3"));
}

TEST_CASE("a repeated candidate is looked up, not simulated again", "[optimize]") {
  // No mutation: once the two parents agree, every child is a copy of them.
  const SearchSpace space = seven();
  OptimizerSettings s;
  s.method = "paper-ga";
  s.population = 4;
  s.mutation_rate = 0.0;
  s.max_generations = 30;
  s.tolerance = 0.0;
  auto opt = make_optimizer(space, s);
  long simulated = 0;
  drive(*opt, [&](const std::vector<double>& x) {
    ++simulated;
    return std::pair<double, double>{x[3] + x[6], 0.0};
  });
  CHECK(opt->evaluations() == simulated);
  CHECK(opt->converged());  // the clones are equally fit
  CHECK(simulated < 4 * opt->generations());
  long candidates = 0;
  for (const GenerationRecord& g : opt->history()) {
    CHECK(g.candidates == 4);
    CHECK(g.feasible == 4);
    candidates += g.candidates;
  }
  CHECK(candidates == 4 * opt->generations());
}

TEST_CASE("every method in the table has a factory and every factory a table entry", "[optimize]") {
  std::vector<std::string> registered = registered_optimizers(), listed = optimizer_method_names();
  std::sort(registered.begin(), registered.end());
  std::sort(listed.begin(), listed.end());
  CHECK(registered == listed);
  for (const OptimizerMethod& m : optimizer_methods()) {
    OptimizerSettings s;
    s.method = m.name;
    CHECK(make_optimizer(seven(), s)->name() == m.name);
    for (const OptionDefault& d : m.options) CHECK(find_optimizer_option(d.key) != nullptr);
  }
  OptimizerSettings unknown;
  unknown.method = "annealing";
  CHECK_THROWS_WITH(make_optimizer(seven(), unknown),
                    "optimizer.method = \"annealing\": expected \"ga\", \"paper-ga\" or \"hybrid\"");
}

TEST_CASE("validation follows the option table's ranges", "[optimize]") {
  CHECK_NOTHROW(validate_optimizer_settings(OptimizerSettings{}));
  for (const OptimizerOption& o : optimizer_options()) {
    INFO(o.key);
    const bool real = o.type == OptionType::real;
    const auto value = [&](double x) { return real ? OptionValue{x} : OptionValue{std::int64_t(x)}; };
    const auto accepts = [&](double x) {
      OptimizerSettings s;
      o.write(s, value(x));
      CHECK(o.read(s) == std::optional<OptionValue>(value(x)));
      validate_optimizer_settings(s);
    };
    const auto rejects = [&](double x) {
      OptimizerSettings s;
      o.write(s, value(x));
      const std::string shown = real ? show_number(x) : std::to_string(std::int64_t(x));
      CHECK_THROWS_WITH(validate_optimizer_settings(s), Catch::StartsWith("optimizer." + o.key + " = " + shown + ":"));
    };
    const double step = real ? 0.5 : 1.0;
    accepts(o.lower);
    rejects(o.lower - step);
    if (std::isfinite(o.upper)) {
      accepts(o.upper);
      rejects(o.upper + step);
    }
  }
}

TEST_CASE("the optimisers' defaults are the method table's", "[optimize]") {
  const SearchSpace space = seven();
  for (const OptimizerMethod& m : optimizer_methods())
    for (const OptionDefault& d : m.options) {
      INFO(m.name << " " << d.key);
      const double expected = d.kind == DefaultKind::value ? d.value : d.kind == DefaultKind::none ? 0 : d.value / 7;
      const OptimizerOption& o = *find_optimizer_option(d.key);
      const double got = o.type == OptionType::integer
                             ? static_cast<double>(integer_option(m.name, OptimizerSettings{}, d.key, 7))
                             : real_option(m.name, OptimizerSettings{}, d.key, 7);
      CHECK(got == expected);
    }
  CHECK(describe_default(find_optimizer_method("ga")->options[1]) == "1/n");
  // paper-ga as docs/model.md#model-optimisation (v2) states it.
  OptimizerSettings s;
  s.method = "paper-ga";
  const PaperGA pga(space, s);
  CHECK((pga.population_size() == 5 && pga.bits() == 16));
  CHECK(pga.mutation_rate() == 0.01);
  CHECK(pga.elitism() == 1);
  CHECK(pga.max_generations() == 200);
  CHECK(pga.tolerance() == 1e-6);
  s.tolerance = 0.25;
  CHECK(PaperGA(space, s).tolerance() == 0.25);  // the scenario's value wins
}

TEST_CASE("the documented ask/tell loop ends cleanly and matches run()", "[optimize][simulate][slow]") {
  for (const std::string method : {"ga", "paper-ga"}) {
    INFO(method);
    Scenario s = short_paper(method);
    s.optimizer.max_evaluations = 45;
    s.optimizer.seed = 3;
    const Problem problem(s);
    auto looped = make_optimizer(problem.space(), s.optimizer);
    while (!looped->done()) {
      std::vector<double> fitness, violation;
      for (const Evaluation& e : evaluate_batch(problem, looped->ask(), 1)) {
        fitness.push_back(e.fitness);
        violation.push_back(e.violation);
      }
      looped->tell(fitness, violation);
    }
    CHECK(looped->ask().empty());
    auto driven = make_optimizer(problem.space(), s.optimizer);
    run(*driven, problem);
    CHECK(looped->message() == driven->message());
    CHECK((looped->best().x == driven->best().x && looped->best().fitness == driven->best().fitness));
    REQUIRE(looped->history().size() == driven->history().size());
    for (std::size_t g = 0; g < driven->history().size(); ++g) {
      const GenerationRecord &a = looped->history()[g], &b = driven->history()[g];
      CHECK((a.evaluations == b.evaluations && a.candidates == b.candidates && a.feasible == b.feasible));
      CHECK((a.best == b.best && a.best_x == b.best_x));
      CHECK((a.mean == b.mean || (std::isnan(a.mean) && std::isnan(b.mean))));
    }
  }
}

TEST_CASE("an infinite fitness counts as a failed candidate, like NaN", "[optimize]") {
  OptimizerSettings s;
  s.method = "paper-ga";
  auto opt = make_optimizer(seven(), s);
  REQUIRE(opt->ask().size() == 5u);
  opt->tell({5, INFINITY, -INFINITY, NAN, 4}, {0, 0, 0, 0, 0});
  CHECK(opt->failures() == 3);
  CHECK(opt->best().fitness == 4.0);  // -inf is a failure, not the best fuel
  CHECK(opt->history()[0].feasible == 2);
}
