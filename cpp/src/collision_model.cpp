#include <utility>

#include "swarmc/scenario.hpp"

namespace swarmc {

namespace {
// The one list of the collision models' names, for the reader, the writer and the reports.
constexpr std::pair<CollisionModel, const char*> kCollisionModelNames[] = {
    {CollisionModel::None, "none"},
    {CollisionModel::Lose, "lose"},
};
}  // namespace

const char* to_string(CollisionModel model) {
  for (const auto& [m, name] : kCollisionModelNames)
    if (m == model) return name;
  throw std::invalid_argument("collision model " + std::to_string(static_cast<int>(model)) + ": no such model");
}

std::optional<CollisionModel> parse_collision_model(std::string_view name) {
  for (const auto& [m, known] : kCollisionModelNames)
    if (name == known) return m;
  return std::nullopt;
}

std::vector<std::string> collision_model_names() {
  std::vector<std::string> names;
  for (const auto& entry : kCollisionModelNames) names.emplace_back(entry.second);
  return names;
}

}  // namespace swarmc
