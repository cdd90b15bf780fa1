#include "swarmc/optimize/driver.hpp"

#include "swarmc/optimize/checkpoint.hpp"

namespace swarmc {

std::string run(Optimizer& optimizer, Evaluator& evaluator, const GenerationCallback& on_generation,
                const Checkpoint* checkpoint) {
  std::string first_failure = checkpoint ? checkpoint->first_failure() : "";
  while (!optimizer.done()) {
    const std::vector<std::vector<double>> batch = optimizer.ask();
    if (batch.empty()) break;
    std::vector<Evaluation> evals;
    if (optimizer.wants_gradients()) {
      const std::vector<GradientEvaluation> gradients = evaluator.evaluate_gradients(batch);
      for (const GradientEvaluation& g : gradients) evals.push_back(g.evaluation);
      optimizer.tell_gradients(gradients);
    } else {
      evals = evaluator.evaluate(batch);
    }
    std::vector<double> fitness(evals.size()), violation(evals.size());
    for (std::size_t k = 0; k < evals.size(); ++k) {
      fitness[k] = evals[k].fitness;
      violation[k] = evals[k].violation;
      if (evals[k].failed && first_failure.empty()) first_failure = evals[k].error;
    }
    optimizer.tell(fitness, violation);
    if (checkpoint) checkpoint->write(optimizer, first_failure);
    if (on_generation && !on_generation(optimizer, optimizer.history().back()))
      optimizer.stop("stopped by the caller after generation " + std::to_string(optimizer.generations() - 1));
  }
  return first_failure;
}

std::string run(Optimizer& optimizer, const Problem& problem, const GenerationCallback& on_generation, int threads,
                const Checkpoint* checkpoint) {
  LocalEvaluator local(problem, threads);
  return run(optimizer, local, on_generation, checkpoint);
}

}  // namespace swarmc
