// The field kernel's indexed obstacle terms (FieldKernel, model.hpp): for each
// craft only the obstacles its ObstacleIndex lists, each within its cutoff.
// Compiled with the kernel's flags (CMakeLists.txt, swarmc_field_kernel).
//
// Each rebuild of the index copies its entries' obstacle data (position,
// velocity, constants) into arrays by entry, so that the sweeps run
// vectorised over entries as the all-obstacles sweep runs over craft: each
// entry's term goes into its own slot, then each craft sums its own entries.
#include <algorithm>
#include <cmath>

#include "simd.hpp"
#include "swarmc/model.hpp"

namespace swarmc {
namespace {

// The entry arrays: position, velocity (p(t) = p + w t), cutoff, C / L, 1 / L.
enum EntryArray { kPx, kPy, kPz, kWx, kWy, kWz, kCutoff, kStrength, kInverseLength, kEntryArrays };

// out[i] += the sum of terms[begin[i] .. begin[i + 1]) for craft i in [lo, hi),
// in a fixed order (four running sums, then their sum): the same bits however
// the craft are spread over threads.
void add_craft_sums(const double* terms, const std::size_t* begin, std::size_t lo, std::size_t hi, double* out) {
  for (std::size_t i = lo; i < hi; ++i) {
    double s[4] = {0.0, 0.0, 0.0, 0.0};
    std::size_t e = begin[i];
    const std::size_t end = begin[i + 1];
    for (; e + 4 <= end; e += 4)
      for (std::size_t l = 0; l < 4; ++l) s[l] += terms[e + l];
    for (std::size_t l = 0; e < end; ++e, ++l) s[l] += terms[e];
    out[i] += (s[0] + s[1]) + (s[2] + s[3]);
  }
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
  }
  obstacle_cutoffs_ = cutoffs;
  obstacle_index_.emplace(std::move(positions), std::move(velocities), cutoffs);
}

void FieldKernel::gather_entries() {
  const ObstacleIndex& index = *obstacle_index_;
  const std::size_t count = index.size();
  entry_stride_ = round_up8(count);
  entries_.resize(kEntryArrays * entry_stride_);
  entry_terms_.resize(3 * entry_stride_);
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
  const std::size_t* begin = index.begin().data();
  const std::uint32_t* craft = index.craft().data();
  const double* E = entries_.data();
  const std::size_t es = entry_stride_;
  const double* X = xs_.data();
  const double* Y = X + stride_;
  const double* Z = Y + stride_;
  double* F[3] = {entry_terms_.data(), entry_terms_.data() + es, entry_terms_.data() + 2 * es};
  // By blocks of craft: each block's entries in sub-blocks, vectorised, then its craft's sums.
  simd::for_blocks(parallel_, n_, kBlock, [&](std::size_t lo, std::size_t hi) {
    for (std::size_t e0 = begin[lo]; e0 < begin[hi]; e0 += kBlock) {
      const std::size_t len = std::min(kBlock, begin[hi] - e0);
      alignas(64) double w0[kBlock], w1[kBlock], w2[kBlock], d[kBlock], e[kBlock];
#pragma omp simd
      for (std::size_t k = 0; k < len; ++k) {
        const std::size_t entry = e0 + k, i = craft[entry];
        w0[k] = X[i] - (E[kPx * es + entry] + E[kWx * es + entry] * t);
        w1[k] = Y[i] - (E[kPy * es + entry] + E[kWy * es + entry] * t);
        w2[k] = Z[i] - (E[kPz * es + entry] + E[kWz * es + entry] * t);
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
        F[0][entry] = f * w0[k];
        F[1][entry] = f * w1[k];
        F[2][entry] = f * w2[k];
        if constexpr (Keep) {
          near_obstacle_.u(0)[entry] = w0[k] * inv;
          near_obstacle_.u(1)[entry] = w1[k] * inv;
          near_obstacle_.u(2)[entry] = w2[k] * inv;
          near_obstacle_.dphi()[entry] = counted ? -phi * E[kInverseLength * es + entry] : 0.0;
          near_obstacle_.phi_r()[entry] = f;
        }
      }
    }
    for (std::size_t a = 0; a < 3; ++a) add_craft_sums(F[a], begin, lo, hi, out_.data() + a * stride_);
  });
}

template void FieldKernel::indexed_obstacles<true>(double, const double*);
template void FieldKernel::indexed_obstacles<false>(double, const double*);

void FieldKernel::indexed_obstacle_derivative(const double* ds, double dt, double* out, std::size_t lo,
                                              std::size_t hi) const {
  const ObstacleIndex& index = *obstacle_index_;
  const std::size_t* begin = index.begin().data();
  const std::uint32_t* craft = index.craft().data();
  const double* E = entries_.data();
  const std::size_t es = entry_stride_;
  double* G[3] = {entry_terms_.data(), entry_terms_.data() + es, entry_terms_.data() + 2 * es};
  const double* U[3] = {near_obstacle_.u(0), near_obstacle_.u(1), near_obstacle_.u(2)};
  const double* dphi = near_obstacle_.dphi();
  const double* phi_r = near_obstacle_.phi_r();
#pragma omp simd
  for (std::size_t entry = begin[lo]; entry < begin[hi]; ++entry) {
    const std::size_t i = craft[entry];
    const double d[3] = {ds[i] - E[kWx * es + entry] * dt, ds[stride_ + i] - E[kWy * es + entry] * dt,
                         ds[2 * stride_ + i] - E[kWz * es + entry] * dt};
    const double ud = (U[0][entry] * d[0] + U[1][entry] * d[1] + U[2][entry] * d[2]) * (dphi[entry] - phi_r[entry]);
    for (std::size_t a = 0; a < 3; ++a) G[a][entry] = phi_r[entry] * d[a] + ud * U[a][entry];
  }
  for (std::size_t a = 0; a < 3; ++a) add_craft_sums(G[a], begin, lo, hi, out + a * stride_);
}

}  // namespace swarmc
