// The one optimisation driver (docs/model.md#model-optimisation): an optimiser asked and
// told until it is done, its batches evaluated by an evaluator
// (analysis/evaluator.hpp: here with OpenMP, or on a Python executor), the
// checkpoint written after every generation and the caller told.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "swarmc/analysis/evaluator.hpp"
#include "swarmc/optimize/optimizer.hpp"

namespace swarmc {

class Checkpoint;

// Called after each generation; return false to stop the run.
using GenerationCallback = std::function<bool(const Optimizer&, const GenerationRecord&)>;

// Drives the optimiser until it is done: a batch that wants_gradients() by
// the evaluator's evaluate_gradients(), any other by its evaluate(). Failed
// simulations are infeasible, never fatal; the first failure's message is
// returned (empty if none failed). With a checkpoint (checkpoint.hpp), it is
// written after every generation with the first failure so far, before
// on_generation (so a run the callback stops resumes where it stopped), and
// the resumed checkpoint's first failure is the run's so far. Throws
// std::invalid_argument, before any work, for an evaluator of another problem
// (other free parameters or bounds, another cost of a candidate). An
// exception of the evaluator's propagates with its batch asked and not told;
// one of the callback's after its generation was told and checkpointed;
// either way the caller stop()s the run (its incumbent stays).
std::string run(Optimizer& optimizer, Evaluator& evaluator, const GenerationCallback& on_generation = {},
                const Checkpoint* checkpoint = nullptr);

// Several runs of one problem side by side (different seeds or methods): each
// round asks every run not yet done, evaluates all their batches as one (the
// plain ones in one evaluate(), those that want gradients in one
// evaluate_gradients(), in the runs' order) and tells each run its part, so
// small generations fill the threads. Each run's history is the one run()
// gives it alone, bit for bit (its batches and answers are the same).
// on_generation(run, record) after each batch a run is told, as run() calls
// it; false stops that run. Returns each run's first failure.
std::vector<std::string> run_many(const std::vector<Optimizer*>& optimizers, Evaluator& evaluator,
                                  const GenerationCallback& on_generation = {});

// The same with the OpenMP evaluator of `problem` over `threads` threads.
std::string run(Optimizer& optimizer, const Problem& problem, const GenerationCallback& on_generation = {},
                int threads = 0, const Checkpoint* checkpoint = nullptr);

}  // namespace swarmc
