// Method "hybrid", two phases composed as pagmo's meta-algorithms compose
// theirs: a global method (the real-coded GA of ga.hpp, with hybrid's
// options) for a share of the budget (ga_fraction of max_evaluations), then
// SLSQP (NLopt, local_search.hpp) with the exact gradients of the fuel and of
// the constraints (g <= 0, docs/model.md#model-sensitivities) from the global phase's best
// point and the next-best distinct members of its final population
// (Algorithm::population()), up to local_runs searches while the budget
// lasts; a search ends when SLSQP stops or its best feasible fuel has stalled.
// Up to local_parallel searches run at once, each in its own handoff thread:
// every batch of the local phase is the point each of them waits on (one
// sensitivity run each, evaluated in parallel; one simulation of the budget
// each), in the order the searches started. A search's points depend only on
// its own answers, so the run is the same at any thread count.
// The optimum is a plain simulation's (optimizer.hpp: a sensitivity run's record
// is never the incumbent): when the searches end, their best local_parallel
// points by the sensitivity runs' values are simulated plainly as one last
// batch, whose simulations the local phase leaves in the budget for it.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "swarmc/optimize/algorithm.hpp"
#include "swarmc/optimize/local_search.hpp"
#include "swarmc/scenario/scenario.hpp"

namespace swarmc {

class Hybrid : public Algorithm {
 public:
  static constexpr const char* kName = "hybrid";
  // The GA with hybrid's options as the global phase. Throws ScenarioError
  // for a robust problem ([optimizer.robust]): a chance constraint over
  // samples has no gradient.
  Hybrid(const SearchSpace& space, const OptimizerSettings& settings);
  // `global` as the global phase: it runs while the budget's ga_fraction
  // lasts, and its population gives the local searches their starts.
  Hybrid(const SearchSpace& space, const OptimizerSettings& settings, std::unique_ptr<Algorithm> global);
  ~Hybrid() override;
  const char* name() const override { return kName; }
  bool wants_gradients() const override { return local_phase_ && !resimulating_; }
  void tell_gradients(const std::vector<GradientEvaluation>& batch) override;
  // Throws ScenarioError under collisions model "lose": no sensitivity run
  // (every point of the local phase) can follow a craft that is lost.
  void check_problem(const Problem& problem) const override;
  std::vector<Candidate> population() const override { return global_->population(); }
  // Local searches started so far.
  long local_runs() const { return static_cast<long>(starts_.size()); }
  const Algorithm& global_phase() const { return *global_; }

  std::vector<std::vector<double>> propose(const Optimizer& run, Random& rng) override;
  std::optional<RunEnd> update(const std::vector<Candidate>& generation, const Optimizer& run, Random& rng) override;
  nlohmann::json save_state() const override;
  void restore_state(const nlohmann::json& state) override;

 private:
  // A search under way, waiting on `next` (unit coordinates).
  struct ActiveSearch {
    std::size_t start = 0;  // its index in starts_
    std::unique_ptr<LocalSearch> search;
    std::vector<double> next;  // empty until the search has asked for its next point
    long slot = -1;            // next's index in the pending batch; -1: left for a later batch
  };

  // Collects the next point of every search that has none, retires the ended
  // ones and starts new ones while slots and runs remain; finishes the run when
  // no search is left.
  std::optional<RunEnd> advance(const Optimizer& run);
  // Starts a search from the best population member distinct from every
  // earlier start and end; false when there is none (or local_runs are used).
  bool start_search();
  LocalAnswer answer_of(const GradientEvaluation& g) const;
  // The simulations the local phase may still take: the budget less what the plain batch keeps.
  long local_room(const Optimizer& run) const;
  // Keeps c among the best sensitivity-run points (by the feasibility rules) when it is one of them.
  void keep_finalist(const Candidate& c);
  // The searches are over (`why`): simulates the finalists plainly, or ends the run when there are none.
  std::optional<RunEnd> resimulate_finalists(bool converged, const std::string& why);

  SearchSpace space_;
  std::unique_ptr<Algorithm> global_;
  long ga_budget_, max_local_runs_, max_parallel_;
  bool local_phase_ = false;
  double scale_ = 1;                        // the objective's divisor: |fuel| of the GA's best
  std::vector<std::vector<double>> starts_, ends_;  // unit coordinates of each search
  std::vector<ActiveSearch> active_;        // in the order they started
  long batch_size_ = 0;                     // distinct points of the pending batch
  std::vector<GradientEvaluation> told_;    // the pending batch's gradients
  // The best local_parallel distinct points of the sensitivity runs, best first;
  // resimulating_: the pending batch is their plain simulation, then the run
  // ends with converged_end_ and end_message_.
  std::vector<Candidate> finalists_;
  bool resimulating_ = false, converged_end_ = false;
  std::string end_message_;
};

}  // namespace swarmc
