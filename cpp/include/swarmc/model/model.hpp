// The velocity field of the swarm (docs/model.md#model-dynamics) and its exact derivatives.
//
// velocity_field<S>() is the model written once, templated on the scalar: on
// double it is the field, on Dual<double> it gives exact directional
// derivatives (the acceleration along the flow, Jacobian-vector products).
// FieldKernel is the hand-derived fast form used by the integrator; the tests
// hold it against the dual-number form.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "swarmc/base/aligned_buffer.hpp"
#include "swarmc/base/dual.hpp"
#include "swarmc/model/neighbors.hpp"
#include "swarmc/model/obstacle_index.hpp"
#include "swarmc/model/parameter_list.hpp"

namespace swarmc {

using Vec3 = Eigen::Vector3d;

// An obstacle moving as p(t) = position + velocity * t.
struct Obstacle {
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  double C = 10.0, L = 2.0;  // repulsion strength and length scale
  double radius = 1.5;       // used only by the clearance observable
  Vec3 position_at(double t) const { return position + velocity * t; }
};

// Everything the velocity field depends on besides the craft positions.
struct Field {
  Potential potential;
  Vec3 center = Vec3::Zero();            // c_0, the virtual leader at t = 0
  Vec3 velocity = Vec3(1.0, 0.0, 0.0);   // u_c, the swarm's travel velocity
  std::vector<Obstacle> obstacles;
  Vec3 center_at(double t) const { return center + velocity * t; }
};

namespace detail {
template <class S>
using V3 = Eigen::Matrix<S, 3, 1>;

template <class S>
V3<S> lift(const Vec3& v) {
  return V3<S>(S(v.x()), S(v.y()), S(v.z()));
}

// phi(|w|) * w/|w| for a radial profile phi; zero where w = 0 (MODEL: unit vector of 0 is 0).
template <class S, class Profile>
V3<S> radial(const V3<S>& w, Profile phi) {
  using std::sqrt;
  const S rho = sqrt(w.dot(w));
  if (primal(rho) == 0.0) return V3<S>::Zero();
  return w * (phi(rho) / rho);
}
}  // namespace detail

// Parameter k of the list (parameter_list.hpp), where the field keeps it.
inline double& parameter_value(Field& f, std::size_t k) {
  const ParameterEntry& e = kParameterList[k];
  return e.member ? f.potential.*e.member : f.velocity[e.velocity_axis];
}
inline double parameter_value(const Field& f, std::size_t k) { return parameter_value(const_cast<Field&>(f), k); }

// The section-5 parameters of a field as scalars S, by slot (param::mu, ...):
// on dual numbers a derivative with respect to any of them rides along,
// which is how sensitivity.hpp differentiates the field by them.
template <class S>
struct FieldParameters {
  std::array<S, kParameterCount> value;
  explicit FieldParameters(const Field& f) {
    for (std::size_t k = 0; k < kParameterCount; ++k) value[k] = S(parameter_value(f, k));
  }
  S& operator[](std::size_t k) { return value[k]; }
  const S& operator[](std::size_t k) const { return value[k]; }
  detail::V3<S> u_c() const { return detail::V3<S>(value[param::u_x], value[param::u_y], value[param::u_z]); }
};

// The terms `terms` of v = dx/dt for n craft at positions x (3n, craft-major)
// and time t, with the parameters p (their other values from field).
template <class S>
void velocity_field(const Field& field, const FieldParameters<S>& p, std::size_t n, const S* x, const S& t, S* v,
                    unsigned terms = kAllTerms) {
  using std::exp;
  using std::sqrt;
  using detail::V3;
  const V3<S> k(p[param::a], p[param::b], p[param::c]);
  const S k_norm2 = p[param::a] * p[param::a] + p[param::b] * p[param::b] + p[param::c] * p[param::c];
  const V3<S> k_hat = primal(k_norm2) > 0.0 ? V3<S>(k / sqrt(k_norm2)) : V3<S>(V3<S>::Zero());
  const V3<S> u_c = p.u_c();
  const V3<S> c = detail::lift<S>(field.center) + u_c * t;
  const S exp_scale = S(2.0) * p[param::mu] * p[param::C_e] / p[param::L_e];
  const S pair_scale = p[param::C_r] / p[param::L_r];

  const auto craft = [&](std::size_t i) { return V3<S>(x[3 * i], x[3 * i + 1], x[3 * i + 2]); };
  for (std::size_t i = 0; i < n; ++i) {
    const V3<S> xi = craft(i);
    V3<S> vi = V3<S>::Zero();
    if (terms & kFormationTerms) {
      const V3<S> y = xi - c;
      vi += u_c;
      vi += detail::radial(y, [&](const S& rho) {
        const S s = rho - p[param::r];
        return exp_scale * s * exp(-s * s / p[param::L_e]);
      });
      const S sigma = k.dot(y);
      vi -= k * (p[param::C_h] * sigma / sqrt(sigma * sigma + S(1.0)));
      const V3<S> yn = y - k_hat * k_hat.dot(y);
      vi -= detail::radial(yn, [&](const S& rho) {
        const S s = rho - p[param::r];
        return p[param::C_h] * s / sqrt(s * s + S(1.0));
      });
    }
    for (std::size_t m = 0; (terms & kObstacleTerms) && m < field.obstacles.size(); ++m) {
      const Obstacle& o = field.obstacles[m];
      const V3<S> xim = xi - (detail::lift<S>(o.position) + detail::lift<S>(o.velocity) * t);
      vi += detail::radial(xim, [&](const S& d) { return S(o.C / o.L) * exp(-d / S(o.L)); });
    }
    for (int a = 0; a < 3; ++a) v[3 * i + a] = vi[a];
  }
  // Each pair once: its term on j is exactly minus its term on i.
  for (std::size_t i = 0; (terms & kPairTerms) && i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const V3<S> term = detail::radial(V3<S>(craft(i) - craft(j)),
                                        [&](const S& d) { return pair_scale * exp(-d / p[param::L_r]); });
      for (int a = 0; a < 3; ++a) {
        v[3 * i + a] += term[a];
        v[3 * j + a] -= term[a];
      }
    }
  }
}

// v = dx/dt for n craft at positions x (3n, craft-major) and time t.
template <class S>
void velocity_field(const Field& field, std::size_t n, const S* x, const S& t, S* v) {
  velocity_field(field, FieldParameters<S>(field), n, x, t, v);
}

// The distance beyond which a term of magnitude (|strength| / length) exp(-d / length)
// is below bound (0 when it is below it everywhere, as for strength 0). The
// sign does not matter: an attracting term (strength < 0) reaches as far.
double exponential_reach(double strength, double length, double bound);

// The distance beyond which one pair's repulsion (or attraction, C_r < 0),
// (C_r / L_r) exp(-d / L_r), is below force_bound in magnitude.
double repulsion_cutoff(const Potential& p, double force_bound);

// From this many craft on, the kernel spreads its passes over OpenMP threads
// (inside an optimiser's parallel evaluation they run on the calling thread).
constexpr std::size_t kParallelCraft = 2000;

// The hand-derived field: one value sweep that keeps per-pair quantities, from
// which directional derivatives and the dense Jacobian follow without another
// exp or sqrt. Its passes run by axis (a structure of arrays), vectorised over
// craft and over pairs. Not thread-safe: one kernel per integrator.
//
// Inter-craft pairs: all of them (pair_cutoff = inf), or only those closer than
// pair_cutoff, from a neighbour list over a cell list, rebuilt when the craft
// have moved. Either way the derivatives are exact for the pairs that are computed.
//
// Obstacles: all of them (no obstacle_cutoffs), or for each craft those
// within obstacle_cutoffs[m], from an ObstacleIndex; the derivatives and the
// Jacobian use the same terms.
class FieldKernel {
 public:
  FieldKernel(const Field& field, std::size_t n, double pair_cutoff = std::numeric_limits<double>::infinity(),
              const std::vector<double>& obstacle_cutoffs = {});

  std::size_t craft() const { return n_; }
  double pair_cutoff() const { return pair_cutoff_; }
  // Pairs within the cutoff at the last evaluation.
  std::size_t pairs() const { return pairs_within_; }
  // Craft-obstacle terms listed by the index at the last evaluation (0 without one).
  std::size_t obstacle_terms() const { return obstacle_index_ ? obstacle_index_->size() : 0; }
  const Field& field() const { return field_; }

  // v = f(x, t); remembers the point for the calls below.
  void velocity(double t, const double* x, double* v);
  // v = f(x, t) alone (the right-hand side): cheaper, and invalidates the calls below
  // until the next velocity().
  void velocity_only(double t, const double* x, double* v);
  // out = sum_j (dv_i/dx_j) dx_j + (dv_i/dt) dt at the last point.
  // (dx = v, dt = 1) is the acceleration along the flow; dt = 0 a Jacobian-vector product.
  void derivative(const double* dx, double dt, double* out) const;
  // Dense dv/dx at the last point: 3n x 3n, column-major, leading dimension ld.
  void jacobian(double* J, std::size_t ld) const;
  // out[k] = (dv/dx) dx[k] for count directions at the last point: as
  // derivative(dx[k], 0, out[k]) (to rounding), the directions side by side
  // in the lanes of one vector, so each term's factors are read once for all.
  void derivatives(const double* const* dx, std::size_t count, double* const* out) const;

 private:
  // Radial terms phi(|w|) w/|w|, one entry per craft, pair or craft x obstacle,
  // as a structure of arrays (the passes run vectorised over entries). Their
  // derivative along d is phi_r d + (dphi - phi_r) (u.d) u with u = w/|w|,
  // phi_r = phi/|w|, dphi = phi'.
  struct Radials {
    AlignedBuffer data;
    std::size_t stride = 0;  // a multiple of 8 doubles: every array starts aligned
    void resize(std::size_t count);
    double* u(int a) { return data.data() + static_cast<std::size_t>(a) * stride; }
    double* dphi() { return data.data() + 3 * stride; }
    double* phi_r() { return data.data() + 4 * stride; }
    const double* u(int a) const { return data.data() + static_cast<std::size_t>(a) * stride; }
    const double* dphi() const { return data.data() + 3 * stride; }
    const double* phi_r() const { return data.data() + 4 * stride; }
  };
  static constexpr std::size_t kBlock = 512;  // pairs (or craft) per vectorised block
  static constexpr double kSkin = 0.1;        // the neighbour list's skin, as a fraction of the cutoff
  template <bool Keep>
  void evaluate(double t, const double* x, double* v);
  // The passes of evaluate() over craft [lo, hi) or pairs [lo, hi), on the
  // positions by axis (xs_) into the velocity by axis (out_).
  template <bool Keep>
  void formation_block(double t, std::size_t lo, std::size_t hi);
  template <bool Keep>
  std::size_t pair_block(std::size_t lo, std::size_t hi);
  template <bool Keep>
  void obstacle_block(std::size_t o, double t, std::size_t lo, std::size_t hi);
  // The indexed obstacle terms (obstacle_terms.cpp): added into out_ for
  // every craft, and their derivative along ds (by axis) for craft [lo, hi).
  void set_up_obstacles(const std::vector<double>& cutoffs);
  // Copies the index's entries' obstacle data into entries_ (after each
  // rebuild at t, x), each craft's entries by their margin (distance minus
  // cutoff) there, closest to being counted first.
  void gather_entries(double t, const double* x);
  // The end of craft i's entries that can be within their cutoffs at xi, t:
  // the rest had a margin larger than craft and obstacle can have closed since.
  std::size_t live_entries_end(std::size_t i, const double* xi, double t) const;
  template <bool Keep>
  void indexed_obstacles(double t, const double* x);
  template <bool Keep, bool Moving>
  void indexed_obstacle_sweep(double t);
  void indexed_obstacle_derivative(const double* ds, double dt, double* out, std::size_t lo, std::size_t hi) const;
  // Adds each craft's indexed obstacle Jacobian block to J (the jacobian()'s layout).
  void add_indexed_obstacle_jacobian(double* J, std::size_t ld) const;
  // Entry (a, b) of craft i's indexed obstacle Jacobian block.
  double indexed_obstacle_entry(std::size_t i, int a, int b) const;
  // craft_blocks_ for the last point, if they are not yet.
  void update_craft_blocks() const;
  // Lists each craft's pair ends (pair_begin_, pair_end_) for gather_pairs.
  void index_pairs();
  // out_i += sum of +g_k over the pairs k = (i, j) and of -g_k over k = (j, i),
  // in list order: craft by craft, so in parallel and thread-independent.
  void gather_pairs(const double* g, double* out) const;
  Field field_;
  std::size_t n_;
  std::size_t stride_;                               // n rounded up to a multiple of 8
  Vec3 k_, k_hat_;
  Radials exp_, hyp_, pair_, obstacle_;              // per craft, per craft, per pair, obstacle x craft
  AlignedBuffer axial_;                              // -C_h (sigma^2 + 1)^(-3/2) per craft
  double pair_cutoff_;
  std::vector<std::uint32_t> pair_i_, pair_j_;       // the pairs (i < j): all, or the neighbour list's
  std::vector<std::size_t> pair_begin_;              // craft i's pair ends: pair_end_[pair_begin_[i]..[i+1])
  std::vector<std::uint32_t> pair_end_;              // 2k for craft i of pair k, 2k + 1 for craft j
  std::size_t pairs_within_ = 0;                     // pairs within the cutoff at the last evaluation
  std::vector<std::size_t> block_within_;            // scratch: their count per block
  NeighborList near_;                                // pairs within cutoff + skin
  // Scratch by axis (x at stride_ * a + i): the positions or displacements
  // read, and the velocity or derivative written.
  mutable AlignedBuffer xs_, out_;
  // derivatives(): each craft's own 3x3 Jacobian block (every term but the
  // pairs', row-major), current until the next evaluation; the directions by lane.
  static constexpr std::size_t kLanes = 8;
  using Lanes = Eigen::Array<double, kLanes, 1>;
  mutable AlignedBuffer craft_blocks_;
  mutable bool craft_blocks_current_ = false;
  mutable std::vector<Lanes> lanes_in_, lanes_out_;
  mutable AlignedBuffer force_;                      // scratch: one 3-vector per pair, padded to 4 (the 4th lane is summed and dropped)
  bool parallel_;                                    // OpenMP over craft and pairs
  std::optional<ObstacleIndex> obstacle_index_;      // none: every obstacle, every craft
  std::vector<double> obstacle_cutoffs_;             // with the index: each obstacle's cutoff
  double obstacle_skin_ = 0.0;                       // the index's skin
  std::vector<double> near_jacobian_;                // per craft: its indexed terms' Jacobian sums (obstacle_terms.cpp)
  AlignedBuffer entries_;                            // the entries' obstacle data by array (obstacle_terms.cpp)
  bool obstacles_move_ = false;                      // any obstacle with a velocity
  std::size_t entry_stride_ = 0;                     // the entry arrays' stride (0: not gathered yet)
  AlignedBuffer previous_entries_;                   // the last gather's entries (kept for unchanged craft)
  std::vector<std::uint32_t> gathered_obstacle_;     // the index's lists at the last gather
  std::vector<std::size_t> gathered_begin_;
  std::vector<double> gathered_x_, gathered_t_;      // per craft: where and when its entries were gathered
  std::vector<double> listed_speed_;                 // per craft: the fastest of its entries' obstacles
};

}  // namespace swarmc
