#include "swarmc/scenario/uncertainty.hpp"

#include <cmath>

#include "swarmc/base/random.hpp"

namespace swarmc {
namespace {

// Steele, Lea and Flood's splitmix64 finaliser: a bijection of 64-bit words
// whose outputs for neighbouring inputs are statistically independent.
std::uint64_t splitmix64(std::uint64_t x) {
  std::uint64_t z = x + 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// Standard normal numbers by the Marsaglia polar method: each accepted pair
// of uniforms gives two normals, used in turn.
class NormalStream {
 public:
  explicit NormalStream(std::uint64_t seed) : uniform_(seed) {}

  double next() {
    if (spare_) {
      const double z = *spare_;
      spare_.reset();
      return z;
    }
    double u, v, r2;
    do {
      u = 2.0 * uniform_.uniform() - 1.0;
      v = 2.0 * uniform_.uniform() - 1.0;
      r2 = u * u + v * v;
    } while (r2 >= 1.0 || r2 == 0.0);
    const double factor = std::sqrt(-2.0 * std::log(r2) / r2);
    spare_ = v * factor;
    return u * factor;
  }

  Vec3 next_vec3(double sigma) {
    const double x = next(), y = next(), z = next();
    return Vec3(sigma * x, sigma * y, sigma * z);
  }

 private:
  Random uniform_;
  std::optional<double> spare_;
};

// One draw of every dispersion, in the documented order, applied to `s`.
void draw_dispersions(const Uncertainty& u, NormalStream& normals, Scenario& s) {
  for (Vec3& p : s.positions) p += normals.next_vec3(u.launch_position);
  for (Obstacle& o : s.field.obstacles) o.position += normals.next_vec3(u.obstacle_position);
  for (Obstacle& o : s.field.obstacles) o.velocity += normals.next_vec3(u.obstacle_velocity);
}

// The key of sample `index`'s stream: its normals' seed, and the base of its fields' seeds.
std::uint64_t sample_key(std::int64_t seed, std::int64_t index) {
  return splitmix64(splitmix64(static_cast<std::uint64_t>(seed)) + static_cast<std::uint64_t>(index));
}

std::string sample_name(std::int64_t index, std::int64_t seed) {
  return "uncertainty sample " + std::to_string(index) + " (seed " + std::to_string(seed) + ")";
}

}  // namespace

std::string invalid_draw(const Scenario& s) {
  // validate() refuses a craft that starts inside an obstacle too (its radius and the craft's overlap).
  try {
    s.validate();
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

Scenario sample_scenario(const Scenario& s, std::int64_t index, std::optional<std::int64_t> seed) {
  if (!s.uncertainty) throw ScenarioError("the scenario has no [uncertainty] table to sample");
  if (index < 0) throw ScenarioError("uncertainty sample " + std::to_string(index) + ": must not be negative");
  const std::int64_t stream_seed = seed.value_or(s.uncertainty->seed);
  if (stream_seed < 0)
    throw ScenarioError("uncertainty.seed = " + std::to_string(stream_seed) + ": must be at least 0");
  s.validate();
  Scenario base = s;
  base.uncertainty.reset();
  base.optimizer.robust.reset();  // robust design samples the table: a sample has none to sample
  base.explicit_positions = true;
  NormalStream normals(sample_key(stream_seed, index));
  std::string why;
  for (int attempt = 0; attempt < kMaxSampleAttempts; ++attempt) {
    Scenario drawn = base;
    draw_dispersions(*s.uncertainty, normals, drawn);
    why = invalid_draw(drawn);
    if (!why.empty()) continue;
    // The fields are drawn after the dispersions: their particles avoid the
    // dispersed launch positions, so the draw needs no check of its own.
    for (std::size_t f = 0; f < drawn.obstacle_fields.size(); ++f)
      drawn.obstacle_fields[f].seed = sample_field_seed(stream_seed, index, f);
    try {
      return drawn.expanded();
    } catch (const ScenarioError& e) {
      throw ScenarioError(sample_name(index, stream_seed) + ": " + e.what());
    }
  }
  throw ScenarioError(sample_name(index, stream_seed) + ": no valid draw in " + std::to_string(kMaxSampleAttempts) +
                      " attempts (the last: " + why + ")");
}

std::int64_t sample_field_seed(std::int64_t seed, std::int64_t index, std::size_t field) {
  const std::uint64_t mixed = splitmix64(sample_key(seed, index) + 1 + static_cast<std::uint64_t>(field));
  return static_cast<std::int64_t>(mixed & 0x7fffffffffffffffULL);
}

std::int64_t validation_seed(std::int64_t seed) {
  const std::uint64_t mixed = splitmix64(static_cast<std::uint64_t>(seed) ^ 0x76616c6964617465ULL);
  return static_cast<std::int64_t>(mixed & 0x7fffffffffffffffULL);
}

}  // namespace swarmc
