// NLopt's SLSQP as a reverse-communication method: NLopt calls its objective
// back, while swarmc's optimisers are asked and told. The search runs in a
// thread of its own that blocks at each point it needs until the point is
// answered; the caller's thread only hands points over, so the sequence of
// points (and every bit) is NLopt's own sequential one.
#pragma once

#include <condition_variable>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace swarmc {

// What the local method is told at a point: the objective and the
// constraints g <= 0 with their gradients (all in the method's coordinates).
struct LocalAnswer {
  bool failed = false;  // ends the search (NLopt cannot step past a failed simulation)
  double objective = 0;
  std::vector<double> objective_gradient;
  std::vector<double> constraints;                      // g_i, held <= 0
  std::vector<std::vector<double>> constraint_gradients;  // d g_i / d x, one per g_i
};

struct LocalSettings {
  std::size_t constraints = 0;  // m, every answer's g count
  double ftol_rel = 1e-7, xtol_rel = 1e-6;
};

// Every point a search asked and its answer, in order.
using LocalLog = std::vector<std::pair<std::vector<double>, LocalAnswer>>;

class LocalSearch {
 public:
  // Starts SLSQP from `start` in the box [0, 1]^n. The points of `replay`
  // (a log() of an earlier search from the same start) are answered from it
  // without a handoff, so a restored search goes on exactly where it stood.
  LocalSearch(std::vector<double> start, LocalSettings settings,
              LocalLog replay = {});
  ~LocalSearch();  // stops the search (if it still runs) and joins its thread
  LocalSearch(const LocalSearch&) = delete;
  LocalSearch& operator=(const LocalSearch&) = delete;

  // Blocks until the search needs a point (returned) or has ended (none).
  std::optional<std::vector<double>> next_point();
  // The answer at the point next_point() returned.
  void answer(const LocalAnswer& a);
  // Every point answered, in order (repeats are answered from it, not asked).
  const LocalLog& log() const { return log_; }
  // Once ended: NLopt's result code and where it ended.
  int status() const { return status_; }
  const std::vector<double>& last() const { return last_; }

 private:
  void search(std::vector<double> start);
  // Called on the search thread by NLopt: the answer at x, from the log or by handoff.
  const LocalAnswer* answer_at(const std::vector<double>& x);
  friend struct LocalCallbacks;

  LocalSettings settings_;
  LocalLog log_;
  std::map<std::vector<double>, std::size_t> logged_;  // x -> its log index
  std::mutex mutex_;
  std::condition_variable changed_;
  std::optional<std::vector<double>> request_;  // the point the search waits on
  bool answered_ = false, ended_ = false, abort_ = false;
  int status_ = 0;
  std::vector<double> last_;
  void* nlopt_ = nullptr;  // the nlopt_opt, owned by the search thread
  std::thread thread_;
};

}  // namespace swarmc
