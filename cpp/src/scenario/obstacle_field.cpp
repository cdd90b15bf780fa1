#include "swarmc/scenario/obstacle_field.hpp"

#include <algorithm>
#include <cmath>

#include "swarmc/base/random.hpp"
#include "swarmc/scenario/input_limits.hpp"
#include "swarmc/scenario/scenario_error.hpp"

namespace swarmc {
namespace {

// N(0, 1) by Box-Muller over Random's uniforms (std::normal_distribution is
// implementation-defined). One value per two uniforms: no state kept.
double standard_normal(Random& random) {
  const double u1 = 1.0 - random.uniform();  // (0, 1]: the logarithm stays finite
  const double u2 = random.uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

// The launch positions near the box (a particle elsewhere cannot touch them).
std::vector<Vec3> launch_near(const ObstacleFieldSpec& spec, const std::vector<Vec3>& launch, double margin) {
  std::vector<Vec3> near;
  for (const Vec3& x : launch)
    if (((x - spec.box_min).array() >= -margin).all() && ((spec.box_max - x).array() >= -margin).all())
      near.push_back(x);
  return near;
}

}  // namespace

double power_law_radius(double lo, double hi, double q, double u) {
  if (!(hi > lo)) return lo;
  const double s = 1.0 - q;
  const double span = std::log(hi / lo);
  if (s == 0.0) return lo * std::exp(u * span);  // log-uniform
  // R^s is uniform between lo^s and hi^s. Measured from lo when s < 0 (hi^s
  // is the small end), from hi when s > 0, so that no power overflows.
  if (s < 0.0) return lo * std::exp(std::log1p(u * std::expm1(s * span)) / s);
  return hi * std::exp(std::log1p((1.0 - u) * std::expm1(-s * span)) / s);
}

std::vector<Obstacle> draw_obstacle_field(const ObstacleFieldSpec& spec, const std::vector<Vec3>& launch,
                                          double craft_radius, const std::string& key) {
  Random random(static_cast<std::uint64_t>(spec.seed));
  const std::vector<Vec3> near = launch_near(spec, launch, spec.radius_max + craft_radius);
  std::vector<Obstacle> out;
  out.reserve(static_cast<std::size_t>(std::max<std::int64_t>(spec.count, 0)));
  for (std::int64_t k = 0; k < spec.count; ++k) {
    for (int attempt = 0;; ++attempt) {
      if (attempt == kMaxFieldRedraws)
        throw ScenarioError(key + ".count = " + std::to_string(spec.count) + ": particle " + std::to_string(k) +
                            " could not be placed clear of the launch positions and within the speed limit in " +
                            std::to_string(kMaxFieldRedraws) + " draws");
      Obstacle o;
      for (int a = 0; a < 3; ++a) o.position[a] = spec.box_min[a] + random.uniform() * (spec.box_max[a] - spec.box_min[a]);
      o.radius = power_law_radius(spec.radius_min, spec.radius_max, spec.q, random.uniform());
      for (int a = 0; a < 3; ++a) o.velocity[a] = spec.velocity[a] + spec.velocity_sigma * standard_normal(random);
      o.C = spec.C;
      o.L = spec.L;
      const double reach = o.radius + craft_radius;
      const bool on_launch = std::any_of(near.begin(), near.end(), [&](const Vec3& x) {
        return (x - o.position).squaredNorm() <= reach * reach;
      });
      const bool too_fast = (o.velocity.array().abs() > kMaxSpeed).any();
      if (!on_launch && !too_fast) {
        out.push_back(o);
        break;
      }
    }
  }
  return out;
}

}  // namespace swarmc
