// The ask/tell interface every optimiser implements (MODEL.md section 5).
//
//   while (!opt.done()) { auto xs = opt.ask(); ...evaluate xs...; opt.tell(fitness, violation); }
//
// The base class keeps what all methods share: the budget, the incumbent by
// the feasibility rules, the per-generation history and the stop reason.
// tell() prepares the next batch as soon as a generation is complete, so
// done() is true right after the tell() that ends the run and the loop above
// ends without an empty ask(). Every random number is drawn inside ask() and
// tell(), on the caller's thread, so a seed gives the same history however
// the batch is evaluated.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "swarmc/analysis/evaluate.hpp"
#include "swarmc/analysis/gradient_evaluation.hpp"
#include "swarmc/base/random.hpp"
#include "swarmc/scenario/scenario.hpp"

namespace swarmc {

struct Candidate {
  std::vector<double> x;
  double fitness = std::numeric_limits<double>::infinity();
  double violation = std::numeric_limits<double>::infinity();
  bool feasible() const { return violation == 0.0; }
};

// The feasibility rules: a feasible candidate beats an infeasible one, two
// feasible ones compare by fitness, two infeasible ones by violation.
bool better(const Candidate& a, const Candidate& b);

// One generation: the told batch and the incumbent after it.
struct GenerationRecord {
  long generation = 0;      // 0 is the initial population
  long candidates = 0;      // in this generation (repeats are looked up, not simulated)
  long evaluations = 0;     // cumulative simulations
  double best = 0;          // incumbent's fitness (best so far by the feasibility rules)
  double best_violation = 0;
  std::vector<double> best_x;
  double mean = 0, worst = 0;  // over the generation's finite fitnesses (NaN if none)
  long feasible = 0;        // candidates of this generation that are feasible
  long failed = 0;          // this generation's simulations that failed (a failed robust candidate: all its samples)
  double seconds = 0;       // wall time from ask() to tell()
};

class Optimizer {
 public:
  virtual ~Optimizer() = default;
  virtual const char* name() const = 0;

  // The parameter vectors to simulate next (in space().names order): the
  // generation's candidates that were never simulated, each once (a repeated
  // candidate takes its recorded result). Empty once done().
  std::vector<std::vector<double>> ask();
  // The batch's fitness and violation, in ask()'s order. A NaN in either, or an
  // infinite one, marks a failed candidate (counted, infeasible).
  void tell(const std::vector<double>& fitness, const std::vector<double>& violation);
  // True when the pending batch needs its gradients: the driver then evaluates
  // it with evaluate_gradients() (each a sensitivity run, one simulation of the
  // budget) and calls tell_gradients() before tell(). Such a batch is simulated
  // even where a candidate was simulated before (without its gradients). Its
  // records count in the history's generation but never become best(): the
  // incumbent is always a plain simulation's (a later plain batch with the same
  // x simulates it again and takes that record).
  virtual bool wants_gradients() const { return false; }
  // The pending batch's gradient evaluations, in ask()'s order (throws
  // std::logic_error for a method that never wants them).
  virtual void tell_gradients(const std::vector<GradientEvaluation>& batch);
  // Throws ScenarioError when the method cannot optimise the problem at all:
  // asked by make_optimizer's callers before any work (the settings alone,
  // which the constructor checks, do not tell).
  virtual void check_problem(const Problem&) const {}
  // Ends the run (for example on Ctrl-C); the incumbent stays.
  void stop(const std::string& why);

  bool done() const { return done_; }
  bool converged() const { return converged_; }
  const std::string& message() const { return message_; }
  const Candidate& best() const { return best_; }
  // The budget in simulations.
  long max_evaluations() const { return max_evaluations_; }
  // Simulations told so far: candidates times simulations_per_candidate().
  long evaluations() const { return evaluations_; }
  // What one candidate costs of max_evaluations: 1, or a robust candidate's
  // training samples (set by make_optimizer before the first ask()).
  long simulations_per_candidate() const { return simulations_per_candidate_; }
  void set_simulations_per_candidate(long simulations);
  long generations() const { return static_cast<long>(history_.size()); }
  long failures() const { return failures_; }
  const std::vector<GenerationRecord>& history() const { return history_; }
  const SearchSpace& space() const { return space_; }

  // The whole state (counters, flags, incumbent, the proposed generation and
  // its pending batch, every simulated candidate, the history, the random
  // engine and the method's own state) with every double exact; defined in
  // optimizer_state.cpp (checkpoint.hpp has the file). restore_state() takes
  // what save_state() gave an optimiser of the same method and settings, and
  // throws CheckpointError (the optimiser unchanged) for anything else. A
  // batch asked but not told is asked again.
  nlohmann::json save_state() const;
  void restore_state(const nlohmann::json& state);

 protected:
  Optimizer(SearchSpace space, long max_evaluations, std::uint64_t seed);
  // The next batch (never empty); called only when not done.
  virtual std::vector<std::vector<double>> propose() = 0;
  // The evaluated batch, in propose()'s order; may call finish().
  virtual void update(const std::vector<Candidate>& batch) = 0;
  void finish(bool converged, const std::string& message);
  // The method's own state for save_state()/restore_state(), in its own file
  // (checkpoint.hpp has the exact encodings). restore_method_state changes
  // nothing when it throws.
  virtual nlohmann::json save_method_state() const = 0;
  virtual void restore_method_state(const nlohmann::json& state) = 0;

  SearchSpace space_;
  Random rng_;

 private:
  // Proposes generations until one has candidates never simulated and fits
  // the budget (it becomes pending_), or the run ends; a generation of repeats
  // only is completed on the spot.
  void prepare_generation();
  // Records the generation (its candidates all simulated by now) and updates the method.
  void complete_generation(long failed);

  long max_evaluations_;
  long simulations_per_candidate_ = 1;
  long evaluations_ = 0, failures_ = 0;
  long resimulated_ = 0;  // simulations of a candidate seen before, for its gradients
  bool done_ = false, converged_ = false;
  bool started_ = false;     // the first generation was prepared
  bool handed_out_ = false;  // ask() returned pending_, tell() is due
  std::string message_ = "running";
  Candidate best_;
  std::vector<std::vector<double>> generation_, pending_;  // proposed; of those, to simulate
  std::map<std::vector<double>, Candidate> seen_;         // every simulated candidate
  // Of seen_, those known only from a sensitivity run (its step sequence is not a
  // plain simulation's): never the incumbent, simulated by a plain batch that has them.
  std::set<std::vector<double>> sensitivity_only_;
  std::chrono::steady_clock::time_point asked_at_;
  std::vector<GenerationRecord> history_;
};

// Called after each generation; return false to stop the run.
using GenerationCallback = std::function<bool(const Optimizer&, const GenerationRecord&)>;

class Checkpoint;

// Drives an optimiser with the OpenMP evaluator until it is done (a batch
// that wants_gradients() by evaluate_gradients()). Failed
// simulations are infeasible, never fatal; the first failure's message is
// returned (empty if none failed). With a checkpoint (checkpoint.hpp), it is
// written after every generation, before on_generation (so a run the callback
// stops resumes where it stopped), and its first failure is the run's so far.
std::string run(Optimizer& optimizer, const Problem& problem, const GenerationCallback& on_generation = {},
                int threads = 0, const Checkpoint* checkpoint = nullptr);

}  // namespace swarmc
