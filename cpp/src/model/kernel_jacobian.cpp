// The kernel's derivatives that read its kept quantities whole: the dense
// Jacobian, and the Jacobian's product with several directions at once.
#include <algorithm>

#include "swarmc/model/model.hpp"

namespace swarmc {
namespace {

// Entry (a, b) of entry e's block: phi_r B + (dphi - phi_r) u u^T, B = I or P.
template <class Radials>
double term(const Radials& R, std::size_t e, const Eigen::Matrix3d& B, int a, int b) {
  const double phi_r = R.phi_r()[e], c = R.dphi()[e] - phi_r;
  return phi_r * B(a, b) + c * R.u(a)[e] * R.u(b)[e];
}

}  // namespace

void FieldKernel::jacobian(double* J, std::size_t ld) const {
  const std::size_t dim = 3 * n_;
  // Every off-diagonal block is one pair's when every pair is listed; otherwise the rest stay 0.
  if (2 * pair_i_.size() != n_ * (n_ - 1))
    for (std::size_t col = 0; col < dim; ++col) std::fill(J + col * ld, J + col * ld + dim, 0.0);
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d P = I - k_hat_ * k_hat_.transpose();
  // The diagonal blocks, each summed from 0 in one order: the formation
  // terms, the craft's pairs in list order, the obstacles.
  for (std::size_t i = 0; i < n_; ++i) {
    double d[3][3];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        d[a][b] = 0.0 + term(exp_, i, I, a, b);
        d[a][b] += term(hyp_, i, P, a, b);
        d[a][b] += axial_[i] * k_[a] * k_[b];
      }
    for (std::size_t e = pair_begin_[i]; e < pair_begin_[i + 1]; ++e)
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) d[a][b] += term(pair_, pair_end_[e] >> 1, I, a, b);
    for (std::size_t o = 0; !obstacle_index_ && o < field_.obstacles.size(); ++o)
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) d[a][b] += term(obstacle_, o * stride_ + i, I, a, b);
    for (std::size_t b = 0; b < 3; ++b)
      for (std::size_t a = 0; a < 3; ++a) J[(3 * i + b) * ld + 3 * i + a] = d[a][b];
  }
  // A pair's off-diagonal blocks: minus its term, as if subtracted from 0.
  for (std::size_t k = 0; k < pair_i_.size(); ++k) {
    const std::size_t i = pair_i_[k], j = pair_j_[k];
    for (int b = 0; b < 3; ++b) {
      double* col_i = J + (3 * i + static_cast<std::size_t>(b)) * ld;
      double* col_j = J + (3 * j + static_cast<std::size_t>(b)) * ld;
      for (int a = 0; a < 3; ++a) {
        const double e = term(pair_, k, I, a, b);
        col_j[3 * i + static_cast<std::size_t>(a)] = 0.0 - e;
        col_i[3 * j + static_cast<std::size_t>(a)] = 0.0 - e;
      }
    }
  }
  if (obstacle_index_) add_indexed_obstacle_jacobian(J, ld);
}

void FieldKernel::update_craft_blocks() const {
  if (craft_blocks_current_) return;
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d P = I - k_hat_ * k_hat_.transpose();
  const Eigen::Matrix3d axial = k_ * k_.transpose();
  // phi_r B + (dphi - phi_r) u u^T of entry e.
  auto block = [](const Radials& R, std::size_t e, const Eigen::Matrix3d& B) -> Eigen::Matrix3d {
    const Vec3 u(R.u(0)[e], R.u(1)[e], R.u(2)[e]);
    const double phi_r = R.phi_r()[e];
    return phi_r * B + ((R.dphi()[e] - phi_r) * u) * u.transpose();
  };
  craft_blocks_.resize(9 * n_);
  for (std::size_t i = 0; i < n_; ++i) {
    Eigen::Matrix3d d = block(exp_, i, I) + block(hyp_, i, P) + axial_[i] * axial;
    for (std::size_t o = 0; !obstacle_index_ && o < field_.obstacles.size(); ++o) d += block(obstacle_, o * stride_ + i, I);
    for (int a = 0; obstacle_index_ && a < 3; ++a)
      for (int b = 0; b < 3; ++b) d(a, b) += indexed_obstacle_entry(i, a, b);
    Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> row_major(&craft_blocks_[9 * i]);
    row_major = d;
  }
  craft_blocks_current_ = true;
}

void FieldKernel::derivatives(const double* const* dx, std::size_t count, double* const* out) const {
  if (parallel_ || count <= 2) {  // a large swarm (the passes spread over threads), or too few directions to share
    for (std::size_t k = 0; k < count; ++k) derivative(dx[k], 0.0, out[k]);
    return;
  }
  update_craft_blocks();
  const std::size_t dim = 3 * n_;
  lanes_in_.resize(dim);
  lanes_out_.resize(dim);
  for (std::size_t first = 0; first < count; first += kLanes) {
    const std::size_t lanes = std::min(kLanes, count - first);
    for (std::size_t r = 0; r < dim; ++r) {
      Lanes& s = lanes_in_[r];
      s.setZero();
      for (std::size_t l = 0; l < lanes; ++l) s[static_cast<Eigen::Index>(l)] = dx[first + l][r];
    }
    const Lanes* S = lanes_in_.data();
    Lanes* O = lanes_out_.data();
    for (std::size_t i = 0; i < n_; ++i) {
      const double* d = &craft_blocks_[9 * i];
      for (std::size_t a = 0; a < 3; ++a)
        O[3 * i + a] = d[3 * a] * S[3 * i] + d[3 * a + 1] * S[3 * i + 1] + d[3 * a + 2] * S[3 * i + 2];
    }
    // Each pair's term once, added to i and taken from j, in list order.
    for (std::size_t k = 0; k < pair_i_.size(); ++k) {
      const std::size_t i = 3 * std::size_t{pair_i_[k]}, j = 3 * std::size_t{pair_j_[k]};
      const double u0 = pair_.u(0)[k], u1 = pair_.u(1)[k], u2 = pair_.u(2)[k];
      const double phi_r = pair_.phi_r()[k], c = pair_.dphi()[k] - phi_r;
      const Lanes w0 = S[i] - S[j], w1 = S[i + 1] - S[j + 1], w2 = S[i + 2] - S[j + 2];
      const Lanes uw = (u0 * w0 + u1 * w1 + u2 * w2) * c;
      const Lanes f0 = phi_r * w0 + uw * u0, f1 = phi_r * w1 + uw * u1, f2 = phi_r * w2 + uw * u2;
      O[i] += f0, O[i + 1] += f1, O[i + 2] += f2;
      O[j] -= f0, O[j + 1] -= f1, O[j + 2] -= f2;
    }
    for (std::size_t l = 0; l < lanes; ++l)
      for (std::size_t r = 0; r < dim; ++r) out[first + l][r] = O[r][static_cast<Eigen::Index>(l)];
  }
}

}  // namespace swarmc
