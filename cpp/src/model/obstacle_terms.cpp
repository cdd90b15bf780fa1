// The field kernel's indexed obstacle terms (FieldKernel, model.hpp): for each
// craft only the obstacles its ObstacleIndex lists, each within its cutoff.
// Compiled with the kernel's flags (CMakeLists.txt, swarmc_field_kernel).
//
// Each rebuild of the index copies its entries' obstacle data (position,
// velocity, constants) into arrays by entry, so that the sweeps run
// vectorised over each craft's entries (contiguous in the index) as the
// all-obstacles sweep runs over craft, and sum them in a fixed order. Each
// craft's entries are ordered by how far they were outside their cutoffs, so
// that a sweep stops where no entry can have come within reach since; the
// velocity() sweep sums each craft's Jacobian block, from which the
// derivatives and the Jacobian follow without a pass over the entries.
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "simd.hpp"
#include "swarmc/model/model.hpp"

namespace swarmc {
namespace {

// The entry arrays: position, velocity (p(t) = p + w t), cutoff, C / L, 1 / L,
// and the margin (distance - cutoff) where the craft's entries were gathered.
enum EntryArray { kPx, kPy, kPz, kWx, kWy, kWz, kCutoff, kStrength, kInverseLength, kMargin, kEntryArrays };

// Each craft's sums kept by a velocity() sweep: its terms' Jacobian block
// (symmetric: six entries), then that block applied to the obstacles'
// velocities (moving obstacles only).
enum CraftSum { kJxx, kJyy, kJzz, kJxy, kJxz, kJyz, kJWx, kJWy, kJWz, kCraftSums };
constexpr std::size_t kJacobianSums = kJWx;

// Distance added to the bound on how far an entry came since its margin was
// measured: covers the rounding of the distances compared.
constexpr double kMarginSlack = 1e-9;
constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Entries per vectorised block: a block's scratch (up to 14 arrays) stays in L1.
constexpr std::size_t kEntryBlock = 128;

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
  near_jacobian_.assign(kCraftSums * n_, 0.0);
  obstacle_index_.emplace(std::move(positions), std::move(velocities), cutoffs);
}

void FieldKernel::gather_entries(double t, const double* x) {
  const ObstacleIndex& index = *obstacle_index_;
  const std::size_t count = index.size();
  const std::size_t previous_stride = entry_stride_;
  std::swap(entries_, previous_entries_);
  entry_stride_ = round_up8(count);
  entries_.resize(kEntryArrays * entry_stride_);
  gathered_x_.resize(3 * n_);
  gathered_t_.resize(n_);
  listed_speed_.resize(n_);
  double* a[kEntryArrays];
  for (std::size_t k = 0; k < kEntryArrays; ++k) a[k] = entries_.data() + k * entry_stride_;
  const std::vector<std::uint32_t>& obstacle = index.obstacle();
  const std::vector<std::size_t>& begin = index.begin();
  std::vector<std::pair<double, std::uint32_t>> by_margin;  // (distance - cutoff, obstacle), ties by obstacle
  for (std::size_t i = 0; i < n_; ++i) {
    const auto first = obstacle.begin() + static_cast<std::ptrdiff_t>(begin[i]);
    const auto last = obstacle.begin() + static_cast<std::ptrdiff_t>(begin[i + 1]);
    // A craft whose list is unchanged keeps its entries (their order, margins
    // and where they were measured): the sums do not depend on when the index
    // was rebuilt for the other craft.
    if (!gathered_begin_.empty() &&
        std::equal(first, last, gathered_obstacle_.begin() + static_cast<std::ptrdiff_t>(gathered_begin_[i]),
                   gathered_obstacle_.begin() + static_cast<std::ptrdiff_t>(gathered_begin_[i + 1]))) {
      for (std::size_t k = 0; k < kEntryArrays; ++k)
        std::copy_n(previous_entries_.data() + k * previous_stride + gathered_begin_[i], begin[i + 1] - begin[i],
                    a[k] + begin[i]);
      continue;
    }
    const Vec3 xi(x[3 * i], x[3 * i + 1], x[3 * i + 2]);
    by_margin.clear();
    for (auto m = first; m != last; ++m)
      by_margin.emplace_back((xi - field_.obstacles[*m].position_at(t)).norm() - obstacle_cutoffs_[*m], *m);
    std::sort(by_margin.begin(), by_margin.end());
    listed_speed_[i] = 0.0;
    for (std::size_t k = 0; k < by_margin.size(); ++k) {
      const std::size_t e = begin[i] + k;
      const Obstacle& o = field_.obstacles[by_margin[k].second];
      for (int c = 0; c < 3; ++c) {
        a[kPx + c][e] = o.position[c];
        a[kWx + c][e] = o.velocity[c];
      }
      a[kCutoff][e] = obstacle_cutoffs_[by_margin[k].second];
      a[kStrength][e] = o.C / o.L;
      a[kInverseLength][e] = 1.0 / o.L;
      a[kMargin][e] = by_margin[k].first;
      listed_speed_[i] = std::max(listed_speed_[i], o.velocity.norm());
    }
    std::copy_n(x + 3 * i, 3, gathered_x_.begin() + static_cast<std::ptrdiff_t>(3 * i));
    gathered_t_[i] = t;
  }
  gathered_obstacle_ = obstacle;
  gathered_begin_ = begin;
}

std::size_t FieldKernel::live_entries_end(std::size_t i, const double* xi, double t) const {
  const std::size_t first = obstacle_index_->begin()[i], last = obstacle_index_->begin()[i + 1];
  const double* g = gathered_x_.data() + 3 * i;
  const double moved = std::sqrt((xi[0] - g[0]) * (xi[0] - g[0]) + (xi[1] - g[1]) * (xi[1] - g[1]) +
                                 (xi[2] - g[2]) * (xi[2] - g[2]));
  const double reach = moved + listed_speed_[i] * std::fabs(t - gathered_t_[i]) + kMarginSlack;
  if (!(reach < kInfinity)) return last;  // a non-finite state: every entry (CVODES rejects the result)
  const double* margin = entries_.data() + kMargin * entry_stride_;
  return static_cast<std::size_t>(std::lower_bound(margin + first, margin + last, reach) - margin);
}

template <bool Keep>
void FieldKernel::indexed_obstacles(double t, const double* x) {
  ObstacleIndex& index = *obstacle_index_;
  if (index.update(t, x, n_, 0.0, obstacle_skin_)) gather_entries(t, x);
  if (obstacles_move_)
    indexed_obstacle_sweep<Keep, true>(t);
  else
    indexed_obstacle_sweep<Keep, false>(t);
}

// Craft by craft, each craft's entries in blocks: a craft's position is the
// same for the whole block, and its terms are summed where they are computed.
// With Keep the sweep also sums each craft's Jacobian block (and, for moving
// obstacles, that block applied to the obstacles' velocities): the obstacle
// terms of craft i depend on x_i alone, so their derivative along any
// direction is that one 3x3 block times it, and no per-entry data is kept.
template <bool Keep, bool Moving>
void FieldKernel::indexed_obstacle_sweep(double t) {
  constexpr std::size_t kSums = 3 + (Keep ? (Moving ? std::size_t(kCraftSums) : kJacobianSums) : 0);
  const std::size_t* begin = obstacle_index_->begin().data();
  const double* E = entries_.data();
  const std::size_t es = entry_stride_;
  simd::for_blocks(parallel_, n_, kBlock, [&](std::size_t lo, std::size_t hi) {
    for (std::size_t i = lo; i < hi; ++i) {
      const double xi[3] = {xs_[i], xs_[stride_ + i], xs_[2 * stride_ + i]};
      const std::size_t end = live_entries_end(i, xi, t);
      double sum[kSums] = {};
      for (std::size_t e0 = begin[i]; e0 < end; e0 += kEntryBlock) {
        const std::size_t len = std::min(kEntryBlock, end - e0);
        alignas(64) double d[kEntryBlock], e[kEntryBlock], term[kSums][kEntryBlock];
#pragma omp simd
        for (std::size_t k = 0; k < len; ++k) {
          const std::size_t entry = e0 + k;
          for (std::size_t a = 0; a < 3; ++a) {
            const double p = E[(kPx + a) * es + entry];
            term[a][k] = xi[a] - (Moving ? p + E[(kWx + a) * es + entry] * t : p);  // the separation, for now
          }
          d[k] = std::sqrt(term[0][k] * term[0][k] + term[1][k] * term[1][k] + term[2][k] * term[2][k]);
          e[k] = -d[k] * E[kInverseLength * es + entry];
        }
        simd::scaled_exp(e, len, 1.0);
#pragma omp simd
        for (std::size_t k = 0; k < len; ++k) {
          const std::size_t entry = e0 + k;
          const bool counted = d[k] < E[kCutoff * es + entry] && d[k] > 0.0;
          const double inv = counted ? 1.0 / d[k] : 0.0;
          const double phi = E[kStrength * es + entry] * e[k];
          const double phi_r = phi * inv;
          if constexpr (Keep) {
            // The term's Jacobian: phi_r I + c u u^T, u = w / |w|, c = phi' - phi_r.
            const double u[3] = {term[0][k] * inv, term[1][k] * inv, term[2][k] * inv};
            const double c = counted ? -phi * E[kInverseLength * es + entry] - phi_r : 0.0;
            term[3 + kJxx][k] = phi_r + c * u[0] * u[0];
            term[3 + kJyy][k] = phi_r + c * u[1] * u[1];
            term[3 + kJzz][k] = phi_r + c * u[2] * u[2];
            term[3 + kJxy][k] = c * u[0] * u[1];
            term[3 + kJxz][k] = c * u[0] * u[2];
            term[3 + kJyz][k] = c * u[1] * u[2];
            if constexpr (Moving) {
              const double wv[3] = {E[kWx * es + entry], E[kWy * es + entry], E[kWz * es + entry]};
              const double cuw = c * (u[0] * wv[0] + u[1] * wv[1] + u[2] * wv[2]);
              for (std::size_t a = 0; a < 3; ++a) term[3 + kJWx + a][k] = phi_r * wv[a] + cuw * u[a];
            }
          }
          for (std::size_t a = 0; a < 3; ++a) term[a][k] *= phi_r;  // the term, in place of the separation
        }
        for (std::size_t s = 0; s < kSums; ++s) sum[s] += block_sum(term[s], len);
      }
      for (std::size_t a = 0; a < 3; ++a) out_[a * stride_ + i] += sum[a];
      if constexpr (Keep) std::copy(sum + 3, sum + kSums, near_jacobian_.begin() + kCraftSums * i);
    }
  });
}

template void FieldKernel::indexed_obstacles<true>(double, const double*);
template void FieldKernel::indexed_obstacles<false>(double, const double*);

void FieldKernel::indexed_obstacle_derivative(const double* ds, double dt, double* out, std::size_t lo,
                                              std::size_t hi) const {
  for (std::size_t i = lo; i < hi; ++i) {
    const double* J = near_jacobian_.data() + kCraftSums * i;
    const double d[3] = {ds[i], ds[stride_ + i], ds[2 * stride_ + i]};
    // Moving obstacles: the explicit time dependence is -J w, summed in the sweep.
    const double jw[3] = {obstacles_move_ ? J[kJWx] * dt : 0.0, obstacles_move_ ? J[kJWy] * dt : 0.0,
                          obstacles_move_ ? J[kJWz] * dt : 0.0};
    out[i] += J[kJxx] * d[0] + J[kJxy] * d[1] + J[kJxz] * d[2] - jw[0];
    out[stride_ + i] += J[kJxy] * d[0] + J[kJyy] * d[1] + J[kJyz] * d[2] - jw[1];
    out[2 * stride_ + i] += J[kJxz] * d[0] + J[kJyz] * d[1] + J[kJzz] * d[2] - jw[2];
  }
}

double FieldKernel::indexed_obstacle_entry(std::size_t i, int a, int b) const {
  constexpr int kSymmetric[3][3] = {{kJxx, kJxy, kJxz}, {kJxy, kJyy, kJyz}, {kJxz, kJyz, kJzz}};
  return near_jacobian_[kCraftSums * i + static_cast<std::size_t>(kSymmetric[a][b])];
}

void FieldKernel::add_indexed_obstacle_jacobian(double* J, std::size_t ld) const {
  for (std::size_t i = 0; i < n_; ++i)
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        J[(3 * i + static_cast<std::size_t>(b)) * ld + 3 * i + static_cast<std::size_t>(a)] += indexed_obstacle_entry(i, a, b);
}

}  // namespace swarmc
