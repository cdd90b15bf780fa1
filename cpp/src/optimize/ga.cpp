#include "swarmc/optimize/ga.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "swarmc/optimize/checkpoint.hpp"
#include "swarmc/optimize/genetic_operators.hpp"
#include "swarmc/optimize/optimizer.hpp"
#include "swarmc/optimize/unit_box.hpp"
#include "swarmc/scenario/optimizer_methods.hpp"

namespace swarmc {

namespace {

// Distribution indices of the operators: children near their parents, as is
// usual for SBX and polynomial mutation.
constexpr double kCrossoverEta = 15.0, kMutationEta = 20.0;
constexpr double kCrossoverRate = 0.9;
// Generations without improvement before a restart.
constexpr long kStallGenerations = 8;

// Whether the method's table lists the option.
bool reads_option(const char* method, const std::string& key) {
  const OptimizerMethod* m = find_optimizer_method(method);
  if (m)
    for (const OptionDefault& d : m->options)
      if (d.key == key) return true;
  return false;
}

}  // namespace

RealGA::RealGA(const SearchSpace& space, const OptimizerSettings& s, const char* method)
    : method_(method),
      space_(space),
      population_size_(integer_option(method, s, "population", space.dimension())),
      elitism_(integer_option(method, s, "elitism", space.dimension())),
      max_generations_(reads_option(method, "max_generations")
                           ? integer_option(method, s, "max_generations", space.dimension())
                           : 0),
      mutation_rate_(real_option(method, s, "mutation_rate", space.dimension())),
      tolerance_(real_option(method, s, "tolerance", space.dimension())) {
  check_population_options(population_size_, elitism_, s.max_evaluations, swarmc::simulations_per_candidate(s));
}

std::size_t RealGA::tournament(Random& rng) const {
  const std::size_t n = population_.size();
  const auto a = static_cast<std::size_t>(rng.below(n));
  auto b = static_cast<std::size_t>(rng.below(n - 1));
  if (b >= a) ++b;
  return better(population_[b], population_[a]) ? b : a;
}

std::vector<std::vector<double>> RealGA::propose(const Optimizer&, Random& rng) {
  const auto P = static_cast<std::size_t>(population_size_);
  const std::size_t n = space_.dimension();
  offspring_.clear();
  if (population_.size() < P) {
    // A fresh population: at the start the initial set and uniform members;
    // after a restart, members drawn around the incumbent (the elites are kept).
    if (centre_.empty()) offspring_.push_back(to_unit(space_, space_.initial));
    while (population_.size() + offspring_.size() < P) {
      std::vector<double> u(n);
      for (std::size_t j = 0; j < n; ++j) {
        const double r = rng.uniform();
        u[j] = centre_.empty() ? r : std::clamp(centre_[j] + radius_ * (2.0 * r - 1.0), 0.0, 1.0);
      }
      offspring_.push_back(std::move(u));
    }
  } else {
    std::vector<double> c1, c2;
    while (offspring_.size() < P) {
      const std::vector<double> p1 = to_unit(space_, population_[tournament(rng)].x);
      const std::vector<double> p2 = to_unit(space_, population_[tournament(rng)].x);
      if (rng.bernoulli(kCrossoverRate)) {
        sbx_crossover(p1, p2, kCrossoverEta, rng, c1, c2);
      } else {
        c1 = p1;
        c2 = p2;
      }
      polynomial_mutation(c1, mutation_rate_, kMutationEta, rng);
      polynomial_mutation(c2, mutation_rate_, kMutationEta, rng);
      offspring_.push_back(c1);
      if (offspring_.size() < P) offspring_.push_back(c2);
    }
  }
  std::vector<std::vector<double>> xs;
  for (const std::vector<double>& u : offspring_) xs.push_back(from_unit(space_, u));
  return xs;
}

std::optional<RunEnd> RealGA::update(const std::vector<Candidate>& batch, const Optimizer& run, Random&) {
  // (mu + lambda): the best P of the current population and the children.
  std::vector<Candidate> pool = population_;
  pool.insert(pool.end(), batch.begin(), batch.end());
  std::stable_sort(pool.begin(), pool.end(), better);
  pool.resize(std::min(pool.size(), static_cast<std::size_t>(population_size_)));
  population_ = std::move(pool);

  const Candidate& lead = population_.front();
  const double incumbent = lead.feasible() ? lead.fitness : INFINITY;
  if (incumbent < stalled_best_ - tolerance_ * std::fabs(stalled_best_) || !std::isfinite(stalled_best_)) {
    if (std::isfinite(incumbent)) stalled_best_ = incumbent;
    stalled_ = 0;
  } else {
    ++stalled_;
  }
  if (max_generations_ > 0 && run.generations() >= max_generations_)
    return RunEnd{false, "max_generations = " + std::to_string(max_generations_) + " reached"};
  if (stalled_ >= kStallGenerations || equally_fit(population_, tolerance_)) restart();
  return std::nullopt;
}

void RealGA::restart() {
  centre_ = to_unit(space_, population_.front().x);
  radius_ = restarts_ == 0 ? 0.25 : std::max(0.02, 0.5 * radius_);
  population_.resize(static_cast<std::size_t>(elitism_));
  stalled_ = 0;
  ++restarts_;
}

nlohmann::json RealGA::save_state() const {
  return {{"population", candidates_json(population_)},
          {"offspring", exact_json(offspring_)},
          {"centre", exact_json(centre_)},
          {"radius", exact_json(radius_)},
          {"stalled_best", exact_json(stalled_best_)},
          {"stalled", stalled_},
          {"restarts", restarts_}};
}

void RealGA::restore_state(const nlohmann::json& j) {
  const std::size_t n = space_.dimension();
  std::vector<Candidate> population = candidates_from_json(j.at("population"), "population", n);
  expect_state(population.size() <= static_cast<std::size_t>(population_size_), "population: too many members");
  std::vector<std::vector<double>> offspring = exact_points(j.at("offspring"), "offspring", n);
  std::vector<double> centre = exact_doubles(j.at("centre"), "centre");
  expect_state(centre.empty() || centre.size() == n, "centre: wrong size");
  const double radius = exact_double(j.at("radius"), "radius");
  expect_state(std::isfinite(radius) && radius >= 0, "radius: must be finite and not negative");
  const double stalled_best = exact_double(j.at("stalled_best"), "stalled_best");
  const long stalled = state_count(j, "stalled"), restarts = state_count(j, "restarts");
  population_ = std::move(population);
  offspring_ = std::move(offspring);
  centre_ = std::move(centre);
  radius_ = radius;
  stalled_best_ = stalled_best;
  stalled_ = stalled;
  restarts_ = restarts;
}

}  // namespace swarmc
