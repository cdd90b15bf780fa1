// An ObstacleIndex over a list of obstacles (anything with a position and a
// velocity at t = 0), each with the reach a caller gives it. Internal to the
// observers that index obstacles.
#pragma once

#include <utility>
#include <vector>

#include "swarmc/model/obstacle_index.hpp"

namespace swarmc {

template <class Items, class Reach>
ObstacleIndex obstacle_index_of(const Items& items, Reach&& reach) {
  std::vector<Eigen::Vector3d> positions, velocities;
  std::vector<double> reaches;
  for (const auto& item : items) {
    positions.push_back(item.position);
    velocities.push_back(item.velocity);
    reaches.push_back(reach(item));
  }
  return ObstacleIndex(std::move(positions), std::move(velocities), std::move(reaches));
}

}  // namespace swarmc
