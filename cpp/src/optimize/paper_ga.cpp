#include "swarmc/optimize/paper_ga.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "swarmc/optimize/checkpoint.hpp"
#include "swarmc/optimize/optimizer.hpp"
#include "swarmc/scenario/optimizer_methods.hpp"

namespace swarmc {
namespace {

// A chromosome in a checkpoint: its bits as a string of 0s and 1s.
nlohmann::json chromosomes_json(const std::vector<Chromosome>& cs) {
  nlohmann::json out = nlohmann::json::array();
  for (const Chromosome& c : cs) {
    std::string bits;
    for (std::uint8_t b : c) bits += b ? '1' : '0';
    out.push_back(bits);
  }
  return out;
}

std::vector<Chromosome> chromosomes_from_json(const nlohmann::json& j, const std::string& what, std::size_t length) {
  expect_state(j.is_array(), what + ": expected an array");
  std::vector<Chromosome> out;
  for (const nlohmann::json& text : j) {
    expect_state(text.is_string() && text.get_ref<const std::string&>().size() == length &&
                     text.get_ref<const std::string&>().find_first_not_of("01") == std::string::npos,
                 what + ": expected strings of " + std::to_string(length) + " bits");
    Chromosome c;
    for (char bit : text.get_ref<const std::string&>()) c.push_back(bit == '1');
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace

PaperGA::PaperGA(const SearchSpace& space, const OptimizerSettings& s)
    : space_(space),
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

std::vector<std::vector<double>> PaperGA::propose(const Optimizer&, Random& rng) {
  const auto P = static_cast<std::size_t>(population_size_);
  children_.clear();
  if (population_.empty()) {
    // Generation 0: the user's initial set and P-1 random members.
    children_.push_back(coding_.encode(space_.initial));
    while (children_.size() < P) {
      Chromosome c(coding_.length());
      for (std::uint8_t& bit : c) bit = rng.bernoulli(0.5);
      children_.push_back(std::move(c));
    }
  } else {
    // The two fittest are the parents of every pair of children.
    Chromosome c1, c2;
    while (children_.size() < P) {
      single_point_crossover(genomes_[0], genomes_[1], rng, c1, c2);
      bit_flip_mutation(c1, mutation_rate_, rng);
      bit_flip_mutation(c2, mutation_rate_, rng);
      children_.push_back(c1);
      if (children_.size() < P) children_.push_back(c2);  // P odd: the last second child is dropped
    }
  }
  std::vector<std::vector<double>> xs;
  for (const Chromosome& c : children_) xs.push_back(coding_.decode(c));
  return xs;
}

std::optional<RunEnd> PaperGA::update(const std::vector<Candidate>& batch, const Optimizer& run, Random&) {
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
    return RunEnd{true, "population equally fit after " + std::to_string(run.generations()) + " generations"};
  if (run.generations() >= max_generations_)
    return RunEnd{false, "max_generations = " + std::to_string(max_generations_) + " reached"};
  return std::nullopt;
}

nlohmann::json PaperGA::save_state() const {
  return {{"population", candidates_json(population_)},
          {"genomes", chromosomes_json(genomes_)},
          {"children", chromosomes_json(children_)}};
}

void PaperGA::restore_state(const nlohmann::json& j) {
  const auto P = static_cast<std::size_t>(population_size_);
  std::vector<Candidate> population = candidates_from_json(j.at("population"), "population", space_.dimension());
  std::vector<Chromosome> genomes = chromosomes_from_json(j.at("genomes"), "genomes", coding_.length());
  std::vector<Chromosome> children = chromosomes_from_json(j.at("children"), "children", coding_.length());
  // update() pairs the members with their genomes and the batch with the children.
  expect_state(genomes.size() == population.size() && (population.empty() || population.size() == P),
               "population: " + std::to_string(population.size()) + " members and " +
                   std::to_string(genomes.size()) + " genomes, expected none or " + std::to_string(P) + " of each");
  expect_state(children.empty() || children.size() == P, "children: expected none or " + std::to_string(P));
  population_ = std::move(population);
  genomes_ = std::move(genomes);
  children_ = std::move(children);
}

}  // namespace swarmc
