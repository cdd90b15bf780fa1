#include "swarmc/scenario/run_budget.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "swarmc/model/neighbors.hpp"
#include "swarmc/scenario/search_cutoffs.hpp"

namespace swarmc {
namespace {

constexpr double kDouble = sizeof(double);

// The neighbour list holds the pairs within the cutoff plus its skin
// (FieldKernel's kSkin, a tenth of the cutoff).
constexpr double kNeighborReach = 1.1;

// Per pair and field kernel that evaluates pairs: the pair list (2 indices),
// its index by craft (2 ends), the neighbour list's copy (2 indices, up to
// twice that in capacity while it grows), the kept radial terms (5 doubles)
// and the padded force scratch (4 doubles).
constexpr double kPairBytes = 2 * 4 + 2 * 4 + 2 * 2 * 4 + 5 * kDouble + 4 * kDouble;
// The pair list alone (an all-pairs kernel built but never evaluated: the Jacobian kernel under Adams).
constexpr double kPairListBytes = 2 * 2 * 4 + 2 * 4;

// CVODES's vectors in state-vector lengths (3N) and quadrature lengths (2N):
// the Nordsieck history (q_max + 1: 13 for Adams, 6 for BDF), the weights,
// corrections and scratch, and the driver's own four.
constexpr double kAdamsStateVectors = 13 + 8 + 4, kAdamsQuadVectors = 13 + 5;
constexpr double kBdfStateVectors = 6 + 8 + 4, kBdfQuadVectors = 6 + 5;
constexpr double kSpgmrVectors = 5 + 1 + 3;  // Krylov basis (maxl = 5) and scratch

// Per craft, besides CVODES: two field kernels (17 doubles each, 5 per
// obstacle), the cell list (28 bytes), the neighbour list's positions, the
// quadrature scratch, the approach tracker (6 doubles, 1 per obstacle, its
// cell list), the launch impulse and the final values (13 doubles).
double per_craft_bytes(std::size_t obstacles) {
  const double m = static_cast<double>(obstacles);
  return 2 * (17 + 5 * m) * kDouble + 28 + 3 * kDouble + 6 * kDouble + (6 + m) * kDouble + 28 + 13 * kDouble;
}

// Per obstacle under the index: its copies in the two kernels' and the
// tracker's indexes (position, velocity, reach, grid slot) and the kernels'
// constants; the terms it lists are taken to be a few per craft and
// obstacle nearby, not counted.
constexpr double kIndexedObstacleBytes = 3 * (7 * kDouble + 16) + 2 * 3 * kDouble;

// Counts pairs within `radius` at x, stopping once more than `enough` are found.
double pairs_within(const std::vector<double>& x, std::size_t n, double radius, double enough) {
  struct Enough {};
  double count = 0;
  CellList cells;
  try {
    cells.for_pairs_within(x.data(), n, radius, [&](std::uint32_t, std::uint32_t, double) {
      if (++count > enough) throw Enough{};
    });
  } catch (const Enough&) {
  }
  return count;
}

// Pairs among n craft spread evenly over the formation (docs/model.md#model-fuel:
// |y| -> r, and sigma -> 0 when k != 0), within `reach`.
double formation_pairs(const Potential& p, double n, double reach) {
  const double all = n * std::max(n - 1, 0.0) / 2;
  const double r = std::max(p.r, 0.0);
  if (!(reach < 2 * r)) return all;
  const double half_angle = std::asin(reach / (2 * r));  // a chord of length reach
  const bool ring = p.a != 0.0 || p.b != 0.0 || p.c != 0.0;
  const double share = ring ? 2 * half_angle / std::acos(-1.0) : std::pow(reach / (2 * r), 2);
  return all * std::min(1.0, share);
}

// The craft that can reach the formation shell (|y| = r) by t_final, moving
// relative to the centre at most at the speed of the terms that gather the
// swarm (the hyperbolic and exponential terms, the obstacles; the craft's
// mutual repulsion spreads it instead), plus the neighbour list's reach.
double craft_reaching_formation(const Scenario& s, double reach) {
  const Potential& p = s.field.potential;
  const double k = Vec3(p.a, p.b, p.c).stableNorm();
  double speed = std::abs(p.C_h) * (k + 1) + std::abs(2 * p.mu * p.C_e) * std::exp(-0.5) / std::sqrt(2 * p.L_e);
  for (const Obstacle& o : s.field.obstacles) speed += std::abs(o.C) / o.L;
  const double travel = speed * s.simulation.t_final + reach;
  double count = 0;
  for (const Vec3& x : s.positions)
    if (std::abs((x - s.field.center).norm() - p.r) <= travel) ++count;
  return count;
}

}  // namespace

double estimated_pairs(const Scenario& scenario, const RunSettings& settings, double enough) {
  const std::size_t n = scenario.count();
  const double all = static_cast<double>(n) * static_cast<double>(n - (n > 0)) / 2;
  if (settings.pair_search != PairSearch::Cells) return all;
  const double reach = kNeighborReach * pair_cutoff(scenario.field.potential, n, settings.pair_tolerance);
  if (!(reach > 0.0)) return 0.0;
  std::vector<double> x(3 * n);
  for (std::size_t i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) x[3 * i + a] = scenario.positions[i][a];
  const double at_launch = pairs_within(x, n, reach, enough);
  const double gathered = craft_reaching_formation(scenario, reach);
  return std::min(all, std::max(at_launch, formation_pairs(scenario.field.potential, gathered, reach)));
}

RunFootprint run_footprint(const Scenario& scenario, const RunSettings& settings, std::size_t output_samples) {
  const double n = static_cast<double>(scenario.count());
  const double samples = static_cast<double>(output_samples);
  const bool bdf = settings.integrator == Integrator::BDF;
  RunFootprint f;
  const bool spgmr = bdf && settings.linear_solver == LinearSolver::SPGMR;
  const bool indexed = settings.obstacle_search == ObstacleSearch::Cells;
  const double state_vectors = bdf ? kBdfStateVectors + (spgmr ? kSpgmrVectors : 0) : kAdamsStateVectors;
  const double quad_vectors = bdf ? kBdfQuadVectors : kAdamsQuadVectors;
  f.state = n * (state_vectors * 3 * kDouble + quad_vectors * 2 * kDouble +
                 per_craft_bytes(indexed ? 0 : scenario.obstacle_count())) +
            (indexed ? kIndexedObstacleBytes * static_cast<double>(scenario.obstacle_count()) : 0.0);
  // Positions, work and delta-v at each sample, and the times: once in the
  // result, once more as the Python arrays copied from it.
  f.outputs = 2 * samples * (5 * n + 1) * kDouble + samples * kDouble;
  // The Jacobian kernel evaluates pairs under BDF; under Adams it only lists them, and only all of them.
  const double second_kernel = bdf ? kPairBytes : settings.pair_search == PairSearch::AllPairs ? kPairListBytes : 0;
  const double per_pair = kPairBytes + second_kernel;
  f.pairs = per_pair * estimated_pairs(scenario, settings, kRunMemoryBudget / per_pair);
  // The matrix, CVODES's saved copy and the LU factors (with their pivots).
  if (bdf && settings.linear_solver == LinearSolver::Dense) f.jacobian = 3 * 9 * n * n * kDouble + 3 * n * 8;
  return f;
}

void check_run_budget(const Scenario& scenario, const RunSettings& settings, std::size_t output_samples,
                      const std::string& outputs_key) {
  const RunFootprint f = run_footprint(scenario, settings, output_samples);
  if (f.total() <= kRunMemoryBudget) return;
  const std::string craft_key = scenario.explicit_positions ? "swarm.positions" : "swarm.count";
  const std::string craft = std::to_string(scenario.count()) + (scenario.explicit_positions ? " craft" : "");
  std::string key = craft_key, value = craft, part = "the state";
  if (f.outputs >= std::max({f.state, f.pairs, f.jacobian})) {
    key = outputs_key;
    value = std::to_string(output_samples) + " samples x " + std::to_string(scenario.count()) + " craft";
    part = "the output samples";
  } else if (f.jacobian >= std::max(f.state, f.pairs)) {
    key = "linear_solver";
    value = "\"dense\" with " + std::to_string(scenario.count()) + " craft";
    part = "the dense Jacobian";
  } else if (f.pairs >= f.state) {
    part = "the inter-craft pairs";
    if (settings.pair_search == PairSearch::AllPairs && scenario.count() >= kCellListCraft) {
      key = "pair_search";
      value = "\"all-pairs\" with " + std::to_string(scenario.count()) + " craft";
    }
  }
  throw std::invalid_argument(key + " = " + value + ": needs about " + show_bytes(f.total()) + " of memory (" + part +
                              " " + show_bytes(std::max({f.state, f.outputs, f.pairs, f.jacobian})) +
                              "), above the budget of " + show_bytes(kRunMemoryBudget) + " per run");
}

std::string show_bytes(double bytes) {
  const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  int u = 0;
  while (bytes >= 1024 && u < 6) bytes /= 1024, ++u;
  char buf[32];
  std::snprintf(buf, sizeof buf, u == 0 ? "%.0f %s" : "%.1f %s", bytes, units[u]);
  return buf;
}

}  // namespace swarmc
