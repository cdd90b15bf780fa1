// The keys inside one [[obstacles]] table and inside one [[obstacle_fields]]
// table: the scenario's array keys (shaped_keys.cpp) read, write and check
// each element by them.
#pragma once

#include <vector>

#include "swarmc/scenario/key_entry.hpp"

namespace swarmc {

// The keys of one [[obstacles]] table.
const std::vector<ObstacleKey>& obstacle_keys();
// The keys of one [[obstacle_fields]] table.
const std::vector<ObstacleFieldKey>& obstacle_field_keys();

}  // namespace swarmc
