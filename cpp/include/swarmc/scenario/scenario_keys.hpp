// The scenario keys (docs/model.md#model-scenario-file), one entry each: the reader,
// to_toml and Scenario::validate all walk this table, so that adding a key
// means one entry here plus its struct field. Keys of special shapes
// (swarm.positions, [[obstacles]], simulation.outputs, optimizer.bounds, ...)
// are entries too, with their own hooks. An entry's type: key_entry.hpp; the
// keys inside one [[obstacles]] or [[obstacle_fields]] table, which every
// walker of this table walks too (the reader, the docs' reference):
// obstacle_keys.hpp, included here.
#pragma once

#include <vector>

#include "swarmc/scenario/key_entry.hpp"
#include "swarmc/scenario/obstacle_keys.hpp"

namespace swarmc {

// Every scenario key, in the order they are read, written and validated.
const std::vector<ScenarioKey>& scenario_keys();

}  // namespace swarmc
