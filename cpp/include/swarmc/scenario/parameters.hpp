// The parameters that can be overridden by name and optimised (docs/model.md
// #model-optimisation): the model's list (swarmc/model/parameter_list.hpp) with each
// one's scenario key, accessor and domain, from which parameter_names(),
// get_parameter, set_parameter, default_bounds(), the [potential] keys and
// the bounds checks are all derived.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "swarmc/scenario/scenario.hpp"

namespace swarmc {

struct ParameterInfo {
  std::string name;  // "C_h"
  // The scenario key users see in messages: "potential.C_h"; the components
  // of the travel velocity are all "motion.velocity".
  std::string key;
  std::function<double&(Scenario&)> field;
  NumberDomain domain;  // finite, bounded in magnitude, and positive for length scales
  std::optional<std::pair<double, double>> default_bound;  // the paper's seven have one
  std::string meaning;  // one line: "hyperbolic term's strength"

  double get(const Scenario& s) const;
  // Why x lies outside the domain ("must be finite", "must be positive", ...), or "".
  std::string domain_violation(double x) const { return domain.violation(x); }
};

// In the canonical order (that of parameter_names() and optimizer.bounds).
const std::vector<ParameterInfo>& parameter_table();
// nullptr for an unknown name.
const ParameterInfo* find_parameter(const std::string& name);
// Throws ScenarioError for an unknown name, listing the known ones.
const ParameterInfo& parameter_info(const std::string& name);
// "key = value: unknown parameter (expected one of a, b, ...)".
std::string unknown_parameter_message(const std::string& key, const std::string& value);
// Throws ScenarioError "key = shown: why" unless value is in p's domain;
// `shown` may be more than the value (a pair of bounds), so the message names p.
void check_parameter_value(const ParameterInfo& p, double value, const std::string& key, const std::string& shown);

}  // namespace swarmc
