// The paper's genetic algorithm (docs/model.md#model-optimisation, method "paper-ga"):
// B-bit binary genes, the two fittest as parents, single-point crossover on
// the whole chromosome, bit-flip mutation, elitism k, stop when the
// population is equally fit.
#pragma once

#include <vector>

#include "swarmc/optimize/genetic_operators.hpp"
#include "swarmc/optimize/algorithm.hpp"
#include "swarmc/scenario/scenario.hpp"

namespace swarmc {

class PaperGA : public Algorithm {
 public:
  static constexpr const char* kName = "paper-ga";
  // Reads the options and defaults that optimizer_methods() lists for kName.
  PaperGA(const SearchSpace& space, const OptimizerSettings& settings);
  const char* name() const override { return kName; }

  long population_size() const { return population_size_; }
  int bits() const { return coding_.bits; }
  double mutation_rate() const { return mutation_rate_; }
  long elitism() const { return elitism_; }
  long max_generations() const { return max_generations_; }
  double tolerance() const { return tolerance_; }

  std::vector<std::vector<double>> propose(const Optimizer& run, Random& rng) override;
  std::optional<RunEnd> update(const std::vector<Candidate>& generation, const Optimizer& run, Random& rng) override;
  std::vector<Candidate> population() const override { return population_; }
  nlohmann::json save_state() const override;
  void restore_state(const nlohmann::json& state) override;

 private:
  SearchSpace space_;
  BinaryCoding coding_;
  long population_size_, elitism_, max_generations_;
  double mutation_rate_, tolerance_;
  // The current population, best first, with its chromosomes.
  std::vector<Candidate> population_;
  std::vector<Chromosome> genomes_, children_;
};

}  // namespace swarmc
