// The field kernel's indexed obstacle terms (FieldKernel, model.hpp): for each
// craft only the obstacles its ObstacleIndex lists, each within its cutoff.
// Compiled with the kernel's flags (CMakeLists.txt, swarmc_field_kernel).
//
// Each rebuild of the index copies its entries' obstacle data (position,
// velocity, constants) into arrays by entry, so that the sweeps run
// vectorised over each craft's entries (contiguous in the index) as the
// all-obstacles sweep runs over craft, and sum them in a fixed order.
#include <algorithm>
#include <cmath>

#include "simd.hpp"
#include "swarmc/model.hpp"

namespace swarmc {
namespace {

// The entry arrays: position, velocity (p(t) = p + w t), cutoff, C / L, 1 / L.
enum EntryArray { kPx, kPy, kPz, kWx, kWy, kWz, kCutoff, kStrength, kInverseLength, kEntryArrays };

// The sum of a[0 .. len), in a fixed order (eight running sums, then the
// tail): the same bits however the craft are spread over threads.
double block_sum(const double* a, std::size_t len) {
  using Lanes = Eigen::Array<double, 8, 1>;
  Lanes lanes = Lanes::Zero();
  std::size_t k = 0;
  for (; k + 8 <= len; k += 8) lanes += Eigen::Map<const Lanes>(a + k);
  double tail = 0.0;
  for (; k < len; ++k) tail += a[k];
  return lanes.sum() + tail;
}

}  // namespace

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
    obstacle_skin_ = std::max(obstacle_skin_, kSkin * cutoffs[m]);
    obstacles_move_ = obstacles_move_ || o.velocity != Vec3::Zero();
  }
  obstacle_cutoffs_ = cutoffs;
  obstacle_index_.emplace(std::move(positions), std::move(velocities), cutoffs);
}

void FieldKernel::gather_entries() {
  const ObstacleIndex& index = *obstacle_index_;
  const std::size_t count = index.size();
  entry_stride_ = round_up8(count);
  entries_.resize(kEntryArrays * entry_stride_);
  near_obstacle_.resize(count);
  double* a[kEntryArrays];
  for (std::size_t k = 0; k < kEntryArrays; ++k) a[k] = entries_.data() + k * entry_stride_;
  const std::uint32_t* obstacle = index.obstacle().data();
  for (std::size_t e = 0; e < count; ++e) {
    const Obstacle& o = field_.obstacles[obstacle[e]];
    for (int c = 0; c < 3; ++c) {
      a[kPx + c][e] = o.position[c];
      a[kWx + c][e] = o.velocity[c];
    }
    a[kCutoff][e] = obstacle_cutoffs_[obstacle[e]];
    a[kStrength][e] = o.C / o.L;
    a[kInverseLength][e] = 1.0 / o.L;
  }
}

template <bool Keep>
void FieldKernel::indexed_obstacles(double t, const double* x) {
  ObstacleIndex& index = *obstacle_index_;
  if (index.update(t, x, n_, 0.0, obstacle_skin_)) gather_entries();
  if (obstacles_move_)
    indexed_obstacle_sweep<Keep, true>(t);
  else
    indexed_obstacle_sweep<Keep, false>(t);
}

// Craft by craft, each craft's entries in blocks: a craft's position is the
// same for the whole block, and its terms are summed where they are computed.
template <bool Keep, bool Moving>
void FieldKernel::indexed_obstacle_sweep(double t) {
  const std::size_t* begin = obstacle_index_->begin().data();
  const double* E = entries_.data();
  const std::size_t es = entry_stride_;
  simd::for_blocks(parallel_, n_, kBlock, [&](std::size_t lo, std::size_t hi) {
    for (std::size_t i = lo; i < hi; ++i) {
      const double xi[3] = {xs_[i], xs_[stride_ + i], xs_[2 * stride_ + i]};
      double v[3] = {0.0, 0.0, 0.0};
      for (std::size_t e0 = begin[i]; e0 < begin[i + 1]; e0 += kBlock) {
        const std::size_t len = std::min(kBlock, begin[i + 1] - e0);
        alignas(64) double w0[kBlock], w1[kBlock], w2[kBlock], d[kBlock], e[kBlock];
#pragma omp simd
        for (std::size_t k = 0; k < len; ++k) {
          const std::size_t entry = e0 + k;
          w0[k] = xi[0] - (Moving ? E[kPx * es + entry] + E[kWx * es + entry] * t : E[kPx * es + entry]);
          w1[k] = xi[1] - (Moving ? E[kPy * es + entry] + E[kWy * es + entry] * t : E[kPy * es + entry]);
          w2[k] = xi[2] - (Moving ? E[kPz * es + entry] + E[kWz * es + entry] * t : E[kPz * es + entry]);
          d[k] = std::sqrt(w0[k] * w0[k] + w1[k] * w1[k] + w2[k] * w2[k]);
          e[k] = -d[k] * E[kInverseLength * es + entry];
        }
        simd::scaled_exp(e, len, 1.0);
#pragma omp simd
        for (std::size_t k = 0; k < len; ++k) {
          const std::size_t entry = e0 + k;
          const bool counted = d[k] < E[kCutoff * es + entry] && d[k] > 0.0;
          const double inv = counted ? 1.0 / d[k] : 0.0;
          const double phi = E[kStrength * es + entry] * e[k];
          const double f = phi * inv;
          if constexpr (Keep) {
            near_obstacle_.u(0)[entry] = w0[k] * inv;
            near_obstacle_.u(1)[entry] = w1[k] * inv;
            near_obstacle_.u(2)[entry] = w2[k] * inv;
            near_obstacle_.dphi()[entry] = counted ? -phi * E[kInverseLength * es + entry] : 0.0;
            near_obstacle_.phi_r()[entry] = f;
          }
          w0[k] *= f;  // the term, in place of the separation
          w1[k] *= f;
          w2[k] *= f;
        }
        v[0] += block_sum(w0, len);
        v[1] += block_sum(w1, len);
        v[2] += block_sum(w2, len);
      }
      for (std::size_t a = 0; a < 3; ++a) out_[a * stride_ + i] += v[a];
    }
  });
}

template void FieldKernel::indexed_obstacles<true>(double, const double*);
template void FieldKernel::indexed_obstacles<false>(double, const double*);

void FieldKernel::indexed_obstacle_derivative(const double* ds, double dt, double* out, std::size_t lo,
                                              std::size_t hi) const {
  const std::size_t* begin = obstacle_index_->begin().data();
  const double* E = entries_.data();
  const std::size_t es = entry_stride_;
  const double* U[3] = {near_obstacle_.u(0), near_obstacle_.u(1), near_obstacle_.u(2)};
  const double* dphi = near_obstacle_.dphi();
  const double* phi_r = near_obstacle_.phi_r();
  const bool moving = obstacles_move_;  // static obstacles: no explicit time dependence (and no reads)
  for (std::size_t i = lo; i < hi; ++i) {
    const double di[3] = {ds[i], ds[stride_ + i], ds[2 * stride_ + i]};
    double o[3] = {0.0, 0.0, 0.0};
    for (std::size_t e0 = begin[i]; e0 < begin[i + 1]; e0 += kBlock) {
      const std::size_t len = std::min(kBlock, begin[i + 1] - e0);
      alignas(64) double g0[kBlock], g1[kBlock], g2[kBlock];
#pragma omp simd
      for (std::size_t k = 0; k < len; ++k) {
        const std::size_t entry = e0 + k;
        const double d[3] = {moving ? di[0] - E[kWx * es + entry] * dt : di[0],
                             moving ? di[1] - E[kWy * es + entry] * dt : di[1],
                             moving ? di[2] - E[kWz * es + entry] * dt : di[2]};
        const double u[3] = {U[0][entry], U[1][entry], U[2][entry]};
        const double ud = (u[0] * d[0] + u[1] * d[1] + u[2] * d[2]) * (dphi[entry] - phi_r[entry]);
        g0[k] = phi_r[entry] * d[0] + ud * u[0];
        g1[k] = phi_r[entry] * d[1] + ud * u[1];
        g2[k] = phi_r[entry] * d[2] + ud * u[2];
      }
      o[0] += block_sum(g0, len);
      o[1] += block_sum(g1, len);
      o[2] += block_sum(g2, len);
    }
    for (std::size_t a = 0; a < 3; ++a) out[a * stride_ + i] += o[a];
  }
}

}  // namespace swarmc
