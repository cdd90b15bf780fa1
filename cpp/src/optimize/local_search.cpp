#include "swarmc/optimize/local_search.hpp"

#include <nlopt.h>

#include <algorithm>
#include <stdexcept>

namespace swarmc {

struct LocalCallbacks {
  static double objective(unsigned n, const double* x, double* grad, void* data) {
    auto* self = static_cast<LocalSearch*>(data);
    const LocalAnswer* a = self->answer_at(std::vector<double>(x, x + n));
    if (!a) {
      nlopt_force_stop(static_cast<nlopt_opt>(self->nlopt_));
      return 0.0;
    }
    if (grad) std::copy(a->objective_gradient.begin(), a->objective_gradient.end(), grad);
    return a->objective;
  }
  static void constraints(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
    auto* self = static_cast<LocalSearch*>(data);
    const LocalAnswer* a = self->answer_at(std::vector<double>(x, x + n));
    if (!a) {
      nlopt_force_stop(static_cast<nlopt_opt>(self->nlopt_));
      std::fill(result, result + m, 0.0);
      return;
    }
    for (unsigned i = 0; i < m; ++i) {
      result[i] = a->constraints[i];
      if (grad) std::copy(a->constraint_gradients[i].begin(), a->constraint_gradients[i].end(), grad + i * n);
    }
  }
};

LocalSearch::LocalSearch(std::vector<double> start, LocalSettings settings,
                         LocalLog replay)
    : settings_(settings), log_(std::move(replay)) {
  for (std::size_t k = 0; k < log_.size(); ++k) logged_.emplace(log_[k].first, k);
  thread_ = std::thread(&LocalSearch::search, this, std::move(start));
}

LocalSearch::~LocalSearch() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    abort_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

void LocalSearch::search(std::vector<double> x) {
  const auto n = static_cast<unsigned>(x.size());
  nlopt_opt opt = nlopt_create(NLOPT_LD_SLSQP, n);
  nlopt_ = opt;
  const std::vector<double> lower(n, 0.0), upper(n, 1.0);
  nlopt_set_lower_bounds(opt, lower.data());
  nlopt_set_upper_bounds(opt, upper.data());
  nlopt_set_min_objective(opt, LocalCallbacks::objective, this);
  if (settings_.constraints > 0) {
    const std::vector<double> tol(settings_.constraints, 0.0);
    nlopt_add_inequality_mconstraint(opt, static_cast<unsigned>(settings_.constraints), LocalCallbacks::constraints,
                                     this, tol.data());
  }
  nlopt_set_ftol_rel(opt, settings_.ftol_rel);
  nlopt_set_xtol_rel(opt, settings_.xtol_rel);
  double f = 0.0;
  const nlopt_result result = nlopt_optimize(opt, x.data(), &f);
  nlopt_destroy(opt);
  std::lock_guard<std::mutex> lock(mutex_);
  nlopt_ = nullptr;
  status_ = static_cast<int>(result);
  last_ = std::move(x);
  ended_ = true;
  changed_.notify_all();
}

const LocalAnswer* LocalSearch::answer_at(const std::vector<double>& x) {
  std::unique_lock<std::mutex> lock(mutex_);
  const auto it = logged_.find(x);
  if (it == logged_.end()) {
    request_ = x;
    answered_ = false;
    changed_.notify_all();
    changed_.wait(lock, [&] { return answered_ || abort_; });
    request_.reset();
    if (abort_) return nullptr;
  }
  // The log only grows on this thread's request, so the entry stays put while it is read.
  const LocalAnswer& a = log_[it == logged_.end() ? log_.size() - 1 : it->second].second;
  return a.failed ? nullptr : &a;
}

std::optional<std::vector<double>> LocalSearch::next_point() {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [&] { return ended_ || (request_ && !answered_); });
  if (ended_) return std::nullopt;
  return request_;
}

void LocalSearch::answer(const LocalAnswer& a) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!request_ || answered_) throw std::logic_error("LocalSearch::answer() without a point asked");
  log_.emplace_back(*request_, a);
  logged_.emplace(*request_, log_.size() - 1);
  answered_ = true;
  changed_.notify_all();
}

}  // namespace swarmc
