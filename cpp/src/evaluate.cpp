#include "swarmc/evaluate.hpp"

#include <omp.h>

#include <functional>
#include <iterator>
#include <stdexcept>

#include "swarmc/parameters.hpp"
#include "swarmc/robust.hpp"
#include "swarmc/uncertainty.hpp"

namespace swarmc {
namespace {

// body(k) for k in [0, n) over `threads` OpenMP threads (0: OpenMP's default).
// Dynamic schedule: simulation costs differ widely between jobs.
void parallel_for(std::size_t n, int threads, const std::function<void(std::size_t)>& body) {
  if (threads != 0) checked_threads(threads);
  const long count = static_cast<long>(n);
  const int team = threads > 0 ? threads : omp_get_max_threads();
#pragma omp parallel for schedule(dynamic, 1) num_threads(team)
  for (long k = 0; k < count; ++k) body(static_cast<std::size_t>(k));
}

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

int checked_threads(long long threads, const std::string& key, const std::string& shown) {
  if (threads < 1 || threads > kMaxThreads)
    throw std::invalid_argument(key + " = " + (shown.empty() ? std::to_string(threads) : shown) +
                                ": must be in [1, " + std::to_string(kMaxThreads) + "]");
  return static_cast<int>(threads);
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

std::vector<BatchOutcome> simulate_batch(const std::vector<SimulationChunk>& chunks, const SolverOptions& options,
                                         int threads) {
  struct Job {
    const SimulationChunk* chunk;
    const std::vector<double>* row;
    const std::int64_t* sample;  // nullptr: the scenario itself
  };
  std::vector<Job> jobs;
  for (const SimulationChunk& c : chunks) {
    if (!c.samples.empty() && c.samples.size() != c.rows.size())
      throw std::invalid_argument("a batch chunk has " + std::to_string(c.samples.size()) + " samples for " +
                                  std::to_string(c.rows.size()) + " rows (one per row, or none)");
    if (!c.samples.empty() && !c.scenario.uncertainty)
      throw std::invalid_argument("a batch chunk runs samples of a scenario without an [uncertainty] table");
    for (std::size_t r = 0; r < c.rows.size(); ++r) {
      const std::vector<double>& row = c.rows[r];
      if (row.size() != c.names.size())
        throw std::invalid_argument("a batch row has " + std::to_string(row.size()) + " values: expected " +
                                    std::to_string(c.names.size()) + " (one per name)");
      jobs.push_back({&c, &row, c.samples.empty() ? nullptr : &c.samples[r]});
    }
  }
  std::vector<BatchOutcome> out(jobs.size());
  parallel_for(jobs.size(), threads, [&](std::size_t k) {
    BatchOutcome& o = out[k];
    try {
      Scenario s = jobs[k].chunk->scenario;
      for (std::size_t j = 0; j < jobs[k].row->size(); ++j)
        set_parameter(s, jobs[k].chunk->names[j], (*jobs[k].row)[j], "params." + jobs[k].chunk->names[j]);
      s.validate();
      if (jobs[k].sample) s = sample_scenario(s, *jobs[k].sample, jobs[k].chunk->sample_seed);
      o.result = simulate(s, options);
      o.scenario = std::move(s);
    } catch (const std::exception& err) {
      o.error = err.what();
    }
  });
  return out;
}

}  // namespace swarmc
