#include "name_table.hpp"
#include "swarmc/scenario/scenario.hpp"

namespace swarmc {

namespace {
// The one list of the collision models' names, for the reader, the writer and the reports.
constexpr std::pair<CollisionModel, const char*> kCollisionModelNames[] = {
    {CollisionModel::None, "none"},
    {CollisionModel::Lose, "lose"},
};
}  // namespace

const char* to_string(CollisionModel model) { return name_in(kCollisionModelNames, model, "collision model"); }
std::optional<CollisionModel> parse_collision_model(std::string_view name) {
  return value_in(kCollisionModelNames, name);
}
std::vector<std::string> collision_model_names() { return names_in(kCollisionModelNames); }

}  // namespace swarmc
