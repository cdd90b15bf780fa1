// The scenario keys whose values have a shape of their own (a list of craft,
// an array of obstacle tables, a count or a list of times, a named enum, a
// table of bounds). Internal: scenario_keys() lists them with the rest.
#pragma once

#include <vector>

#include "swarmc/scenario/key_entry.hpp"

namespace swarmc::tomlio {

ScenarioKey swarm_count_key();
ScenarioKey swarm_positions_key();
ScenarioKey obstacles_key();
ScenarioKey obstacle_fields_key();
ScenarioKey simulation_outputs_key();
ScenarioKey fuel_metric_key();
ScenarioKey collision_model_key();
ScenarioKey min_separation_key();
ScenarioKey optimizer_bounds_key();
// The keys of the optional [uncertainty] table (uncertainty_keys.cpp).
void add_uncertainty_keys(std::vector<ScenarioKey>& keys);
// The keys of the optional [optimizer.robust] table (robust_keys.cpp).
void add_robust_keys(std::vector<ScenarioKey>& keys);

}  // namespace swarmc::tomlio
