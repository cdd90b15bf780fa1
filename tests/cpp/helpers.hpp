#pragma once
#include <random>
#include <vector>

#include "swarmc/model/model.hpp"
#include "swarmc/scenario/scenario.hpp"

// A field with every term switched on: a tilted axis, a moving frame and a moving obstacle.
inline swarmc::Field busy_field() {
  swarmc::Field f;
  f.potential = {0.7, -0.3, 0.4, 1.3, 1.1, 0.9, 6.0, 0.2, 2.0, 1.2};
  f.center = swarmc::Vec3(0.5, -0.2, 0.1);
  f.velocity = swarmc::Vec3(1.0, 0.3, -0.2);
  f.obstacles = {{swarmc::Vec3(3, 1, -2), swarmc::Vec3(0.2, -0.1, 0.3), 10, 2, 1.5},
                 {swarmc::Vec3(-4, 2, 5), swarmc::Vec3::Zero(), 5, 1.5, 1.0}};
  return f;
}

inline std::vector<double> random_positions(std::size_t n, unsigned seed, double scale = 8.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-scale, scale);
  std::vector<double> x(3 * n);
  for (double& xi : x) xi = u(rng);
  return x;
}
