#include "swarmc/model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace swarmc {
namespace {

// Fills a Radial for the profile value phi and slope dphi at w; returns phi/|w|
// (the factor that turns w into the term). Zero for w = 0.
double set_radial(double w0, double w1, double w2, double rho, double phi, double dphi,
                  double* u, double& dphi_out, double& phi_r_out) {
  if (rho == 0.0) {
    u[0] = u[1] = u[2] = 0.0;
    dphi_out = phi_r_out = 0.0;
    return 0.0;
  }
  const double inv = 1.0 / rho;
  u[0] = w0 * inv;
  u[1] = w1 * inv;
  u[2] = w2 * inv;
  dphi_out = dphi;
  phi_r_out = phi * inv;
  return phi_r_out;
}

// body(k) for k in [0, count): over OpenMP threads when parallel, else a plain
// loop (an OpenMP region costs microseconds even when it runs on one thread).
template <class Body>
void for_each(bool parallel, std::size_t count, Body&& body) {
  const auto n = static_cast<long>(count);
  if (parallel) {
#pragma omp parallel for schedule(static)
    for (long k = 0; k < n; ++k) body(static_cast<std::size_t>(k));
  } else {
    for (long k = 0; k < n; ++k) body(static_cast<std::size_t>(k));
  }
}

// d[k - lo] = |x_i[k] - x_j[k]| for the pairs k in [lo, hi).
void pair_distances(const double* x, const std::uint32_t* i, const std::uint32_t* j, std::size_t lo,
                    std::size_t hi, double* d) {
  for (std::size_t k = lo; k < hi; ++k) {
    const double* xi = x + 3 * i[k];
    const double* xj = x + 3 * j[k];
    const double w0 = xi[0] - xj[0], w1 = xi[1] - xj[1], w2 = xi[2] - xj[2];
    d[k - lo] = std::sqrt(w0 * w0 + w1 * w1 + w2 * w2);
  }
}

// out += phi_r * d + (dphi - phi_r) (u.d) u
inline void add_radial_derivative(const double* u, double dphi, double phi_r, const double* d,
                                  double* out, double sign = 1.0) {
  const double ud = (u[0] * d[0] + u[1] * d[1] + u[2] * d[2]) * (dphi - phi_r);
  for (int a = 0; a < 3; ++a) out[a] += sign * (phi_r * d[a] + ud * u[a]);
}

}  // namespace

double repulsion_cutoff(const Potential& p, double force_bound) {
  const double ratio = p.C_r / (p.L_r * force_bound);
  return ratio > 1.0 ? p.L_r * std::log(ratio) : 0.0;
}

FieldKernel::FieldKernel(const Field& field, std::size_t n, double pair_cutoff)
    : field_(field),
      n_(n),
      exp_(n),
      hyp_(n),
      obstacle_(n * field.obstacles.size()),
      axial_(n),
      pair_cutoff_(pair_cutoff),
      obstacle_decay_(obstacle_.size()),
      parallel_(n >= kParallelCraft) {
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
  const Potential& p = field_.potential;
  const Vec3 c = field_.center_at(t);
  const Vec3& u_c = field_.velocity;
  const double exp_scale = 2.0 * p.mu * p.C_e / p.L_e;

  for_each(parallel_, n_, [&](std::size_t i) {
    const double* xi = x + 3 * i;
    double* vi = v + 3 * i;
    const double y[3] = {xi[0] - c[0], xi[1] - c[1], xi[2] - c[2]};
    for (int a = 0; a < 3; ++a) vi[a] = u_c[a];

    // Exponential term on |y|.
    {
      const double rho = std::sqrt(y[0] * y[0] + y[1] * y[1] + y[2] * y[2]);
      const double s = rho - p.r;
      const double g = exp_scale * std::exp(-s * s / p.L_e);
      Radial& R = exp_[i];
      const double f = set_radial(y[0], y[1], y[2], rho, g * s, g * (1.0 - 2.0 * s * s / p.L_e),
                                  R.u, R.dphi, R.phi_r);
      for (int a = 0; a < 3; ++a) vi[a] += f * y[a];
    }
    // Hyperbolic term: axial part along k, normal part towards the ring.
    {
      const double sigma = k_[0] * y[0] + k_[1] * y[1] + k_[2] * y[2];
      const double q = sigma * sigma + 1.0;
      const double sq = std::sqrt(q);
      axial_[i] = -p.C_h / (q * sq);
      for (int a = 0; a < 3; ++a) vi[a] -= p.C_h * sigma / sq * k_[a];

      const double kh = k_hat_[0] * y[0] + k_hat_[1] * y[1] + k_hat_[2] * y[2];
      const double yn[3] = {y[0] - kh * k_hat_[0], y[1] - kh * k_hat_[1], y[2] - kh * k_hat_[2]};
      const double rho = std::sqrt(yn[0] * yn[0] + yn[1] * yn[1] + yn[2] * yn[2]);
      const double s = rho - p.r;
      const double qs = s * s + 1.0;
      const double sqs = std::sqrt(qs);
      Radial& R = hyp_[i];
      const double f = set_radial(yn[0], yn[1], yn[2], rho, -p.C_h * s / sqs, -p.C_h / (qs * sqs),
                                  R.u, R.dphi, R.phi_r);
      for (int a = 0; a < 3; ++a) vi[a] += f * yn[a];
    }
  });

  // Inter-craft repulsion, each pair once (antisymmetric): each pair's term is
  // computed (in parallel for a large swarm, the exponentials as vectorised
  // array operations) into its own slot, then each craft gathers its pairs'
  // terms in list order, so the sums do not depend on the number of threads.
  // With a cutoff the pairs are the neighbour list's (within cutoff + skin, a
  // list that changes only when the craft have moved); those beyond the
  // cutoff get a zero term.
  const double cr = p.C_r / p.L_r;
  const double inv_lr = 1.0 / p.L_r;
  const bool cutoff = !std::isinf(pair_cutoff_);
  if (cutoff && near_.update(x, n_, pair_cutoff_, kSkin * pair_cutoff_)) {
    pair_i_ = near_.first();
    pair_j_ = near_.second();
    index_pairs();
  }
  const std::size_t pairs = pair_i_.size();
  const std::size_t blocks = (pairs + kBlock - 1) / kBlock;
  if (Keep) pair_.resize(pairs);
  force_.resize(3 * pairs);
  block_within_.assign(blocks, 0);
  for_each(parallel_, blocks, [&](std::size_t b) {
    const std::size_t lo = b * kBlock, hi = std::min(pairs, lo + kBlock);
    // A block's distances and exponentials live on the stack: no pass over
    // memory for them. Aligned for the widest packet, so that which elements
    // take Eigen's scalar path never depends on the stack's address.
    alignas(64) double distance[kBlock], decay[kBlock];
    pair_distances(x, pair_i_.data(), pair_j_.data(), lo, hi, distance);
    const auto len = static_cast<Eigen::Index>(hi - lo);
    Eigen::Map<Eigen::ArrayXd>(decay, len) = cr * (Eigen::Map<const Eigen::ArrayXd>(distance, len) * -inv_lr).exp();
    std::size_t within = 0;
    for (std::size_t k = lo; k < hi; ++k) {
      const double* xi = x + 3 * pair_i_[k];
      const double* xj = x + 3 * pair_j_[k];
      const double w[3] = {xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]};
      const double d = distance[k - lo];
      const bool counted = d < pair_cutoff_;
      within += counted;
      const double e = counted ? decay[k - lo] : 0.0;
      double f;
      if constexpr (Keep) {
        Radial& R = pair_[k];
        f = set_radial(w[0], w[1], w[2], counted ? d : 0.0, e, -e * inv_lr, R.u, R.dphi, R.phi_r);
      } else {
        f = counted && d > 0.0 ? e / d : 0.0;
      }
      for (int a = 0; a < 3; ++a) force_[3 * k + static_cast<std::size_t>(a)] = f * w[a];
    }
    block_within_[b] = within;
  });
  pairs_within_ = 0;
  for (std::size_t c : block_within_) pairs_within_ += c;
  gather_pairs(force_.data(), v);

  // Obstacle repulsion, craft by craft.
  const std::size_t m = field_.obstacles.size();
  for (std::size_t o = 0; o < m; ++o) {
    const Obstacle& ob = field_.obstacles[o];
    const Vec3 po = ob.position_at(t);
    const double co = ob.C / ob.L;
    const double inv_l = 1.0 / ob.L;
    double* decay = obstacle_decay_.data() + o * n_;
    for_each(parallel_, (n_ + kBlock - 1) / kBlock, [&](std::size_t b) {
      const std::size_t lo = b * kBlock, hi = std::min(n_, lo + kBlock);
      for (std::size_t i = lo; i < hi; ++i) {
        const double* xi = x + 3 * i;
        const double w0 = xi[0] - po[0], w1 = xi[1] - po[1], w2 = xi[2] - po[2];
        decay[i] = -std::sqrt(w0 * w0 + w1 * w1 + w2 * w2) * inv_l;
      }
      Eigen::Map<Eigen::ArrayXd> e(decay + lo, static_cast<Eigen::Index>(hi - lo));
      e = e.exp();
      for (std::size_t i = lo; i < hi; ++i) {
        const double* xi = x + 3 * i;
        const double w[3] = {xi[0] - po[0], xi[1] - po[1], xi[2] - po[2]};
        const double d = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
        const double ei = co * decay[i];
        double f;
        if constexpr (Keep) {
          Radial& R = obstacle_[o * n_ + i];
          f = set_radial(w[0], w[1], w[2], d, ei, -ei * inv_l, R.u, R.dphi, R.phi_r);
        } else {
          f = d > 0.0 ? ei / d : 0.0;
        }
        for (int a = 0; a < 3; ++a) v[3 * i + a] += f * w[a];
      }
    });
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
  for_each(parallel_, n_, [&](std::size_t i) {
    double sum[3] = {0.0, 0.0, 0.0};
    for (std::size_t e = pair_begin_[i]; e < pair_begin_[i + 1]; ++e) {
      const std::uint32_t end = pair_end_[e];
      const double* gk = g + 3 * static_cast<std::size_t>(end >> 1);
      const double sign = (end & 1u) ? -1.0 : 1.0;
      for (int a = 0; a < 3; ++a) sum[a] += sign * gk[a];
    }
    for (int a = 0; a < 3; ++a) out[3 * i + static_cast<std::size_t>(a)] += sum[a];
  });
}

void FieldKernel::derivative(const double* dx, double dt, double* out) const {
  const Vec3& u_c = field_.velocity;
  for_each(parallel_, n_, [&](std::size_t i) {
    const double* di = dx + 3 * i;
    double* oi = out + 3 * i;
    // The formation terms see y = x - c(t): their direction is dx - u_c dt.
    const double d[3] = {di[0] - u_c[0] * dt, di[1] - u_c[1] * dt, di[2] - u_c[2] * dt};
    oi[0] = oi[1] = oi[2] = 0.0;
    const Radial& E = exp_[i];
    add_radial_derivative(E.u, E.dphi, E.phi_r, d, oi);
    const double kd = (k_[0] * d[0] + k_[1] * d[1] + k_[2] * d[2]) * axial_[i];
    for (int a = 0; a < 3; ++a) oi[a] += kd * k_[a];
    // The normal part acts on P d, P = I - k_hat k_hat^T.
    const double khd = k_hat_[0] * d[0] + k_hat_[1] * d[1] + k_hat_[2] * d[2];
    const double pd[3] = {d[0] - khd * k_hat_[0], d[1] - khd * k_hat_[1], d[2] - khd * k_hat_[2]};
    const Radial& H = hyp_[i];
    add_radial_derivative(H.u, H.dphi, H.phi_r, pd, oi);
  });
  // Pair terms into their slots, then gathered craft by craft (as in evaluate()).
  for_each(parallel_, pair_i_.size(), [&](std::size_t k) {
    const std::size_t i = pair_i_[k], j = pair_j_[k];
    const double w[3] = {dx[3 * i] - dx[3 * j], dx[3 * i + 1] - dx[3 * j + 1], dx[3 * i + 2] - dx[3 * j + 2]};
    const Radial& R = pair_[k];
    const double ud = (R.u[0] * w[0] + R.u[1] * w[1] + R.u[2] * w[2]) * (R.dphi - R.phi_r);
    for (int a = 0; a < 3; ++a) force_[3 * k + static_cast<std::size_t>(a)] = R.phi_r * w[a] + ud * R.u[a];
  });
  gather_pairs(force_.data(), out);
  const std::size_t m = field_.obstacles.size();
  for (std::size_t o = 0; o < m; ++o) {
    const Vec3& wo = field_.obstacles[o].velocity;
    for_each(parallel_, n_, [&](std::size_t i) {
      const double d[3] = {dx[3 * i] - wo[0] * dt, dx[3 * i + 1] - wo[1] * dt,
                           dx[3 * i + 2] - wo[2] * dt};
      const Radial& R = obstacle_[o * n_ + i];
      add_radial_derivative(R.u, R.dphi, R.phi_r, d, out + 3 * i);
    });
  }
}

void FieldKernel::jacobian(double* J, std::size_t ld) const {
  const std::size_t dim = 3 * n_;
  for (std::size_t col = 0; col < dim; ++col)
    for (std::size_t row = 0; row < dim; ++row) J[col * ld + row] = 0.0;
  // Adds s * (phi_r B + (dphi - phi_r) u u^T) to the 3x3 block (bi, bj), B = I or P.
  auto add_block = [&](std::size_t bi, std::size_t bj, const Radial& R, const Eigen::Matrix3d& B,
                       double s) {
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        J[(3 * bj + b) * ld + 3 * bi + a] +=
            s * (R.phi_r * B(a, b) + (R.dphi - R.phi_r) * R.u[a] * R.u[b]);
  };
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d P = I - k_hat_ * k_hat_.transpose();
  for (std::size_t i = 0; i < n_; ++i) {
    add_block(i, i, exp_[i], I, 1.0);
    add_block(i, i, hyp_[i], P, 1.0);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) J[(3 * i + b) * ld + 3 * i + a] += axial_[i] * k_[a] * k_[b];
  }
  for (std::size_t k = 0; k < pair_i_.size(); ++k) {
    const std::size_t i = pair_i_[k], j = pair_j_[k];
    add_block(i, i, pair_[k], I, 1.0);
    add_block(j, j, pair_[k], I, 1.0);
    add_block(i, j, pair_[k], I, -1.0);
    add_block(j, i, pair_[k], I, -1.0);
  }
  for (std::size_t o = 0; o < field_.obstacles.size(); ++o)
    for (std::size_t i = 0; i < n_; ++i) add_block(i, i, obstacle_[o * n_ + i], I, 1.0);
}

}  // namespace swarmc
