// Neighbour search for the inter-craft terms: a cell list (uniform grid with
// cells the size of the search radius, hashed by sorting, so a swarm spread
// over any extent costs O(N log N)). Used by the field kernel (pairs within
// the repulsion cutoff) and by the closest-approach tracker.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace swarmc {

// Groups items by cell: order becomes 0..count-1 sorted by key (ties by
// index), cell_key the distinct keys in increasing order, and cell c's items
// order[cell_begin[c] .. cell_begin[c + 1]) (cell_begin ends with count).
inline void group_by_cell(const std::vector<std::uint64_t>& key, std::vector<std::uint32_t>& order,
                          std::vector<std::uint64_t>& cell_key, std::vector<std::size_t>& cell_begin) {
  const std::size_t count = key.size();
  order.resize(count);
  for (std::size_t k = 0; k < count; ++k) order[k] = static_cast<std::uint32_t>(k);
  std::sort(order.begin(), order.end(),
            [&](std::uint32_t a, std::uint32_t b) { return key[a] != key[b] ? key[a] < key[b] : a < b; });
  cell_key.clear();
  cell_begin.clear();
  for (std::size_t p = 0; p < count; ++p) {
    const std::uint64_t k = key[order[p]];
    if (cell_key.empty() || cell_key.back() != k) {
      cell_key.push_back(k);
      cell_begin.push_back(p);
    }
  }
  cell_begin.push_back(count);
}

class CellList {
 public:
  // Calls f(i, j, d) for every pair i < j with |x_i - x_j| = d < radius, in
  // a deterministic order (by cell, then by craft). x holds n craft, 3n doubles.
  template <class F>
  void for_pairs_within(const double* x, std::size_t n, double radius, F&& f) {
    if (n < 2 || !(radius > 0.0)) return;
    const double r2 = radius * radius;
    if (n <= kBruteForce) {  // a few craft: the plain double loop is cheaper than sorting
      for (std::uint32_t i = 0; i < n; ++i)
        for (std::uint32_t j = i + 1; j < n; ++j) {
          const double w0 = x[3 * i] - x[3 * j], w1 = x[3 * i + 1] - x[3 * j + 1], w2 = x[3 * i + 2] - x[3 * j + 2];
          const double d2 = w0 * w0 + w1 * w1 + w2 * w2;
          if (d2 < r2) f(i, j, std::sqrt(d2));
        }
      return;
    }
    build(x, n, radius);
    for (std::size_t a = 0; a < cell_key_.size(); ++a) {
      const std::uint64_t ka = cell_key_[a];
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const std::uint64_t kb = shifted(ka, dx, dy, dz);
            if (kb < ka) continue;  // each unordered pair of cells once
            const auto it = std::lower_bound(cell_key_.begin(), cell_key_.end(), kb);
            if (it == cell_key_.end() || *it != kb) continue;
            const std::size_t b = static_cast<std::size_t>(it - cell_key_.begin());
            for (std::size_t p = cell_begin_[a]; p < cell_begin_[a + 1]; ++p) {
              const std::uint32_t i = order_[p];
              const double* xi = x + 3 * i;
              for (std::size_t q = (a == b ? p + 1 : cell_begin_[b]); q < cell_begin_[b + 1]; ++q) {
                const std::uint32_t j = order_[q];
                const double* xj = x + 3 * j;
                const double w0 = xi[0] - xj[0], w1 = xi[1] - xj[1], w2 = xi[2] - xj[2];
                const double d2 = w0 * w0 + w1 * w1 + w2 * w2;
                if (d2 < r2) f(std::min(i, j), std::max(i, j), std::sqrt(d2));
              }
            }
          }
    }
  }

 private:
  static constexpr std::size_t kBruteForce = 48;
  static constexpr int kBits = 21;
  static constexpr std::int64_t kOffset = std::int64_t(1) << (kBits - 1);

  static std::uint64_t pack(std::int64_t cx, std::int64_t cy, std::int64_t cz) {
    auto part = [](std::int64_t c) {
      return static_cast<std::uint64_t>(std::clamp<std::int64_t>(c + kOffset, 1, (kOffset << 1) - 2));
    };
    return (part(cz) << (2 * kBits)) | (part(cy) << kBits) | part(cx);
  }
  // The key of the cell (dx, dy, dz) away (components never wrap: they are kept off the edges).
  static std::uint64_t shifted(std::uint64_t key, int dx, int dy, int dz) {
    const std::uint64_t mask = (std::uint64_t(1) << kBits) - 1;
    const auto cx = static_cast<std::int64_t>(key & mask) + dx;
    const auto cy = static_cast<std::int64_t>((key >> kBits) & mask) + dy;
    const auto cz = static_cast<std::int64_t>(key >> (2 * kBits)) + dz;
    return (static_cast<std::uint64_t>(cz) << (2 * kBits)) | (static_cast<std::uint64_t>(cy) << kBits) |
           static_cast<std::uint64_t>(cx);
  }

  void build(const double* x, std::size_t n, double radius) {
    const double inv = 1.0 / radius;
    key_.resize(n);
    auto cell = [&](double c) {
      const double f = std::floor(c * inv);
      if (std::isnan(f)) return std::int64_t(0);  // a non-finite state: CVODES rejects it after the call
      return static_cast<std::int64_t>(std::clamp(f, -double(kOffset), double(kOffset)));
    };
    for (std::size_t i = 0; i < n; ++i) key_[i] = pack(cell(x[3 * i]), cell(x[3 * i + 1]), cell(x[3 * i + 2]));
    group_by_cell(key_, order_, cell_key_, cell_begin_);
  }

  std::vector<std::uint64_t> key_, cell_key_;
  std::vector<std::uint32_t> order_;
  std::vector<std::size_t> cell_begin_;
};

// A neighbour (Verlet) list over a CellList: the pairs within radius + skin,
// rebuilt only when a query could miss a pair. Between rebuilds a pair's
// distance changes by at most |dx_i - c| + |dx_j - c| for any common shift c
// (the mean displacement, so the swarm's drift does not count), so the list
// holds every pair within r as long as r + 2 max |dx_i - c| < radius + skin.
class NeighborList {
 public:
  // Makes the list cover every pair within `radius` at x; `skin` is the extra
  // reach a rebuild adds. Returns true if it rebuilt.
  bool update(const double* x, std::size_t n, double radius, double skin) {
    if (!listed_.empty() && radius + 2.0 * drift(x, n) < reach_) return false;
    listed_.assign(x, x + 3 * n);
    reach_ = radius + skin;
    i_.clear();
    j_.clear();
    cells_.for_pairs_within(x, n, reach_, [&](std::uint32_t i, std::uint32_t j, double) {
      i_.push_back(i);
      j_.push_back(j);
    });
    return true;
  }
  std::size_t size() const { return i_.size(); }
  const std::vector<std::uint32_t>& first() const { return i_; }
  const std::vector<std::uint32_t>& second() const { return j_; }

 private:
  // max_i |x_i - listed_i - c| with c the mean displacement (NaN for a non-finite x).
  double drift(const double* x, std::size_t n) const {
    double c[3] = {0, 0, 0};
    for (std::size_t i = 0; i < n; ++i)
      for (int a = 0; a < 3; ++a) c[a] += x[3 * i + a] - listed_[3 * i + a];
    for (double& ca : c) ca /= static_cast<double>(n);
    double worst = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      double d2 = 0.0;
      for (int a = 0; a < 3; ++a) {
        const double d = x[3 * i + a] - listed_[3 * i + a] - c[a];
        d2 += d * d;
      }
      if (!(d2 <= worst)) worst = d2;  // NaN propagates
    }
    return std::sqrt(worst);
  }

  CellList cells_;
  std::vector<double> listed_;  // positions at the last rebuild
  double reach_ = 0.0;
  std::vector<std::uint32_t> i_, j_;
};

}  // namespace swarmc
