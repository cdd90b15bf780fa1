// The paper's genetic algorithm (MODEL.md section 5, method "paper-ga"):
// B-bit binary genes, the two fittest as parents, single-point crossover on
// the whole chromosome, bit-flip mutation, elitism k, stop when the
// population is equally fit.
#pragma once

#include <cstdint>
#include <vector>

#include "swarmc/optimize/optimizer.hpp"

namespace swarmc {

using Chromosome = std::vector<std::uint8_t>;  // one 0/1 entry per bit, gene by gene, MSB first

// The binary coding of a search space with `bits` bits per parameter.
struct BinaryCoding {
  const SearchSpace* space;
  int bits;
  // Gene k in [0, 2^B - 1] maps linearly onto [lower, upper].
  std::vector<double> decode(const Chromosome& c) const;
  // The nearest chromosome to x (x clamped to the bounds).
  Chromosome encode(const std::vector<double>& x) const;
  std::size_t length() const { return space->dimension() * static_cast<std::size_t>(bits); }
};

// Single-point crossover: a random cut in [1, L-1], prefixes swapped.
void crossover(const Chromosome& p1, const Chromosome& p2, Random& rng, Chromosome& c1, Chromosome& c2);
// Flips each bit with probability rate.
void mutate(Chromosome& c, double rate, Random& rng);
// True when every member is feasible and (max - min) of the fitness <= tol |mean|.
bool equally_fit(const std::vector<Candidate>& population, double tolerance);

class PaperGA : public Optimizer {
 public:
  // Options: population (5), bits (16), mutation_rate (0.01), elitism (1),
  // max_generations (200), tolerance (1e-3), max_evaluations, seed.
  PaperGA(const SearchSpace& space, const OptimizerSettings& settings);
  const char* name() const override { return "paper-ga"; }

  long population_size() const { return population_size_; }
  int bits() const { return coding_.bits; }
  double mutation_rate() const { return mutation_rate_; }
  long elitism() const { return elitism_; }
  long max_generations() const { return max_generations_; }
  double tolerance() const { return tolerance_; }

 protected:
  std::vector<std::vector<double>> propose() override;
  void update(const std::vector<Candidate>& batch) override;

 private:
  BinaryCoding coding_;
  long population_size_, elitism_, max_generations_;
  double mutation_rate_, tolerance_;
  // The current population, best first, with its chromosomes.
  std::vector<Candidate> population_;
  std::vector<Chromosome> genomes_, children_;
};

}  // namespace swarmc
