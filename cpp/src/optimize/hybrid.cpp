#include "swarmc/optimize/hybrid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "swarmc/optimize/checkpoint.hpp"
#include "swarmc/optimize/ga.hpp"
#include "swarmc/optimize/optimizer.hpp"
#include "swarmc/optimize/unit_box.hpp"
#include "swarmc/scenario/optimizer_methods.hpp"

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

// A search ends once its best feasible fuel has gained less than kStallGain
// (relative) over its last kStallPoints points: SLSQP's own tests, on steps of
// the smooth model, go on creeping at well under what tells two designs apart.
constexpr std::size_t kStallPoints = 5;
constexpr double kStallGain = 1e-5;

bool feasible(const LocalAnswer& a) {
  return !a.failed && std::all_of(a.constraints.begin(), a.constraints.end(),
                                  [](double g) { return g <= kConstraintMargin; });
}

// The logged point with the lowest feasible objective (none: the last one).
const std::vector<double>& best_point(const LocalLog& log) {
  std::size_t best = log.size() - 1;
  for (std::size_t k = 0; k < log.size(); ++k)
    if (feasible(log[k].second) && (!feasible(log[best].second) || log[k].second.objective < log[best].second.objective))
      best = k;
  return log[best].first;
}

bool stalled(const LocalLog& log) {
  if (log.size() <= kStallPoints) return false;
  double before = INFINITY, now = INFINITY;
  for (std::size_t k = 0; k < log.size(); ++k) {
    if (!feasible(log[k].second)) continue;
    now = std::min(now, log[k].second.objective);
    if (k + kStallPoints < log.size()) before = now;
  }
  return std::isfinite(before) && before - now <= kStallGain * std::fabs(now);
}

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
                                         LocalLog replay = {}) {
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

Hybrid::Hybrid(const SearchSpace& space, const OptimizerSettings& s)
    : Hybrid(space, s, std::make_unique<RealGA>(space, nominal(s), kName)) {}

Hybrid::Hybrid(const SearchSpace& space, const OptimizerSettings& s, std::unique_ptr<Algorithm> global)
    : space_(space),
      global_(std::move(global)),
      ga_budget_(static_cast<long>(std::floor(real_option(kName, s, "ga_fraction", space.dimension()) *
                                              static_cast<double>(s.max_evaluations)))),
      max_local_runs_(integer_option(kName, s, "local_runs", space.dimension())),
      max_parallel_(integer_option(kName, s, "local_parallel", space.dimension())) {
  nominal(s);
  if (!global_) throw std::invalid_argument("hybrid: no global phase");
}

Hybrid::~Hybrid() = default;

void Hybrid::check_problem(const Problem& problem) const {
  const Scenario& s = problem.scenario();
  if (s.collision_model == CollisionModel::Lose)
    throw ScenarioError("optimizer.method = \"hybrid\": cannot run with collisions.model = \"lose\" "
                        "(constraints.max_lost = " + std::to_string(s.constraints.max_lost) +
                        "): its local phase needs exact gradients, and a sensitivity run needs every craft to fly "
                        "the whole horizon; use \"ga\"");
  // The local phase is told each constraint's gradient: one that can bind and
  // has none would be treated as inactive, so the scenario is refused instead.
  for (const ConstraintRule& rule : constraint_rules())
    if (!rule.observable->differentiable && rule.observable->can_bind(s))
      throw ScenarioError("optimizer.method = \"hybrid\": cannot run with constraints." + std::string(rule.name) +
                          " = " + show_number(*rule.bound(s.constraints)) + " (" + rule.observable->name +
                          " has no gradient, and its local phase would ignore the constraint); use \"ga\"");
}

void Hybrid::tell_gradients(const std::vector<GradientEvaluation>& batch) {
  if (!local_phase_) global_->tell_gradients(batch);  // throws: the global phase wants none
  if (static_cast<long>(batch.size()) != batch_size_)
    throw std::invalid_argument("tell_gradients() got " + std::to_string(batch.size()) +
                                " evaluations for a batch of " + std::to_string(batch_size_));
  told_ = batch;
}

long Hybrid::local_room(const Optimizer& run) const {
  return run.max_evaluations() - run.evaluations() - max_parallel_;
}

std::vector<std::vector<double>> Hybrid::propose(const Optimizer& run, Random& rng) {
  if (!local_phase_) return global_->propose(run, rng);
  if (resimulating_) {
    std::vector<std::vector<double>> batch;
    for (const Candidate& c : finalists_) batch.push_back(c.x);
    return batch;
  }
  // The searches' points in their order, each distinct x once, as many as the
  // budget holds (the rest wait for the next batch, which the budget ends).
  const long room = std::max(1L, local_room(run));
  std::vector<std::vector<double>> batch;
  for (ActiveSearch& a : active_) {
    std::vector<double> x = from_unit(space_, a.next);
    const auto same = std::find(batch.begin(), batch.end(), x);
    a.slot = same != batch.end() ? same - batch.begin() : static_cast<long>(batch.size());
    if (same != batch.end()) continue;
    if (static_cast<long>(batch.size()) >= room) {
      a.slot = -1;
      continue;
    }
    batch.push_back(std::move(x));
  }
  batch_size_ = static_cast<long>(batch.size());
  return batch;
}

std::optional<RunEnd> Hybrid::update(const std::vector<Candidate>& batch, const Optimizer& run, Random& rng) {
  if (!local_phase_) {
    if (std::optional<RunEnd> end = global_->update(batch, run, rng)) return end;
    if (run.evaluations() < ga_budget_) return std::nullopt;
    local_phase_ = true;
    const std::vector<Candidate> members = global_->population();
    if (members.empty())
      throw std::logic_error(std::string("hybrid: the global phase \"") + global_->name() +
                             "\" has no population to start the local searches from");
    const Candidate& lead = members.front();
    scale_ = std::isfinite(lead.fitness) && lead.fitness != 0.0 ? std::fabs(lead.fitness) : 1.0;
    return advance(run);
  }
  if (resimulating_)
    return RunEnd{converged_end_, end_message_ + "; the optimum by plain simulations of the searches' best " +
                                      std::to_string(batch.size()) + " point(s)"};
  if (static_cast<long>(told_.size()) != batch_size_)
    throw std::logic_error("hybrid: a local batch told without its gradients");
  for (std::size_t k = 0; k < batch.size(); ++k) {
    const Evaluation& e = told_[k].evaluation;
    Candidate c;
    c.x = batch[k].x;
    if (!e.failed && std::isfinite(e.fitness) && std::isfinite(e.violation)) {
      c.fitness = e.fitness;
      c.violation = e.violation;
    }
    keep_finalist(c);
  }
  // All answered first: the searches take their next steps side by side.
  for (ActiveSearch& a : active_)
    if (a.slot >= 0) {
      a.search->answer(answer_of(told_[static_cast<std::size_t>(a.slot)]));
      a.next.clear();
    }
  told_.clear();
  return advance(run);
}

LocalAnswer Hybrid::answer_of(const GradientEvaluation& g) const {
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

bool Hybrid::start_search() {
  if (static_cast<long>(starts_.size()) >= max_local_runs_) return false;
  for (const Candidate& c : global_->population()) {
    const std::vector<double> u = to_unit(space_, c.x);
    const auto near = [&](const std::vector<double>& p) { return max_distance(p, u) < kDistinct; };
    if (std::any_of(starts_.begin(), starts_.end(), near) || std::any_of(ends_.begin(), ends_.end(), near)) continue;
    starts_.push_back(u);
    active_.push_back({starts_.size() - 1, make_search(u), {}, -1});
    return true;
  }
  return false;
}

std::optional<RunEnd> Hybrid::advance(const Optimizer& run) {
  do {
    for (auto a = active_.begin(); a != active_.end();) {
      if (!a->next.empty()) {
        ++a;
      } else if (stalled(a->search->log())) {
        ends_.push_back(best_point(a->search->log()));
        a = active_.erase(a);  // its thread is stopped and joined
      } else if (const std::optional<std::vector<double>> point = a->search->next_point()) {
        (a++)->next = *point;
      } else {
        ends_.push_back(a->search->last());
        a = active_.erase(a);
      }
    }
  } while (static_cast<long>(active_.size()) < max_parallel_ && start_search());
  if (active_.empty())
    return resimulate_finalists(true, "local searches done: " + std::to_string(starts_.size()) +
                                          " SLSQP run(s) from distinct GA points (local_runs = " +
                                          std::to_string(max_local_runs_) + ")");
  if (local_room(run) > 0) return std::nullopt;
  active_.clear();  // their threads are stopped and joined
  const std::string used = "simulation budget used (" + std::to_string(run.evaluations()) +
                           " of max_evaluations = " + std::to_string(run.max_evaluations());
  // No finalist: the GA left no room for a search's first point, so nothing is re-simulated.
  return resimulate_finalists(false, finalists_.empty() ? used + "; no room for a local search after the GA)"
                                                        : used + ", " + std::to_string(max_parallel_) +
                                                              " kept for the plain simulations)");
}

void Hybrid::keep_finalist(const Candidate& c) {
  const auto same = [&](const Candidate& f) { return f.x == c.x; };
  if (std::any_of(finalists_.begin(), finalists_.end(), same)) return;  // its first run stands
  const auto after = [&](const Candidate& f) { return better(c, f); };
  finalists_.insert(std::find_if(finalists_.begin(), finalists_.end(), after), c);
  if (static_cast<long>(finalists_.size()) > max_parallel_) finalists_.pop_back();
}

std::optional<RunEnd> Hybrid::resimulate_finalists(bool converged, const std::string& why) {
  if (finalists_.empty()) return RunEnd{converged, why};
  resimulating_ = true;
  converged_end_ = converged;
  end_message_ = why;
  return std::nullopt;
}

nlohmann::json Hybrid::save_state() const {
  nlohmann::json active = nlohmann::json::array();
  for (const ActiveSearch& a : active_) {
    nlohmann::json log = nlohmann::json::array();
    for (const auto& [x, answer] : a.search->log())
      log.push_back({{"x", exact_json(x)}, {"answer", answer_json(answer)}});
    active.push_back({{"start", a.start}, {"next", exact_json(a.next)}, {"slot", a.slot}, {"log", log}});
  }
  return {{"ga", global_->save_state()}, {"local_phase", local_phase_}, {"scale", exact_json(scale_)},
          {"starts", exact_json(starts_)},     {"ends", exact_json(ends_)},   {"active", active},
          {"batch_size", batch_size_}, {"finalists", candidates_json(finalists_)},
          {"resimulating", resimulating_}, {"converged_end", converged_end_}, {"end_message", end_message_}};
}

void Hybrid::restore_state(const nlohmann::json& j) {
  const std::size_t n = space_.dimension(), m = constraint_rules().size();
  const bool local_phase = j.at("local_phase").get<bool>();
  const double scale = exact_double(j.at("scale"), "scale");
  std::vector<std::vector<double>> starts = exact_points(j.at("starts"), "starts", n);
  std::vector<std::vector<double>> ends = exact_points(j.at("ends"), "ends", n);
  const long batch_size = j.at("batch_size").get<long>();
  // A state written before the plain simulations of the end: none kept so far.
  std::vector<Candidate> finalists;
  if (j.contains("finalists")) finalists = candidates_from_json(j.at("finalists"), "finalists", n);
  const bool resimulating = j.contains("resimulating") && j.at("resimulating").get<bool>();
  const bool converged_end = j.contains("converged_end") && j.at("converged_end").get<bool>();
  const std::string end_message = j.contains("end_message") ? j.at("end_message").get<std::string>() : "";
  expect_state(static_cast<long>(finalists.size()) <= max_parallel_ && (!resimulating || !finalists.empty()),
               "finalists: more than local_parallel, or none to simulate");
  std::vector<ActiveSearch> active;
  for (const nlohmann::json& entry : j.at("active")) {
    ActiveSearch a;
    a.start = entry.at("start").get<std::size_t>();
    a.next = exact_doubles(entry.at("next"), "next", n);
    a.slot = entry.at("slot").get<long>();
    expect_state(local_phase && a.start < starts.size() && a.slot >= -1 && a.slot < batch_size,
                 "a search without its start or its batch slot");
    LocalLog log;
    for (const nlohmann::json& step : entry.at("log"))
      log.emplace_back(exact_doubles(step.at("x"), "log x", n), answer_from_json(step.at("answer"), n, m));
    // The search replays its log from its start: it must stand at the pending point again.
    a.search = make_search(starts[a.start], std::move(log));
    const std::optional<std::vector<double>> point = a.search->next_point();
    expect_state(point && *point == a.next, "a local search does not replay to its pending point");
    active.push_back(std::move(a));
  }
  expect_state(batch_size >= 0 && (active.empty() || batch_size > 0), "batch_size: not the searches' batch");
  global_->restore_state(j.at("ga"));
  local_phase_ = local_phase;
  scale_ = scale;
  starts_ = std::move(starts);
  ends_ = std::move(ends);
  active_ = std::move(active);
  batch_size_ = batch_size;
  finalists_ = std::move(finalists);
  resimulating_ = resimulating;
  converged_end_ = converged_end;
  end_message_ = end_message;
  told_.clear();
}

}  // namespace swarmc
