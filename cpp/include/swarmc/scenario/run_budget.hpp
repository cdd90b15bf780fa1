// The memory a run needs, estimated before anything is allocated, and the
// budget a run must fit: a run that would not fit is refused up front,
// naming the key that drives it, instead of failing in std::bad_alloc.
#pragma once

#include <cstddef>
#include <string>

#include "swarmc/scenario/run_settings.hpp"
#include "swarmc/scenario/scenario.hpp"

namespace swarmc {

// The most memory one run may need. A fixed figure rather than a share of
// this machine's memory, so that a scenario is accepted or refused the same
// way everywhere (tests, other machines, a distributed optimisation); it
// holds every documented workload (a million craft in the scaled ring).
constexpr double kRunMemoryBudget = 8.0 * (1u << 30);  // bytes (8 GiB)

// A run's memory by part, in bytes.
struct RunFootprint {
  double state = 0;     // CVODES's vectors, the field kernels' per-craft buffers, trackers, final values
  double outputs = 0;   // the output arrays (T x N x (3 + 2) doubles) and their copies in Python
  double pairs = 0;     // inter-craft pair lists and per-pair arrays of the field kernels
  double jacobian = 0;  // BDF's dense 3N x 3N Jacobian, CVODES's saved copy and the LU factors
  double total() const { return state + outputs + pairs + jacobian; }
};

// The inter-craft pairs the field kernel keeps: all of them, or (cells) the
// most within the neighbour list's reach at launch and in the formation the
// field draws the swarm to (a ring of radius r about the axis k, a sphere
// when k = 0), among the craft that can reach it by t_final. Counting stops
// once more than `enough` pairs are found.
double estimated_pairs(const Scenario& scenario, const RunSettings& settings, double enough);

// output_samples: the run's output times (settings.outputs may not hold them yet).
RunFootprint run_footprint(const Scenario& scenario, const RunSettings& settings, std::size_t output_samples);

// Throws std::invalid_argument "key = value: why" when the footprint exceeds
// kRunMemoryBudget; the key is that of the largest part: outputs_key for the
// outputs (the option's name or "simulation.outputs"), swarm.count (or
// swarm.positions) for the state and the pairs, linear_solver for the Jacobian.
void check_run_budget(const Scenario& scenario, const RunSettings& settings, std::size_t output_samples,
                      const std::string& outputs_key);

// A byte count for messages: "512 B", "3.2 MiB", "12.8 GiB".
std::string show_bytes(double bytes);

}  // namespace swarmc
