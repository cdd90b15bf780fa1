// A spatial index of moving obstacles for the craft near them: for each craft
// the obstacles within their reach, found through a uniform grid of the
// obstacles' positions. Like a Verlet list it lists a skin beyond the reach
// and is rebuilt only when a craft, or an obstacle along its own velocity,
// may have moved into reach since the last build.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace swarmc {

class ObstacleIndex {
 public:
  // Obstacle m moves as positions[m] + velocities[m] t; reach[m] is its
  // reach (its cutoff, or its radius plus the craft's).
  ObstacleIndex(std::vector<Eigen::Vector3d> positions, std::vector<Eigen::Vector3d> velocities,
                std::vector<double> reach);

  // Makes the lists hold, for each craft i of x (n craft at time t), every
  // obstacle m with |x_i - p_m(t)| < reach[m] + margin; `skin` is the extra
  // distance a rebuild adds. Returns true if it rebuilt.
  bool update(double t, const double* x, std::size_t n, double margin, double skin);

  // Craft i's obstacles: obstacle()[begin()[i] .. begin()[i + 1]), in increasing order.
  const std::vector<std::size_t>& begin() const { return begin_; }
  const std::vector<std::uint32_t>& obstacle() const { return obstacle_; }
  // The craft of each entry.
  const std::vector<std::uint32_t>& craft() const { return craft_; }
  std::size_t size() const { return obstacle_.size(); }
  long rebuilds() const { return rebuilds_; }

 private:
  void rebuild(double t, const double* x, std::size_t n, double margin, double skin);
  // The grid's cell of a position and its key.
  std::uint64_t key_of(const double* p) const;

  Eigen::Vector3d position_at(std::size_t m, double t) const { return positions_[m] + velocities_[m] * t; }

  std::vector<Eigen::Vector3d> positions_, velocities_;
  std::vector<double> reach_;
  double max_reach_ = 0.0, max_speed_ = 0.0;
  // The last build: when, where the craft were, and what it covers.
  double built_t_ = 0.0, covered_ = -1.0;  // covered_: the margin + skin it lists (< 0: never built)
  std::vector<double> built_x_;
  // The grid: cell size, obstacles sorted by cell key, and each cell's range.
  double cell_ = 1.0, grid_t_ = 0.0;
  bool grid_valid_ = false;
  std::vector<std::uint64_t> cell_key_;
  std::vector<std::size_t> cell_begin_;
  std::vector<std::uint32_t> by_cell_;
  std::vector<std::size_t> begin_;
  std::vector<std::uint32_t> obstacle_, craft_;
  long rebuilds_ = 0;
};

}  // namespace swarmc
