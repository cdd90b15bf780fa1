// The closest approaches of a run, located between output samples.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "swarmc/model/neighbors.hpp"
#include "swarmc/model/obstacle_index.hpp"
#include "swarmc/simulate/observables.hpp"
#include "swarmc/scenario/scenario.hpp"

namespace swarmc {

class StepPolynomial;

// Tracks the closest approaches step by step. A minimum of |w(t)| inside a
// step shows as a sign change of w.w' from - to +; it is then located by
// regula falsi on CVODES's interpolating polynomial of that step. Only pairs
// that can beat the best so far are looked at: within a step of length h the
// distance of a pair falls at most h times its relative speed, itself bounded
// by twice the larger speed at the step's two ends (with a factor 2 of safety),
// so a neighbour list (rebuilt only when the craft have moved) gives the
// candidates in O(N) a step. With index_obstacles the same bound selects the
// craft-obstacle candidates from an ObstacleIndex (every obstacle whose
// clearance can fall below the best within the step), instead of visiting all.
class ApproachTracker {
 public:
  ApproachTracker(const Scenario& s, std::size_t n, bool index_obstacles = false);

  Approach separation, clearance;

  // Positions x and velocities v at time t, the end of the step that began at
  // t_begin (the first call: t = t_begin, the launch or a restart after a
  // loss); poly is the step's interpolant.
  void observe(double t_begin, double t, const double* x, const double* v, StepPolynomial* poly);

 private:
  void observe_pairs(double t_begin, double t, const double* x, const double* v, double speed, StepPolynomial* poly);
  void observe_obstacles(double t_begin, double t, const double* x, const double* v, double speed, bool first,
                         StepPolynomial* poly);
  // The same through the index; it reads the previous step's end (x_prev_, v_prev_ at t_prev_).
  void observe_indexed_obstacles(double t_begin, double t, const double* x, const double* v, double speed, bool first,
                                 StepPolynomial* poly);
  // Locates a closest approach of craft i to obstacle m inside [t_begin, t] on the step's polynomial.
  void refine_obstacle(double t_begin, double t, std::size_t i, std::size_t m, StepPolynomial* poly);
  // The closest pair at the first observation (time t): pairs within a radius that grows until one is found.
  void initial_separation(double t, const double* x);
  double obstacle_clearance(const double* x, std::size_t i, std::size_t m, double t) const;
  // Records the clearance of craft i of x and v (recorded as craft `who`) from
  // obstacle m, at p at time t, and returns x_im . (v_i - w_m).
  double obstacle_rate(const double* x, const double* v, std::size_t i, std::size_t m, const Vec3& p, double t,
                       std::size_t who);

  std::size_t n_;
  const std::vector<Obstacle>& obstacles_;
  double rho_;
  CellList cells_;      // the launch's closest pair
  NeighborList near_;   // candidate pairs step by step
  std::vector<double> x_prev_, v_prev_;  // the state at the end of the previous step
  double speed_prev_ = 0.0;
  std::vector<double> obstacle_rate_;     // all obstacles: each craft-obstacle rate at the previous step
  std::optional<ObstacleIndex> obstacle_index_;  // or the candidates through the index
  double obstacle_speed_ = 0.0;           // the fastest obstacle's speed
  double t_prev_ = 0.0;                   // the previous step's end
};

}  // namespace swarmc
