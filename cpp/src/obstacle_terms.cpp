// The field kernel's indexed obstacle terms (FieldKernel, model.hpp): for each
// craft only the obstacles its ObstacleIndex lists, each within its cutoff.
// Compiled with the kernel's flags (CMakeLists.txt, swarmc_field_kernel).
#include <algorithm>
#include <cmath>

#include "simd.hpp"
#include "swarmc/model.hpp"

namespace swarmc {

void FieldKernel::set_up_obstacles(const std::vector<double>& cutoffs) {
  const std::vector<Obstacle>& obstacles = field_.obstacles;
  if (cutoffs.empty()) {
    obstacle_.resize(stride_ * obstacles.size());  // every craft x obstacle
    return;
  }
  std::vector<Vec3> positions, velocities;
  for (std::size_t m = 0; m < obstacles.size(); ++m) {
    const Obstacle& o = obstacles[m];
    positions.push_back(o.position);
    velocities.push_back(o.velocity);
    obstacle_constants_.insert(obstacle_constants_.end(), {cutoffs[m], o.C / o.L, 1.0 / o.L});
    obstacle_skin_ = std::max(obstacle_skin_, kSkin * cutoffs[m]);
  }
  obstacle_index_.emplace(std::move(positions), std::move(velocities), cutoffs);
}

template <bool Keep>
void FieldKernel::indexed_obstacles(double t, const double* x) {
  ObstacleIndex& index = *obstacle_index_;
  index.update(t, x, n_, 0.0, obstacle_skin_);
  if (Keep && near_obstacle_.stride < index.size()) near_obstacle_.resize(index.size());
  const std::size_t* begin = index.begin().data();
  const std::uint32_t* craft = index.craft().data();
  const std::uint32_t* obstacle = index.obstacle().data();
  const std::vector<Obstacle>& obstacles = field_.obstacles;
  const double* X = xs_.data();
  const double* Y = X + stride_;
  const double* Z = Y + stride_;
  double* V[3] = {out_.data(), out_.data() + stride_, out_.data() + 2 * stride_};
  // By blocks of craft (each craft's terms in obstacle order: thread-independent sums).
  simd::for_blocks(parallel_, n_, kBlock, [&](std::size_t lo, std::size_t hi) {
    for (std::size_t e0 = begin[lo]; e0 < begin[hi]; e0 += kBlock) {
      const std::size_t len = std::min(kBlock, begin[hi] - e0);
      alignas(64) double w0[kBlock], w1[kBlock], w2[kBlock], d[kBlock], e[kBlock];
      for (std::size_t k = 0; k < len; ++k) {
        const std::size_t i = craft[e0 + k], m = obstacle[e0 + k];
        const Obstacle& o = obstacles[m];
        w0[k] = X[i] - (o.position[0] + o.velocity[0] * t);
        w1[k] = Y[i] - (o.position[1] + o.velocity[1] * t);
        w2[k] = Z[i] - (o.position[2] + o.velocity[2] * t);
        d[k] = std::sqrt(w0[k] * w0[k] + w1[k] * w1[k] + w2[k] * w2[k]);
        e[k] = -d[k] * obstacle_constants_[3 * m + 2];
      }
      simd::scaled_exp(e, len, 1.0);
      for (std::size_t k = 0; k < len; ++k) {
        const std::size_t entry = e0 + k, i = craft[entry];
        const double* c = &obstacle_constants_[3 * obstacle[entry]];  // cutoff, C / L, 1 / L
        const bool counted = d[k] < c[0] && d[k] > 0.0;
        const double inv = counted ? 1.0 / d[k] : 0.0;
        const double phi = c[1] * e[k];
        const double f = phi * inv;
        V[0][i] += f * w0[k];
        V[1][i] += f * w1[k];
        V[2][i] += f * w2[k];
        if constexpr (Keep) {
          near_obstacle_.u(0)[entry] = w0[k] * inv;
          near_obstacle_.u(1)[entry] = w1[k] * inv;
          near_obstacle_.u(2)[entry] = w2[k] * inv;
          near_obstacle_.dphi()[entry] = counted ? -phi * c[2] : 0.0;
          near_obstacle_.phi_r()[entry] = f;
        }
      }
    }
  });
}

template void FieldKernel::indexed_obstacles<true>(double, const double*);
template void FieldKernel::indexed_obstacles<false>(double, const double*);

void FieldKernel::indexed_obstacle_derivative(const double* ds, double dt, double* out, std::size_t lo,
                                              std::size_t hi) const {
  const ObstacleIndex& index = *obstacle_index_;
  const std::vector<Obstacle>& obstacles = field_.obstacles;
  for (std::size_t entry = index.begin()[lo]; entry < index.begin()[hi]; ++entry) {
    const std::size_t i = index.craft()[entry];
    const Vec3& wo = obstacles[index.obstacle()[entry]].velocity;
    const double d[3] = {ds[i] - wo[0] * dt, ds[stride_ + i] - wo[1] * dt, ds[2 * stride_ + i] - wo[2] * dt};
    const double u[3] = {near_obstacle_.u(0)[entry], near_obstacle_.u(1)[entry], near_obstacle_.u(2)[entry]};
    const double phi_r = near_obstacle_.phi_r()[entry];
    const double ud = (u[0] * d[0] + u[1] * d[1] + u[2] * d[2]) * (near_obstacle_.dphi()[entry] - phi_r);
    for (std::size_t a = 0; a < 3; ++a) out[a * stride_ + i] += phi_r * d[a] + ud * u[a];
  }
}

}  // namespace swarmc
