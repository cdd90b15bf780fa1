#include "swarmc/report.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <stdexcept>

namespace swarmc {
namespace {

nlohmann::json finite_or_null(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }
nlohmann::ordered_json nullable(double x) { return std::isfinite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json(); }

nlohmann::json approach_json(const Approach& a) {
  if (!std::isfinite(a.value)) return nullptr;
  return {{"value", a.value}, {"time", a.time}, {"i", a.i}, {"j", a.j}};
}

void put(std::string& line, double x) {
  char buf[32];
  auto res = std::to_chars(buf, buf + sizeof buf, x);
  line.append(buf, res.ptr);
}

}  // namespace

nlohmann::json summary_json(const SimulationResult& r) {
  nlohmann::json j;
  const std::size_t n = r.craft;
  j["total_fuel"] = r.total_fuel;
  j["total_work"] = r.total_work;
  j["total_delta_v"] = r.total_delta_v;
  std::vector<double> fuel(n);
  for (std::size_t i = 0; i < n; ++i) fuel[i] = r.fuel(r.final_work[i], r.final_delta_v[i]);
  j["fuel_metric"] = r.fuel_metric == FuelMetric::Work ? "work" : "delta_v";
  j["fuel_per_craft"] = fuel;
  j["delta_v_per_craft"] = r.final_delta_v;
  nlohmann::json pos = nlohmann::json::array();
  for (std::size_t i = 0; i < n; ++i)
    pos.push_back({r.final_positions[3 * i], r.final_positions[3 * i + 1], r.final_positions[3 * i + 2]});
  j["final_positions"] = pos;
  j["min_separation"] = finite_or_null(r.min_separation.value);
  j["min_clearance"] = finite_or_null(r.min_clearance.value);
  j["closest_pair"] = approach_json(r.min_separation);
  j["closest_obstacle"] = approach_json(r.min_clearance);
  j["formation_error"] = r.formation_error;
  j["feasible"] = r.feasible;
  j["violation"] = r.violation;
  const SolverStats& s = r.stats;
  j["stats"] = {{"method", s.integrator},
                {"linear_solver", s.linear_solver},
                {"pair_search", s.pair_search},
                {"pair_cutoff", finite_or_null(s.pair_cutoff)},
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
                {"seconds", s.total_seconds}};
  return j;
}

namespace {

// Writes to a temporary file beside `path` and renames it: a failure leaves no half-written file.
void write_atomically(const std::string& path, const std::string& what,
                      const std::function<void(std::ostream&)>& write) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(path + ": cannot write the " + what + " file");
    try {
      write(out);
    } catch (...) {
      out.close();
      std::remove(tmp.c_str());
      throw;
    }
    out.flush();
    if (!out) {
      out.close();
      std::remove(tmp.c_str());
      throw std::runtime_error(path + ": writing the " + what + " file failed");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot write the " + what + " file");
  }
}

}  // namespace

void write_csv(const SimulationResult& r, const std::string& path) {
  write_atomically(path, "CSV", [&](std::ostream& out) {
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

nlohmann::ordered_json optimize_json(const Optimizer& opt, const std::string& first_failure) {
  const SearchSpace& space = opt.space();
  auto named = [&](const std::vector<double>& x) {
    nlohmann::ordered_json d = nlohmann::ordered_json::object();
    for (std::size_t j = 0; j < x.size(); ++j) d[space.names[j]] = x[j];
    return d;
  };
  nlohmann::ordered_json history = nlohmann::ordered_json::array();
  for (const GenerationRecord& g : opt.history())
    history.push_back({{"generation", g.generation},
                       {"candidates", g.candidates},
                       {"evaluations", g.evaluations},
                       {"best", nullable(g.best)},
                       {"best_violation", nullable(g.best_violation)},
                       {"best_x", named(g.best_x)},
                       {"mean", nullable(g.mean)},
                       {"worst", nullable(g.worst)},
                       {"feasible", g.feasible},
                       {"failed", g.failed},
                       {"seconds", g.seconds}});
  const Candidate& best = opt.best();
  return {{"method", opt.name()},
          {"x", named(best.x)},
          {"fun", nullable(best.fitness)},
          {"feasible", best.feasible()},
          {"violation", nullable(best.violation)},
          {"nfev", opt.evaluations()},
          {"ngen", opt.generations()},
          {"nfail", opt.failures()},
          {"failure", first_failure.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(first_failure)},
          {"converged", opt.converged()},
          {"message", opt.message()},
          {"history", history}};
}

void write_json(const nlohmann::ordered_json& j, const std::string& path) {
  write_atomically(path, "JSON", [&](std::ostream& out) { out << j.dump(2) << "\n"; });
}

}  // namespace swarmc
