#include "swarmc/scenario/search_cutoffs.hpp"

#include <algorithm>

namespace swarmc {

std::vector<double> obstacle_cutoffs(const std::vector<Obstacle>& obstacles, double velocity_bound) {
  std::vector<double> cutoffs;
  const double per_term = velocity_bound / static_cast<double>(std::max<std::size_t>(obstacles.size(), 1));
  for (const Obstacle& o : obstacles) cutoffs.push_back(exponential_reach(o.C, o.L, per_term));
  return cutoffs;
}

double pair_cutoff(const Potential& p, std::size_t n, double velocity_bound) {
  return n < 2 ? 0.0 : repulsion_cutoff(p, velocity_bound / static_cast<double>(n - 1));
}

}  // namespace swarmc
