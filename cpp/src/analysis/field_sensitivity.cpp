#include "field_sensitivity.hpp"

#include <algorithm>

#include "swarmc/model/formation_derivatives.hpp"
#include "swarmc/simulate/observables.hpp"
#include "swarmc/scenario/parameters.hpp"

namespace swarmc {
const std::vector<DifferentiableParameter>& differentiable_parameters() {
  static const std::vector<DifferentiableParameter> table = [] {
    std::vector<DifferentiableParameter> t;
    for (const ParameterEntry& e : kParameterList) t.push_back({e.name.data(), e.terms});
    return t;
  }();
  return table;
}

std::size_t differentiable_parameter_index(const std::string& name) {
  const std::vector<DifferentiableParameter>& table = differentiable_parameters();
  for (std::size_t k = 0; k < table.size(); ++k)
    if (name == table[k].name) return k;
  throw ScenarioError(unknown_parameter_message("wrt", abbreviated(name)));
}

FieldSensitivity::FieldSensitivity(const Field& field, std::size_t craft, std::vector<std::size_t> wrt)
    : field_(field),
      n_(craft),
      wrt_(std::move(wrt)),
      fp_(wrt_.size() * 3 * craft),
      fp_rows_(wrt_.size()),
      xm_(3 * craft),
      vm_(3 * craft),
      x2_(3 * craft),
      v2_(3 * craft) {
  for (std::size_t k = 0; k < wrt_.size(); ++k) fp_rows_[k] = &fp_[k * 3 * craft];
  // The formation terms' parameters by hand (formation_derivatives.hpp); the
  // others on dual numbers, those of the same terms sharing an evaluation of those terms alone.
  for (std::size_t k = 0; k < wrt_.size(); ++k) {
    if (!is_formation_parameter(wrt_[k])) continue;
    formation_.push_back(k);
    formation_slots_.push_back(wrt_[k]);
  }
  formation_out_.resize(formation_.size());
  for (unsigned terms = 1; terms <= kAllTerms; ++terms) {
    std::vector<std::size_t> group;
    for (std::size_t k = 0; k < wrt_.size(); ++k)
      if (!is_formation_parameter(wrt_[k]) && differentiable_parameters()[wrt_[k]].terms == terms) group.push_back(k);
    for (std::size_t first = 0; first < group.size(); first += kChunk)
      chunks_.emplace_back(group.begin() + static_cast<std::ptrdiff_t>(first),
                           group.begin() + static_cast<std::ptrdiff_t>(std::min(group.size(), first + kChunk)));
  }
}

double FieldSensitivity::value(std::size_t k) const {
  FieldParameters<double> p(field_);
  return p[wrt_[k]];
}

void FieldSensitivity::add_parameter_derivatives(double t, const double* x, double* const* out) {
  for (std::size_t j = 0; j < formation_.size(); ++j) formation_out_[j] = out[formation_[j]];
  add_formation_parameter_derivatives(field_, n_, t, x, formation_slots_.data(), formation_.size(),
                                      formation_out_.data());
  if (chunks_.empty()) return;
  for (std::size_t a = 0; a < 3 * n_; ++a) xm_[a] = M(x[a]);
  for (const std::vector<std::size_t>& chunk : chunks_) {
    FieldParameters<M> p(field_);
    for (std::size_t j = 0; j < chunk.size(); ++j) p[wrt_[chunk[j]]].d[j] = 1.0;
    velocity_field(field_, p, n_, xm_.data(), M(t), vm_.data(), differentiable_parameters()[wrt_[chunk[0]]].terms);
    for (std::size_t j = 0; j < chunk.size(); ++j) {
      double* o = out[chunk[j]];
      for (std::size_t a = 0; a < 3 * n_; ++a) o[a] += vm_[a].d[j];
    }
  }
}

const double* FieldSensitivity::velocity_derivatives(KernelPoint& point, double t, const double* x,
                                                     const double* const* s, double* const* out) {
  const std::size_t ns = wrt_.size(), dim = 3 * n_;
  const double* v = point.velocity(t, x);
  if (fp_point_ != &point || fp_generation_ != point.generation()) {
    std::fill(fp_.begin(), fp_.end(), 0.0);
    add_parameter_derivatives(t, x, fp_rows_.data());
    fp_point_ = &point;
    fp_generation_ = point.generation();
  }
  if (s) {
    point.kernel().derivatives(s, ns, out);
  } else {
    for (std::size_t k = 0; k < ns; ++k) std::fill(out[k], out[k] + dim, 0.0);
  }
  for (std::size_t k = 0; k < ns; ++k)
    for (std::size_t a = 0; a < dim; ++a) out[k][a] += fp_rows_[k][a];
  return v;
}

void FieldSensitivity::acceleration_derivative(std::size_t k, double t, const double* x, const double* v,
                                               const double* s, const double* dv, double* out) {
  // Inner direction: along the flow (x by v, t by 1); outer: by p_k (x by s, v by dv, p_k by 1).
  FieldParameters<DD> p(field_);
  p[wrt_[k]].deriv.value = 1.0;
  for (std::size_t a = 0; a < 3 * n_; ++a) x2_[a] = DD(D(x[a], v[a]), D(s[a], dv[a]));
  velocity_field(field_, p, n_, x2_.data(), DD(D(t, 1.0)), v2_.data());
  for (std::size_t a = 0; a < 3 * n_; ++a) out[a] = v2_[a].deriv.deriv;
}

double FieldSensitivity::formation_distance_derivative(std::size_t k, double t, const double* x_i,
                                                       const double* s_i) const {
  FieldParameters<D> p(field_);
  p[wrt_[k]].deriv = 1.0;
  const detail::V3<D> center = detail::lift<D>(field_.center) + p.u_c() * D(t);
  const detail::V3<D> y = detail::V3<D>(D(x_i[0], s_i[0]), D(x_i[1], s_i[1]), D(x_i[2], s_i[2])) - center;
  return formation_distance(p[param::a], p[param::b], p[param::c], p[param::r], y).deriv;
}

}  // namespace swarmc
