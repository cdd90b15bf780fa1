// Method "hybrid" reports a plain simulation's optimum: the sensitivity runs of
// its local phase are told values a little off the plain ones (as an adaptive
// integration with another step sequence is), and the result must carry the
// plain values only.
#include <catch2/catch.hpp>
#include <cmath>

#include "hybrid_box.hpp"
#include "swarmc/optimize/checkpoint.hpp"
#include "swarmc/optimize/hybrid.hpp"
#include "swarmc/optimize/registry.hpp"

using namespace swarmc;

namespace {

// The plain simulation's fuel and violation (hybrid_box.hpp's problem).
std::pair<double, double> plain(const SearchSpace& space, const std::vector<double>& x) {
  const GradientEvaluation g = hybrid_box_gradients(space, x);
  return {g.evaluation.fitness, g.evaluation.violation};
}

// A sensitivity run: the exact gradients, but a fuel kBias below the plain one
// (had the incumbent taken it, best() would be below every plain value).
constexpr double kBias = 1e-7;
GradientEvaluation sensitivity_run(const SearchSpace& space, const std::vector<double>& x) {
  return hybrid_box_gradients(space, x, kBias);
}

// One ask/tell round: sensitivity runs when the optimiser wants gradients, plain ones otherwise.
void step(Optimizer& opt) {
  const SearchSpace& space = opt.space();
  const auto xs = opt.ask();
  REQUIRE_FALSE(xs.empty());
  std::vector<double> fit, vio;
  std::vector<GradientEvaluation> gs;
  for (const auto& x : xs) {
    if (opt.wants_gradients()) {
      gs.push_back(sensitivity_run(space, x));
      fit.push_back(gs.back().evaluation.fitness);
      vio.push_back(gs.back().evaluation.violation);
    } else {
      const auto [f, v] = plain(space, x);
      fit.push_back(f);
      vio.push_back(v);
    }
  }
  if (opt.wants_gradients()) opt.tell_gradients(gs);
  opt.tell(fit, vio);
}

OptimizerSettings settings() { return hybrid_box_settings(); }

}  // namespace

TEST_CASE("hybrid's optimum and history are plain simulations' values, bit for bit", "[optimize][hybrid]") {
  const SearchSpace space = hybrid_box();
  auto opt = make_optimizer(space, settings());
  while (!opt->done()) step(*opt);
  double ga_best = INFINITY;  // the incumbent after the GA phase's last generation (16 candidates)
  for (const GenerationRecord& r : opt->history())
    if (r.candidates > 2) ga_best = r.best;
  CHECK(opt->converged());
  CHECK_THAT(opt->message(), Catch::Contains("the optimum by plain simulations of the searches' best 2 point(s)"));
  CHECK(opt->evaluations() <= 400);
  REQUIRE(opt->best().feasible());
  CHECK(opt->best().fitness == plain(space, opt->best().x).first);
  CHECK(opt->best().fitness < ga_best);  // the local phase's gain, carried by the plain batch
  CHECK(opt->best().fitness == Approx(0.01).epsilon(1e-4));
  for (const GenerationRecord& r : opt->history()) CHECK(r.best == plain(space, r.best_x).first);
  // The last generation is the plain batch: local_parallel (2) points.
  CHECK(opt->history().back().candidates == 2);
}

TEST_CASE("hybrid resumes its plain batch from the checkpoint state to the same optimum", "[optimize][hybrid]") {
  const SearchSpace space = hybrid_box();
  auto whole = make_optimizer(space, settings());
  while (!whole->done()) step(*whole);
  // Up to the plain batch (the first batch after the gradient ones), asked but not told.
  auto first = make_optimizer(space, settings());
  bool local = false;
  while (!(local && !first->wants_gradients())) {
    step(*first);
    local |= first->wants_gradients();
  }
  first->ask();
  const nlohmann::json state = first->save_state();
  first.reset();
  // The sensitivity runs' points are in the state; one that names the incumbent is corrupt.
  REQUIRE(state.contains("sensitivity_only"));
  nlohmann::json corrupt = state;
  corrupt["sensitivity_only"].push_back(state["best"]["x"]);
  CHECK_THROWS_AS(make_optimizer(hybrid_box(), settings())->restore_state(corrupt), CheckpointError);
  auto resumed = make_optimizer(space, settings());
  resumed->restore_state(state);
  REQUIRE_FALSE(resumed->wants_gradients());
  while (!resumed->done()) step(*resumed);
  CHECK(resumed->best().fitness == whole->best().fitness);
  CHECK(resumed->best().x == whole->best().x);
  CHECK(resumed->evaluations() == whole->evaluations());
  CHECK(resumed->message() == whole->message());
  CHECK(resumed->history().size() == whole->history().size());
}

TEST_CASE("hybrid keeps the plain batch inside its budget", "[optimize][hybrid]") {
  const SearchSpace space = hybrid_box();
  for (long budget : {84L, 85L, 86L, 87L, 95L}) {
    OptimizerSettings s = settings();
    s.max_evaluations = budget;
    s.ga_fraction = 0.8;  // a GA phase of 68 to 83 simulations: little or no room after it
    auto opt = make_optimizer(space, s);
    while (!opt->done()) step(*opt);
    CHECK(opt->evaluations() <= budget);
    CHECK(opt->best().fitness == plain(space, opt->best().x).first);
  }
}
