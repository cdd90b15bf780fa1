#include "swarmc/report.hpp"

#include "swarmc/output_file.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <stdexcept>

namespace swarmc {
namespace {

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

void put(std::string& line, double x) {
  char buf[32];
  auto res = std::to_chars(buf, buf + sizeof buf, x);
  line.append(buf, res.ptr);
}

}  // namespace

nlohmann::ordered_json summary_json(const SimulationResult& r) {
  const std::size_t n = r.craft;
  std::vector<double> fuel(n);
  for (std::size_t i = 0; i < n; ++i) fuel[i] = r.fuel(r.final_work[i], r.final_delta_v[i]);
  const SolverStats& s = r.stats;
  return {{"total_fuel", r.total_fuel},
          {"fuel_metric", to_string(r.fuel_metric)},
          {"total_work", r.total_work},
          {"total_delta_v", r.total_delta_v},
          {"fuel_per_craft", fuel},
          {"delta_v_per_craft", r.final_delta_v},
          {"final_positions", rows_of_three(r.final_positions)},
          {"final_velocities", rows_of_three(r.final_velocities)},
          {"min_separation", r.min_separation.value},
          {"min_separation_time", r.min_separation.time},
          {"min_separation_pair", pair_json(r.min_separation)},
          {"min_clearance", r.min_clearance.value},
          {"min_clearance_time", r.min_clearance.time},
          {"min_clearance_craft_obstacle", pair_json(r.min_clearance)},
          {"formation_error", r.formation_error},
          {"max_craft_delta_v", r.max_craft_delta_v},
          {"violation", r.violation},
          {"feasible", r.feasible},
          {"stats",
           {{"integrator", s.integrator},
            {"linear_solver", s.linear_solver},
            {"pair_search", s.pair_search},
            {"pair_cutoff", s.pair_cutoff},
            {"pairs", s.pairs},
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
            {"seconds", s.total_seconds}}}};
}

void write_csv(const SimulationResult& r, const std::string& path) {
  write_file_atomically(path, "CSV", [&](std::ostream& out) {
    out << "t,craft,x,y,z,vx,vy,vz,fuel,delta_v\n";
    const std::size_t n = r.craft;
    const std::vector<double> velocities = r.velocities();
    std::string line;
    for (std::size_t k = 0; k < r.t.size(); ++k) {
      for (std::size_t i = 0; i < n; ++i) {
        line.clear();
        put(line, r.t[k]);
        line += ',';
        line += std::to_string(i);
        for (int a = 0; a < 3; ++a) { line += ','; put(line, r.positions[(k * n + i) * 3 + a]); }
        for (int a = 0; a < 3; ++a) { line += ','; put(line, velocities[(k * n + i) * 3 + a]); }
        line += ',';
        put(line, r.fuel(r.work[k * n + i], r.delta_v[k * n + i]));
        line += ',';
        put(line, r.delta_v[k * n + i]);
        line += '\n';
        out << line;
      }
    }
  });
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

nlohmann::ordered_json optimize_json(const Optimizer& opt, const std::string& first_failure) {
  nlohmann::ordered_json history = nlohmann::ordered_json::array();
  for (const GenerationRecord& g : opt.history()) history.push_back(generation_json(g, opt.space()));
  const Candidate& best = opt.best();
  return {{"method", opt.name()},
          {"x", named_json(opt.space(), best.x)},
          {"fun", best.fitness},
          {"feasible", best.feasible()},
          {"violation", best.violation},
          {"nfev", opt.evaluations()},
          {"ngen", opt.generations()},
          {"nfail", opt.failures()},
          {"failure", first_failure.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(first_failure)},
          {"converged", opt.converged()},
          {"message", opt.message()},
          {"history", history}};
}

void write_json(const nlohmann::ordered_json& j, const std::string& path) {
  write_file_atomically(path, "JSON", [&](std::ostream& out) { out << j.dump(2) << "\n"; });
}

}  // namespace swarmc
