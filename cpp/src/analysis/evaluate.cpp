#include "swarmc/analysis/evaluate.hpp"

#include <functional>
#include <iterator>
#include <stdexcept>

#include "swarmc/scenario/parameters.hpp"
#include "swarmc/analysis/robust.hpp"
#include "swarmc/scenario/uncertainty.hpp"

namespace swarmc {
namespace {

// One simulation's outcome; never throws (a bad scenario is a failure too).
Evaluation simulated(const std::function<Scenario()>& scenario, const SolverOptions& options) {
  Evaluation e;
  try {
    const SimulationResult r = simulate(scenario(), options);
    e.fitness = r.total_fuel;
    e.violation = r.violation;
    e.observables = r;
    e.failed = false;
  } catch (const std::exception& err) {
    e.error = err.what();
  }
  return e;
}

}  // namespace

Problem::Problem(Scenario scenario, SolverOptions options)
    : scenario_(std::move(scenario)), options_(std::move(options)) {
  scenario_.validate();
  // The optimiser needs only the totals and the margins, not samples.
  options_.outputs = std::vector<double>{};
  options_.output_count.reset();
  expanded_ = scenario_.expanded();
  validate(options_, expanded_);  // bad options are refused here, not by every candidate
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

Scenario Problem::scenario_at(const std::vector<double>& x) const { return at(scenario_, x); }

Scenario Problem::at(const Scenario& base, const std::vector<double>& x) const {
  if (x.size() != space_.dimension())
    throw std::invalid_argument("x has " + std::to_string(x.size()) + " values: expected " +
                                std::to_string(space_.dimension()) + " (one per free parameter)");
  Scenario s = base;
  for (std::size_t j = 0; j < x.size(); ++j) set_parameter(s, space_.names[j], x[j]);
  return s;
}

Evaluation Problem::evaluate(const std::vector<double>& x) const {
  if (const RobustSettings* r = robust())
    return robust_evaluation(evaluate_samples(*this, {x}, r->samples).front(), *r, scenario_.constraints);
  return simulated([&] { return at(expanded_, x); }, options_);
}

const RobustSettings* Problem::robust() const {
  return scenario_.optimizer.robust ? &*scenario_.optimizer.robust : nullptr;
}

std::vector<Evaluation> evaluate_batch(const Problem& problem, const std::vector<std::vector<double>>& candidates,
                                       int threads) {
  std::vector<Evaluation> out(candidates.size());
  if (const RobustSettings* r = problem.robust()) {
    const std::vector<std::vector<Evaluation>> samples = evaluate_samples(problem, candidates, r->samples, {}, threads);
    for (std::size_t k = 0; k < out.size(); ++k)
      out[k] = robust_evaluation(samples[k], *r, problem.scenario().constraints);
    return out;
  }
  parallel_for(candidates.size(), threads, [&](std::size_t k) { out[k] = problem.evaluate(candidates[k]); });
  return out;
}

std::vector<std::vector<Evaluation>> evaluate_samples(const Problem& problem,
                                                      const std::vector<std::vector<double>>& candidates,
                                                      std::int64_t count, std::optional<std::int64_t> seed,
                                                      int threads) {
  if (!problem.scenario().uncertainty)
    throw ScenarioError("uncertainty = {}: samples of a scenario need its [uncertainty] table");
  if (count < 0) throw std::invalid_argument("samples = " + std::to_string(count) + ": must not be negative");
  const auto n = static_cast<std::size_t>(count);
  std::vector<Evaluation> flat(candidates.size() * n);
  // Sample s of candidate c is a pure function of (seed, s) and c: any order, any thread.
  parallel_for(flat.size(), threads, [&](std::size_t k) {
    const std::vector<double>& x = candidates[k / n];
    const auto index = static_cast<std::int64_t>(k % n);
    flat[k] = simulated([&] { return sample_scenario(problem.scenario_at(x), index, seed); }, problem.options());
  });
  std::vector<std::vector<Evaluation>> out(candidates.size());
  for (std::size_t c = 0; c < out.size(); ++c)
    out[c].assign(std::make_move_iterator(flat.begin() + static_cast<long>(c * n)),
                  std::make_move_iterator(flat.begin() + static_cast<long>((c + 1) * n)));
  return out;
}

std::optional<SampleStatistics> validate_optimum(const Problem& problem, const std::vector<double>& x, int threads) {
  const RobustSettings* robust = problem.robust();
  if (!robust || robust->validation_samples == 0) return std::nullopt;
  const std::int64_t seed = validation_seed(problem.scenario().uncertainty->seed);
  const std::vector<std::vector<Evaluation>> samples =
      evaluate_samples(problem, {x}, robust->validation_samples, seed, threads);
  return sample_statistics(samples.front(), robust->alpha, problem.scenario().constraints);
}

}  // namespace swarmc
