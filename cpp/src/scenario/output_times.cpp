#include <algorithm>
#include <cmath>

#include "swarmc/scenario/scenario.hpp"
#include "toml_reader.hpp"

namespace swarmc {

std::vector<double> even_output_times(double t_final, std::int64_t count) {
  std::vector<double> t(static_cast<std::size_t>(std::max<std::int64_t>(count, 0)));
  // The last sample is t_final exactly, not the rounded product.
  for (std::int64_t i = 0; i < count; ++i)
    t[static_cast<std::size_t>(i)] =
        i == count - 1 ? t_final : t_final * static_cast<double>(i) / static_cast<double>(count - 1);
  return t;
}

std::vector<double> Scenario::output_times() const {
  if (!simulation.output_times.empty()) return simulation.output_times;
  return even_output_times(simulation.t_final, simulation.output_count);
}

void validate_output_times(const std::vector<double>& times, double t_final, const std::string& key) {
  using tomlio::fail;
  using tomlio::show;
  for (std::size_t i = 0; i < times.size(); ++i) {
    const double ti = times[i];
    const std::string key_i = key + "[" + std::to_string(i) + "]";
    if (!std::isfinite(ti)) fail(key_i, show(ti), "must be finite");
    if (ti < 0.0 || ti > t_final) fail(key_i, show(ti), "outside [0, t_final = " + show(t_final) + "]");
    if (i > 0 && !(ti > times[i - 1]))
      fail(key_i, show(ti), "output times must be strictly increasing (previous " + show(times[i - 1]) + ")");
  }
}

}  // namespace swarmc
