#include "swarmc/evaluate.hpp"

#include <omp.h>

#include <stdexcept>

#include "swarmc/parameters.hpp"

namespace swarmc {

Problem::Problem(Scenario scenario, SolverOptions options)
    : scenario_(std::move(scenario)), options_(std::move(options)) {
  scenario_.validate();
  // The optimiser needs only the totals and the margins, not samples.
  options_.outputs = std::vector<double>{};
  for (const Bound& b : scenario_.optimizer.bounds) {
    const double x0 = get_parameter(scenario_, b.name);
    if (!(x0 >= b.lower && x0 <= b.upper))
      throw ScenarioError(parameter_info(b.name).key + " = " + show_number(x0) + ": the initial set lies outside " +
                          "optimizer.bounds." + b.name + " = [" + show_number(b.lower) + ", " +
                          show_number(b.upper) + "]");
    space_.names.push_back(b.name);
    space_.lower.push_back(b.lower);
    space_.upper.push_back(b.upper);
    space_.initial.push_back(x0);
  }
}

Scenario Problem::scenario_at(const std::vector<double>& x) const {
  if (x.size() != space_.dimension())
    throw std::invalid_argument("x has " + std::to_string(x.size()) + " values: expected " +
                                std::to_string(space_.dimension()) + " (one per free parameter)");
  Scenario s = scenario_;
  for (std::size_t j = 0; j < x.size(); ++j) set_parameter(s, space_.names[j], x[j]);
  return s;
}

Evaluation Problem::evaluate(const std::vector<double>& x) const {
  Evaluation e;
  try {
    const SimulationResult r = simulate(scenario_at(x), options_);
    e.fitness = r.total_fuel;
    e.violation = r.violation;
    e.failed = false;
  } catch (const std::exception& err) {
    e.error = err.what();
  }
  return e;
}

int checked_threads(long long threads, const std::string& key) {
  if (threads < 0 || threads > kMaxThreads)
    throw std::invalid_argument(key + " = " + std::to_string(threads) + ": must be in [1, " +
                                std::to_string(kMaxThreads) + "]");
  return static_cast<int>(threads);
}

std::vector<Evaluation> evaluate_batch(const Problem& problem, const std::vector<std::vector<double>>& candidates,
                                       int threads) {
  checked_threads(threads);
  std::vector<Evaluation> out(candidates.size());
  const long n = static_cast<long>(candidates.size());
  const int team = threads > 0 ? threads : omp_get_max_threads();
  // Dynamic schedule: simulation costs differ widely between candidates.
#pragma omp parallel for schedule(dynamic, 1) num_threads(team)
  for (long k = 0; k < n; ++k) out[static_cast<std::size_t>(k)] = problem.evaluate(candidates[static_cast<std::size_t>(k)]);
  return out;
}

}  // namespace swarmc
