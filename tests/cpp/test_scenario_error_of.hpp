// Shared by the scenario tests.
#pragma once

#include <string>

#include "swarmc/scenario/scenario.hpp"

// The error message for a scenario text, or "" when it loads.
inline std::string error_of(const std::string& text) {
  try {
    swarmc::parse_scenario(text, "test.toml");
  } catch (const swarmc::ScenarioError& e) {
    return e.what();
  }
  return "";
}
