// An optimisation run and its ask/tell interface (docs/model.md#model-optimisation).
//
//   while (!opt.done()) { auto xs = opt.ask(); ...evaluate xs...; opt.tell(fitness, violation); }
//
// The run keeps what all methods share: the budget, the candidates simulated
// (a repeat is looked up), the incumbent by the feasibility rules, the
// per-generation history, the random engine and the stop reason; its method
// (algorithm.hpp) proposes the generations and learns from them; driver.hpp
// runs the loop above with an evaluator. tell() prepares the next batch as
// soon as a generation is complete, so done() is true right after the tell()
// that ends the run and the loop above ends without an empty ask(). Every
// random number is drawn inside ask() and tell(), on the caller's thread, so
// a seed gives the same history however the batch is evaluated.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "swarmc/optimize/algorithm.hpp"

namespace swarmc {

// Throws ScenarioError for a space without free parameters or a budget out of range.
void check_run(const SearchSpace& space, long max_evaluations);

class Optimizer {
 public:
  // A run of `method` over `space`, checked by check_run() first.
  Optimizer(SearchSpace space, long max_evaluations, std::uint64_t seed, std::unique_ptr<Algorithm> method);
  Optimizer(const Optimizer&) = delete;
  Optimizer& operator=(const Optimizer&) = delete;
  const char* name() const { return method_->name(); }
  // The method, for what only it knows (a GA's restarts, hybrid's local runs).
  const Algorithm& method() const { return *method_; }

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
  bool wants_gradients() const { return method_->wants_gradients(); }
  // The pending batch's gradient evaluations, in ask()'s order (throws
  // std::logic_error for a method that never wants them).
  void tell_gradients(const std::vector<GradientEvaluation>& batch) { method_->tell_gradients(batch); }
  // Throws ScenarioError when the method cannot optimise the problem at all:
  // asked by make_optimizer's callers before any work (the settings alone,
  // which the method's constructor checks, do not tell).
  void check_problem(const Problem& problem) const { method_->check_problem(problem); }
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
  // optimizer_state.cpp (checkpoint.hpp has the file and the encodings).
  // restore_state() takes what save_state() gave an optimiser of the same
  // method and settings, and throws CheckpointError (the optimiser unchanged)
  // for anything else. A batch asked but not told is asked again.
  nlohmann::json save_state() const;
  void restore_state(const nlohmann::json& state);

 private:
  // Proposes generations until one has candidates never simulated and fits
  // the budget (it becomes pending_), or the run ends; a generation of repeats
  // only is completed on the spot.
  void prepare_generation();
  // Records the generation (its candidates all simulated by now) and updates the method.
  void complete_generation(long failed);
  void finish(bool converged, const std::string& message);

  SearchSpace space_;
  Random rng_;
  std::unique_ptr<Algorithm> method_;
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

}  // namespace swarmc
