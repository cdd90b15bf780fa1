// The scenario's own members: the paper scenario every missing key defaults
// to, and the scenario with its obstacle fields drawn.
#include "swarmc/scenario/scenario.hpp"

namespace swarmc {

Scenario Scenario::paper() {
  Scenario s;
  s.positions = launch_positions(s.launch, 20);
  s.field.obstacles = {
      {Vec3(10, 0, 9.5), Vec3::Zero(), 10, 2, 1.5},
      {Vec3(18, -9, -3), Vec3::Zero(), 10, 2, 1.5},
      {Vec3(26, 5, -8.5), Vec3::Zero(), 10, 2, 1.5},
  };
  s.optimizer.bounds = default_bounds();
  return s;
}

Scenario Scenario::expanded() const {
  Scenario s = *this;
  s.obstacle_fields.clear();
  for (std::size_t f = 0; f < obstacle_fields.size(); ++f) {
    const std::vector<Obstacle> drawn = draw_obstacle_field(obstacle_fields[f], positions, craft_radius,
                                                            "obstacle_fields[" + std::to_string(f) + "]");
    s.field.obstacles.insert(s.field.obstacles.end(), drawn.begin(), drawn.end());
  }
  return s;
}

}  // namespace swarmc
