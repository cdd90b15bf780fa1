// Method "hybrid": the real-coded GA (ga.hpp) for a share of the budget
// (ga_fraction of max_evaluations), then SLSQP (NLopt, local_search.hpp) with
// the exact gradients of the fuel and of the constraints (g <= 0, MODEL.md
// section 10) from the GA's best point, then from the next-best distinct
// members of its final population, up to local_runs searches, while the
// budget lasts. In the local phase every batch is one point that wants its
// gradients: one sensitivity run, one simulation of the budget, one
// generation of the history.
#pragma once

#include <memory>
#include <vector>

#include "swarmc/optimize/ga.hpp"
#include "swarmc/optimize/local_search.hpp"

namespace swarmc {

class HybridOptimizer : public RealGA {
 public:
  static constexpr const char* kName = "hybrid";
  // Throws ScenarioError for a robust problem ([optimizer.robust]): a chance
  // constraint over samples has no gradient.
  HybridOptimizer(const SearchSpace& space, const OptimizerSettings& settings);
  ~HybridOptimizer() override;
  const char* name() const override { return kName; }
  bool wants_gradients() const override { return local_phase_; }
  void tell_gradients(const std::vector<GradientEvaluation>& batch) override;
  // Local searches started so far.
  long local_runs() const { return static_cast<long>(starts_.size()); }

 protected:
  std::vector<std::vector<double>> propose() override;
  void update(const std::vector<Candidate>& batch) override;
  nlohmann::json save_method_state() const override;
  void restore_method_state(const nlohmann::json& state) override;

 private:
  // The search's next point (next_ set), else the next search's first point;
  // finishes the run when no search is left.
  void advance();
  // Starts a search from the best population member distinct from every
  // earlier start and end; false when there is none (or local_runs are used).
  bool start_search();
  LocalAnswer answer_of(const GradientEvaluation& g) const;

  long ga_budget_, max_local_runs_;
  bool local_phase_ = false;
  double scale_ = 1;                        // the objective's divisor: |fuel| of the GA's best
  std::vector<std::vector<double>> starts_, ends_;  // unit coordinates of each search
  std::vector<double> next_;                // the point the search waits on (unit)
  std::vector<GradientEvaluation> told_;    // the pending batch's gradients
  std::unique_ptr<LocalSearch> search_;
};

}  // namespace swarmc
