// The default optimiser (method "ga"): a real-coded genetic algorithm for
// this problem. Binary tournaments by the feasibility rules, simulated binary
// crossover (SBX), polynomial mutation, (mu + lambda) survival, and a restart
// around the incumbent when the population stagnates.
#pragma once

#include <vector>

#include "swarmc/optimize/optimizer.hpp"

namespace swarmc {

class RealGA : public Optimizer {
 public:
  static constexpr const char* kName = "ga";
  // Reads the options and defaults that optimizer_methods() lists for kName:
  // elitism is the members kept across a restart, max_generations none lets
  // the budget decide, tolerance is the relative improvement below which a
  // generation counts as stagnant.
  RealGA(const SearchSpace& space, const OptimizerSettings& settings);
  const char* name() const override { return kName; }
  long restarts() const { return restarts_; }

 protected:
  // For a method that runs this GA as a phase: its options and defaults are
  // `method`'s (max_generations none unless the method reads it).
  RealGA(const SearchSpace& space, const OptimizerSettings& settings, const char* method);
  // The population, best first by the feasibility rules.
  const std::vector<Candidate>& population() const { return population_; }
  std::vector<double> to_unit(const std::vector<double>& x) const;
  std::vector<double> from_unit(const std::vector<double>& u) const;
  std::vector<std::vector<double>> propose() override;
  void update(const std::vector<Candidate>& batch) override;
  nlohmann::json save_method_state() const override;
  void restore_method_state(const nlohmann::json& state) override;

 private:
  std::size_t tournament();
  void restart();

  long population_size_, elitism_, max_generations_;
  double mutation_rate_, tolerance_;
  std::vector<Candidate> population_;  // best first
  std::vector<std::vector<double>> offspring_;  // the pending batch, unit coordinates
  std::vector<double> centre_;  // restart: sample around this (unit), empty at start
  double radius_ = 0.5;         // restart sampling radius (unit box)
  double stalled_best_ = INFINITY;
  long stalled_ = 0, restarts_ = 0;
};

}  // namespace swarmc
