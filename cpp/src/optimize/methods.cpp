#include "swarmc/optimize/methods.hpp"

#include <algorithm>

namespace swarmc {
namespace {
[[noreturn]] void fail(const std::string& key, const std::string& value, const std::string& why) {
  throw ScenarioError(key + " = " + value + ": " + why);
}
}  // namespace

const std::vector<std::string>& optimizer_method_names() {
  static const std::vector<std::string> names = {"ga", "paper-ga"};
  return names;
}

void validate_optimizer_settings(const OptimizerSettings& o) {
  const std::vector<std::string>& methods = optimizer_method_names();
  if (std::find(methods.begin(), methods.end(), o.method) == methods.end())
    fail("optimizer.method", "\"" + o.method + "\"", "expected \"ga\" or \"paper-ga\"");
  if (o.seed < 0) fail("optimizer.seed", std::to_string(o.seed), "must not be negative");
  if (o.max_evaluations < 1)
    fail("optimizer.max_evaluations", std::to_string(o.max_evaluations), "must be at least 1");
  if (o.population && *o.population < 2)
    fail("optimizer.population", std::to_string(*o.population), "must be at least 2");
  if (o.bits && (*o.bits < 1 || *o.bits > 32))
    fail("optimizer.bits", std::to_string(*o.bits), "must be between 1 and 32");
  if (o.mutation_rate && !(*o.mutation_rate >= 0.0 && *o.mutation_rate <= 1.0))
    fail("optimizer.mutation_rate", show_number(*o.mutation_rate), "must be in [0, 1]");
  if (o.elitism && *o.elitism < 0)
    fail("optimizer.elitism", std::to_string(*o.elitism), "must not be negative");
  if (o.elitism && o.population && *o.elitism > *o.population)
    fail("optimizer.elitism", std::to_string(*o.elitism), "must not exceed the population");
  if (o.max_generations && *o.max_generations < 1)
    fail("optimizer.max_generations", std::to_string(*o.max_generations), "must be at least 1");
  if (o.tolerance && !(*o.tolerance >= 0.0))
    fail("optimizer.tolerance", show_number(*o.tolerance), "must not be negative");
}

}  // namespace swarmc
