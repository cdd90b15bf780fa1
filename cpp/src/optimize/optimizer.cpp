#include "swarmc/optimize/optimizer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "swarmc/scenario/optimizer_methods.hpp"

namespace swarmc {

bool better(const Candidate& a, const Candidate& b) {
  const bool fa = a.feasible(), fb = b.feasible();
  if (fa != fb) return fa;
  if (fa) return a.fitness < b.fitness;
  return a.violation < b.violation;
}

void Algorithm::tell_gradients(const std::vector<GradientEvaluation>&) {
  throw std::logic_error(std::string("tell_gradients(): method \"") + name() + "\" asks for no gradients");
}

void check_run(const SearchSpace& space, long max_evaluations) {
  if (space.dimension() == 0) throw ScenarioError("optimizer.bounds = {}: needs at least one free parameter");
  check_option_range("max_evaluations", OptionValue{std::int64_t{max_evaluations}});
}

Optimizer::Optimizer(SearchSpace space, long max_evaluations, std::uint64_t seed, std::unique_ptr<Algorithm> method)
    : space_(std::move(space)), rng_(seed), method_(std::move(method)), max_evaluations_(max_evaluations) {
  check_run(space_, max_evaluations_);
  if (!method_) throw std::invalid_argument("Optimizer: no method");
}

std::vector<std::vector<double>> Optimizer::ask() {
  if (!started_) {
    started_ = true;
    prepare_generation();
  }
  if (done_) return {};
  if (handed_out_) throw std::logic_error("ask() called twice: tell() the pending batch first");
  handed_out_ = true;
  asked_at_ = std::chrono::steady_clock::now();
  return pending_;
}

void Optimizer::prepare_generation() {
  for (long idle = 0; !done_; ++idle) {
    generation_ = method_->propose(*this, rng_);
    asked_at_ = std::chrono::steady_clock::now();
    // Only candidates never simulated, each once: a repeated x is looked up.
    // A batch that wants gradients is simulated all the same: the record has none;
    // a plain batch simulates an x known only from a sensitivity run.
    for (const std::vector<double>& x : generation_)
      if ((wants_gradients() || !seen_.count(x) || sensitivity_only_.count(x)) &&
          std::find(pending_.begin(), pending_.end(), x) == pending_.end())
        pending_.push_back(x);
    const long needed = simulations_per_candidate_ * static_cast<long>(pending_.size());
    if (evaluations_ + needed > max_evaluations_) {
      finish(false, "simulation budget used (" + std::to_string(evaluations_) + " of max_evaluations = " +
                        std::to_string(max_evaluations_) + "; the next generation needs " + std::to_string(needed) +
                        ")");
      return;
    }
    if (!pending_.empty()) return;
    if (idle >= 10000) finish(false, "10000 generations in a row proposed nothing new");
    complete_generation(0);
  }
}

void Optimizer::tell(const std::vector<double>& fitness, const std::vector<double>& violation) {
  if (!handed_out_) throw std::logic_error("tell() without a pending batch: call ask() first");
  if (fitness.size() != pending_.size() || violation.size() != pending_.size())
    throw std::invalid_argument("tell() got " + std::to_string(fitness.size()) + " fitness and " +
                                std::to_string(violation.size()) + " violation values for a batch of " +
                                std::to_string(pending_.size()));
  for (std::size_t k = 0; k < violation.size(); ++k)
    if (violation[k] < 0.0)
      throw std::invalid_argument("violation[" + std::to_string(k) + "] = " + show_number(violation[k]) +
                                  ": must not be negative");
  long failed = 0;
  const bool sensitivity_runs = wants_gradients();
  for (std::size_t k = 0; k < pending_.size(); ++k) {
    Candidate c;
    c.x = pending_[k];
    if (!std::isfinite(fitness[k]) || !std::isfinite(violation[k])) {
      ++failed;  // stays infeasible with infinite fitness and violation
    } else {
      c.fitness = fitness[k];
      c.violation = violation[k];
    }
    // A candidate simulated again for its gradients keeps its first record; a
    // plain simulation replaces a sensitivity run's record.
    const auto [entry, added] = seen_.emplace(pending_[k], c);
    if (added && sensitivity_runs) sensitivity_only_.insert(pending_[k]);
    if (added) continue;
    ++resimulated_;
    if (!sensitivity_runs && sensitivity_only_.erase(pending_[k])) entry->second = std::move(c);
  }
  evaluations_ += simulations_per_candidate_ * static_cast<long>(pending_.size());
  failed *= simulations_per_candidate_;  // simulations, as the budget counts them
  failures_ += failed;
  pending_.clear();
  handed_out_ = false;
  complete_generation(failed);
  // The next batch now, so that done() already tells whether there is one.
  if (!done_) prepare_generation();
}

void Optimizer::complete_generation(long failed) {
  GenerationRecord rec;
  rec.generation = generations();
  rec.candidates = static_cast<long>(generation_.size());
  rec.failed = failed;
  std::vector<Candidate> batch;
  batch.reserve(generation_.size());
  double sum = 0.0;
  long finite = 0;
  rec.worst = -std::numeric_limits<double>::infinity();
  for (const std::vector<double>& x : generation_) {
    const Candidate& c = seen_.at(x);
    batch.push_back(c);
    rec.feasible += c.feasible();
    if (std::isfinite(c.fitness)) {
      sum += c.fitness;
      ++finite;
      rec.worst = std::max(rec.worst, c.fitness);
    }
    // The incumbent is a plain simulation's: what simulate() gives at its x, bit for bit.
    if (!sensitivity_only_.count(x) && (best_.x.empty() || better(c, best_))) best_ = c;
  }
  rec.evaluations = evaluations_;
  rec.mean = finite ? sum / static_cast<double>(finite) : std::nan("");
  if (!finite) rec.worst = std::nan("");
  rec.best = best_.fitness;
  rec.best_violation = best_.violation;
  rec.best_x = best_.x;
  rec.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - asked_at_).count();
  history_.push_back(std::move(rec));
  if (const std::optional<RunEnd> end = method_->update(batch, *this, rng_)) finish(end->converged, end->message);
}

void Optimizer::stop(const std::string& why) { finish(false, why); }

void Optimizer::set_simulations_per_candidate(long simulations) {
  if (started_) throw std::logic_error("set_simulations_per_candidate() after the first ask()");
  if (simulations < 1)
    throw std::invalid_argument("simulations per candidate = " + std::to_string(simulations) + ": must be >= 1");
  simulations_per_candidate_ = simulations;
}

void Optimizer::finish(bool converged, const std::string& message) {
  if (done_) return;
  done_ = true;
  converged_ = converged;
  message_ = message;
  pending_.clear();
  handed_out_ = false;
}

}  // namespace swarmc
