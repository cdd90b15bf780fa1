#include <cmath>
#include <Eigen/Geometry>

#include "swarmc/scenario/scenario.hpp"

namespace swarmc {

std::vector<Vec3> launch_positions(const Launch& launch, std::size_t n) {
  // Scaled before squaring: a tiny or a huge normal keeps its direction.
  const Vec3 nh = launch.normal.stableNormalized();
  Vec3 e1 = Vec3::UnitZ().cross(nh);
  e1 = e1.norm() > 1e-12 ? Vec3(e1.normalized()) : Vec3(Vec3::UnitX());
  const Vec3 e2 = nh.cross(e1);
  std::vector<Vec3> out(n);
  const double pi = std::acos(-1.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double th = 2.0 * pi * static_cast<double>(i) / static_cast<double>(n);
    out[i] = launch.center + launch.radius * (std::cos(th) * e1 + std::sin(th) * e2);
  }
  return out;
}

}  // namespace swarmc
