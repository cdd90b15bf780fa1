// The CVODES driver: integrates the swarm with the fuel integrals as
// quadratures and measures the observables of MODEL.md section 3.
#pragma once

#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "swarmc/scenario.hpp"

namespace swarmc {

// The integration failed (CVODES error, too much work, non-finite values).
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Method { Auto, BDF, Adams };
enum class LinearSolver { Auto, Dense, SPGMR };
// Inter-craft pairs: all of them, or those within a cutoff found by a cell list.
enum class PairSearch { Auto, AllPairs, Cells };

const char* to_string(Method m);
const char* to_string(LinearSolver s);
Method parse_method(const std::string& s);               // "auto", "bdf", "adams"
LinearSolver parse_linear_solver(const std::string& s);  // "auto", "dense", "spgmr"
const char* to_string(PairSearch s);
PairSearch parse_pair_search(const std::string& s);      // "auto", "all-pairs", "cells"

// Below this many craft, PairSearch::Auto computes all pairs: exact, and no slower
// (measured on Scenario.scaled(n), bench/bench_scale.py: the same up to 80 craft,
// within the machine's noise; cells 1.7x faster at 96 and 3.6x at 256).
constexpr std::size_t kCellListCraft = 96;

// The repulsion cutoff for n craft: the pairs it drops change any craft's
// velocity by at most velocity_bound (each dropped pair's term is below
// velocity_bound / (n - 1)).
double pair_cutoff(const Potential& p, std::size_t n, double velocity_bound);

struct SolverOptions {
  std::optional<double> rtol, atol;            // default: the scenario's
  std::optional<std::vector<double>> outputs;  // default: the scenario's output times
  Method method = Method::Auto;                // Auto: Adams (see BENCHMARKS.md)
  LinearSolver linear_solver = LinearSolver::Auto;  // BDF only; Auto: dense up to 100 craft
  long max_steps = 1'000'000;                  // then "too much work"
  PairSearch pair_search = PairSearch::Auto;   // Auto: cells from kCellListCraft craft on
  std::optional<double> pair_tolerance;        // velocity bound of the cutoff; default 1e-3 atol
};

struct SolverStats {
  std::string method, linear_solver, pair_search;
  double pair_cutoff = std::numeric_limits<double>::infinity();
  long pairs = 0;  // inter-craft pairs computed at the last evaluation
  long steps = 0, rhs_evals = 0, quad_evals = 0, jac_evals = 0, jtimes_evals = 0;
  long linear_iterations = 0, nonlinear_iterations = 0;
  long error_test_failures = 0, convergence_failures = 0;
  double rhs_seconds = 0, quad_seconds = 0, jac_seconds = 0, observe_seconds = 0, total_seconds = 0;
};

// A closest approach: its value, when, and between which craft i and j
// (j is an obstacle index for the clearance). value = inf when there is nothing to measure.
struct Approach {
  double value = std::numeric_limits<double>::infinity();
  double time = std::numeric_limits<double>::quiet_NaN();
  int i = -1, j = -1;
};

struct SimulationResult {
  std::size_t craft = 0;
  double mass = 1.0;
  FuelMetric fuel_metric = FuelMetric::Work;
  std::vector<double> t;                      // output times, T
  std::vector<double> positions;               // T x N x 3
  std::vector<double> work, delta_v;          // T x N, cumulative per craft
  std::vector<double> final_positions, final_velocities;  // N x 3, at t_final
  std::vector<double> final_work, final_delta_v;          // N, at t_final
  double total_work = 0, total_delta_v = 0;
  double total_fuel = 0;  // by the scenario's fuel metric
  // A craft's fuel by the scenario's metric: its work, or m times its delta-v.
  double fuel(double work_i, double delta_v_i) const {
    return fuel_metric == FuelMetric::Work ? work_i : mass * delta_v_i;
  }
  Approach min_separation, min_clearance;
  double formation_error = 0;
  double violation = 0;  // MODEL.md section 5; 0 when feasible
  bool feasible = false;
  SolverStats stats;
  Field field;  // the field that was integrated
  double pair_cutoff = std::numeric_limits<double>::infinity();  // and its repulsion cutoff

  // The commanded velocities f(x, t) at the output samples, T x N x 3.
  // Computed on demand: the integration itself never needs them.
  std::vector<double> velocities() const;
};

SimulationResult simulate(const Scenario& scenario, const SolverOptions& options = {});

// Distance from a craft's relative position y to the formation's target set (ring or sphere).
double formation_distance(const Potential& p, const Vec3& y);
// The constraint violation of MODEL.md section 5 for the given observables.
double constraint_violation(const Constraints& c, double min_separation, double min_clearance,
                            double formation_error);

}  // namespace swarmc
