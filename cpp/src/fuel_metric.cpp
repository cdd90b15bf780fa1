#include <utility>

#include "swarmc/scenario.hpp"

namespace swarmc {

namespace {
// The one list of the metrics' names, for the reader, the writer and the reports.
constexpr std::pair<FuelMetric, const char*> kFuelMetricNames[] = {
    {FuelMetric::Work, "work"},
    {FuelMetric::DeltaV, "delta_v"},
};
}  // namespace

const char* to_string(FuelMetric metric) {
  for (const auto& [m, name] : kFuelMetricNames)
    if (m == metric) return name;
  throw std::invalid_argument("fuel metric " + std::to_string(static_cast<int>(metric)) + ": no such metric");
}

std::optional<FuelMetric> parse_fuel_metric(std::string_view name) {
  for (const auto& [m, known] : kFuelMetricNames)
    if (name == known) return m;
  return std::nullopt;
}

std::vector<std::string> fuel_metric_names() {
  std::vector<std::string> names;
  for (const auto& entry : kFuelMetricNames) names.emplace_back(entry.second);
  return names;
}

}  // namespace swarmc
