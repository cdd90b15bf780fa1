// The field's exact derivatives with respect to its section-5 parameters
// (docs/model.md#model-sensitivities), on dual numbers over the templated field.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "swarmc/model/kernel_point.hpp"
#include "swarmc/base/multi_dual.hpp"
#include "swarmc/model/model.hpp"

namespace swarmc {

// A parameter the field can be differentiated by.
struct DifferentiableParameter {
  const char* name;  // as the list names it
  unsigned terms;    // the field terms that depend on it (FieldTerm)
};

// Every parameter of the list (parameter_list.hpp), in its order, with the terms it enters.
const std::vector<DifferentiableParameter>& differentiable_parameters();
// Index into differentiable_parameters(); throws ScenarioError naming an unknown name.
std::size_t differentiable_parameter_index(const std::string& name);

// The derivatives, for one field and swarm, by a list of parameters
// (indices into differentiable_parameters()).
class FieldSensitivity {
 public:
  FieldSensitivity(const Field& field, std::size_t craft, std::vector<std::size_t> wrt);

  std::size_t parameters() const { return wrt_.size(); }
  // p_k's value in the field.
  double value(std::size_t k) const;

  // out[k] += df/dp_k at (x, t) (x held fixed) for every parameter k: the
  // formation terms' by hand, the others by one evaluation of the field's
  // terms on multi-directional duals per kChunk parameters of the same terms.
  void add_parameter_derivatives(double t, const double* x, double* const* out);
  // out[k] = dv/dp_k = (df/dx) s[k] + df/dp_k for every k at (x, t), the
  // point's kernel moved there; s = nullptr: s = 0. df/dp is computed once
  // per point (the staggered corrector asks again with new s). Returns v = f(x, t).
  const double* velocity_derivatives(KernelPoint& point, double t, const double* x, const double* const* s,
                                     double* const* out);
  // The total derivative by p_k of the acceleration along the flow,
  // a = (df/dx) f + df/dt, where x moves by s = dx/dp_k and v = f(x, t) by
  // dv = dv/dp_k: a second derivative of the field, by nested dual numbers.
  void acceleration_derivative(std::size_t k, double t, const double* x, const double* v, const double* s,
                               const double* dv, double* out);
  // The derivative by p_k of craft i's formation distance at t (docs/model.md
  // #model-observables), its position x_i moving by s_i.
  double formation_distance_derivative(std::size_t k, double t, const double* x_i, const double* s_i) const;

 private:
  Field field_;
  std::size_t n_;
  std::vector<std::size_t> wrt_;
  static constexpr std::size_t kChunk = 8;
  using D = Dual<double>;
  using DD = Dual<D>;
  using M = MultiDual<static_cast<int>(kChunk)>;
  std::vector<std::size_t> formation_, formation_slots_;  // the formation terms' parameters: positions in wrt_, indices
  std::vector<double*> formation_out_;                  // scratch: their rows of out
  std::vector<std::vector<std::size_t>> chunks_;  // the others: positions in wrt_, at most kChunk each, one kind of terms
  std::vector<double> fp_;                 // df/dp_k (K x 3N), at fp_point_ in its generation fp_generation_
  std::vector<double*> fp_rows_;
  const KernelPoint* fp_point_ = nullptr;
  unsigned long fp_generation_ = 0;
  std::vector<M> xm_, vm_;
  std::vector<DD> x2_, v2_;
};

}  // namespace swarmc
