// The domains of the scenario's numbers by what each number is (a
// coordinate, a speed, a field parameter, a length scale), from the input
// limits: the key builders and the parameter table bound their values by
// them. Internal to the scenario sources.
#pragma once

#include "swarmc/scenario/scenario.hpp"

namespace swarmc::tomlio {

// The domains of the float keys, by what the number is (the limits: input_limits.hpp).
using Sign = NumberDomain::Sign;
inline NumberDomain unbounded(Sign sign = Sign::Any) { return {sign}; }
inline NumberDomain coordinate(Sign sign = Sign::Any) { return {sign, kMaxCoordinate}; }
inline NumberDomain speed() { return {Sign::Any, kMaxSpeed}; }
inline NumberDomain field_parameter() { return {Sign::Any, kMaxFieldParameter}; }
inline NumberDomain length_scale() { return {Sign::Positive, kMaxFieldParameter, kMinLengthScale}; }

}  // namespace swarmc::tomlio
