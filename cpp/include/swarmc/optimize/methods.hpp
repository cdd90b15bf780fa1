// The optimiser methods a scenario may name, and the checks of its
// [optimizer] table that depend on the method. Scenario validation reads
// this file; it names no optimiser class (the factory is in registry.hpp).
#pragma once

#include <string>
#include <vector>

#include "swarmc/scenario.hpp"

namespace swarmc {

// The names accepted as optimizer.method, in the order the docs list them.
const std::vector<std::string>& optimizer_method_names();

// Throws ScenarioError naming the first invalid [optimizer] key and its value.
void validate_optimizer_settings(const OptimizerSettings& settings);

}  // namespace swarmc
