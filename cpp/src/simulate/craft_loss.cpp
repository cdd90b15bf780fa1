// What a run's losses mean for its series: the loss times, and the velocities
// of the craft flying at each sample.
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

#include "swarmc/model/model.hpp"
#include "swarmc/simulate/simulation_result.hpp"

namespace swarmc {

const char* to_string(LossCause cause) {
  switch (cause) {
    case LossCause::Obstacle: return "obstacle";
    case LossCause::Craft: return "craft";
  }
  throw std::invalid_argument("loss cause " + std::to_string(static_cast<int>(cause)) + ": no such cause");
}

std::vector<double> SimulationResult::loss_times() const {
  std::vector<double> times(craft, std::numeric_limits<double>::infinity());
  for (const Loss& loss : lost) times[loss.craft] = loss.time;
  return times;
}

std::vector<double> SimulationResult::velocities() const {
  const std::size_t dim = 3 * craft;
  std::vector<double> v(positions.size(), 0.0);
  if (lost.empty()) {
    FieldKernel kernel(field, craft, pair_cutoff, obstacle_cutoffs);
    for (std::size_t k = 0; k < t.size(); ++k) kernel.velocity(t[k], &positions[k * dim], &v[k * dim]);
    return v;
  }
  // The flying craft change only at losses: one kernel per set of them.
  const std::vector<double> lost_at = loss_times();
  std::optional<FieldKernel> kernel;
  std::vector<std::size_t> flying;
  std::vector<double> x, vf;
  for (std::size_t k = 0; k < t.size(); ++k) {
    std::vector<std::size_t> now;
    for (std::size_t i = 0; i < craft; ++i)
      if (t[k] < lost_at[i]) now.push_back(i);
    if (!kernel || now != flying) {
      flying = std::move(now);
      kernel.emplace(field, flying.size(), pair_cutoff, obstacle_cutoffs);
      x.resize(3 * flying.size());
      vf.resize(3 * flying.size());
    }
    if (flying.empty()) continue;
    for (std::size_t i = 0; i < flying.size(); ++i)
      for (std::size_t a = 0; a < 3; ++a) x[3 * i + a] = positions[k * dim + 3 * flying[i] + a];
    kernel->velocity(t[k], x.data(), vf.data());
    for (std::size_t i = 0; i < flying.size(); ++i)
      for (std::size_t a = 0; a < 3; ++a) v[k * dim + 3 * flying[i] + a] = vf[3 * i + a];
  }
  return v;
}

}  // namespace swarmc
