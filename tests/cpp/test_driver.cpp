// The one driver with any evaluator, and hybrid as a composition of a global
// method and local searches (docs/architecture.md, "One driver").
#include <catch2/catch.hpp>

#include <memory>

#include "hybrid_box.hpp"
#include "swarmc/analysis/evaluator.hpp"
#include "swarmc/optimize/driver.hpp"
#include "swarmc/optimize/ga.hpp"
#include "swarmc/optimize/hybrid.hpp"
#include "swarmc/optimize/registry.hpp"

using namespace swarmc;

namespace {

// The analytic box of hybrid_box.hpp as an evaluator; every `fail_every`-th
// plain candidate fails with a message naming its call.
class BoxEvaluator : public Evaluator {
 public:
  explicit BoxEvaluator(SearchSpace space, long fail_every = 0) : space_(std::move(space)), fail_every_(fail_every) {}
  std::vector<Evaluation> evaluate(const std::vector<std::vector<double>>& batch) override {
    ++plain_batches;
    std::vector<Evaluation> out;
    for (const std::vector<double>& x : batch) {
      out.push_back(hybrid_box_gradients(space_, x).evaluation);
      if (fail_every_ > 0 && ++candidates % fail_every_ == 0) {
        out.back() = Evaluation{};
        out.back().error = "failed at candidate " + std::to_string(candidates);
      }
    }
    return out;
  }
  std::vector<GradientEvaluation> evaluate_gradients(const std::vector<std::vector<double>>& batch) override {
    ++gradient_batches;
    std::vector<GradientEvaluation> out;
    for (const std::vector<double>& x : batch) out.push_back(hybrid_box_gradients(space_, x));
    return out;
  }
  long plain_batches = 0, gradient_batches = 0, candidates = 0;

 private:
  SearchSpace space_;
  long fail_every_;
};

// The documented loop by hand: ask, evaluate (with the gradients when wanted), tell.
void by_hand(Optimizer& opt, BoxEvaluator& evaluator) {
  while (!opt.done()) {
    const auto xs = opt.ask();
    std::vector<Evaluation> evals;
    if (opt.wants_gradients()) {
      const std::vector<GradientEvaluation> gs = evaluator.evaluate_gradients(xs);
      for (const GradientEvaluation& g : gs) evals.push_back(g.evaluation);
      opt.tell_gradients(gs);
    } else {
      evals = evaluator.evaluate(xs);
    }
    std::vector<double> f, v;
    for (const Evaluation& e : evals) {
      f.push_back(e.fitness);
      v.push_back(e.violation);
    }
    opt.tell(f, v);
  }
}

}  // namespace

TEST_CASE("the driver with any evaluator is the documented ask/tell loop, bit for bit", "[optimize][driver]") {
  const SearchSpace space = hybrid_box();
  for (const char* method : {"ga", "paper-ga", "hybrid"}) {
    OptimizerSettings s = hybrid_box_settings();
    s.method = method;
    auto driven = make_optimizer(space, s), manual = make_optimizer(space, s);
    BoxEvaluator e1(space, 7), e2(space, 7);
    const std::string failure = run(*driven, e1);
    by_hand(*manual, e2);
    INFO(method);
    REQUIRE(driven->history().size() == manual->history().size());
    for (std::size_t g = 0; g < driven->history().size(); ++g) {
      CHECK(driven->history()[g].best_x == manual->history()[g].best_x);
      CHECK(driven->history()[g].evaluations == manual->history()[g].evaluations);
    }
    CHECK(driven->best().fitness == manual->best().fitness);  // bit for bit: the same calls in the same order
    CHECK(failure == "failed at candidate 7");                  // the first failure, not a later one
    // Only hybrid's local phase asks for gradients, and every batch went to the evaluator.
    CHECK((e1.gradient_batches > 0) == (std::string(method) == "hybrid"));
    CHECK(e1.plain_batches + e1.gradient_batches == driven->generations());
  }
}

TEST_CASE("a callback that returns false stops the driver after that generation", "[optimize][driver]") {
  const SearchSpace space = hybrid_box();
  OptimizerSettings s = hybrid_box_settings();
  s.method = "ga";
  auto opt = make_optimizer(space, s);
  BoxEvaluator evaluator(space);
  run(*opt, evaluator, [](const Optimizer&, const GenerationRecord& g) { return g.generation < 2; });
  CHECK(opt->done());
  CHECK(opt->generations() == 3);
  CHECK(opt->message() == "stopped by the caller after generation 2");
}

TEST_CASE("hybrid's global phase is the GA it holds, proposal for proposal", "[optimize][hybrid][driver]") {
  // The GA with hybrid's options, run alone, proposes what hybrid proposes until the local phase.
  const SearchSpace space = hybrid_box();
  const OptimizerSettings s = hybrid_box_settings();
  Optimizer hybrid(space, static_cast<long>(s.max_evaluations), static_cast<std::uint64_t>(s.seed),
                   std::make_unique<Hybrid>(space, s));
  Optimizer ga(space, static_cast<long>(s.max_evaluations), static_cast<std::uint64_t>(s.seed),
               std::make_unique<RealGA>(space, s, Hybrid::kName));
  CHECK(std::string(dynamic_cast<const Hybrid&>(hybrid.method()).global_phase().name()) == "hybrid");
  BoxEvaluator e1(space), e2(space);
  long generations = 0;
  while (!hybrid.wants_gradients()) {
    const auto a = hybrid.ask(), b = ga.ask();
    REQUIRE(a == b);
    const std::vector<Evaluation> ea = e1.evaluate(a), eb = e2.evaluate(b);
    std::vector<double> f, v;
    for (const Evaluation& e : ea) {
      f.push_back(e.fitness);
      v.push_back(e.violation);
    }
    hybrid.tell(f, v);
    ga.tell(f, v);
    ++generations;
  }
  // The GA phase took its share of the budget (ga_fraction 0.2 of 400), then the searches start
  // from the GA's population: hybrid's population is its global phase's.
  CHECK(hybrid.evaluations() >= 80);
  CHECK(generations >= 2);
  const std::vector<Candidate> mine = hybrid.method().population(), its = ga.method().population();
  REQUIRE(mine.size() == its.size());
  for (std::size_t k = 0; k < mine.size(); ++k) CHECK(mine[k].x == its[k].x);
}

TEST_CASE("runs side by side are each the run alone, bit for bit, in fewer batches", "[optimize][driver]") {
  const SearchSpace space = hybrid_box();
  std::vector<std::unique_ptr<Optimizer>> alone, together;
  std::vector<std::string> alone_failures;
  long alone_batches = 0, alone_calls = 0;
  const std::vector<std::pair<const char*, std::int64_t>> runs = {{"ga", 1}, {"ga", 2}, {"paper-ga", 3}, {"hybrid", 4}};
  for (const auto& [method, seed] : runs) {
    OptimizerSettings s = hybrid_box_settings();
    s.method = method;
    s.seed = seed;
    alone.push_back(make_optimizer(space, s));
    together.push_back(make_optimizer(space, s));
    BoxEvaluator e(space);
    alone_failures.push_back(
        run(*alone.back(), e, [&](const Optimizer&, const GenerationRecord&) { return ++alone_calls > 0; }));
    alone_batches += e.plain_batches + e.gradient_batches;
  }
  std::vector<Optimizer*> pointers;
  for (auto& o : together) pointers.push_back(o.get());
  // An evaluator that fails none (the box evaluator's failures count calls, which sharing reorders).
  BoxEvaluator shared(space);
  long called = 0;
  const std::vector<std::string> failures =
      run_many(pointers, shared, [&](const Optimizer&, const GenerationRecord&) { return ++called > 0; });
  for (std::size_t r = 0; r < runs.size(); ++r) {
    INFO(runs[r].first << " seed " << runs[r].second);
    const Optimizer &a = *alone[r], &b = *together[r];
    REQUIRE(a.history().size() == b.history().size());
    for (std::size_t g = 0; g < a.history().size(); ++g) {
      CHECK(a.history()[g].best_x == b.history()[g].best_x);
      CHECK(a.history()[g].best == b.history()[g].best);
    }
    CHECK(b.message() == a.message());
    CHECK(failures[r] == alone_failures[r]);
  }
  CHECK(called == alone_calls);  // after each batch told, as run() calls it
  // Each round one plain and at most one gradient batch: fewer calls than the runs alone made.
  CHECK(shared.plain_batches + shared.gradient_batches < alone_batches);
}
