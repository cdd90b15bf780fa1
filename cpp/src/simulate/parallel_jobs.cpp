#include "swarmc/simulate/parallel_jobs.hpp"

#include <omp.h>

#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "swarmc/base/stopwatch.hpp"
#include "swarmc/scenario/solver_options.hpp"
#include "swarmc/simulate/simulation_errors.hpp"

namespace swarmc {

int checked_threads(long long threads, const std::string& key, const std::string& shown) {
  if (threads < 1 || threads > kMaxThreads)
    throw std::invalid_argument(key + " = " + (shown.empty() ? std::to_string(threads) : shown) +
                                ": must be in [1, " + std::to_string(kMaxThreads) + "]");
  return static_cast<int>(threads);
}

namespace {

std::mutex g_interrupt_mutex;
std::function<bool()> g_interrupt;  // set_batch_interrupt's check

// One batch's stop, shared by its threads. Only its own thread asks the
// installed check and the progress (both may run the face's code: Python's
// handlers must run on the main thread); the others read the flag.
class BatchStop {
 public:
  BatchStop(std::size_t total, const BatchProgress& progress, const BatchStop* parent)
      : total_(total), progress_(progress), parent_(parent), owner_(std::this_thread::get_id()) {
    std::lock_guard<std::mutex> lock(g_interrupt_mutex);
    interrupt_ = g_interrupt;
  }
  // Whether anything could stop the batch.
  bool active() const { return interrupt_ || progress_ || parent_; }

  // Any thread: true once the batch is to stop.
  bool stopped() const {
    if (stop_.load(std::memory_order_relaxed)) return true;
    if (parent_ && parent_->stopped()) return stop();
    if (std::this_thread::get_id() != owner_) return false;
    const Clock::time_point now = Clock::now();
    if (interrupt_ && seconds(now, asked_) >= kInterruptCheckSeconds) {
      asked_ = now;
      if (guarded([&] { return interrupt_(); })) return stop();
    }
    if (progress_ && seconds(now, reported_) >= kBatchProgressSeconds) {
      reported_ = now;
      guarded([&] { progress_(done_.load(), total_); return false; });
    }
    return stop_.load();
  }
  void job_done() { done_.fetch_add(1, std::memory_order_relaxed); }
  // After the batch: what stopped it, thrown.
  void rethrow() const {
    if (!stop_.load()) return;
    if (error_) std::rethrow_exception(error_);
    throw SimulationInterrupted("batch interrupted after " + std::to_string(done_.load()) + " of " +
                                std::to_string(total_) + " simulations");
  }

 private:
  static double seconds(Clock::time_point now, Clock::time_point then) {
    return std::chrono::duration<double>(now - then).count();
  }
  bool stop() const {
    stop_.store(true);
    return true;
  }
  // ask(), what it throws kept for rethrow(): nothing may leave an OpenMP region.
  template <class Ask>
  bool guarded(const Ask& ask) const {
    try {
      return ask();
    } catch (...) {
      error_ = std::current_exception();
      return stop();
    }
  }

  const std::size_t total_;
  const BatchProgress& progress_;
  const BatchStop* parent_;
  const std::thread::id owner_;
  std::function<bool()> interrupt_;
  std::atomic<std::size_t> done_{0};
  // Touched by the owner only, or (stop_) by any thread.
  mutable std::atomic<bool> stop_{false};
  mutable std::exception_ptr error_;
  mutable Clock::time_point asked_ = Clock::now(), reported_ = Clock::now();
};

// The batch the calling thread runs a job of (nullptr outside any).
thread_local const BatchStop* t_batch = nullptr;

}  // namespace

void set_batch_interrupt(std::function<bool()> interrupted) {
  std::lock_guard<std::mutex> lock(g_interrupt_mutex);
  g_interrupt = std::move(interrupted);
}

std::function<bool()> with_batch_stop(std::function<bool()> interrupted) {
  const BatchStop* batch = t_batch;
  if (!batch) return interrupted;
  return [batch, interrupted = std::move(interrupted)] { return (interrupted && interrupted()) || batch->stopped(); };
}

void parallel_for(std::size_t n, int threads, const std::function<void(std::size_t)>& body,
                  const BatchProgress& progress) {
  if (threads != 0) checked_threads(threads);
  const long count = static_cast<long>(n);
  const int team = threads > 0 ? threads : omp_get_max_threads();
  BatchStop stop(n, progress, t_batch);
  if (!stop.active()) {
#pragma omp parallel for schedule(dynamic, 1) num_threads(team)
    for (long k = 0; k < count; ++k) body(static_cast<std::size_t>(k));
    return;
  }
  const std::thread::id owner = std::this_thread::get_id();
  std::atomic<long> ended{0};  // jobs run or skipped
#pragma omp parallel num_threads(team)
  {
#pragma omp for schedule(dynamic, 1) nowait
    for (long k = 0; k < count; ++k) {
      if (!stop.stopped()) {
        const BatchStop* outer = t_batch;
        t_batch = &stop;
        body(static_cast<std::size_t>(k));
        t_batch = outer;
        stop.job_done();
      }
      ended.fetch_add(1);
    }
    // Only this thread asks the check: once no job is left for it, it keeps asking while the
    // others' last jobs run (else a batch's tail, or a batch of as many jobs as threads, could
    // not be stopped). A tenth of a millisecond between looks: the batch ends at most that late.
    if (std::this_thread::get_id() == owner)
      while (ended.load() < count && !stop.stopped()) std::this_thread::sleep_for(std::chrono::microseconds(100));
  }
  stop.rethrow();
}

}  // namespace swarmc
