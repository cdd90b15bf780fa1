#include "swarmc/scenario/parameters.hpp"

#include <cmath>

#include "key_builders.hpp"

namespace swarmc {

namespace {
using Bounds = std::pair<double, double>;
using tomlio::field_parameter;
using tomlio::length_scale;
using tomlio::speed;
}  // namespace

const std::vector<ParameterInfo>& parameter_table() {
  const NumberDomain value = field_parameter(), length = length_scale(), velocity = speed();
  static const std::vector<ParameterInfo> table = {
      {"a", "potential.a", [](Scenario& s) -> double& { return s.field.potential.a; }, value, Bounds{-1, 1}},
      {"b", "potential.b", [](Scenario& s) -> double& { return s.field.potential.b; }, value, Bounds{-1, 1}},
      {"c", "potential.c", [](Scenario& s) -> double& { return s.field.potential.c; }, value, Bounds{-1, 1}},
      {"C_h", "potential.C_h", [](Scenario& s) -> double& { return s.field.potential.C_h; }, value, Bounds{0.1, 3}},
      {"C_e", "potential.C_e", [](Scenario& s) -> double& { return s.field.potential.C_e; }, value, Bounds{0, 3}},
      {"L_e", "potential.L_e", [](Scenario& s) -> double& { return s.field.potential.L_e; }, length, Bounds{0.1, 3}},
      {"r", "potential.r", [](Scenario& s) -> double& { return s.field.potential.r; }, value, Bounds{5, 15}},
      {"mu", "potential.mu", [](Scenario& s) -> double& { return s.field.potential.mu; }, value, std::nullopt},
      {"C_r", "potential.C_r", [](Scenario& s) -> double& { return s.field.potential.C_r; }, value, std::nullopt},
      {"L_r", "potential.L_r", [](Scenario& s) -> double& { return s.field.potential.L_r; }, length, std::nullopt},
      {"u_x", "motion.velocity", [](Scenario& s) -> double& { return s.field.velocity[0]; }, velocity, std::nullopt},
      {"u_y", "motion.velocity", [](Scenario& s) -> double& { return s.field.velocity[1]; }, velocity, std::nullopt},
      {"u_z", "motion.velocity", [](Scenario& s) -> double& { return s.field.velocity[2]; }, velocity, std::nullopt},
  };
  return table;
}

// The accessor only hands out a reference; reading through it leaves the scenario as it was.
double ParameterInfo::get(const Scenario& s) const { return field(const_cast<Scenario&>(s)); }

const ParameterInfo* find_parameter(const std::string& name) {
  for (const ParameterInfo& p : parameter_table())
    if (p.name == name) return &p;
  return nullptr;
}

std::string unknown_parameter_message(const std::string& key, const std::string& value) {
  std::string names;
  for (const ParameterInfo& p : parameter_table()) names += (names.empty() ? "" : ", ") + p.name;
  return key + " = " + value + ": unknown parameter (expected one of " + names + ")";
}

const ParameterInfo& parameter_info(const std::string& name) {
  const ParameterInfo* p = find_parameter(name);
  if (!p) throw ScenarioError(unknown_parameter_message("parameter " + name, "?"));
  return *p;
}

void check_parameter_value(const ParameterInfo& p, double value, const std::string& key, const std::string& shown) {
  const std::string why = p.domain_violation(value);
  if (why.empty()) return;
  tomlio::fail(key, shown, std::isfinite(value) ? p.name + " " + why : why);
}

const std::vector<std::string>& parameter_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const ParameterInfo& p : parameter_table()) v.push_back(p.name);
    return v;
  }();
  return names;
}

double get_parameter(const Scenario& s, const std::string& name) { return parameter_info(name).get(s); }

void set_parameter(Scenario& s, const std::string& name, double value, const std::string& key) {
  const std::string shown_key = key.empty() ? "parameter " + name : key;
  const ParameterInfo* p = find_parameter(name);
  if (!p) throw ScenarioError(unknown_parameter_message(shown_key, show_number(value)));
  check_parameter_value(*p, value, shown_key, show_number(value));
  p->field(s) = value;
}

std::vector<Bound> default_bounds() {
  std::vector<Bound> bounds;
  for (const ParameterInfo& p : parameter_table())
    if (p.default_bound) bounds.push_back({p.name, p.default_bound->first, p.default_bound->second});
  return bounds;
}

}  // namespace swarmc
