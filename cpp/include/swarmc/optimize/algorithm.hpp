// An optimisation method as the run sees it (docs/model.md#model-optimisation): it proposes
// generations and learns from their outcomes; the Optimizer that owns it
// (optimizer.hpp) keeps everything methods share: the budget, the
// candidates simulated, the incumbent, the history and the random engine.
// A method holds only its own state, so one can run another as a phase
// (hybrid.hpp runs a GA, then local searches), as pagmo's meta-algorithms do.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "swarmc/analysis/evaluate.hpp"
#include "swarmc/analysis/gradient_evaluation.hpp"
#include "swarmc/base/random.hpp"
#include "swarmc/optimize/candidate.hpp"

namespace swarmc {

class Optimizer;

// Why a method ended the run.
struct RunEnd {
  bool converged = false;
  std::string message;
};

class Algorithm {
 public:
  Algorithm() = default;
  // A method's state may point into itself (paper-ga's coding reads its own space): never copied.
  Algorithm(const Algorithm&) = delete;
  Algorithm& operator=(const Algorithm&) = delete;
  virtual ~Algorithm() = default;
  virtual const char* name() const = 0;

  // The next generation (never empty), drawing every random number from `rng`
  // (the run's): called only while the run goes on.
  virtual std::vector<std::vector<double>> propose(const Optimizer& run, Random& rng) = 0;
  // The generation propose() gave, in its order, every candidate simulated
  // (the run's counters and history already count it); an end stops the run.
  virtual std::optional<RunEnd> update(const std::vector<Candidate>& generation, const Optimizer& run,
                                       Random& rng) = 0;

  // Whether the generation just proposed needs its gradients (optimizer.hpp's
  // wants_gradients), and those gradients, in its order.
  virtual bool wants_gradients() const { return false; }
  virtual void tell_gradients(const std::vector<GradientEvaluation>& batch);
  // Throws ScenarioError when the method cannot optimise the problem at all.
  virtual void check_problem(const Problem&) const {}
  // The method's population, best first by the feasibility rules (empty for a
  // method without one): where a method run after it as a phase starts.
  virtual std::vector<Candidate> population() const { return {}; }

  // The method's own state, every double exact (checkpoint.hpp);
  // restore_state() changes nothing when it throws CheckpointError.
  virtual nlohmann::json save_state() const = 0;
  virtual void restore_state(const nlohmann::json& state) = 0;
};

}  // namespace swarmc
