// Drawn obstacle fields (docs/model.md#model-obstacle-fields): a [[obstacle_fields]] table is
// a recipe for `count` particles, drawn deterministically from its seed.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "swarmc/model/model.hpp"

namespace swarmc {

struct ObstacleFieldSpec {
  std::int64_t count = 0;
  Vec3 box_min = Vec3(8.0, -30.0, -30.0);  // initial centres are uniform in [box_min, box_max]
  Vec3 box_max = Vec3(80.0, 30.0, 30.0);
  double radius_min = 0.05, radius_max = 1.0;  // radii: n(R) ~ R^-q, truncated to [radius_min, radius_max]
  double q = 3.0;
  double C = 2.0, L = 1.0;                     // every particle's strength and length scale
  Vec3 velocity = Vec3::Zero();                // mean velocity ...
  double velocity_sigma = 0.0;                 // ... plus N(0, sigma^2) on each axis
  std::int64_t seed = 1;
};

// A particle is redrawn at most this many times before the draw gives up.
constexpr int kMaxFieldRedraws = 1000;

// The inverse CDF of the truncated power law n(R) ~ R^-q on [lo, hi] at u in [0, 1)
// (log-uniform for q = 1). Written from the end that cannot overflow.
double power_law_radius(double lo, double hi, double q, double u);

// The field's particles in draw order: a function of (spec, launch positions,
// craft radius) only. A particle whose sphere (R + craft_radius) contains a
// launch position, or whose velocity exceeds kMaxSpeed on an axis, is redrawn;
// after kMaxFieldRedraws redraws of one particle it throws ScenarioError naming `key`.
// Particles may overlap one another (the model does not forbid it: docs/model.md#model-obstacle-fields).
std::vector<Obstacle> draw_obstacle_field(const ObstacleFieldSpec& spec, const std::vector<Vec3>& launch,
                                          double craft_radius, const std::string& key = "obstacle_fields[0]");

}  // namespace swarmc
