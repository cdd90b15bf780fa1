// The cutoffs of the pair and obstacle searches: how far a term reaches
// before dropping it changes no craft's velocity by more than a bound. The
// run sets its field kernels' cutoffs from them and the memory budget counts
// the pairs within them.
#pragma once

#include <cstddef>
#include <vector>

#include "swarmc/model/model.hpp"

namespace swarmc {

// Each obstacle's cutoff among M obstacles: the terms it drops change any
// craft's velocity by at most velocity_bound, as pair_cutoff does for the pairs.
// Proof: obstacle m's term has magnitude (|C_m| / L_m) exp(-d / L_m), which
// falls with d; its cutoff r_m = L_m ln(M |C_m| / (L_m velocity_bound)) makes
// it at most velocity_bound / M wherever it is dropped (d >= r_m). Craft i's
// velocity changes by the sum of its dropped terms, at most their magnitudes'
// sum: at most M of them, so at most velocity_bound, at every craft, time and
// position. (Only an obstacle's own distance enters: the bound holds for any
// arrangement of the obstacles. One from a uniform density n, the tail
// 4 pi n C (r^2 + 2 r L + 2 L^2) exp(-r / L), would shorten r only by
// L ln(M / (4 pi n L (r^2 + 2 r L + 2 L^2))), 14-19 % at the fields of
// BENCHMARKS.md#bench-fields, and would not hold for a clustered field.)
std::vector<double> obstacle_cutoffs(const std::vector<Obstacle>& obstacles, double velocity_bound);

// The repulsion cutoff for n craft: the pairs it drops change any craft's
// velocity by at most velocity_bound (each dropped pair's term is below
// velocity_bound / (n - 1)).
double pair_cutoff(const Potential& p, std::size_t n, double velocity_bound);

}  // namespace swarmc
