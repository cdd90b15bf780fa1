#include "swarmc/scenario/parameters.hpp"

#include <cmath>

#include "number_domains.hpp"
#include "toml_reader.hpp"

namespace swarmc {

namespace {

NumberDomain domain_of(ParameterDomain kind) {
  switch (kind) {
    case ParameterDomain::LengthScale: return tomlio::length_scale();
    case ParameterDomain::Speed: return tomlio::speed();
    case ParameterDomain::Value: break;
  }
  return tomlio::field_parameter();
}

ParameterInfo info_of(std::size_t slot) {
  const ParameterEntry& e = kParameterList[slot];
  const std::string name(e.name);
  std::optional<std::pair<double, double>> bound;
  if (e.default_bound) bound = std::pair{e.default_bound->lower, e.default_bound->upper};
  // Potential's members are the [potential] keys; the travel velocity's components share motion.velocity.
  return {name, e.member ? "potential." + name : "motion.velocity",
          [slot](Scenario& s) -> double& { return parameter_value(s.field, slot); }, domain_of(e.domain), bound,
          std::string(e.meaning)};
}

}  // namespace

// The model's list (parameter_list.hpp), as the scenario names, checks and bounds it.
const std::vector<ParameterInfo>& parameter_table() {
  static const std::vector<ParameterInfo> table = [] {
    std::vector<ParameterInfo> t;
    for (std::size_t slot = 0; slot < kParameterCount; ++slot) t.push_back(info_of(slot));
    return t;
  }();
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
