// Building a scenario from an already-parsed TOML table (the Python bindings
// turn a dict into one), with the same validation as a file.
#pragma once

#include <toml++/toml.h>

#include "swarmc/scenario.hpp"

namespace swarmc {
Scenario scenario_from_table(const toml::table& table);
}
