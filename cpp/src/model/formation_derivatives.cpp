#include "swarmc/model/formation_derivatives.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>

namespace swarmc {
namespace {

// The parameters derived below, by their slots in the list (parameter_list.hpp).
// Any other parameter of the formation terms is differentiated on dual numbers.
constexpr std::size_t kAxis[] = {param::a, param::b, param::c};
constexpr std::size_t kTravel[] = {param::u_x, param::u_y, param::u_z};
constexpr std::size_t kByHand[] = {param::a,  param::b,  param::c,   param::C_h, param::C_e, param::L_e,
                                   param::r,  param::mu, param::u_x, param::u_y, param::u_z};

constexpr bool only_formation_terms() {
  for (std::size_t k : kByHand)
    if (kParameterList[k].terms != kFormationTerms) return false;
  return true;
}
static_assert(only_formation_terms(), "the derivatives below are of the formation terms alone");

// The derivative along w of a radial term phi(|y|) y/|y| at unit vector u:
// (phi/rho) w + (phi' - phi/rho) (u . w) u.
Vec3 radial_along(const Vec3& u, double phi_r, double dphi, const Vec3& w) {
  return phi_r * w + (dphi - phi_r) * u.dot(w) * u;
}

}  // namespace

bool is_formation_parameter(std::size_t index) {
  return std::find(std::begin(kByHand), std::end(kByHand), index) != std::end(kByHand);
}

void add_formation_parameter_derivatives(const Field& field, std::size_t n, double t, const double* x,
                                         const std::size_t* params, std::size_t count, double* const* out) {
  const Potential& p = field.potential;
  const Vec3 k(p.a, p.b, p.c);
  const double k_norm = k.norm();
  const Vec3 k_hat = k_norm > 0.0 ? Vec3(k / k_norm) : Vec3::Zero();
  const Vec3 c = field.center_at(t);
  const double exp_scale = 2.0 * p.mu * p.C_e / p.L_e;
  const Eigen::Matrix3d project = Eigen::Matrix3d::Identity() - k_hat * k_hat.transpose();
  // The motion's derivatives (through y = x - c0 - u_c t) only where asked for.
  const bool motion = std::any_of(params, params + count, [](std::size_t m) {
    return std::find(std::begin(kTravel), std::end(kTravel), m) != std::end(kTravel);
  });
  Vec3 d[kParameterCount];  // d f_i / d p by slot, for one craft
  for (std::size_t i = 0; i < n; ++i) {
    for (Vec3& v : d) v.setZero();
    const Vec3 y = Vec3(x[3 * i], x[3 * i + 1], x[3 * i + 2]) - c;
    // The exponential term phi_e(|y|) y/|y|, phi_e = (2 mu C_e / L_e) s exp(-s^2 / L_e), s = |y| - r.
    Vec3 u_e = Vec3::Zero();
    double phi_e_r = 0.0, dphi_e = 0.0;
    const double rho = y.norm();
    if (rho > 0.0) {
      u_e = y / rho;
      const double s = rho - p.r, e = std::exp(-s * s / p.L_e), shape = s * e;  // phi_e = exp_scale * shape
      phi_e_r = exp_scale * shape / rho;
      dphi_e = exp_scale * e * (1.0 - 2.0 * s * s / p.L_e);
      d[param::mu] = (2.0 * p.C_e / p.L_e) * shape * u_e;
      d[param::C_e] = (2.0 * p.mu / p.L_e) * shape * u_e;
      d[param::L_e] = exp_scale * shape * (s * s / p.L_e - 1.0) / p.L_e * u_e;
      d[param::r] = -dphi_e * u_e;
    }
    // The axial term -C_h k g(sigma), g = sigma / sqrt(sigma^2 + 1), sigma = k . y.
    const double sigma = k.dot(y), root = std::sqrt(sigma * sigma + 1.0);
    const double g = sigma / root, dg = 1.0 / (root * root * root);
    d[param::C_h] = -g * k;
    for (std::size_t j = 0; j < 3; ++j) d[kAxis[j]] = -p.C_h * (g * Vec3::Unit(static_cast<Eigen::Index>(j)) + dg * y[j] * k);
    // The hyperbolic term -phi_h(|y_n|) y_n/|y_n|, y_n = P y, phi_h = C_h s / sqrt(s^2 + 1), s = |y_n| - r.
    const Vec3 yn = project * y;
    const double rho_n = yn.norm();
    Vec3 u_h = Vec3::Zero();
    double phi_h_r = 0.0, dphi_h = 0.0;
    if (rho_n > 0.0) {
      u_h = yn / rho_n;
      const double s = rho_n - p.r, q_root = std::sqrt(s * s + 1.0), q = s / q_root;
      phi_h_r = p.C_h * q / rho_n;
      dphi_h = p.C_h / (q_root * q_root * q_root);
      d[param::C_h] -= q * u_h;
      d[param::r] += dphi_h * u_h;
      // y_n moves with k_hat: d k_hat / d k_j = (e_j - k_hat k_hat_j) / |k| (k_hat = 0, constant, at k = 0).
      for (std::size_t j = 0; k_norm > 0.0 && j < 3; ++j) {
        const Vec3 dk_hat = (Vec3::Unit(static_cast<Eigen::Index>(j)) - k_hat[j] * k_hat) / k_norm;
        const Vec3 dyn = -(dk_hat * k_hat.dot(y) + k_hat * dk_hat.dot(y));
        d[kAxis[j]] -= radial_along(u_h, phi_h_r, dphi_h, dyn);
      }
    }
    // u_c: directly, and through y = x - c0 - u_c t: e_j - t (d f / d y) e_j.
    for (std::size_t j = 0; motion && j < 3; ++j) {
      const Vec3 e = Vec3::Unit(static_cast<Eigen::Index>(j));
      const Vec3 by_y = radial_along(u_e, phi_e_r, dphi_e, e) - p.C_h * dg * k[j] * k -
                        radial_along(u_h, phi_h_r, dphi_h, project * e);
      d[kTravel[j]] = e - t * by_y;
    }
    for (std::size_t m = 0; m < count; ++m)
      for (int a = 0; a < 3; ++a) out[m][3 * i + static_cast<std::size_t>(a)] += d[params[m]][a];
  }
}

}  // namespace swarmc
