// The formation terms' derivatives by their parameters (a, b, c, C_h, C_e,
// L_e, r, mu, u_c), derived by hand from velocity_field() (model.hpp), x held
// fixed: the sensitivities' right-hand sides need them at every call, where
// the same derivatives on multi-directional dual numbers cost several
// evaluations of the whole field. The dual numbers stay the reference the
// tests hold these to.
#pragma once

#include <cstddef>

#include "swarmc/model/model.hpp"

namespace swarmc {

// Whether the parameter of slot `index` (parameter_list.hpp) is one of the
// formation terms' that add_formation_parameter_derivatives derives.
bool is_formation_parameter(std::size_t index);

// out[j][3i + a] += d f_i,a / d p for p the parameter of slot params[j]
// (each a formation parameter), j < count, for the n craft at positions x and time t.
void add_formation_parameter_derivatives(const Field& field, std::size_t n, double t, const double* x,
                                         const std::size_t* params, std::size_t count, double* const* out);

}  // namespace swarmc
