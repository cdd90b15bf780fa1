// Jobs in parallel over OpenMP threads, and their stop: the thread count a
// caller may ask for, the loop, and the stop that every simulation run in one
// of its jobs asks (simulate.cpp, through with_batch_stop). Apart from the
// batch of simulations (batch.hpp), which runs simulate() in such jobs.
#pragma once

#include <cstddef>
#include <functional>
#include <string>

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

}  // namespace swarmc
