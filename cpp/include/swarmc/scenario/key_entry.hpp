// One entry of a key table (docs/model.md#model-scenario-file): a key's path, type, help and
// examples, and how it is read, written and checked. Apart from the tables
// themselves (scenario_keys.hpp, obstacle_keys.hpp), so that the builders of
// entries and the tables built from them need not know each other.
#pragma once

#include <functional>
#include <iosfwd>
#include <string>
#include <toml++/toml.h>
#include <vector>

#include "swarmc/scenario/scenario.hpp"

namespace swarmc {

// What a missing key means.
enum class Presence {
  Defaulted,  // the paper scenario's value (docs/model.md#model-paper-scenario and #model-scenario-file)
  Optional,   // unset: the optimiser method's own default
  Required,   // must be given
};

// How the key's value is written.
enum class KeyShape {
  Value,          // name = value
  Table,          // [path] with entries of its own (optimizer.bounds)
  ArrayOfTables,  // [[path]], one table per element (obstacles)
};

template <class Owner>
struct KeyEntry {
  std::string path;  // "simulation.rtol"; for an obstacle's keys, the name inside one obstacle
  std::string type;  // as users see it: "float", "integer", "array of 3 floats", ...
  std::string help;  // one line
  Presence presence = Presence::Defaulted;
  KeyShape shape = KeyShape::Value;
  std::string example;                        // a valid value other than the default, as TOML
  std::vector<std::string> invalid_examples;  // values (as TOML) that are rejected

  // Reads `value` (nullptr when the key is missing; `parent` is nullptr when
  // its whole table is) into the owner. `key` is the full key for messages.
  std::function<void(const toml::node* value, const toml::table* parent, const std::string& key, Owner&)> read;
  // Writes the key's TOML lines (nothing when it has no value to write).
  std::function<void(const Owner&, std::ostream&)> write;
  // Throws ScenarioError "key = value: why" when the value is outside the domain (may be empty).
  std::function<void(const Owner&, const std::string& key)> check;

  // The table holding the key ("simulation"; "" at the top level) and its name in it ("rtol").
  std::string table() const {
    const auto dot = path.rfind('.');
    return dot == std::string::npos ? std::string() : path.substr(0, dot);
  }
  std::string name() const {
    const auto dot = path.rfind('.');
    return dot == std::string::npos ? path : path.substr(dot + 1);
  }
};

using ScenarioKey = KeyEntry<Scenario>;
using ObstacleKey = KeyEntry<Obstacle>;
using ObstacleFieldKey = KeyEntry<ObstacleFieldSpec>;

}  // namespace swarmc
