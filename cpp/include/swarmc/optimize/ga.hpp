// The default optimiser (method "ga"): a real-coded genetic algorithm for
// this problem. Binary tournaments by the feasibility rules, simulated binary
// crossover (SBX), polynomial mutation, (mu + lambda) survival, and a restart
// around the incumbent when the population stagnates.
#pragma once

#include <vector>

#include "swarmc/optimize/algorithm.hpp"
#include "swarmc/scenario/scenario.hpp"

namespace swarmc {

class RealGA : public Algorithm {
 public:
  static constexpr const char* kName = "ga";
  // Reads the options and defaults that optimizer_methods() lists for
  // `method` (kName, or a method that runs this GA as a phase: its options,
  // max_generations none unless the method reads it): elitism is the members
  // kept across a restart, max_generations none lets the budget decide,
  // tolerance is the relative improvement below which a generation counts as
  // stagnant.
  RealGA(const SearchSpace& space, const OptimizerSettings& settings, const char* method = kName);
  const char* name() const override { return method_; }
  long restarts() const { return restarts_; }

  std::vector<std::vector<double>> propose(const Optimizer& run, Random& rng) override;
  std::optional<RunEnd> update(const std::vector<Candidate>& generation, const Optimizer& run, Random& rng) override;
  std::vector<Candidate> population() const override { return population_; }
  nlohmann::json save_state() const override;
  void restore_state(const nlohmann::json& state) override;

 private:
  std::size_t tournament(Random& rng) const;
  void restart();

  const char* method_;
  SearchSpace space_;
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
