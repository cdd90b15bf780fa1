// The errors of a scenario's values. Apart from the scenario's types, so that
// what checks a value below the scenario (an obstacle field's draw) can throw them.
#pragma once

#include <stdexcept>

namespace swarmc {

// An invalid scenario value; the message names the key and the value.
class ScenarioError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};
// A value of the wrong type (a string where a number belongs, ...).
class ScenarioTypeError : public ScenarioError {
 public:
  using ScenarioError::ScenarioError;
};

}  // namespace swarmc
