#include "swarmc/model/obstacle_index.hpp"

#include <algorithm>
#include <cmath>

#include "swarmc/model/neighbors.hpp"

namespace swarmc {
namespace {

constexpr int kBits = 21;
constexpr std::int64_t kOffset = std::int64_t(1) << (kBits - 1);

// A cell coordinate kept off the packed range's edges (so that its neighbours do not wrap).
std::int64_t cell_coordinate(double c, double inv_cell) {
  const double f = std::floor(c * inv_cell);
  if (std::isnan(f)) return 0;  // a non-finite state: CVODES rejects it after the call
  return std::clamp<std::int64_t>(static_cast<std::int64_t>(std::clamp(f, -double(kOffset), double(kOffset))),
                                  1 - kOffset, kOffset - 2);
}

std::uint64_t pack(std::int64_t cx, std::int64_t cy, std::int64_t cz) {
  auto part = [](std::int64_t c) { return static_cast<std::uint64_t>(c + kOffset); };
  return (part(cz) << (2 * kBits)) | (part(cy) << kBits) | part(cx);
}

}  // namespace

ObstacleIndex::ObstacleIndex(std::vector<Eigen::Vector3d> positions, std::vector<Eigen::Vector3d> velocities,
                             std::vector<double> reach)
    : positions_(std::move(positions)), velocities_(std::move(velocities)), reach_(std::move(reach)) {
  for (std::size_t m = 0; m < positions_.size(); ++m) {
    max_reach_ = std::max(max_reach_, reach_[m]);
    max_speed_ = std::max(max_speed_, velocities_[m].norm());
  }
}

bool ObstacleIndex::update(double t, const double* x, std::size_t n, double margin, double skin) {
  if (covered_ >= 0.0 && built_x_.size() == 3 * n) {
    double drift2 = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double d[3] = {x[3 * i] - built_x_[3 * i], x[3 * i + 1] - built_x_[3 * i + 1],
                           x[3 * i + 2] - built_x_[3 * i + 2]};
      const double d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
      if (!(d2 <= drift2)) drift2 = d2;  // NaN propagates: it rebuilds
    }
    if (margin + std::sqrt(drift2) + max_speed_ * std::fabs(t - built_t_) <= covered_) return false;
  }
  rebuild(t, x, n, margin, skin);
  return true;
}

std::uint64_t ObstacleIndex::key_of(const double* p) const {
  const double inv = 1.0 / cell_;
  return pack(cell_coordinate(p[0], inv), cell_coordinate(p[1], inv), cell_coordinate(p[2], inv));
}

void ObstacleIndex::rebuild(double t, const double* x, std::size_t n, double margin, double skin) {
  ++rebuilds_;
  const double cover = std::max(margin, 0.0) + skin;
  // Static obstacles keep their grid while its cells are wide enough.
  const bool grid_stale = !grid_valid_ || cell_ < max_reach_ + cover || (max_speed_ > 0.0 && grid_t_ != t);
  const std::size_t count = positions_.size();
  if (grid_stale) {
    cell_ = std::max(max_reach_ + cover, 1e-9);
    grid_t_ = t;
    std::vector<std::uint64_t> key(count);
    for (std::size_t m = 0; m < count; ++m) {
      const Eigen::Vector3d p = position_at(m, t);
      key[m] = key_of(p.data());
    }
    group_by_cell(key, by_cell_, cell_key_, cell_begin_);
    grid_valid_ = true;
  }
  begin_.assign(n + 1, 0);
  obstacle_.clear();
  craft_.clear();
  const double inv = 1.0 / cell_;
  for (std::size_t i = 0; i < n; ++i) {
    const double* xi = x + 3 * i;
    const std::int64_t c[3] = {cell_coordinate(xi[0], inv), cell_coordinate(xi[1], inv), cell_coordinate(xi[2], inv)};
    const std::size_t first = obstacle_.size();
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const std::uint64_t kb = pack(c[0] + dx, c[1] + dy, c[2] + dz);
          const auto it = std::lower_bound(cell_key_.begin(), cell_key_.end(), kb);
          if (it == cell_key_.end() || *it != kb) continue;
          const std::size_t b = static_cast<std::size_t>(it - cell_key_.begin());
          for (std::size_t k = cell_begin_[b]; k < cell_begin_[b + 1]; ++k) {
            const std::uint32_t m = by_cell_[k];
            const Eigen::Vector3d p = position_at(m, grid_t_);
            const double w[3] = {xi[0] - p[0], xi[1] - p[1], xi[2] - p[2]};
            // The grid may be older than t for static obstacles only: p does not depend on it then.
            const double r = reach_[m] + cover;
            if (w[0] * w[0] + w[1] * w[1] + w[2] * w[2] < r * r) obstacle_.push_back(m);
          }
        }
    std::sort(obstacle_.begin() + static_cast<std::ptrdiff_t>(first), obstacle_.end());
    craft_.resize(obstacle_.size(), static_cast<std::uint32_t>(i));
    begin_[i + 1] = obstacle_.size();
  }
  built_t_ = t;
  covered_ = cover;
  built_x_.assign(x, x + 3 * n);
}

}  // namespace swarmc
