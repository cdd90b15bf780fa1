// The command line's texts (command_text.hpp).
#include "swarmc/io/command_text.hpp"

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <limits>

#include "swarmc/analysis/evaluate.hpp"

namespace swarmc {
namespace {

// printf into a string.
std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
std::string format(const char* fmt, ...) {
  va_list args, again;
  va_start(args, fmt);
  va_copy(again, args);
  const int n = std::vsnprintf(nullptr, 0, fmt, args);
  va_end(args);
  std::string text(n > 0 ? static_cast<std::size_t>(n) : 0, '\0');
  if (n > 0) std::vsnprintf(text.data(), text.size() + 1, fmt, again);
  va_end(again);
  return text;
}

// A record's number; null (a non-finite value after a JSON round trip) is NaN.
double number(const nlohmann::ordered_json& record, const char* key) {
  const nlohmann::ordered_json& v = record.at(key);
  return v.is_null() ? std::numeric_limits<double>::quiet_NaN() : v.get<double>();
}
long long count(const nlohmann::ordered_json& record, const char* key) { return record.at(key).get<long long>(); }

std::string measured(double x) {
  return std::isfinite(x) ? format("%.10g", x) : std::string("inf (nothing to measure)");
}

}  // namespace

std::string simulation_summary(const SimulationResult& r) {
  std::string t = format("craft            %zu\n", r.craft);
  t += format("total fuel       %.10g %s\n", r.total_fuel,
              r.fuel_metric == FuelMetric::Work ? "J (work)" : "kg m/s (m * delta-v)");
  t += format("total work       %.10g J\n", r.total_work);
  t += format("total delta-v    %.10g m/s\n", r.total_delta_v);
  t += format("min separation   %s m", measured(r.min_separation.value).c_str());
  if (r.min_separation.i >= 0)
    t += format("  (craft %d and %d at t = %.4g s)", r.min_separation.i, r.min_separation.j, r.min_separation.time);
  t += format("\nmin clearance    %s m", measured(r.min_clearance.value).c_str());
  if (r.min_clearance.i >= 0)
    t += format("  (craft %d, obstacle %d at t = %.4g s)", r.min_clearance.i, r.min_clearance.j, r.min_clearance.time);
  t += format("\nformation error  %.6g m\n", r.formation_error);
  for (const Loss& loss : r.lost)
    t += format("lost: craft %zu at t = %.10g s at (%.6g, %.6g, %.6g) (%s %zu)\n", loss.craft, loss.time,
                loss.position[0], loss.position[1], loss.position[2], to_string(loss.cause), loss.other);
  if (r.collision_model == CollisionModel::Lose) t += format("survivors        %zu\n", r.survivors);
  t += format("feasible         %s (violation %.3g)\n", r.feasible ? "yes" : "no", r.violation);
  const SolverStats& s = r.stats;
  t += format("solver           %s, %s: %ld steps, %ld rhs, %ld quadrature, %ld Jacobian evaluations, %.3f s\n",
              s.integrator.c_str(), s.linear_solver.c_str(), s.steps, s.rhs_evals, s.quad_evals, s.jac_evals,
              s.total_seconds);
  return t;
}

std::string optimize_start(const Optimizer& optimizer, const Problem& problem, const std::string& file,
                           double initial_fuel, double initial_violation, const Checkpoint* resumed) {
  std::string t = format("%s on %s: %zu free parameters, budget %lld simulations; initial fuel %.10g (%s)\n",
                         optimizer.name(), file.c_str(), problem.space().dimension(),
                         static_cast<long long>(problem.scenario().optimizer.max_evaluations), initial_fuel,
                         initial_violation == 0.0 ? "feasible" : "infeasible");
  if (resumed != nullptr && resumed->resumed_generations() > 0)
    t += format("resumed from %s after generation %ld (%ld simulations)%s\n", resumed->path().c_str(),
                static_cast<long>(resumed->resumed_generations() - 1), static_cast<long>(optimizer.evaluations()),
                optimizer.done() ? ("; the run had ended: " + optimizer.message()).c_str() : "");
  return t;
}

std::string generation_line(const nlohmann::ordered_json& g, double initial_fuel) {
  const double best = number(g, "best"), violation = number(g, "best_violation");
  std::string t = format("gen %4lld  sims %5lld  best %.8g", count(g, "generation"), count(g, "evaluations"), best);
  t += violation == 0.0 ? format(" (cut %5.1f%%)", 100.0 * (1.0 - best / initial_fuel))
                        : format(" (infeasible, violation %.3g)", violation);
  t += format("  mean %.6g  feasible %lld/%lld  failed %lld  %.2f s\n", number(g, "mean"), count(g, "feasible"),
              count(g, "candidates"), count(g, "failed"), number(g, "seconds"));
  return t;
}

namespace {

// What holds the optimum (optimize/active_set.hpp), a line each when anything does.
std::string active_set_lines(const nlohmann::ordered_json& record) {
  std::string t;
  const nlohmann::ordered_json& bounds = record.value("active_bounds", nlohmann::ordered_json::array());
  if (!bounds.empty()) {
    t += "at a bound of the search box:";
    for (const auto& b : bounds)
      t += format(" %s = %.10g (%s)", b.at("name").get<std::string>().c_str(), b.at("value").get<double>(),
                  b.at("side").get<std::string>().c_str());
    t += "\n";
  }
  const nlohmann::ordered_json& active = record.value("active_constraints", nlohmann::ordered_json::array());
  if (!active.empty()) {
    t += "on a constraint (no margin):";
    for (const auto& a : active)
      t += format(" %s (margin %.3g)", a.at("name").get<std::string>().c_str(), a.at("margin").get<double>());
    t += "\n";
  }
  return t;
}

}  // namespace

std::string optimize_end(const nlohmann::ordered_json& record, const SimulationResult* optimum) {
  const std::string method = record.at("method").get<std::string>();
  const nlohmann::ordered_json& failure = record.at("failure");
  std::string t = format("%s: %s\n", method.c_str(), record.at("message").get<std::string>().c_str());
  t += format("simulations %lld in %lld generations, %lld failed%s\n", count(record, "nfev"), count(record, "ngen"),
              count(record, "nfail"),
              failure.is_null() ? "" : (" (first: " + failure.get<std::string>() + ")").c_str());
  if (optimum == nullptr) return t;
  for (const auto& [name, value] : record.at("x").items())
    t += format("  %-4s = %.10g\n", name.c_str(), value.is_null() ? std::nan("") : value.get<double>());
  const double f0 = number(record, "initial_fuel"), fun = number(record, "fun");
  t += format("fuel %.10g -> %.10g (cut %.1f%%), %s\n", f0, fun, 100.0 * (1.0 - fun / f0),
              record.at("feasible").get<bool>() ? "feasible" : "INFEASIBLE");
  t += active_set_lines(record);
  if (!record.at("robust").is_null()) t += "(robust: the fuel is the training objective; the nominal run:)\n";
  t += simulation_summary(*optimum);
  const nlohmann::ordered_json& v = record.at("validation");
  if (!v.is_null())
    t += format("validation (%lld independent samples, %.2f s, not in the budget): mean fuel %.8g, quantile(%g) %.8g, "
                "CVaR %.8g, P(violation) %.4g [%.4g, %.4g]\n",
                count(v, "samples"), number(v, "seconds"), number(v, "mean"), number(v, "alpha"),
                number(v, "quantile"), number(v, "cvar"), number(v, "p_violation"),
                v.at("p_violation_interval").at(0).get<double>(), v.at("p_violation_interval").at(1).get<double>());
  return t;
}

}  // namespace swarmc
