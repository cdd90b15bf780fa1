// What evaluates an optimiser's batches (docs/model.md#model-optimisation): the engine's
// own OpenMP evaluator, or one that hands the batch elsewhere (a Python
// executor through the bindings' trampoline) and may leave the gradients to
// the local one. The driver (optimize/driver.hpp) asks nothing else of it.
#pragma once

#include <vector>

#include "swarmc/analysis/evaluate.hpp"
#include "swarmc/analysis/gradient_evaluation.hpp"

namespace swarmc {

class Evaluator {
 public:
  virtual ~Evaluator() = default;
  // Each candidate's outcome, in order; a failed simulation is a failed
  // Evaluation, never an exception (an exception is the evaluator's own
  // failure, and ends the run).
  virtual std::vector<Evaluation> evaluate(const std::vector<std::vector<double>>& batch) = 0;
  // Each candidate by a sensitivity run (gradient_evaluation.hpp), in order.
  virtual std::vector<GradientEvaluation> evaluate_gradients(const std::vector<std::vector<double>>& batch) = 0;
  // The problem it evaluates, where it has one (the driver checks that it is
  // the optimiser's: the same free parameters and bounds, the same cost of a
  // candidate); nullptr for an evaluator of its own problem.
  virtual const Problem* problem_evaluated() const { return nullptr; }
};

// The problem's candidates simulated here, in parallel over `threads` OpenMP
// threads (0: OpenMP's default): evaluate_batch() and evaluate_gradients().
class LocalEvaluator : public Evaluator {
 public:
  LocalEvaluator(const Problem& problem, int threads) : problem_(problem), threads_(threads) {}
  std::vector<Evaluation> evaluate(const std::vector<std::vector<double>>& batch) override {
    return evaluate_batch(problem_, batch, threads_);
  }
  std::vector<GradientEvaluation> evaluate_gradients(const std::vector<std::vector<double>>& batch) override {
    return swarmc::evaluate_gradients(problem_, batch, threads_);
  }
  const Problem& problem() const { return problem_; }
  const Problem* problem_evaluated() const override { return &problem_; }
  int threads() const { return threads_; }

 private:
  const Problem& problem_;
  int threads_;
};

}  // namespace swarmc
