// The scenario keys (MODEL.md section 6), one entry each: the reader,
// to_toml and Scenario::validate all walk this table, so that adding a key
// means one entry here plus its struct field. Keys of special shapes
// (swarm.positions, [[obstacles]], simulation.outputs, optimizer.bounds, ...)
// are entries too, with their own hooks.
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
  Defaulted,  // the paper scenario's value (MODEL.md sections 4 and 6)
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

// Every scenario key, in the order they are read, written and validated.
const std::vector<ScenarioKey>& scenario_keys();
// The keys of one [[obstacles]] table.
const std::vector<ObstacleKey>& obstacle_keys();
// The keys of one [[obstacle_fields]] table.
const std::vector<ObstacleFieldKey>& obstacle_field_keys();

}  // namespace swarmc
