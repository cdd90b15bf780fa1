#include "swarmc/optimize/paper_ga.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "swarmc/optimize/methods.hpp"

namespace swarmc {

PaperGA::PaperGA(const SearchSpace& space, const OptimizerSettings& s)
    : Optimizer(space, static_cast<long>(s.max_evaluations), static_cast<std::uint64_t>(s.seed)),
      coding_{&space_, 0},
      population_size_(integer_option(kName, s, "population", space.dimension())),
      elitism_(integer_option(kName, s, "elitism", space.dimension())),
      max_generations_(integer_option(kName, s, "max_generations", space.dimension())),
      mutation_rate_(real_option(kName, s, "mutation_rate", space.dimension())),
      tolerance_(real_option(kName, s, "tolerance", space.dimension())) {
  const std::int64_t bits = integer_option(kName, s, "bits", space.dimension());
  check_population_options(population_size_, elitism_, s.max_evaluations, swarmc::simulations_per_candidate(s));
  check_option_range("bits", OptionValue{bits});
  coding_.bits = static_cast<int>(bits);
}

std::vector<std::vector<double>> PaperGA::propose() {
  const auto P = static_cast<std::size_t>(population_size_);
  children_.clear();
  if (population_.empty()) {
    // Generation 0: the user's initial set and P-1 random members.
    children_.push_back(coding_.encode(space_.initial));
    while (children_.size() < P) {
      Chromosome c(coding_.length());
      for (std::uint8_t& bit : c) bit = rng_.bernoulli(0.5);
      children_.push_back(std::move(c));
    }
  } else {
    // The two fittest are the parents of every pair of children.
    Chromosome c1, c2;
    while (children_.size() < P) {
      single_point_crossover(genomes_[0], genomes_[1], rng_, c1, c2);
      bit_flip_mutation(c1, mutation_rate_, rng_);
      bit_flip_mutation(c2, mutation_rate_, rng_);
      children_.push_back(c1);
      if (children_.size() < P) children_.push_back(c2);  // P odd: the last second child is dropped
    }
  }
  std::vector<std::vector<double>> xs;
  for (const Chromosome& c : children_) xs.push_back(coding_.decode(c));
  return xs;
}

void PaperGA::update(const std::vector<Candidate>& batch) {
  // The next population: the best P of the children and the k best current members.
  std::vector<Candidate> pool = batch;
  std::vector<Chromosome> genes = children_;
  const auto elites = std::min(static_cast<std::size_t>(elitism_), population_.size());
  for (std::size_t k = 0; k < elites; ++k) {
    pool.push_back(population_[k]);
    genes.push_back(genomes_[k]);
  }
  std::vector<std::size_t> order(pool.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return better(pool[a], pool[b]); });
  order.resize(static_cast<std::size_t>(population_size_));
  population_.clear();
  genomes_.clear();
  for (std::size_t k : order) {
    population_.push_back(pool[k]);
    genomes_.push_back(genes[k]);
  }
  if (equally_fit(population_, tolerance_))
    finish(true, "population equally fit after " + std::to_string(generations()) + " generations");
  else if (generations() >= max_generations_)
    finish(false, "max_generations = " + std::to_string(max_generations_) + " reached");
}

}  // namespace swarmc
