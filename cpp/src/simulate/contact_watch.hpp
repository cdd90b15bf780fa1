// Contacts under collisions model "lose" (docs/model.md#model-collisions): the root
// functions CVODES watches, the contacts at a root, and the dips inside a
// step that its ends do not show.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "swarmc/model/neighbors.hpp"
#include "swarmc/model/obstacle_index.hpp"
#include "swarmc/simulate/cvodes_system.hpp"
#include "swarmc/simulate/simulation_result.hpp"

namespace swarmc {

class StepPolynomial;

// A craft touching an obstacle or another craft; indices are the watch's own
// (the craft integrated together).
struct Contact {
  std::size_t craft;
  LossCause cause;
  std::size_t other;  // the obstacle, or the other craft
  double gap;         // |x_im| - R_m - rho, or |x_ij| - 2 rho
};

// Two root functions, each the smallest gap of its kind over the candidate
// pairs: craft against craft (|x_ij| - 2 rho) and craft against obstacle
// (|x_im - p_m(t)| - R_m - rho). A minimum of continuous gaps is continuous,
// and a contact starts exactly where it crosses zero. The craft pairs come
// from a neighbour list covering every pair within 2 rho + cap, and the
// function is min(cap, that minimum): pairs outside the list have gaps above
// cap, so leaving them out changes nothing and the function stays continuous.
//
// CVODES sees a sign change only between the ends of a step, so a gap that
// dips below zero and comes back within one step would pass unseen; and when
// the ends do differ in sign, its root search may settle on a later crossing
// than a dip before it. first_dip covers both: as the closest-approach tracker
// does, it finds every pair whose distance has a minimum inside the step (its
// rate x.v turns from - to +), among the pairs close enough for the step's
// length and speeds, locates that minimum on the step's polynomial and, where
// it is a contact, the first crossing before it. (Like the tracker it assumes
// one minimum of a pair's distance per step: a step resolves the motion.)
//
// With index_obstacles the craft-obstacle pairs come from an ObstacleIndex
// (reach R_m + rho, plus the margin each query needs: cap for the root
// function and the contacts, the step's travel for the dips) instead of all
// of them: a pair it does not list has a gap beyond that margin, where it
// changes neither a minimum nor a contact, so the results are the same.
class ContactWatch {
 public:
  static constexpr int kRootFunctions = 2;  // craft-craft, craft-obstacle

  ContactWatch(const Field& field, double craft_radius, std::size_t n, bool index_obstacles = false);

  // The root functions at (t, x): g[0] craft-craft, g[1] craft-obstacle.
  void gaps(double t, const double* x, double* g);

  // Every contact at (t, x): the gaps within the contact slack, and with
  // at_root at least the smallest gap (a root CVODES located lies within its
  // own time tolerance of the contact). Sorted by craft, then gap; a
  // craft-craft contact lists both craft.
  std::vector<Contact> contacts(double t, const double* x, bool at_root);

  // The first contact time inside (t_begin, t] that a gap dipping to zero
  // between the step's ends gives, or t when there is none. x and v are the
  // state at t, poly the step's interpolant; the state at t_begin is the one
  // passed the previous time (or to start()).
  double first_dip(double t_begin, double t, const double* x, const double* v, StepPolynomial& poly);

  // The state at the watch's first time (the launch or a restart).
  void start(const double* x, const double* v);

 private:
  double obstacle_gap(const double* x, std::size_t i, std::size_t m, double t) const;
  double obstacle_rate(const double* x, const double* v, std::size_t i, std::size_t m, double t) const;
  // The first crossing of gap(s) = 0 in [lo, hi] with gap(lo) > 0 > gap at the minimum;
  // rate_gap(s) returns {rate, gap}.
  template <class RateGap>
  double dip_time(double lo, double hi, RateGap&& rate_gap) const;
  // f(i, m) for every craft-obstacle pair whose gap at (t, x) may be below margin
  // (all of them without the index; those it lists with it, by craft).
  template <class F>
  void for_obstacle_candidates(double t, const double* x, double margin, F&& f);

  const std::vector<Obstacle>& obstacles_;
  double contact_;  // 2 rho: the craft-craft contact distance
  double rho_;
  double cap_;      // the craft-craft root function's ceiling
  std::size_t n_;
  NeighborList near_, dip_near_;
  CellList cells_;
  std::vector<double> x_prev_, v_prev_;
  std::optional<ObstacleIndex> obstacle_index_;
  double obstacle_speed_ = 0.0;  // the fastest obstacle's speed
};

// CVODES (set up by set_up_cvodes) watching the watch's root functions:
// system.watch set to it, a contact stops the step at its root.
void watch_contacts(Sundials& sun, OdeSystem& system, ContactWatch& watch);

// The slack within which a gap counts as a contact at a root: relative to
// the contact distance (at least 1 m), far below any position tolerance.
constexpr double kContactSlack = 1e-10;

}  // namespace swarmc
