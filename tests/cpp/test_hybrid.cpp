#include <catch2/catch.hpp>
#include <cmath>

#include "hybrid_box.hpp"
#include "swarmc/analysis/evaluate.hpp"
#include "swarmc/optimize/checkpoint.hpp"
#include "swarmc/optimize/hybrid.hpp"
#include "swarmc/scenario/optimizer_methods.hpp"
#include "swarmc/optimize/driver.hpp"
#include "swarmc/optimize/registry.hpp"
#include "swarmc/simulate/simulate.hpp"

using namespace swarmc;

namespace {

SearchSpace box() { return hybrid_box(); }
GradientEvaluation analytic(const SearchSpace& space, const std::vector<double>& x) {
  return hybrid_box_gradients(space, x);
}

// One ask/tell round, with the gradients when the optimiser wants them; returns the batch.
std::vector<std::vector<double>> step(Optimizer& opt, const SearchSpace& space) {
  const auto xs = opt.ask();
  REQUIRE_FALSE(xs.empty());
  std::vector<double> fit, vio;
  std::vector<GradientEvaluation> gs;
  for (const auto& x : xs) {
    gs.push_back(analytic(space, x));
    fit.push_back(gs.back().evaluation.fitness);
    vio.push_back(gs.back().evaluation.violation);
  }
  if (opt.wants_gradients()) opt.tell_gradients(gs);
  opt.tell(fit, vio);
  return xs;
}

// A local generation: the searches' points (at most local_parallel, 2 by default), never a GA population of 16.
bool local(const GenerationRecord& r) { return r.candidates <= 2; }

OptimizerSettings hybrid_settings() { return hybrid_box_settings(); }

}  // namespace

TEST_CASE("hybrid ends on the analytic constrained minimum, within its budget", "[optimize][hybrid]") {
  const SearchSpace space = box();
  auto opt = make_optimizer(space, hybrid_settings());
  while (!opt->done()) step(*opt, space);
  CHECK(opt->converged());
  CHECK(opt->evaluations() <= 400);
  REQUIRE(opt->best().feasible());
  // SLSQP aims 1e-6 inside the bound: f = (0.1 + 1e-6)^2 to the rounding of its stopping test.
  CHECK(opt->best().fitness == Approx(0.01).epsilon(1e-4));
  // The GA alone, on the same budget, stays well above it.
  OptimizerSettings ga = hybrid_settings();
  ga.method = "ga";
  auto plain = make_optimizer(space, ga);
  while (!plain->done()) step(*plain, space);
  CHECK(opt->best().fitness <= plain->best().fitness);
  // The GA phase took its share (20 % of 400) before the first gradient point.
  long first_local = -1;
  for (const GenerationRecord& r : opt->history())
    if (local(r) && first_local < 0) first_local = r.evaluations;
  CHECK(first_local > 80);
  CHECK(first_local <= 80 + 16 + 1);
}

TEST_CASE("hybrid is deterministic and resumes mid-search from its checkpoint state", "[optimize][hybrid]") {
  const SearchSpace space = box();
  auto whole = make_optimizer(space, hybrid_settings());
  while (!whole->done()) step(*whole, space);
  // Stop in the middle of the first local search, save, restore into a fresh optimiser, go on.
  auto first = make_optimizer(space, hybrid_settings());
  while (!first->wants_gradients()) step(*first, space);
  for (int k = 0; k < 3; ++k) step(*first, space);
  REQUIRE(first->wants_gradients());
  first->ask();  // a batch asked but not told is asked again after the restore
  const nlohmann::json state = first->save_state();
  first.reset();  // its search thread is stopped and joined
  auto resumed = make_optimizer(space, hybrid_settings());
  resumed->restore_state(state);
  while (!resumed->done()) step(*resumed, space);
  REQUIRE(resumed->history().size() == whole->history().size());
  for (std::size_t g = 0; g < whole->history().size(); ++g) {
    CHECK(resumed->history()[g].best == whole->history()[g].best);
    CHECK(resumed->history()[g].best_x == whole->history()[g].best_x);
  }
  CHECK(resumed->message() == whole->message());
}

TEST_CASE("hybrid refuses a robust problem and checks its options", "[optimize][hybrid]") {
  OptimizerSettings s = hybrid_settings();
  s.robust = RobustSettings{};
  CHECK_THROWS_WITH(make_optimizer(box(), s), Catch::StartsWith("optimizer.method = \"hybrid\": cannot run with "
                                                                "[optimizer.robust]"));
  s = hybrid_settings();
  s.local_runs = 0;
  CHECK_THROWS_WITH(validate_optimizer_settings(s), "optimizer.local_runs = 0: must be at least 1");
  s = hybrid_settings();
  s.ga_fraction = 1.5;
  CHECK_THROWS_WITH(validate_optimizer_settings(s), "optimizer.ga_fraction = 1.5: must be in [0, 1]");
  // The GA's own phase wants no gradients: telling them is a logic error.
  auto opt = make_optimizer(box(), hybrid_settings());
  opt->ask();
  CHECK_THROWS_AS(opt->tell_gradients({}), std::logic_error);
}

TEST_CASE("hybrid refuses collisions model \"lose\" before any work; the GA takes it", "[optimize][hybrid]") {
  // Every point of hybrid's local phase is a sensitivity run, and none can follow a lost craft.
  Scenario s = Scenario::paper();
  s.collision_model = CollisionModel::Lose;
  s.constraints.max_lost = 2;
  s.optimizer.method = "hybrid";
  const Problem problem(s);
  auto opt = make_optimizer(problem.space(), s.optimizer);
  CHECK_THROWS_AS(opt->check_problem(problem), ScenarioError);
  CHECK_THROWS_WITH(opt->check_problem(problem),
                    Catch::StartsWith("optimizer.method = \"hybrid\": cannot run with collisions.model = \"lose\" "
                                      "(constraints.max_lost = 2)"));
  CHECK(opt->evaluations() == 0);
  s.optimizer.method = "ga";
  CHECK_NOTHROW(make_optimizer(problem.space(), s.optimizer)->check_problem(problem));
  s.collision_model = CollisionModel::None;
  s.optimizer.method = "hybrid";
  CHECK_NOTHROW(opt->check_problem(Problem(s)));
}

TEST_CASE("hybrid on a short paper scenario: same history on 1 and 2 threads, feasible, budget kept",
          "[optimize][hybrid][simulate]") {
  // Sensitivity runs of 20 craft, about a second; tests/python/test_hybrid.py covers the same on 6 craft.
  Scenario s = Scenario::paper();
  s.simulation.t_final = 20.0;
  s.constraints.formation_tolerance = 5.0;
  s.optimizer.method = "hybrid";
  s.optimizer.max_evaluations = 40;
  s.optimizer.population = 8;
  s.optimizer.ga_fraction = 0.5;  // local_runs and local_parallel: the defaults (2 and 2)
  const Problem problem(s);
  std::vector<std::vector<GenerationRecord>> runs;
  for (int threads : {1, 2}) {
    auto opt = make_optimizer(problem.space(), s.optimizer);
    run(*opt, problem, {}, threads);
    CHECK(opt->evaluations() <= 40);
    CHECK(opt->best().feasible());
    // The optimum is a plain simulation's, bit for bit (the local phase's are sensitivity runs).
    CHECK(simulate(problem.scenario_at(opt->best().x), problem.options()).total_fuel == opt->best().fitness);
    runs.push_back(opt->history());
  }
  REQUIRE(runs[0].size() == runs[1].size());
  // It reached the local phase: batches of the two searches' points (the GA's have 8), then the plain one.
  REQUIRE(runs[0].back().candidates <= 2);
  REQUIRE(runs[0][runs[0].size() - 2].candidates <= 2);
  for (std::size_t g = 0; g < runs[0].size(); ++g) {
    CHECK(runs[0][g].best == runs[1][g].best);
    CHECK(runs[0][g].best_x == runs[1][g].best_x);
  }
}

namespace {

// The local batches of a run to its end, each with how many searches had started when it was asked.
struct LocalBatch {
  std::vector<std::vector<double>> points;
  long started = 0;
};

std::vector<LocalBatch> local_batches(Optimizer& opt, const SearchSpace& space) {
  std::vector<LocalBatch> out;
  while (!opt.done()) {
    const bool gradients = opt.wants_gradients();
    const long started = dynamic_cast<const Hybrid&>(opt.method()).local_runs();
    std::vector<std::vector<double>> xs = step(opt, space);
    if (gradients) out.push_back({std::move(xs), started});
  }
  return out;
}

std::unique_ptr<Optimizer> hybrid(const SearchSpace& space, const OptimizerSettings& s) {
  return std::make_unique<Optimizer>(space, static_cast<long>(s.max_evaluations), static_cast<std::uint64_t>(s.seed),
                                     std::make_unique<Hybrid>(space, s));
}

}  // namespace

TEST_CASE("hybrid's concurrent searches: the first one takes the points it takes alone", "[optimize][hybrid]") {
  const SearchSpace space = box();
  OptimizerSettings one = hybrid_settings();
  one.local_parallel = 1;
  auto alone = hybrid(space, one);
  const std::vector<LocalBatch> sequential = local_batches(*alone, space);
  auto side_by_side = hybrid(space, hybrid_settings());  // local_parallel 2 by default
  const std::vector<LocalBatch> parallel = local_batches(*side_by_side, space);
  // Alone, the first search's points are the batches asked while it was the only one started.
  std::vector<std::vector<double>> first;
  for (const LocalBatch& b : sequential) {
    REQUIRE(b.points.size() == 1);
    if (b.started == 1) first.push_back(b.points.front());
  }
  REQUIRE(first.size() >= 3);
  REQUIRE(parallel.size() >= first.size());
  // Side by side, it leads every batch (it started first) until it ends; two searches ran at once from the first batch.
  CHECK(parallel.front().started == 2);
  CHECK(parallel.front().points.size() == 2);
  for (std::size_t k = 0; k < first.size(); ++k) CHECK(parallel[k].points.front() == first[k]);
  CHECK(side_by_side->evaluations() <= 400);
  CHECK(side_by_side->converged());
  CHECK(side_by_side->best().fitness == Approx(0.01).epsilon(1e-4));
  // Fewer batches than the same points one at a time: the two searches shared them.
  CHECK(parallel.size() < sequential.size());
}

TEST_CASE("hybrid's concurrent searches fill the budget but the plain simulations' share", "[optimize][hybrid]") {
  const SearchSpace space = box();
  OptimizerSettings s = hybrid_settings();
  // The GA phase ends at 83 simulations (some candidates repeat): 5 left for batches of 2, and
  // local_parallel (2) kept for the plain simulations of the searches' best points.
  s.max_evaluations = 90;
  s.ga_fraction = 0.78;  // a GA phase of 70 simulations, as 0.8 of 88 was
  auto opt = hybrid(space, s);
  const std::vector<LocalBatch> batches = local_batches(*opt, space);
  REQUIRE(batches.size() == 3);
  CHECK(batches[0].points.size() == 2);
  CHECK(batches[1].points.size() == 2);
  CHECK(batches[2].points.size() == 1);  // what the budget still allows: the first search's point
  CHECK(batches[2].points.front() != batches[1].points.front());
  CHECK(opt->history()[opt->history().size() - 2].evaluations == 88);  // the last gradient batch
  CHECK_FALSE(opt->converged());
  CHECK_THAT(opt->message(), Catch::StartsWith("simulation budget used (88 of max_evaluations = 90, 2 kept"));
  // Then the plain batch: the two best points of the sensitivity runs, simulated again where
  // they have no plain record (here one is a search's start, a GA member: looked up).
  CHECK(opt->history().back().candidates == 2);
  CHECK(opt->evaluations() == 89);
}

TEST_CASE("hybrid says so where its GA leaves no room for a local search", "[optimize][hybrid]") {
  const SearchSpace space = box();
  OptimizerSettings s = hybrid_settings();
  s.max_evaluations = 30;
  s.ga_fraction = 0.8;
  auto opt = make_optimizer(space, s);
  while (!opt->done()) step(*opt, space);
  CHECK(opt->evaluations() <= 30);
  CHECK_FALSE(opt->converged());
  CHECK_THAT(opt->message(), Catch::Contains("no room for a local search after the GA"));
  CHECK_THAT(opt->message(), !Catch::Contains("kept for the plain simulations"));
  for (const GenerationRecord& r : opt->history()) CHECK_FALSE(local(r));  // GA generations only
}

TEST_CASE("hybrid resumes from its checkpoint state at every local batch of its concurrent searches",
          "[optimize][hybrid]") {
  const SearchSpace space = box();
  auto whole = hybrid(space, hybrid_settings());
  const std::vector<LocalBatch> batches = local_batches(*whole, space);
  REQUIRE(batches.size() >= 3);
  for (std::size_t stop = 0; stop < batches.size(); ++stop) {
    auto first = hybrid(space, hybrid_settings());
    while (!first->wants_gradients()) step(*first, space);
    for (std::size_t k = 0; k < stop; ++k) step(*first, space);
    const nlohmann::json state = first->save_state();
    first.reset();
    auto resumed = hybrid(space, hybrid_settings());
    resumed->restore_state(state);
    const std::vector<LocalBatch> rest = local_batches(*resumed, space);
    REQUIRE(rest.size() == batches.size() - stop);
    for (std::size_t k = 0; k < rest.size(); ++k) CHECK(rest[k].points == batches[stop + k].points);
    CHECK(resumed->history().back().best_x == whole->history().back().best_x);
    CHECK(resumed->evaluations() == whole->evaluations());
    CHECK(resumed->message() == whole->message());
  }
}
