#include "swarmc/optimize/hybrid.hpp"

#include <algorithm>
#include <cmath>

#include "swarmc/optimize/checkpoint.hpp"
#include "swarmc/optimize/methods.hpp"

namespace swarmc {
namespace {

// Two starts closer than this on every axis of the unit box are one basin.
constexpr double kDistinct = 0.05;
// SLSQP ends on its active constraints to within rounding; aiming this far
// inside them (in the observable's unit, m or m/s) keeps its end feasible.
constexpr double kConstraintMargin = 1e-6;
// A rule the search cannot see (not set, or nothing to measure): g held at this.
constexpr double kInactive = -1.0;
// SLSQP's stopping tolerances (relative): the fuel of an adaptive integration
// is smooth to about the integrator's rtol, so tighter ones only chase noise.
constexpr double kFtolRel = 1e-7, kXtolRel = 1e-5;

double max_distance(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0.0;
  for (std::size_t j = 0; j < a.size(); ++j) d = std::max(d, std::fabs(a[j] - b[j]));
  return d;
}

nlohmann::json answer_json(const LocalAnswer& a) {
  return {{"failed", a.failed},
          {"objective", exact_json(a.objective)},
          {"objective_gradient", exact_json(a.objective_gradient)},
          {"constraints", exact_json(a.constraints)},
          {"constraint_gradients", exact_json(a.constraint_gradients)}};
}

LocalAnswer answer_from_json(const nlohmann::json& j, std::size_t n, std::size_t m) {
  LocalAnswer a;
  a.failed = j.at("failed").get<bool>();
  a.objective = exact_double(j.at("objective"), "log objective");
  if (a.failed) return a;
  a.objective_gradient = exact_doubles(j.at("objective_gradient"), "log objective_gradient", n);
  a.constraints = exact_doubles(j.at("constraints"), "log constraints", m);
  a.constraint_gradients = exact_points(j.at("constraint_gradients"), "log constraint_gradients", n);
  expect_state(a.constraint_gradients.size() == m, "log constraint_gradients: wrong count");
  return a;
}

std::unique_ptr<LocalSearch> make_search(const std::vector<double>& start,
                                         std::vector<std::pair<std::vector<double>, LocalAnswer>> replay = {}) {
  LocalSettings settings;
  settings.constraints = constraint_rules().size();
  settings.ftol_rel = kFtolRel;
  settings.xtol_rel = kXtolRel;
  return std::make_unique<LocalSearch>(start, settings, std::move(replay));
}

// The settings, unless robust: refused before the GA checks its options against a robust budget.
const OptimizerSettings& nominal(const OptimizerSettings& s) {
  if (s.robust)
    throw ScenarioError("optimizer.method = \"hybrid\": cannot run with [optimizer.robust] (the gradient of a "
                        "chance constraint over samples is not defined); use \"ga\"");
  return s;
}

}  // namespace

HybridOptimizer::HybridOptimizer(const SearchSpace& space, const OptimizerSettings& s)
    : RealGA(space, nominal(s), kName),
      ga_budget_(static_cast<long>(std::floor(real_option(kName, s, "ga_fraction", space.dimension()) *
                                              static_cast<double>(s.max_evaluations)))),
      max_local_runs_(integer_option(kName, s, "local_runs", space.dimension())) {}

HybridOptimizer::~HybridOptimizer() = default;

void HybridOptimizer::tell_gradients(const std::vector<GradientEvaluation>& batch) {
  if (!local_phase_) RealGA::tell_gradients(batch);  // throws: the GA phase wants none
  if (batch.size() != 1)
    throw std::invalid_argument("tell_gradients() got " + std::to_string(batch.size()) +
                                " evaluations for a batch of 1");
  told_ = batch;
}

std::vector<std::vector<double>> HybridOptimizer::propose() {
  if (!local_phase_) return RealGA::propose();
  return {from_unit(next_)};
}

void HybridOptimizer::update(const std::vector<Candidate>& batch) {
  if (!local_phase_) {
    RealGA::update(batch);
    if (done() || evaluations() < ga_budget_) return;
    local_phase_ = true;
    const Candidate& lead = population().front();
    scale_ = std::isfinite(lead.fitness) && lead.fitness != 0.0 ? std::fabs(lead.fitness) : 1.0;
    advance();
    return;
  }
  if (told_.size() != 1) throw std::logic_error("hybrid: a local point told without its gradients");
  search_->answer(answer_of(told_.front()));
  told_.clear();
  advance();
}

LocalAnswer HybridOptimizer::answer_of(const GradientEvaluation& g) const {
  LocalAnswer a;
  const std::size_t n = space_.dimension();
  const Evaluation& e = g.evaluation;
  a.failed = e.failed || !std::isfinite(e.fitness) || g.fuel_gradient.size() != n;
  if (a.failed) return a;
  std::vector<double> width(n);
  for (std::size_t j = 0; j < n; ++j) width[j] = space_.upper[j] - space_.lower[j];
  a.objective = e.fitness / scale_;
  for (std::size_t j = 0; j < n; ++j) a.objective_gradient.push_back(g.fuel_gradient[j] * width[j] / scale_);
  for (std::size_t k = 0; k < g.constraint_excess.size(); ++k) {
    const std::vector<double>& d = g.constraint_gradients[k];
    std::vector<double> du(n, 0.0);
    double value = kInactive;
    if (std::isfinite(g.constraint_excess[k]) && d.size() == n) {
      value = g.constraint_excess[k] + kConstraintMargin;
      for (std::size_t j = 0; j < n; ++j) du[j] = d[j] * width[j];
    }
    a.constraints.push_back(value);
    a.constraint_gradients.push_back(std::move(du));
  }
  for (double v : a.objective_gradient) a.failed = a.failed || !std::isfinite(v);
  for (const std::vector<double>& du : a.constraint_gradients)
    for (double v : du) a.failed = a.failed || !std::isfinite(v);
  return a;
}

bool HybridOptimizer::start_search() {
  if (static_cast<long>(starts_.size()) >= max_local_runs_) return false;
  for (const Candidate& c : population()) {
    const std::vector<double> u = to_unit(c.x);
    const auto near = [&](const std::vector<double>& p) { return max_distance(p, u) < kDistinct; };
    if (std::any_of(starts_.begin(), starts_.end(), near) || std::any_of(ends_.begin(), ends_.end(), near)) continue;
    starts_.push_back(u);
    search_ = make_search(u);
    return true;
  }
  return false;
}

void HybridOptimizer::advance() {
  for (;;) {
    if (!search_ && !start_search()) {
      finish(true, "local searches done: " + std::to_string(starts_.size()) +
                       " SLSQP run(s) from distinct GA points (local_runs = " + std::to_string(max_local_runs_) +
                       ")");
      return;
    }
    if (const std::optional<std::vector<double>> point = search_->next_point()) {
      next_ = *point;
      return;
    }
    ends_.push_back(search_->last());
    search_.reset();
  }
}

nlohmann::json HybridOptimizer::save_method_state() const {
  nlohmann::json log = nlohmann::json::array();
  if (search_)
    for (const auto& [x, a] : search_->log()) log.push_back({{"x", exact_json(x)}, {"answer", answer_json(a)}});
  return {{"ga", RealGA::save_method_state()}, {"local_phase", local_phase_}, {"scale", exact_json(scale_)},
          {"starts", exact_json(starts_)},     {"ends", exact_json(ends_)},   {"searching", search_ != nullptr},
          {"next", exact_json(next_)},         {"log", log}};
}

void HybridOptimizer::restore_method_state(const nlohmann::json& j) {
  const std::size_t n = space_.dimension(), m = constraint_rules().size();
  const bool local_phase = j.at("local_phase").get<bool>(), searching = j.at("searching").get<bool>();
  const double scale = exact_double(j.at("scale"), "scale");
  std::vector<std::vector<double>> starts = exact_points(j.at("starts"), "starts", n);
  std::vector<std::vector<double>> ends = exact_points(j.at("ends"), "ends", n);
  std::vector<double> next = exact_doubles(j.at("next"), "next");
  std::vector<std::pair<std::vector<double>, LocalAnswer>> log;
  for (const nlohmann::json& entry : j.at("log"))
    log.emplace_back(exact_doubles(entry.at("x"), "log x", n), answer_from_json(entry.at("answer"), n, m));
  expect_state(!searching || (local_phase && !starts.empty() && next.size() == n), "a search without its start");
  // The search replays its log from its start: it must stand at the pending point again.
  std::unique_ptr<LocalSearch> search;
  if (searching) {
    search = make_search(starts.back(), std::move(log));
    const std::optional<std::vector<double>> point = search->next_point();
    expect_state(point && *point == next, "the local search does not replay to its pending point");
  }
  RealGA::restore_method_state(j.at("ga"));
  local_phase_ = local_phase;
  scale_ = scale;
  starts_ = std::move(starts);
  ends_ = std::move(ends);
  next_ = std::move(next);
  search_ = std::move(search);
  told_.clear();
}

}  // namespace swarmc
