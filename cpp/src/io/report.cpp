#include "swarmc/io/report.hpp"

#include "swarmc/scenario/optimizer_methods.hpp"
#include "swarmc/base/output_file.hpp"
#include "swarmc/analysis/robust.hpp"
#include "swarmc/optimize/active_set.hpp"
#include "swarmc/scenario/uncertainty.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <variant>

namespace swarmc {
namespace {

// The level of an ensemble's fuel quantile and CVaR in its reports (docs/model.md#model-uncertainty).
constexpr double kEnsembleAlpha = 0.9;

// A closest approach's two indices, or null when there was nothing to measure.
nlohmann::ordered_json pair_json(const Approach& a) {
  if (a.i < 0) return nullptr;
  return nlohmann::ordered_json::array({a.i, a.j});
}

nlohmann::ordered_json rows_of_three(const std::vector<double>& v) {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i + 2 < v.size(); i += 3) rows.push_back({v[i], v[i + 1], v[i + 2]});
  return rows;
}

nlohmann::ordered_json number_or_null(double x, bool present) {
  return present ? nlohmann::ordered_json(x) : nlohmann::ordered_json();
}

nlohmann::ordered_json string_or_null(const std::string& s) {
  return s.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(s);
}

void put(std::string& line, double x) {
  char buf[32];
  auto res = std::to_chars(buf, buf + sizeof buf, x);
  line.append(buf, res.ptr);
}

// The losses, one object each: craft, time, cause, other, position.
nlohmann::ordered_json losses_json(const std::vector<Loss>& lost) {
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const Loss& loss : lost)
    list.push_back({{"craft", loss.craft},
                    {"time", loss.time},
                    {"cause", to_string(loss.cause)},
                    {"other", loss.other},
                    {"position", {loss.position[0], loss.position[1], loss.position[2]}}});
  return list;
}

}  // namespace

nlohmann::ordered_json sample_statistics_json(const SampleStatistics& s);

namespace {

// A robust run's settings and its optimum's training statistics; null for a nominal run.
nlohmann::ordered_json robust_json(const std::optional<RobustSettings>& robust, const Evaluation& optimum) {
  if (!robust) return nullptr;
  return {{"objective", to_string(robust->objective)},
          {"alpha", robust->alpha},
          {"samples", robust->samples},
          {"chance", robust->chance},
          {"validation_samples", robust->validation_samples},
          {"training", optimum.statistics ? sample_statistics_json(*optimum.statistics) : nlohmann::ordered_json()}};
}

nlohmann::ordered_json validation_json(const OptimizeReport& report, const Scenario& scenario) {
  if (!report.validation || !scenario.uncertainty) return nullptr;
  nlohmann::ordered_json j = sample_statistics_json(*report.validation);
  j["seed"] = validation_seed(scenario.uncertainty->seed);
  j["seconds"] = report.validation_seconds;
  return j;
}

}  // namespace

nlohmann::ordered_json summary_json(const SimulationResult& r) {
  const std::size_t n = r.craft;
  std::vector<double> fuel(n);
  for (std::size_t i = 0; i < n; ++i) fuel[i] = r.fuel(r.final_work[i], r.final_delta_v[i]);
  const SolverStats& s = r.stats;
  nlohmann::ordered_json j = {{"total_fuel", r.total_fuel},
                               {"fuel_metric", to_string(r.fuel_metric)},
                               {"total_work", r.total_work},
                               {"total_delta_v", r.total_delta_v},
                               {"fuel_per_craft", fuel},
                               {"delta_v_per_craft", r.final_delta_v},
                               {"final_positions", rows_of_three(r.final_positions)},
                               {"final_velocities", rows_of_three(r.final_velocities)}};
  for (const ObservableInfo& info : observable_table()) {
    if (!info.in_summary) continue;
    const Approach a = info.get(r);
    j[info.name] = a.value;
    if (!info.where_key) continue;
    j[std::string(info.name) + "_time"] = a.time;
    j[info.where_key] = pair_json(a);
  }
  j.update({{"collision_model", to_string(r.collision_model)},
          {"lost", losses_json(r.lost)},
          {"survivors", r.survivors},
          {"violation", r.violation},
          {"feasible", r.feasible},
          {"stats",
           {{"integrator", s.integrator},
            {"linear_solver", s.linear_solver},
            {"pair_search", s.pair_search},
            {"pair_cutoff", s.pair_cutoff},
            {"pairs", s.pairs},
            {"obstacle_search", s.obstacle_search},
            {"obstacle_terms", s.obstacle_terms},
            {"steps", s.steps},
            {"rhs_evals", s.rhs_evals},
            {"quad_evals", s.quad_evals},
            {"jac_evals", s.jac_evals},
            {"jtimes_evals", s.jtimes_evals},
            {"linear_iterations", s.linear_iterations},
            {"nonlinear_iterations", s.nonlinear_iterations},
            {"error_test_failures", s.error_test_failures},
            {"convergence_failures", s.convergence_failures},
            {"rhs_seconds", s.rhs_seconds},
            {"quad_seconds", s.quad_seconds},
            {"jac_seconds", s.jac_seconds},
            {"observe_seconds", s.observe_seconds},
            {"seconds", s.total_seconds}}}});
  return j;
}

nlohmann::ordered_json margins_json(const Observables& o, const Constraints& c) {
  nlohmann::ordered_json m = nlohmann::ordered_json::object();
  for (const ConstraintRule& rule : constraint_rules()) {
    const std::optional<double> bound = rule.bound(c);
    const double observed = rule.observed(o);
    m[rule.name] = number_or_null(rule.at_most ? *bound - observed : observed - *bound, bound.has_value());
  }
  return m;
}

nlohmann::ordered_json provenance_json(const Scenario& scenario, const SolverOptions& options) {
  return {{"swarmc_version", SWARMC_VERSION},
          {"scenario", to_toml(scenario)},
          {"tolerances",
           {{"rtol", options.rtol.value_or(scenario.simulation.rtol)},
            {"atol", options.atol.value_or(scenario.simulation.atol)},
            {"max_steps", options.max_steps}}}};
}

nlohmann::ordered_json simulation_json(const SimulationResult& r, const Scenario& scenario,
                                       const SolverOptions& options) {
  nlohmann::ordered_json j = summary_json(r);
  j["margins"] = margins_json(r, scenario.constraints);
  j["provenance"] = provenance_json(scenario, options);
  return j;
}

void write_csv(const SeriesView& s, const std::string& path) {
  const std::size_t n = s.craft, samples = s.t.size();
  if (s.positions.size() != samples * n * 3 || s.velocities.size() != samples * n * 3 ||
      s.fuel.size() != samples * n || s.delta_v.size() != samples * n || (s.loss_times && s.loss_times->size() != n))
    throw std::invalid_argument("CSV " + path + ": the series' sizes do not match " + std::to_string(samples) +
                                " samples of " + std::to_string(n) + " craft");
  write_file_atomically(path, "CSV", [&](std::ostream& out) {
    out << "t,craft,x,y,z,vx,vy,vz,fuel,delta_v" << (s.loss_times ? ",lost\n" : "\n");
    std::string line;
    for (std::size_t k = 0; k < samples; ++k) {
      for (std::size_t i = 0; i < n; ++i) {
        line.clear();
        put(line, s.t[k]);
        line += ',';
        line += std::to_string(i);
        for (int a = 0; a < 3; ++a) { line += ','; put(line, s.positions[(k * n + i) * 3 + a]); }
        for (int a = 0; a < 3; ++a) { line += ','; put(line, s.velocities[(k * n + i) * 3 + a]); }
        line += ',';
        put(line, s.fuel[k * n + i]);
        line += ',';
        put(line, s.delta_v[k * n + i]);
        if (s.loss_times) line += s.t[k] >= (*s.loss_times)[i] ? ",1" : ",0";
        line += '\n';
        out << line;
      }
    }
  });
}

void write_csv(const SimulationResult& r, const std::string& path) {
  std::vector<double> fuel(r.work.size());
  for (std::size_t k = 0; k < fuel.size(); ++k) fuel[k] = r.fuel(r.work[k], r.delta_v[k]);
  const std::vector<double> velocities = r.velocities();
  const std::vector<double> loss_times = r.loss_times();
  const bool lose = r.collision_model == CollisionModel::Lose;
  write_csv(SeriesView{r.t, r.positions, velocities, fuel, r.delta_v, r.craft, lose ? &loss_times : nullptr}, path);
}

nlohmann::ordered_json named_json(const SearchSpace& space, const std::vector<double>& x) {
  nlohmann::ordered_json d = nlohmann::ordered_json::object();
  for (std::size_t j = 0; j < x.size(); ++j) d[space.names[j]] = x[j];
  return d;
}

nlohmann::ordered_json generation_json(const GenerationRecord& g, const SearchSpace& space) {
  return {{"generation", g.generation},
          {"candidates", g.candidates},
          {"evaluations", g.evaluations},
          {"best", g.best},
          {"best_violation", g.best_violation},
          {"best_x", named_json(space, g.best_x)},
          {"mean", g.mean},
          {"worst", g.worst},
          {"feasible", g.feasible},
          {"failed", g.failed},
          {"seconds", g.seconds}};
}

OptimizeReport evaluate_report(const Optimizer& opt, const Problem& problem, std::string first_failure,
                               double seconds, int threads) {
  OptimizeReport report;
  report.first_failure = std::move(first_failure);
  report.seconds = seconds;
  report.initial = problem.evaluate(problem.space().initial);
  const Candidate& best = opt.best();
  if (std::isfinite(best.violation)) report.optimum = problem.evaluate(best.x);
  if (!best.x.empty()) validate_into(report, problem, best.x, threads);
  return report;
}

void validate_into(OptimizeReport& report, const Problem& problem, const std::vector<double>& x, int threads) {
  const auto start = std::chrono::steady_clock::now();
  try {
    report.validation = validate_optimum(problem, x, threads);
  } catch (const SimulationInterrupted&) {
    report.validation.reset();
    report.validation_interrupted = true;
  }
  report.validation_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

nlohmann::ordered_json sample_statistics_json(const SampleStatistics& s) {
  nlohmann::ordered_json violations = nlohmann::ordered_json::object();
  const std::vector<ConstraintRule>& rules = constraint_rules();
  for (std::size_t r = 0; r < rules.size() && r < s.by_constraint.size(); ++r)
    violations[rules[r].name] = s.by_constraint[r];
  return {{"samples", s.samples},
          {"mean", s.mean},
          {"quantile", s.quantile},
          {"cvar", s.cvar},
          {"alpha", s.alpha},
          {"p_violation", s.p_violation.p},
          {"p_violation_interval", {s.p_violation.lower, s.p_violation.upper}},
          {"violating", s.violating},
          {"failed", s.failed},
          {"mean_violation", s.mean_violation},
          {"violations", violations},
          {"fuel", s.fuel},
          {"violation", s.violation}};
}

namespace {

nlohmann::ordered_json active_bounds_json(const SearchSpace& space, const std::vector<double>& x) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const ActiveBound& b : active_bounds(space, x))
    out.push_back({{"name", b.name}, {"side", b.upper ? "upper" : "lower"}, {"value", b.value}});
  return out;
}

nlohmann::ordered_json active_constraints_json(const Observables& o, const Scenario& s) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const ActiveConstraint& a : active_constraints(o, s)) out.push_back({{"name", a.name}, {"margin", a.margin}});
  return out;
}

}  // namespace

nlohmann::ordered_json optimize_json(const Optimizer& opt, const Problem& problem, const OptimizeReport& report) {
  const Scenario& scenario = problem.scenario();
  const SearchSpace& space = opt.space();
  nlohmann::ordered_json options = nlohmann::ordered_json::object();
  for (const OptimizerOption& o : optimizer_options()) {
    const std::optional<OptionValue> v = o.read(scenario.optimizer);
    options[o.key] = !v ? nlohmann::ordered_json() : std::visit([](auto x) { return nlohmann::ordered_json(x); }, *v);
  }
  nlohmann::ordered_json bounds = nlohmann::ordered_json::object();
  for (std::size_t j = 0; j < space.dimension(); ++j) bounds[space.names[j]] = {space.lower[j], space.upper[j]};
  auto margins = [&](const Evaluation& e) {
    return e.failed ? nlohmann::ordered_json() : margins_json(e.observables, scenario.constraints);
  };
  nlohmann::ordered_json history = nlohmann::ordered_json::array();
  for (const GenerationRecord& g : opt.history()) history.push_back(generation_json(g, space));
  const Candidate& best = opt.best();
  const Evaluation& initial = report.initial;
  return {{"method", opt.name()},
          {"seed", scenario.optimizer.seed},
          {"options", options},
          {"bounds", bounds},
          {"x", named_json(space, best.x)},
          {"fun", best.fitness},
          {"feasible", best.feasible()},
          {"violation", best.violation},
          {"margins", margins(report.optimum)},
          {"active_bounds", active_bounds_json(space, best.x)},
          // A robust optimum's observables are the worst sample's, which the chance constraint lets
          // violate: what binds it is the chance constraint (robust.training), so none are listed.
          {"active_constraints", report.optimum.failed || problem.robust()
                                     ? nlohmann::ordered_json::array()
                                     : active_constraints_json(report.optimum.observables, scenario)},
          {"initial_fuel", number_or_null(initial.fitness, !initial.failed)},
          {"initial_violation", number_or_null(initial.violation, !initial.failed)},
          {"initial_margins", margins(initial)},
          {"initial_failure", string_or_null(initial.error)},
          {"nfev", opt.evaluations()},
          {"ngen", opt.generations()},
          {"nfail", opt.failures()},
          {"failure", string_or_null(report.first_failure)},
          {"converged", opt.converged()},
          {"message", opt.message() + (report.validation_interrupted ? kValidationInterrupted : "")},
          {"seconds", report.seconds},
          {"robust", robust_json(scenario.optimizer.robust, report.optimum)},
          {"validation", validation_json(report, scenario)},
          {"provenance", provenance_json(scenario, problem.options())},
          {"history", history}};
}

nlohmann::ordered_json ensemble_json(const EnsembleResult& e) {
  using json = nlohmann::ordered_json;
  json params = json::object();
  for (const auto& [name, value] : e.params) params[name] = value;
  json per_sample = json::object();
  std::vector<std::string> columns = {"fuel", "delta_v", "violation", "feasible"};
  for (const ObservableInfo& info : observable_table()) columns.push_back(info.name);
  columns.push_back("error");
  for (const std::string& key : columns) per_sample[key] = json::array();
  json margins = json::object();
  for (const ConstraintRule& rule : constraint_rules()) margins[rule.name] = json::array();
  for (std::size_t k = 0; k < e.samples.size(); ++k) {
    const EnsembleSample& s = e.samples[k];
    per_sample["fuel"].push_back(s.fuel);
    per_sample["delta_v"].push_back(s.delta_v);
    per_sample["violation"].push_back(s.violation);
    per_sample["feasible"].push_back(s.feasible);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (const ObservableInfo& info : observable_table())
      per_sample[info.name].push_back(s.failed ? nan : info.get(s.observables).value);
    per_sample["error"].push_back(s.failed ? json(s.error) : json());
    const json m = s.failed ? json() : margins_json(s.observables, e.scenario.constraints);
    for (const ConstraintRule& rule : constraint_rules())
      margins[rule.name].push_back(m.is_null() || m[rule.name].is_null() ? json(nan) : m[rule.name]);
  }
  json j = {{"samples", e.samples.size()}, {"seed", e.seed()}, {"params", params}};
  for (auto& [key, value] : per_sample.items()) j[key] = value;
  j["margins"] = margins;
  const std::vector<double> fuel = e.fuel();
  const Proportion p = e.p_violation();
  json violations = json::object();
  for (const auto& [name, count] : e.violations_by_constraint()) violations[name] = count;
  j.update({{"mean", mean(fuel)},
            {"std", standard_deviation(fuel)},
            {"alpha", kEnsembleAlpha},
            {"quantile", quantile(fuel, kEnsembleAlpha)},
            {"cvar", cvar(fuel, kEnsembleAlpha)},
            {"p_violation", p.p},
            {"p_violation_interval", {p.lower, p.upper}},
            {"violations", violations},
            {"failed", e.failed()},
            {"seconds", e.seconds},
            {"provenance", provenance_json(e.scenario, e.options)}});
  return j;
}

std::string ensemble_summary(const EnsembleResult& e) {
  std::string text;
  const auto line = [&text](const char* format, auto... values) {
    char buffer[256];
    std::snprintf(buffer, sizeof buffer, format, values...);
    text += buffer;
  };
  const std::vector<double> fuel = e.fuel();
  const Proportion p = e.p_violation();
  line("samples          %zu (seed %lld), %lld failed, %.3f s\n", e.samples.size(), static_cast<long long>(e.seed()),
       static_cast<long long>(e.failed()), e.seconds);
  line("fuel mean        %.10g\n", mean(fuel));
  line("fuel std         %.6g\n", standard_deviation(fuel));
  line("fuel quantile_90 %.10g\n", quantile(fuel, kEnsembleAlpha));
  line("fuel CVaR_0.9    %.10g\n", cvar(fuel, kEnsembleAlpha));
  line("P(violation)     %.4g  (95 %% Wilson interval %.4g to %.4g; %lld of %zu)\n", p.p, p.lower, p.upper,
       static_cast<long long>(e.violating()), e.samples.size());
  for (const auto& [name, count] : e.violations_by_constraint())
    line("  %-20s %lld violating\n", name.c_str(), static_cast<long long>(count));
  if (e.scenario.collision_model == CollisionModel::Lose) {  // only then can a sample lose craft
    const std::vector<double> lost = e.lost();
    const auto losing = std::count_if(lost.begin(), lost.end(), [](double n) { return n >= 1.0; });
    line("craft lost       mean %.4g a sample; %lld of %zu samples lost any\n", mean(lost),
         static_cast<long long>(losing), lost.size());
  }
  return text;
}

void write_json(const nlohmann::ordered_json& j, const std::string& path) {
  write_file_atomically(path, "JSON", [&](std::ostream& out) { out << j.dump(2) << "\n"; });
}

}  // namespace swarmc
