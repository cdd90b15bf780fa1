// A choice's names as one table of (value, name) pairs, and the three lookups
// every named enum of a scenario needs. Internal to the scenario sources.
#pragma once

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace swarmc {

template <class Enum, std::size_t N>
using NameTable = std::pair<Enum, const char*>[N];

// The name of `value`; `what` names the choice in the error for a value not in the table.
template <class Enum, std::size_t N>
const char* name_in(const NameTable<Enum, N>& table, Enum value, const char* what) {
  for (const auto& [v, name] : table)
    if (v == value) return name;
  throw std::invalid_argument(std::string(what) + " " + std::to_string(static_cast<int>(value)) + ": no such " + what);
}

// std::nullopt for an unknown name.
template <class Enum, std::size_t N>
std::optional<Enum> value_in(const NameTable<Enum, N>& table, std::string_view name) {
  for (const auto& [v, known] : table)
    if (name == known) return v;
  return std::nullopt;
}

// Every name, in the table's order.
template <class Enum, std::size_t N>
std::vector<std::string> names_in(const NameTable<Enum, N>& table) {
  std::vector<std::string> names;
  for (const auto& entry : table) names.emplace_back(entry.second);
  return names;
}

}  // namespace swarmc
