// Reading TOML values for the scenario keys, and showing values in error
// messages ("key = value: why"). Internal to the scenario sources.
#pragma once

#include <cstdint>
#include <set>
#include <string>
#include <toml++/toml.h>

#include "swarmc/scenario/scenario.hpp"

namespace swarmc::tomlio {

[[noreturn]] void fail(const std::string& key, const std::string& value, const std::string& why);
// A value of the wrong type: a ScenarioTypeError.
[[noreturn]] void type_fail(const std::string& key, const toml::node& node, const std::string& why);

std::string show(double x);
std::string show(const Vec3& v);
// A TOML value, compactly (at most 80 characters).
std::string show(const toml::node& node);

// The typed values of a node; they throw naming the key and the value.
double read_number(const toml::node& node, const std::string& key);  // finite; integers accepted
std::int64_t read_integer(const toml::node& node, const std::string& key);
bool read_boolean(const toml::node& node, const std::string& key);
std::string read_string(const toml::node& node, const std::string& key);
Vec3 read_vec3(const toml::node& node, const std::string& key);

// Throw "key = value: why" unless the value (each component of v) lies in the domain.
void require_in(const NumberDomain& domain, const std::string& key, double x);
void require_in(const NumberDomain& domain, const std::string& key, const Vec3& v);

// Reads the keys of one table, remembering which were read so that the rest
// can be reported as unknown.
class TableReader {
 public:
  TableReader(const toml::table& table, std::string path) : table_(table), path_(std::move(path)) {}

  const toml::table& table() const { return table_; }
  // The full key of one of this table's keys ("simulation" + "rtol").
  std::string key(const std::string& name) const { return path_.empty() ? name : path_ + "." + name; }
  // The value, or nullptr when absent; either way the name counts as known.
  const toml::node* get(const std::string& name);
  // A sub-table, or nullptr when absent; a ScenarioTypeError if it is not a table.
  const toml::table* subtable(const std::string& name);
  // Throws naming the first key that was never asked for.
  void reject_unknown() const;

 private:
  const toml::table& table_;
  std::string path_;
  std::set<std::string> seen_;
};

}  // namespace swarmc::tomlio
