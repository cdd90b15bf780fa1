#include "swarmc/analysis/ensemble.hpp"

#include <omp.h>

#include <algorithm>
#include <numeric>

#include "swarmc/base/stopwatch.hpp"
#include "swarmc/analysis/evaluate.hpp"

namespace swarmc {

std::vector<double> EnsembleResult::fuel() const {
  std::vector<double> v;
  v.reserve(samples.size());
  for (const EnsembleSample& s : samples) v.push_back(s.fuel);
  return v;
}

std::vector<double> EnsembleResult::observed(const std::string& observable) const {
  const ObservableInfo& info = observable_table()[observable_index(observable)];
  std::vector<double> v;
  v.reserve(samples.size());
  for (const EnsembleSample& s : samples)
    v.push_back(s.failed ? std::numeric_limits<double>::quiet_NaN() : info.get(s.observables).value);
  return v;
}

std::vector<double> EnsembleResult::lost() const { return observed("lost"); }

std::int64_t EnsembleResult::violating() const {
  return std::count_if(samples.begin(), samples.end(), [](const EnsembleSample& s) { return !s.feasible; });
}

std::int64_t EnsembleResult::failed() const {
  return std::count_if(samples.begin(), samples.end(), [](const EnsembleSample& s) { return s.failed; });
}

Proportion EnsembleResult::p_violation() const {
  return wilson_interval(violating(), static_cast<std::int64_t>(samples.size()));
}

std::vector<std::pair<std::string, std::int64_t>> EnsembleResult::violations_by_constraint() const {
  std::vector<std::pair<std::string, std::int64_t>> counts;
  for (const ConstraintRule& rule : constraint_rules()) {
    std::int64_t k = 0;
    for (const EnsembleSample& s : samples)
      if (!s.failed && rule.violation(scenario.constraints, s.observables) > 0.0) ++k;
    counts.emplace_back(rule.name, k);
  }
  return counts;
}

namespace {
// The totals and the margins only, as the optimisers integrate.
SolverOptions without_outputs(SolverOptions options) {
  options.outputs = std::vector<double>{};
  options.output_count.reset();
  return options;
}
}  // namespace

EnsembleResult prepare_ensemble(const Scenario& scenario, std::optional<std::int64_t> samples,
                                std::optional<std::int64_t> seed,
                                const std::vector<std::pair<std::string, double>>& params, SolverOptions options) {
  if (!scenario.uncertainty) throw ScenarioError("the scenario has no [uncertainty] table: nothing to sample");
  EnsembleResult out;
  out.scenario = scenario;
  out.params = params;
  for (const auto& [name, value] : params) set_parameter(out.scenario, name, value, "params." + name);
  Uncertainty& u = *out.scenario.uncertainty;
  if (samples) u.samples = *samples;
  if (seed) u.seed = *seed;
  out.scenario.validate();
  options = without_outputs(std::move(options));
  validate(options, out.scenario);
  out.options = options;
  return out;
}

std::vector<EnsembleSample> ensemble_rows(const SimulationChunk& chunk, SolverOptions options, int threads,
                                          const BatchProgress& progress) {
  const std::vector<BatchOutcome> outcomes =
      simulate_batch({chunk}, without_outputs(std::move(options)), threads, progress);
  std::vector<EnsembleSample> rows(outcomes.size());
  for (std::size_t k = 0; k < outcomes.size(); ++k) {
    EnsembleSample& row = rows[k];
    if (!outcomes[k].result) {
      row.error = outcomes[k].error;
      continue;
    }
    const SimulationResult& r = *outcomes[k].result;
    row.fuel = r.total_fuel;
    row.delta_v = r.total_delta_v;
    row.violation = r.violation;
    row.feasible = r.feasible;
    row.failed = false;
    row.observables = r;
  }
  return rows;
}

EnsembleResult run_ensemble(const Scenario& scenario, std::optional<std::int64_t> samples,
                            std::optional<std::int64_t> seed,
                            const std::vector<std::pair<std::string, double>>& params, SolverOptions options,
                            int threads, const EnsembleProgress& progress) {
  if (!scenario.uncertainty) throw ScenarioError("the scenario has no [uncertainty] table: nothing to sample");
  if (threads != 0) checked_threads(threads);
  EnsembleResult out = prepare_ensemble(scenario, samples, seed, params, std::move(options));
  const std::int64_t total = out.scenario.uncertainty->samples;
  // Parts of many samples per thread between progress reports: the threads
  // idle only at the end of each part.
  const std::int64_t team = threads > 0 ? threads : omp_get_max_threads();
  const std::int64_t part = std::max<std::int64_t>(32 * team, (total + 9) / 10);
  out.samples.reserve(static_cast<std::size_t>(total));
  const Clock::time_point t0 = Clock::now();
  for (std::int64_t start = 0; start < total; start += part) {
    SimulationChunk chunk{out.scenario, {}, {}, {}, std::nullopt};
    const std::int64_t end = std::min(total, start + part);
    chunk.rows.resize(static_cast<std::size_t>(end - start));
    chunk.samples.resize(chunk.rows.size());
    std::iota(chunk.samples.begin(), chunk.samples.end(), start);
    // Progress (and with it Ctrl-C) is told inside a part too: a part may take minutes.
    const BatchProgress within = [&](std::size_t done, std::size_t) {
      progress(start + static_cast<std::int64_t>(done), total);
    };
    std::vector<EnsembleSample> rows = ensemble_rows(chunk, out.options, threads, progress ? within : BatchProgress());
    out.samples.insert(out.samples.end(), std::make_move_iterator(rows.begin()), std::make_move_iterator(rows.end()));
    if (progress) progress(end, total);
  }
  out.seconds = seconds_since(t0);
  return out;
}

}  // namespace swarmc
