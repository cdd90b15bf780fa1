// What the engine reports outside the process: a simulation's JSON summary and
// CSV series, an optimisation's JSON result. The CLI prints them; Python
// exposes the same summary.
#pragma once

#include <nlohmann/json.hpp>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "swarmc/analysis/ensemble.hpp"
#include "swarmc/analysis/evaluate.hpp"
#include "swarmc/optimize/optimizer.hpp"
#include "swarmc/simulate/simulate.hpp"

namespace swarmc {

// The one list of a simulation's summary fields: `swarmc_cli simulate
// --summary-json` prints it and Python's SimulationResult takes its attributes
// from it. Non-finite values stay in the object (inf: nothing to measure) and
// JSON prints them as null.
nlohmann::ordered_json summary_json(const SimulationResult& r);

// Each constraint's margin, by its [constraints] key (observables.hpp's
// rules): observed - bound for a lower bound, bound - observed for an upper
// one, so >= 0 holds; null when the constraint is not set.
nlohmann::ordered_json margins_json(const Observables& o, const Constraints& c);

// Where a result comes from: swarmc_version, the scenario as TOML, and the
// tolerances and step budget it was integrated with (options over the scenario's).
nlohmann::ordered_json provenance_json(const Scenario& scenario, const SolverOptions& options);

// What `swarmc_cli simulate --summary-json` prints and
// SimulationResult.summary() returns: summary_json, the margins of the
// scenario's constraints, and the provenance.
nlohmann::ordered_json simulation_json(const SimulationResult& r, const Scenario& scenario,
                                       const SolverOptions& options);

// A run's series at its T output samples for N craft: t (T), positions and
// velocities (T x N x 3), fuel and delta_v (T x N); under collisions model
// "lose", each craft's loss time (N, infinity for a survivor).
struct SeriesView {
  const std::vector<double>& t;
  const std::vector<double>& positions;
  const std::vector<double>& velocities;
  const std::vector<double>& fuel;
  const std::vector<double>& delta_v;
  std::size_t craft;
  const std::vector<double>* loss_times = nullptr;
};

// One row per sample and craft: t, craft, x, y, z, vx, vy, vz, fuel, delta_v,
// and with loss times a column `lost`: 1 from the craft's loss on, else 0.
// Written whole or not at all (output_file.hpp); throws std::runtime_error
// when it cannot write, std::invalid_argument when the series' sizes disagree.
void write_csv(const SeriesView& series, const std::string& path);
void write_csv(const SimulationResult& r, const std::string& path);

// A parameter vector as name -> value, in the space's order.
nlohmann::ordered_json named_json(const SearchSpace& space, const std::vector<double>& x);
// One generation's history record (the keys of OptimizeResult.history).
nlohmann::ordered_json generation_json(const GenerationRecord& g, const SearchSpace& space);
// What an optimisation's record holds beside the optimiser's own state.
struct OptimizeReport {
  std::string first_failure;  // the first failed simulation's message ("" if none)
  Evaluation initial;         // the scenario's own parameters
  Evaluation optimum;         // the incumbent, evaluated again for its margins (failed if there is none)
  double seconds = std::numeric_limits<double>::quiet_NaN();  // wall time of the run
  // A robust run's optimum on its independent validation ensemble (robust.hpp),
  // and the wall time of those simulations (not in the run's budget or seconds).
  std::optional<SampleStatistics> validation;
  double validation_seconds = 0;
  // The validation was stopped (Ctrl-C: SimulationInterrupted): no validation,
  // and the record's message ends with kValidationInterrupted.
  bool validation_interrupted = false;
};

// What an optimisation's message gains when its validation was interrupted.
inline constexpr const char* kValidationInterrupted = "; validation interrupted (Ctrl-C)";

// A robust incumbent validated into `report` (validate_optimum, over
// `threads` OpenMP threads; its wall time apart): an interrupted validation
// (SimulationInterrupted) leaves none and marks the report.
void validate_into(OptimizeReport& report, const Problem& problem, const std::vector<double>& x, int threads = 0);

// The report for a finished run: the initial set and the incumbent evaluated
// (the incumbent only when it has a finite violation), and a robust
// incumbent validated (validate_into, over `threads` OpenMP threads).
OptimizeReport evaluate_report(const Optimizer& optimizer, const Problem& problem, std::string first_failure,
                               double seconds, int threads = 0);

// A parameter set's statistics over an ensemble: samples, mean, quantile and
// cvar (at alpha), alpha, p_violation, p_violation_interval ([lower, upper],
// 95 % Wilson), violating, failed, mean_violation, by_constraint (each
// [constraints] key's violating samples), and the per-sample fuel and violation.
nlohmann::ordered_json sample_statistics_json(const SampleStatistics& s);

// The one serialisation of an optimisation, for `swarmc_cli optimize --json`
// and OptimizeResult.to_dict(): method, seed, options (every optimiser
// option: the scenario's value or null for the method's default), bounds
// (name -> [lower, upper]), x (name -> value), fun, feasible, violation,
// margins (the incumbent's), initial_fuel, initial_violation, initial_margins
// and initial_failure (the initial set's; null when it failed or succeeded),
// nfev, ngen, nfail, failure (the first failed simulation's message, or
// null), converged, message (the optimiser's, kValidationInterrupted
// appended when the validation was interrupted), seconds, robust (null for a nominal run; else
// the [optimizer.robust] settings and the optimum's training statistics),
// validation (null, or the optimum's sample_statistics_json on the
// validation ensemble with its seed and seconds), provenance
// (provenance_json of the problem's scenario), and the history (a record a
// generation). In a robust run fun, initial_fuel and the history's fitnesses
// are the objective over the training samples, the margins the worst
// sample's, nfev counts every training simulation.
nlohmann::ordered_json optimize_json(const Optimizer& optimizer, const Problem& problem,
                                     const OptimizeReport& report);

// The one serialisation of an ensemble, for `swarmc_cli ensemble --json` and
// EnsembleResult.to_dict(): samples, seed, params (name -> value); per sample
// (arrays of S) fuel, delta_v, violation, feasible, min_separation,
// min_clearance, formation_error, margins (constraint -> array, null when not
// set), error (null or why the sample failed); the statistics over the
// finite fuels mean, std, quantile_90, cvar_90; p_violation with
// p_violation_interval (95 % Wilson), violations (constraint -> count),
// failed (count); seconds, and provenance (provenance_json of the scenario
// that ran: its parameters set, its [uncertainty] the ensemble's).
nlohmann::ordered_json ensemble_json(const EnsembleResult& e);
// The human summary `swarmc_cli ensemble` prints (on a cluster too): a line
// each for the samples, the fuel statistics, P(violation) and each constraint.
std::string ensemble_summary(const EnsembleResult& e);

// Pretty-printed JSON, written like the CSV.
void write_json(const nlohmann::ordered_json& j, const std::string& path);

}  // namespace swarmc
