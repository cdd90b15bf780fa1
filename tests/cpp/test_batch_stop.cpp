// Stopping a batch (simulate/batch.hpp): the installed check and a
// progress that throws stop every thread's simulations within a few of its
// checks, and are asked only on the batch's own thread.
#include <catch2/catch.hpp>
#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>

#include "swarmc/analysis/ensemble.hpp"
#include "swarmc/analysis/evaluate.hpp"
#include "swarmc/analysis/gradient_evaluation.hpp"
#include "swarmc/simulate/batch.hpp"

using namespace swarmc;

namespace {

// The paper's swarm with dispersions: about 20 ms a sample, so 4,000 samples take a minute.
Scenario dispersed() {
  Scenario s = Scenario::paper();
  s.uncertainty = Uncertainty{};
  s.uncertainty->launch_position = 0.02;
  s.uncertainty->obstacle_position = 0.5;
  return s;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Installs `check` for the scope of a test (the batches of every test after see none).
struct Installed {
  explicit Installed(std::function<bool()> check) { set_batch_interrupt(std::move(check)); }
  ~Installed() { set_batch_interrupt({}); }
};

}  // namespace

TEST_CASE("the installed check stops a batch on every thread, asked on the batch's thread only", "[batch]") {
  const auto t0 = std::chrono::steady_clock::now();
  const std::thread::id caller = std::this_thread::get_id();
  std::atomic<bool> elsewhere{false};
  std::atomic<int> asked{0};
  const Installed installed([&] {
    if (std::this_thread::get_id() != caller) elsewhere = true;
    ++asked;
    return seconds_since(t0) > 0.3;
  });
  const Problem problem(dispersed());
  // 4,000 validation samples on two threads: a minute of work, stopped after 0.3 s.
  CHECK_THROWS_AS(evaluate_samples(problem, {problem.space().initial}, 4000, std::nullopt, 2), SimulationInterrupted);
  const double took = seconds_since(t0);
  CHECK(took < 0.3 + 1.0);  // a few checks of 20 ms, a loaded machine's margin
  CHECK_FALSE(elsewhere);
  CHECK(asked > 2);
}

TEST_CASE("a progress that throws stops an ensemble inside its first part, with its exception", "[batch][ensemble]") {
  const auto t0 = std::chrono::steady_clock::now();
  std::int64_t calls = 0, last_done = -1;
  // 20,000 samples: parts of 2,000, half a minute each on two threads.
  const EnsembleProgress stop_at = [&](std::int64_t done, std::int64_t total) {
    CHECK(total == 20000);
    CHECK(done >= last_done);
    last_done = done;
    ++calls;
    if (seconds_since(t0) > 0.3) throw std::range_error("stop");
  };
  CHECK_THROWS_AS(run_ensemble(dispersed(), 20000, std::nullopt, {}, {}, 2, stop_at), std::range_error);
  CHECK(seconds_since(t0) < 0.3 + 1.0);
  CHECK(calls >= 2);  // told within the part, every kBatchProgressSeconds
  CHECK(last_done < 2000);
}

TEST_CASE("a check that never stops leaves a batch's results bit for bit", "[batch]") {
  Scenario s = dispersed();
  s.simulation.t_final = 20.0;
  const Problem problem(s);
  const std::vector<std::vector<double>> x = {problem.space().initial};
  const auto plain = evaluate_samples(problem, x, 30, std::nullopt, 2);
  std::atomic<int> asked{0};
  const Installed installed([&] {
    ++asked;
    return false;
  });
  const auto checked = evaluate_samples(problem, x, 30, std::nullopt, 2);
  for (std::size_t k = 0; k < 30; ++k) {
    CHECK(checked[0][k].fitness == plain[0][k].fitness);
    CHECK(checked[0][k].violation == plain[0][k].violation);
  }
  CHECK(asked > 0);
}

TEST_CASE("the installed check stops a gradient batch (hybrid's local phase) inside its sensitivity runs",
          "[batch][hybrid]") {
  const auto t0 = std::chrono::steady_clock::now();
  const Installed installed([&] { return seconds_since(t0) > 0.3; });
  const Problem problem(Scenario::paper());
  // 200 sensitivity runs by the paper's seven free parameters on two threads: several seconds
  // of work (each run a few times a plain one's 7 ms), stopped after 0.3 s.
  const std::vector<std::vector<double>> candidates(200, problem.space().initial);
  CHECK_THROWS_AS(evaluate_gradients(problem, candidates, 2), SimulationInterrupted);
  CHECK(seconds_since(t0) < 0.3 + 1.0);  // a few checks of 20 ms, a loaded machine's margin
}

TEST_CASE("a gradient batch under a check that never stops: the bits of one without, at any thread count",
          "[batch][hybrid]") {
  const Problem problem(Scenario::paper());  // a run long enough (tens of ms) to ask the check inside it
  std::vector<std::vector<double>> candidates(3, problem.space().initial);
  candidates[1][0] *= 1.01;
  candidates[2][1] *= 0.99;
  const std::vector<GradientEvaluation> plain = evaluate_gradients(problem, candidates, 1);
  std::atomic<int> asked{0};
  const Installed installed([&] {
    ++asked;
    return false;
  });
  const std::vector<GradientEvaluation> checked = evaluate_gradients(problem, candidates, 2);
  REQUIRE(checked.size() == plain.size());
  for (std::size_t k = 0; k < plain.size(); ++k) {
    REQUIRE_FALSE(plain[k].evaluation.failed);
    CHECK(checked[k].evaluation.fitness == plain[k].evaluation.fitness);
    CHECK(checked[k].evaluation.violation == plain[k].evaluation.violation);
    CHECK(checked[k].fuel_gradient == plain[k].fuel_gradient);
    CHECK(checked[k].constraint_excess == plain[k].constraint_excess);
  }
  CHECK(asked > 0);
}

TEST_CASE("the installed check stops a batch whose own thread has no job left (its last jobs elsewhere)", "[batch]") {
  // Two jobs on two threads: the batch's thread takes one and ends it at once (once the other
  // thread has started the second: a long simulation), then only waits for it. The check, asked on
  // the batch's thread only, must still be asked while it waits.
  const std::thread::id caller = std::this_thread::get_id();
  std::atomic<bool> long_started{false}, interrupted{false};
  std::atomic<int> long_jobs{0};
  Scenario s = Scenario::paper();
  s.simulation.t_final = 3e5;  // a minute or more of integration
  const auto t0 = std::chrono::steady_clock::now();
  const Installed installed([&] { return seconds_since(t0) > 0.3; });
  CHECK_THROWS_AS(parallel_for(2, 2, [&](std::size_t) {
    if (std::this_thread::get_id() == caller) {
      const auto wait = std::chrono::steady_clock::now();
      while (!long_started && seconds_since(wait) < 5.0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      return;
    }
    long_started = true;
    ++long_jobs;
    try {
      simulate(s, {});
    } catch (const SimulationInterrupted&) {
      interrupted = true;
    }
  }), SimulationInterrupted);
  REQUIRE(long_jobs == 1);  // the case it is about: the long job ran on the other thread
  CHECK(interrupted);
  CHECK(seconds_since(t0) < 0.3 + 1.0);
}
