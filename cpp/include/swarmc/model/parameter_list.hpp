// The potential's parameters (docs/model.md#model-dynamics and #model-optimisation), listed once: each
// one's name, where the field keeps it, the field terms it enters, its domain
// and its default bound. Everything else reads this list: the slots of
// FieldParameters (model.hpp) and of the sensitivities, which terms are
// evaluated to differentiate by each, the scenario's parameter table (names,
// keys, checks, default bounds). Equations name their parameters by slot
// (param:: below), so no other list follows the order.
#pragma once

#include <cstddef>
#include <iterator>
#include <optional>
#include <stdexcept>
#include <string_view>

namespace swarmc {

// Potential parameters, the paper's TABLE 1 (defaults: the paper's initial set).
// Members in the list's order (tests set them positionally); a new one goes last.
struct Potential {
  double a = 1.0, b = 0.0, c = 0.0;  // formation axis k = (a, b, c)
  double C_h = 1.0;                  // hyperbolic term
  double C_e = 1.5, L_e = 1.5;       // exponential (bifurcating) term
  double r = 10.0;                   // formation radius
  double mu = 0.1;                   // bifurcation parameter
  double C_r = 2.0, L_r = 1.0;       // inter-craft repulsion
};

// The terms of the field, to evaluate some of them: a parameter's derivative
// needs only the terms that depend on it.
enum FieldTerm : unsigned {
  kFormationTerms = 1,  // u_c and the exponential and hyperbolic terms
  kPairTerms = 2,       // inter-craft repulsion
  kObstacleTerms = 4,   // obstacle repulsion
  kAllTerms = 7,
};

// The values a parameter may take (the scenario layer holds the limits, README "Limits").
enum class ParameterDomain {
  Value,        // finite and bounded in magnitude
  LengthScale,  // also positive, and not too small
  Speed,        // a component of a velocity
};

struct ParameterRange {
  double lower, upper;
};

struct ParameterEntry {
  std::string_view name;      // "C_h": parameter_names(), its key, optimizer.bounds, wrt
  double Potential::*member;  // its member of Potential; nullptr for a component of the travel velocity,
  int velocity_axis;          // which one (Field::velocity, u_c); -1 for a member of Potential
  unsigned terms;             // the FieldTerm bits of the terms that depend on it
  ParameterDomain domain;
  std::optional<ParameterRange> default_bound;  // the paper's seven free parameters (docs/model.md#model-optimisation)
  std::string_view meaning;                     // one line, for its key's help
};

// The canonical order: that of parameter_names(), optimizer.bounds and the sensitivities.
inline constexpr ParameterEntry kParameterList[] = {
    // name, member, velocity_axis, terms, domain, default_bound, meaning
    {"a", &Potential::a, -1, kFormationTerms, ParameterDomain::Value, ParameterRange{-1, 1},
     "formation axis k = (a, b, c)"},
    {"b", &Potential::b, -1, kFormationTerms, ParameterDomain::Value, ParameterRange{-1, 1},
     "formation axis k = (a, b, c)"},
    {"c", &Potential::c, -1, kFormationTerms, ParameterDomain::Value, ParameterRange{-1, 1},
     "formation axis k = (a, b, c)"},
    {"C_h", &Potential::C_h, -1, kFormationTerms, ParameterDomain::Value, ParameterRange{0.1, 3},
     "hyperbolic term's strength"},
    {"C_e", &Potential::C_e, -1, kFormationTerms, ParameterDomain::Value, ParameterRange{0, 3},
     "exponential term's strength"},
    {"L_e", &Potential::L_e, -1, kFormationTerms, ParameterDomain::LengthScale, ParameterRange{0.1, 3},
     "exponential term's length scale"},
    {"r", &Potential::r, -1, kFormationTerms, ParameterDomain::Value, ParameterRange{5, 15},
     "formation radius"},
    {"mu", &Potential::mu, -1, kFormationTerms, ParameterDomain::Value, std::nullopt,
     "bifurcation parameter"},
    {"C_r", &Potential::C_r, -1, kPairTerms, ParameterDomain::Value, std::nullopt,
     "inter-craft repulsion's strength"},
    {"L_r", &Potential::L_r, -1, kPairTerms, ParameterDomain::LengthScale, std::nullopt,
     "inter-craft repulsion's length scale"},
    {"u_x", nullptr, 0, kFormationTerms, ParameterDomain::Speed, std::nullopt,
     "travel velocity u_c, x component"},
    {"u_y", nullptr, 1, kFormationTerms, ParameterDomain::Speed, std::nullopt,
     "travel velocity u_c, y component"},
    {"u_z", nullptr, 2, kFormationTerms, ParameterDomain::Speed, std::nullopt,
     "travel velocity u_c, z component"},
};
inline constexpr std::size_t kParameterCount = std::size(kParameterList);

// A parameter's slot (its index in the list) by name; an unknown name does
// not compile where a constant is needed.
constexpr std::size_t parameter_index(std::string_view name) {
  for (std::size_t k = 0; k < kParameterCount; ++k)
    if (kParameterList[k].name == name) return k;
  throw std::invalid_argument("not a potential parameter");
}

// The slots the equations and their hand derivatives name.
namespace param {
inline constexpr std::size_t a = parameter_index("a"), b = parameter_index("b"), c = parameter_index("c");
inline constexpr std::size_t C_h = parameter_index("C_h"), C_e = parameter_index("C_e"), L_e = parameter_index("L_e");
inline constexpr std::size_t r = parameter_index("r"), mu = parameter_index("mu");
inline constexpr std::size_t C_r = parameter_index("C_r"), L_r = parameter_index("L_r");
inline constexpr std::size_t u_x = parameter_index("u_x"), u_y = parameter_index("u_y"), u_z = parameter_index("u_z");
}  // namespace param

}  // namespace swarmc
