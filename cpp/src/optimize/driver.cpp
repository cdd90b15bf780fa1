#include "swarmc/optimize/driver.hpp"

#include <algorithm>
#include <iterator>
#include <stdexcept>

#include "swarmc/optimize/checkpoint.hpp"

namespace swarmc {
namespace {

// Tells the optimiser its evaluated batch; the first failure is kept.
void tell(Optimizer& optimizer, const std::vector<Evaluation>& evals, std::string& first_failure) {
  std::vector<double> fitness(evals.size()), violation(evals.size());
  for (std::size_t k = 0; k < evals.size(); ++k) {
    fitness[k] = evals[k].fitness;
    violation[k] = evals[k].violation;
    if (evals[k].failed && first_failure.empty()) first_failure = evals[k].error;
  }
  optimizer.tell(fitness, violation);
}

// The evaluator's problem must be the optimiser's: a batch of another space would be
// simulated as the wrong parameters (or refused, every candidate failing).
void check_evaluator(const Optimizer& optimizer, const Evaluator& evaluator) {
  const Problem* problem = evaluator.problem_evaluated();
  if (!problem) return;
  const SearchSpace &mine = optimizer.space(), &its = problem->space();
  if (mine.names != its.names || mine.lower != its.lower || mine.upper != its.upper)
    throw std::invalid_argument("evaluator: its problem's free parameters or bounds are not the optimiser's");
  const long per_candidate = problem->robust() ? static_cast<long>(problem->robust()->samples) : 1;
  if (per_candidate != optimizer.simulations_per_candidate())
    throw std::invalid_argument("evaluator: its problem's candidate costs " + std::to_string(per_candidate) +
                                " simulations, the optimiser's " +
                                std::to_string(optimizer.simulations_per_candidate()));
}

void call_back(Optimizer& optimizer, const GenerationCallback& on_generation) {
  if (on_generation && !on_generation(optimizer, optimizer.history().back()))
    optimizer.stop("stopped by the caller after generation " + std::to_string(optimizer.generations() - 1));
}

}  // namespace

std::string run(Optimizer& optimizer, Evaluator& evaluator, const GenerationCallback& on_generation,
                const Checkpoint* checkpoint) {
  check_evaluator(optimizer, evaluator);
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
    tell(optimizer, evals, first_failure);
    if (checkpoint) checkpoint->write(optimizer, first_failure);
    call_back(optimizer, on_generation);
  }
  return first_failure;
}

std::vector<std::string> run_many(const std::vector<Optimizer*>& optimizers, Evaluator& evaluator,
                                  const GenerationCallback& on_generation) {
  for (const Optimizer* o : optimizers) check_evaluator(*o, evaluator);
  std::vector<std::string> failures(optimizers.size());
  for (;;) {
    // This round's batches: each run's, in the runs' order, split by whether it wants gradients.
    std::vector<std::size_t> plain_runs, gradient_runs;
    std::vector<std::vector<double>> plain, with_gradients;
    std::vector<std::size_t> plain_sizes, gradient_sizes;
    for (std::size_t r = 0; r < optimizers.size(); ++r) {
      if (optimizers[r]->done()) continue;
      std::vector<std::vector<double>> batch = optimizers[r]->ask();
      if (batch.empty()) continue;
      const bool gradients = optimizers[r]->wants_gradients();
      (gradients ? gradient_runs : plain_runs).push_back(r);
      (gradients ? gradient_sizes : plain_sizes).push_back(batch.size());
      std::vector<std::vector<double>>& into = gradients ? with_gradients : plain;
      into.insert(into.end(), std::make_move_iterator(batch.begin()), std::make_move_iterator(batch.end()));
    }
    if (plain_runs.empty() && gradient_runs.empty()) break;
    const std::vector<Evaluation> evals = plain.empty() ? std::vector<Evaluation>{} : evaluator.evaluate(plain);
    const std::vector<GradientEvaluation> gradients =
        with_gradients.empty() ? std::vector<GradientEvaluation>{} : evaluator.evaluate_gradients(with_gradients);
    std::size_t at = 0;
    for (std::size_t k = 0; k < gradient_runs.size(); ++k) {
      Optimizer& opt = *optimizers[gradient_runs[k]];
      const std::vector<GradientEvaluation> part(gradients.begin() + static_cast<long>(at),
                                                 gradients.begin() + static_cast<long>(at + gradient_sizes[k]));
      at += gradient_sizes[k];
      std::vector<Evaluation> plain_part;
      for (const GradientEvaluation& g : part) plain_part.push_back(g.evaluation);
      opt.tell_gradients(part);
      tell(opt, plain_part, failures[gradient_runs[k]]);
    }
    at = 0;
    for (std::size_t k = 0; k < plain_runs.size(); ++k) {
      const std::vector<Evaluation> part(evals.begin() + static_cast<long>(at),
                                         evals.begin() + static_cast<long>(at + plain_sizes[k]));
      at += plain_sizes[k];
      tell(*optimizers[plain_runs[k]], part, failures[plain_runs[k]]);
    }
    // The callbacks in the runs' order, after every run of the round was told.
    for (std::size_t r = 0; r < optimizers.size(); ++r)
      if (std::find(plain_runs.begin(), plain_runs.end(), r) != plain_runs.end() ||
          std::find(gradient_runs.begin(), gradient_runs.end(), r) != gradient_runs.end())
        call_back(*optimizers[r], on_generation);
  }
  return failures;
}

std::string run(Optimizer& optimizer, const Problem& problem, const GenerationCallback& on_generation, int threads,
                const Checkpoint* checkpoint) {
  LocalEvaluator local(problem, threads);
  return run(optimizer, local, on_generation, checkpoint);
}

}  // namespace swarmc
