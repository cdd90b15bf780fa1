#include "swarmc/optimize/paper_ga.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace swarmc {

std::vector<double> BinaryCoding::decode(const Chromosome& c) const {
  const std::size_t n = space->dimension();
  const double top = std::ldexp(1.0, bits) - 1.0;  // exact: bits <= 32
  std::vector<double> x(n);
  for (std::size_t j = 0; j < n; ++j) {
    std::uint64_t k = 0;
    for (int b = 0; b < bits; ++b) k = (k << 1) | c[j * static_cast<std::size_t>(bits) + static_cast<std::size_t>(b)];
    const double lo = space->lower[j], hi = space->upper[j];
    x[j] = k == 0 ? lo : static_cast<double>(k) == top ? hi : lo + (hi - lo) * (static_cast<double>(k) / top);
  }
  return x;
}

Chromosome BinaryCoding::encode(const std::vector<double>& x) const {
  const std::size_t n = space->dimension();
  const double top = std::ldexp(1.0, bits) - 1.0;
  Chromosome c(length());
  for (std::size_t j = 0; j < n; ++j) {
    const double lo = space->lower[j], hi = space->upper[j];
    const double u = hi > lo ? std::clamp((x[j] - lo) / (hi - lo), 0.0, 1.0) : 0.0;
    auto k = static_cast<std::uint64_t>(std::llround(u * top));
    for (int b = bits - 1; b >= 0; --b, k >>= 1) c[j * static_cast<std::size_t>(bits) + static_cast<std::size_t>(b)] = k & 1u;
  }
  return c;
}

void crossover(const Chromosome& p1, const Chromosome& p2, Random& rng, Chromosome& c1, Chromosome& c2) {
  const std::size_t L = p1.size();
  const std::size_t cut = L > 1 ? 1 + static_cast<std::size_t>(rng.below(L - 1)) : 0;
  c1 = p1;
  c2 = p2;
  std::swap_ranges(c1.begin(), c1.begin() + static_cast<std::ptrdiff_t>(cut), c2.begin());
}

void mutate(Chromosome& c, double rate, Random& rng) {
  for (std::uint8_t& bit : c)
    if (rng.bernoulli(rate)) bit ^= 1u;
}

bool equally_fit(const std::vector<Candidate>& population, double tolerance) {
  double lo = INFINITY, hi = -INFINITY, sum = 0.0;
  for (const Candidate& c : population) {
    if (!c.feasible() || !std::isfinite(c.fitness)) return false;
    lo = std::min(lo, c.fitness);
    hi = std::max(hi, c.fitness);
    sum += c.fitness;
  }
  return hi - lo <= tolerance * std::fabs(sum / static_cast<double>(population.size()));
}

PaperGA::PaperGA(const SearchSpace& space, const OptimizerSettings& s)
    : Optimizer(space, static_cast<long>(s.max_evaluations), static_cast<std::uint64_t>(s.seed)),
      coding_{&space_, static_cast<int>(option_or(s.bits, 16))},
      population_size_(option_or(s.population, 5)),
      elitism_(option_or(s.elitism, 1)),
      max_generations_(option_or(s.max_generations, 200)),
      mutation_rate_(s.mutation_rate.value_or(0.01)),
      tolerance_(s.tolerance.value_or(1e-3)) {
  check_population_options(population_size_, elitism_, s.max_evaluations);
  if (coding_.bits < 1 || coding_.bits > 32)
    throw ScenarioError("optimizer.bits = " + std::to_string(coding_.bits) + ": must be between 1 and 32");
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
      crossover(genomes_[0], genomes_[1], rng_, c1, c2);
      mutate(c1, mutation_rate_, rng_);
      mutate(c2, mutation_rate_, rng_);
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
