// The hand-derived field kernel (FieldKernel, model.hpp): value sweeps by axis
// over craft and pairs and their directional derivatives (the dense Jacobian
// and several directions at once: kernel_jacobian.cpp).
#include "swarmc/model/model.hpp"

#include <cmath>
#include <stdexcept>

#include "simd.hpp"

// The loops vectorise only if sqrt need not set errno (nothing reads it): the
// kernel's sources are built with -fno-math-errno (CMakeLists.txt,
// swarmc_field_kernel). Moved out of that target, this file would still build
// and give the same bits, only slower; this stops it.
#if !defined(__NO_MATH_ERRNO__)
#error "model.cpp must be compiled with -fno-math-errno (CMake target swarmc_field_kernel)"
#endif

namespace swarmc {

using simd::for_blocks;
using simd::from_axes;
using simd::scaled_exp;
using simd::to_axes;

double exponential_reach(double strength, double length, double bound) {
  const double ratio = std::fabs(strength) / (length * bound);
  return ratio > 1.0 ? length * std::log(ratio) : 0.0;
}

double repulsion_cutoff(const Potential& p, double force_bound) {
  return exponential_reach(p.C_r, p.L_r, force_bound);
}

void FieldKernel::Radials::resize(std::size_t count) {
  stride = round_up8(count);
  data.assign(5 * stride, 0.0);
}

FieldKernel::FieldKernel(const Field& field, std::size_t n, double pair_cutoff,
                         const std::vector<double>& obstacle_cutoffs)
    : field_(field),
      n_(n),
      stride_(round_up8(n)),
      axial_(stride_),
      pair_cutoff_(pair_cutoff),
      xs_(3 * stride_),
      out_(3 * stride_),
      parallel_(n >= kParallelCraft) {
  exp_.resize(n);
  hyp_.resize(n);
  set_up_obstacles(obstacle_cutoffs);
  if (std::isinf(pair_cutoff_)) {
    // All pairs, in a fixed order (i < j, row by row).
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) {
        pair_i_.push_back(static_cast<std::uint32_t>(i));
        pair_j_.push_back(static_cast<std::uint32_t>(j));
      }
    index_pairs();
  }
  const Potential& p = field_.potential;
  k_ = Vec3(p.a, p.b, p.c);
  const double kn = k_.norm();
  k_hat_ = kn > 0.0 ? Vec3(k_ / kn) : Vec3::Zero();
}

void FieldKernel::velocity(double t, const double* x, double* v) { evaluate<true>(t, x, v); }
void FieldKernel::velocity_only(double t, const double* x, double* v) { evaluate<false>(t, x, v); }

template <bool Keep>
void FieldKernel::evaluate(double t, const double* x, double* v) {
  craft_blocks_current_ = false;
  // The passes read and write by axis, so that they run vectorised over craft and pairs.
  for_blocks(parallel_, n_, kBlock, [&](std::size_t lo, std::size_t hi) {
    to_axes(x, stride_, lo, hi, xs_.data());
    formation_block<Keep>(t, lo, hi);
  });

  // Inter-craft repulsion, each pair once (antisymmetric): each pair's term is
  // computed (in parallel for a large swarm) into its own slot, then each
  // craft gathers its pairs' terms in list order, so the sums do not depend on
  // the number of threads. With a cutoff the pairs are the neighbour list's
  // (within cutoff + skin, a list that changes only when the craft have
  // moved); those beyond the cutoff get a zero term.
  if (!std::isinf(pair_cutoff_) && near_.update(x, n_, pair_cutoff_, kSkin * pair_cutoff_)) {
    pair_i_ = near_.first();
    pair_j_ = near_.second();
    index_pairs();
  }
  const std::size_t pairs = pair_i_.size();
  if (Keep && pair_.stride < pairs) pair_.resize(pairs);
  if (force_.size() < 4 * pairs) force_.resize(4 * pairs);
  block_within_.assign((pairs + kBlock - 1) / kBlock, 0);
  for_blocks(parallel_, pairs, kBlock, [&](std::size_t lo, std::size_t hi) {
    block_within_[lo / kBlock] = pair_block<Keep>(lo, hi);
  });
  pairs_within_ = 0;
  for (std::size_t c : block_within_) pairs_within_ += c;
  gather_pairs(force_.data(), out_.data());

  if (obstacle_index_) indexed_obstacles<Keep>(t, x);
  for_blocks(parallel_, n_, kBlock, [&](std::size_t lo, std::size_t hi) {
    if (!obstacle_index_)
      for (std::size_t o = 0; o < field_.obstacles.size(); ++o) obstacle_block<Keep>(o, t, lo, hi);
    from_axes(out_.data(), stride_, lo, hi, v);
  });
}

template <bool Keep>
void FieldKernel::formation_block(double t, std::size_t lo, std::size_t hi) {
  const Potential& p = field_.potential;
  const Vec3 c = field_.center_at(t);
  const Vec3& u_c = field_.velocity;
  const double exp_scale = 2.0 * p.mu * p.C_e / p.L_e;
  const double inv_le = 1.0 / p.L_e;
  const double* X = xs_.data();
  const double* Y = X + stride_;
  const double* Z = Y + stride_;
  double* VX = out_.data();
  double* VY = VX + stride_;
  double* VZ = VY + stride_;
  const std::size_t len = hi - lo;
  // The exponential term's Gaussian factor, exp(-s^2 / L_e) with s = |y| - r, y = x - c.
  alignas(64) double rho[kBlock], g[kBlock];
  for (std::size_t k = 0; k < len; ++k) {
    const std::size_t i = lo + k;
    const double y0 = X[i] - c[0], y1 = Y[i] - c[1], y2 = Z[i] - c[2];
    rho[k] = std::sqrt(y0 * y0 + y1 * y1 + y2 * y2);
    const double s = rho[k] - p.r;
    g[k] = -s * s * inv_le;
  }
  scaled_exp(g, len, exp_scale);
#pragma omp simd
  for (std::size_t k = 0; k < len; ++k) {
    const std::size_t i = lo + k;
    const double y[3] = {X[i] - c[0], Y[i] - c[1], Z[i] - c[2]};
    double vi[3] = {u_c[0], u_c[1], u_c[2]};
    // Exponential term on |y| (zero at y = 0: the unit vector of 0 is 0).
    {
      const double s = rho[k] - p.r;
      const double inv = rho[k] > 0.0 ? 1.0 / rho[k] : 0.0;
      const double f = g[k] * s * inv;
      for (int a = 0; a < 3; ++a) vi[a] += f * y[a];
      if constexpr (Keep) {
        for (int a = 0; a < 3; ++a) exp_.u(a)[i] = y[a] * inv;
        exp_.dphi()[i] = rho[k] > 0.0 ? g[k] * (1.0 - 2.0 * s * s * inv_le) : 0.0;
        exp_.phi_r()[i] = f;
      }
    }
    // Hyperbolic term: axial part along k, normal part towards the ring.
    {
      const double sigma = k_[0] * y[0] + k_[1] * y[1] + k_[2] * y[2];
      const double q = sigma * sigma + 1.0;
      const double inv_sq = 1.0 / std::sqrt(q);
      if constexpr (Keep) axial_[i] = -p.C_h * inv_sq * inv_sq * inv_sq;
      const double h = p.C_h * sigma * inv_sq;
      for (int a = 0; a < 3; ++a) vi[a] -= h * k_[a];

      const double kh = k_hat_[0] * y[0] + k_hat_[1] * y[1] + k_hat_[2] * y[2];
      const double yn[3] = {y[0] - kh * k_hat_[0], y[1] - kh * k_hat_[1], y[2] - kh * k_hat_[2]};
      const double rn = std::sqrt(yn[0] * yn[0] + yn[1] * yn[1] + yn[2] * yn[2]);
      const double s = rn - p.r;
      const double inv_sqs = 1.0 / std::sqrt(s * s + 1.0);
      const double inv = rn > 0.0 ? 1.0 / rn : 0.0;
      const double f = -p.C_h * s * inv_sqs * inv;
      for (int a = 0; a < 3; ++a) vi[a] += f * yn[a];
      if constexpr (Keep) {
        for (int a = 0; a < 3; ++a) hyp_.u(a)[i] = yn[a] * inv;
        hyp_.dphi()[i] = rn > 0.0 ? -p.C_h * inv_sqs * inv_sqs * inv_sqs : 0.0;
        hyp_.phi_r()[i] = f;
      }
    }
    VX[i] = vi[0];
    VY[i] = vi[1];
    VZ[i] = vi[2];
  }
}

template <bool Keep>
std::size_t FieldKernel::pair_block(std::size_t lo, std::size_t hi) {
  const Potential& p = field_.potential;
  const double cr = p.C_r / p.L_r;
  const double inv_lr = 1.0 / p.L_r;
  const double* X = xs_.data();
  const double* Y = X + stride_;
  const double* Z = Y + stride_;
  const std::uint32_t* pi = pair_i_.data();
  const std::uint32_t* pj = pair_j_.data();
  const std::size_t len = hi - lo;
  // A block's separations and exponentials live on the stack: no pass over
  // memory for them. Aligned for the widest packet, so that which elements
  // take Eigen's scalar path never depends on the stack's address.
  alignas(64) double w0[kBlock], w1[kBlock], w2[kBlock], d[kBlock], e[kBlock];
  for (std::size_t k = 0; k < len; ++k) {
    const std::size_t i = pi[lo + k], j = pj[lo + k];
    w0[k] = X[i] - X[j];
    w1[k] = Y[i] - Y[j];
    w2[k] = Z[i] - Z[j];
    d[k] = std::sqrt(w0[k] * w0[k] + w1[k] * w1[k] + w2[k] * w2[k]);
    e[k] = -d[k] * inv_lr;
  }
  scaled_exp(e, len, cr);
  std::size_t within = 0;
  double* force = force_.data() + 4 * lo;
#pragma omp simd reduction(+ : within)
  for (std::size_t k = 0; k < len; ++k) {
    const bool counted = d[k] < pair_cutoff_;
    within += counted;
    const double inv = counted && d[k] > 0.0 ? 1.0 / d[k] : 0.0;
    const double f = e[k] * inv;
    force[4 * k] = f * w0[k];
    force[4 * k + 1] = f * w1[k];
    force[4 * k + 2] = f * w2[k];
    if constexpr (Keep) {
      pair_.u(0)[lo + k] = w0[k] * inv;
      pair_.u(1)[lo + k] = w1[k] * inv;
      pair_.u(2)[lo + k] = w2[k] * inv;
      pair_.dphi()[lo + k] = counted && d[k] > 0.0 ? -e[k] * inv_lr : 0.0;
      pair_.phi_r()[lo + k] = f;
    }
  }
  return within;
}

template <bool Keep>
void FieldKernel::obstacle_block(std::size_t o, double t, std::size_t lo, std::size_t hi) {
  const Obstacle& ob = field_.obstacles[o];
  const Vec3 po = ob.position_at(t);
  const double co = ob.C / ob.L;
  const double inv_l = 1.0 / ob.L;
  const double* X = xs_.data();
  const double* Y = X + stride_;
  const double* Z = Y + stride_;
  double* V[3] = {out_.data(), out_.data() + stride_, out_.data() + 2 * stride_};
  const std::size_t len = hi - lo, base = o * stride_;
  alignas(64) double w0[kBlock], w1[kBlock], w2[kBlock], d[kBlock], e[kBlock];
  for (std::size_t k = 0; k < len; ++k) {
    const std::size_t i = lo + k;
    w0[k] = X[i] - po[0];
    w1[k] = Y[i] - po[1];
    w2[k] = Z[i] - po[2];
    d[k] = std::sqrt(w0[k] * w0[k] + w1[k] * w1[k] + w2[k] * w2[k]);
    e[k] = -d[k] * inv_l;
  }
  scaled_exp(e, len, co);
#pragma omp simd
  for (std::size_t k = 0; k < len; ++k) {
    const std::size_t i = lo + k;
    const double inv = d[k] > 0.0 ? 1.0 / d[k] : 0.0;
    const double f = e[k] * inv;
    V[0][i] += f * w0[k];
    V[1][i] += f * w1[k];
    V[2][i] += f * w2[k];
    if constexpr (Keep) {
      obstacle_.u(0)[base + i] = w0[k] * inv;
      obstacle_.u(1)[base + i] = w1[k] * inv;
      obstacle_.u(2)[base + i] = w2[k] * inv;
      obstacle_.dphi()[base + i] = d[k] > 0.0 ? -e[k] * inv_l : 0.0;
      obstacle_.phi_r()[base + i] = f;
    }
  }
}

void FieldKernel::index_pairs() {
  if (pair_i_.size() > (std::size_t{1} << 31) - 1)
    throw std::length_error("more than 2^31 - 1 inter-craft pairs: use pair_search = \"cells\"");
  // Counting sort of the pair ends by craft, in list order.
  pair_begin_.assign(n_ + 1, 0);
  for (std::size_t k = 0; k < pair_i_.size(); ++k) ++pair_begin_[pair_i_[k] + 1], ++pair_begin_[pair_j_[k] + 1];
  for (std::size_t i = 0; i < n_; ++i) pair_begin_[i + 1] += pair_begin_[i];
  pair_end_.resize(2 * pair_i_.size());
  std::vector<std::size_t> next(pair_begin_.begin(), pair_begin_.end() - 1);
  for (std::size_t k = 0; k < pair_i_.size(); ++k) {
    pair_end_[next[pair_i_[k]]++] = static_cast<std::uint32_t>(2 * k);      // craft i: + g_k
    pair_end_[next[pair_j_[k]]++] = static_cast<std::uint32_t>(2 * k + 1);  // craft j: - g_k
  }
}

void FieldKernel::gather_pairs(const double* g, double* out) const {
  simd::for_each(parallel_, n_, [&](std::size_t i) {
    // Two running sums (even and odd ends), added at the end: half the chain
    // of dependent additions. A term is a 4-vector (padded), one packet.
    using Term = Eigen::Matrix<double, 4, 1>;
    Term s0 = Term::Zero(), s1 = Term::Zero();
    auto term = [&](std::uint32_t pe) {
      const Eigen::Map<const Term, Eigen::Aligned32> gk(g + 4 * static_cast<std::size_t>(pe >> 1));
      return ((pe & 1u) ? -1.0 : 1.0) * gk;
    };
    const std::uint32_t* ends = pair_end_.data();
    std::size_t e = pair_begin_[i];
    const std::size_t end = pair_begin_[i + 1];
    for (; e + 1 < end; e += 2) {
      s0 += term(ends[e]);
      s1 += term(ends[e + 1]);
    }
    if (e < end) s0 += term(ends[e]);
    for (std::size_t a = 0; a < 3; ++a) out[a * stride_ + i] += s0[a] + s1[a];
  });
}

void FieldKernel::derivative(const double* dx, double dt, double* result) const {
  const Vec3& u_c = field_.velocity;
  double* ds = xs_.data();  // dx by axis (the positions are not needed any more)
  double* out = out_.data();
  for_blocks(parallel_, n_, kBlock, [&](std::size_t lo, std::size_t hi) {
    to_axes(dx, stride_, lo, hi, ds);
#pragma omp simd
    for (std::size_t i = lo; i < hi; ++i) {
      // The formation terms see y = x - c(t): their direction is dx - u_c dt.
      const double d[3] = {ds[i] - u_c[0] * dt, ds[stride_ + i] - u_c[1] * dt,
                           ds[2 * stride_ + i] - u_c[2] * dt};
      double o[3];
      const double ue = (exp_.u(0)[i] * d[0] + exp_.u(1)[i] * d[1] + exp_.u(2)[i] * d[2]) *
                        (exp_.dphi()[i] - exp_.phi_r()[i]);
      for (int a = 0; a < 3; ++a) o[a] = exp_.phi_r()[i] * d[a] + ue * exp_.u(a)[i];
      const double kd = (k_[0] * d[0] + k_[1] * d[1] + k_[2] * d[2]) * axial_[i];
      for (int a = 0; a < 3; ++a) o[a] += kd * k_[a];
      // The normal part acts on P d, P = I - k_hat k_hat^T.
      const double khd = k_hat_[0] * d[0] + k_hat_[1] * d[1] + k_hat_[2] * d[2];
      const double pd[3] = {d[0] - khd * k_hat_[0], d[1] - khd * k_hat_[1], d[2] - khd * k_hat_[2]};
      const double uh = (hyp_.u(0)[i] * pd[0] + hyp_.u(1)[i] * pd[1] + hyp_.u(2)[i] * pd[2]) *
                        (hyp_.dphi()[i] - hyp_.phi_r()[i]);
      for (int a = 0; a < 3; ++a) o[a] += hyp_.phi_r()[i] * pd[a] + uh * hyp_.u(a)[i];
      for (std::size_t a = 0; a < 3; ++a) out[a * stride_ + i] = o[a];
    }
  });
  // Pair terms into their slots, then gathered craft by craft (as in evaluate()).
  const std::size_t pairs = pair_i_.size();
  for_blocks(parallel_, pairs, kBlock, [&](std::size_t lo, std::size_t hi) {
    const double* DX = ds;
    const double* DY = ds + stride_;
    const double* DZ = ds + 2 * stride_;
#pragma omp simd
    for (std::size_t k = lo; k < hi; ++k) {
      const std::size_t i = pair_i_[k], j = pair_j_[k];
      const double w[3] = {DX[i] - DX[j], DY[i] - DY[j], DZ[i] - DZ[j]};
      const double u[3] = {pair_.u(0)[k], pair_.u(1)[k], pair_.u(2)[k]};
      const double phi_r = pair_.phi_r()[k];
      const double ud = (u[0] * w[0] + u[1] * w[1] + u[2] * w[2]) * (pair_.dphi()[k] - phi_r);
      for (int a = 0; a < 3; ++a) force_[4 * k + static_cast<std::size_t>(a)] = phi_r * w[a] + ud * u[a];
    }
  });
  gather_pairs(force_.data(), out);
  for_blocks(parallel_, n_, kBlock, [&](std::size_t lo, std::size_t hi) {
    if (obstacle_index_) indexed_obstacle_derivative(ds, dt, out, lo, hi);
    for (std::size_t o = 0; !obstacle_index_ && o < field_.obstacles.size(); ++o) {
      const Vec3& wo = field_.obstacles[o].velocity;
      const std::size_t base = o * stride_;
#pragma omp simd
      for (std::size_t i = lo; i < hi; ++i) {
        const double d[3] = {ds[i] - wo[0] * dt, ds[stride_ + i] - wo[1] * dt, ds[2 * stride_ + i] - wo[2] * dt};
        const double u[3] = {obstacle_.u(0)[base + i], obstacle_.u(1)[base + i], obstacle_.u(2)[base + i]};
        const double phi_r = obstacle_.phi_r()[base + i];
        const double ud = (u[0] * d[0] + u[1] * d[1] + u[2] * d[2]) * (obstacle_.dphi()[base + i] - phi_r);
        for (std::size_t a = 0; a < 3; ++a) out[a * stride_ + i] += phi_r * d[a] + ud * u[a];
      }
    }
    from_axes(out, stride_, lo, hi, result);
  });
}

}  // namespace swarmc
