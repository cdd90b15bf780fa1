#include "name_table.hpp"
#include "swarmc/scenario/scenario.hpp"

namespace swarmc {

namespace {
// The one list of the metrics' names, for the reader, the writer and the reports.
constexpr std::pair<FuelMetric, const char*> kFuelMetricNames[] = {
    {FuelMetric::Work, "work"},
    {FuelMetric::DeltaV, "delta_v"},
};
}  // namespace

const char* to_string(FuelMetric metric) { return name_in(kFuelMetricNames, metric, "fuel metric"); }
std::optional<FuelMetric> parse_fuel_metric(std::string_view name) { return value_in(kFuelMetricNames, name); }
std::vector<std::string> fuel_metric_names() { return names_in(kFuelMetricNames); }

}  // namespace swarmc
