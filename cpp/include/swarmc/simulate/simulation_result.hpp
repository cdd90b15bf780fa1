// A run's result: its samples, final values, fuel and observables, the craft
// it lost and the solver's statistics. Apart from the driver (simulate.hpp),
// so that the integration's parts (CVODES's system, the contact watch) can
// fill it in without knowing the driver. Its members: craft_loss.cpp.
#pragma once

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "swarmc/scenario/scenario.hpp"
#include "swarmc/simulate/observables.hpp"

namespace swarmc {

struct SolverStats {
  std::string integrator, linear_solver, pair_search, obstacle_search;
  double pair_cutoff = std::numeric_limits<double>::infinity();
  long pairs = 0;  // inter-craft pairs computed at the last evaluation
  long obstacle_terms = 0;  // craft-obstacle terms the index listed at the last evaluation (0: all computed)
  long steps = 0, rhs_evals = 0, quad_evals = 0, jac_evals = 0, jtimes_evals = 0;
  long linear_iterations = 0, nonlinear_iterations = 0;
  long error_test_failures = 0, convergence_failures = 0;
  double rhs_seconds = 0, quad_seconds = 0, jac_seconds = 0, observe_seconds = 0, total_seconds = 0;
};

// Why a craft was lost (collisions model "lose", docs/model.md#model-collisions).
enum class LossCause { Obstacle, Craft };
const char* to_string(LossCause cause);  // "obstacle", "craft"

// A craft lost at `time` touching obstacle `other` or craft `other`, at `position`.
struct Loss {
  std::size_t craft = 0;
  double time = 0;
  LossCause cause = LossCause::Obstacle;
  std::size_t other = 0;
  Vec3 position = Vec3::Zero();
};

// A run's samples, final values and fuel, and its observables (the base:
// min_separation, min_clearance, formation_error).
struct SimulationResult : Observables {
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
  double violation = 0;  // docs/model.md#model-optimisation; 0 when feasible
  bool feasible = false;
  SolverStats stats;
  Field field;  // the field that was integrated
  double pair_cutoff = std::numeric_limits<double>::infinity();  // and its repulsion cutoff
  std::vector<double> obstacle_cutoffs;  // and each obstacle's cutoff (empty: every obstacle counted)
  CollisionModel collision_model = CollisionModel::None;
  // The craft lost, in the order of their losses (craft order within one
  // instant), and the craft still flying at t_final. A lost craft's samples
  // stay where it was lost, its fuel at its value then, its velocity 0.
  std::vector<Loss> lost;
  std::size_t survivors = 0;
  // Each craft's loss time; infinity for a survivor.
  std::vector<double> loss_times() const;

  // The commanded velocities f(x, t) at the output samples, T x N x 3, of the
  // craft flying at each sample (0 for a craft lost at or before it).
  // Computed on demand: the integration itself never needs them.
  std::vector<double> velocities() const;
};

}  // namespace swarmc
