// Building a scenario from an already-parsed TOML table (the Python bindings
// turn a dict into one), with the same validation as a file.
#pragma once

#include <toml++/toml.h>

#include "swarmc/scenario/scenario.hpp"

namespace swarmc {
Scenario scenario_from_table(const toml::table& table);
// The TOML table of scenario text or a scenario file (the file read with the
// checks of read_scenario_file), before it becomes a scenario: the CLI edits
// it (--set, --bounds). Syntax errors are ScenarioErrors naming the line.
toml::table parse_scenario_table(std::string_view text, std::string_view source);
toml::table load_scenario_table(const std::string& path);
}
