// Simulations in parallel (MODEL.md section 5's batches): OpenMP over
// independent runs, one CVODES instance each, results in the callers' order
// whatever the thread count. The optimisers' evaluations and the ensembles
// are built on it (analysis/evaluate.hpp).
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "swarmc/scenario/scenario.hpp"
#include "swarmc/scenario/solver_options.hpp"
#include "swarmc/simulate/simulate.hpp"

namespace swarmc {

// The most OpenMP threads a batch may ask for: beyond it libgomp may fail to
// create them, and no machine this runs on has as many cores.
constexpr long long kMaxThreads = 1024;
// A thread count a caller asks for: throws std::invalid_argument
// ("KEY = VALUE: must be in [1, kMaxThreads]") outside 1..kMaxThreads; `shown`
// is the value as the caller wrote it, when that is not a long long.
int checked_threads(long long threads, const std::string& key = "threads", const std::string& shown = "");

// Stopping a batch early (Ctrl-C). A face installs the check its signals
// need (the Python module: PyErr_CheckSignals, which sees Ctrl-C only on
// Python's main thread); `progress` of a batch may throw to stop it too. Both
// are asked on the batch's own thread (the one that called parallel_for),
// between its jobs and inside its simulations, and while it waits for the
// other threads' last jobs, at most every
// kInterruptCheckSeconds (progress: kBatchProgressSeconds); the other
// threads' simulations stop at their next check (SimulationInterrupted),
// no job starts after, and parallel_for throws SimulationInterrupted (or what
// progress threw): a batch never returns results with holes. A batch run in
// a job of another batch stops with it. Without a check and a progress, a
// batch is never asked anything.
void set_batch_interrupt(std::function<bool()> interrupted);
// Called with the jobs done so far; it may throw to stop the batch.
using BatchProgress = std::function<void(std::size_t done, std::size_t total)>;
constexpr double kBatchProgressSeconds = 0.1;

// body(k) for k in [0, n) over `threads` OpenMP threads (0: OpenMP's default),
// stopped as above (body itself must not throw).
// Dynamic schedule: simulation costs differ widely between jobs.
void parallel_for(std::size_t n, int threads, const std::function<void(std::size_t)>& body,
                  const BatchProgress& progress = {});
// `interrupted` (a SolverOptions hook, maybe unset) joined with the stop of
// the batch the calling thread works for: what a simulation asks.
std::function<bool()> with_batch_stop(std::function<bool()> interrupted);

// One chunk of a simulation batch: a scenario and parameter rows over
// `names` (each row one simulation; no names and one empty row: the scenario
// itself). A batch travels as such chunks so that a chunk can be shipped
// elsewhere as its scenario's TOML and a matrix.
struct SimulationChunk {
  Scenario scenario;
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
  // Empty: each row runs the scenario itself. Else one entry per row: the row
  // runs sample samples[r] (sample_scenario, uncertainty.hpp) of the scenario
  // with the row's parameters set, under sample_seed (default: the table's).
  std::vector<std::int64_t> samples;
  std::optional<std::int64_t> sample_seed;
};

// One simulation of a batch: its result and the scenario it ran, or why it
// failed (a bad parameter value or a failed integration: never thrown).
struct BatchOutcome {
  std::optional<SimulationResult> result;
  std::optional<Scenario> scenario;
  std::string error;
};

// Every row of every chunk, in parallel over `threads` OpenMP threads (0:
// OpenMP's default); outcomes in the chunks' and rows' order, each the same
// bits whatever the thread count. Throws std::invalid_argument for a bad
// thread count, a row whose length differs from its chunk's names, or a
// chunk's samples that are not one per row or need an [uncertainty] it lacks.
std::vector<BatchOutcome> simulate_batch(const std::vector<SimulationChunk>& chunks, const SolverOptions& options,
                                         int threads = 0, const BatchProgress& progress = {});

}  // namespace swarmc
