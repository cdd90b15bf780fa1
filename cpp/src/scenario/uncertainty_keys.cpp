// The [uncertainty] keys (docs/model.md#model-uncertainty). The table is optional as a
// whole: any of its keys (or an empty [uncertainty]) makes the scenario carry
// one, with the remaining keys at their defaults; without it, none is written
// or checked. Each key is built for the Uncertainty struct by the common
// builders and lifted onto the Scenario (in_optional_table).
#include <limits>

#include "key_builders.hpp"
#include "shaped_keys.hpp"

namespace swarmc::tomlio {

void add_uncertainty_keys(std::vector<ScenarioKey>& keys) {
  const NumberDomain length_sigma = coordinate(Sign::NonNegative);
  const NumberDomain speed_sigma{Sign::NonNegative, kMaxSpeed};
  std::vector<KeyEntry<Uncertainty>> table = {
      bounded_integer_key<Uncertainty>("uncertainty.samples", "ensemble size S (samples 0..S-1)", "16",
                                       [](auto& u) -> auto& { return u.samples; }, 1, kMaxSamples),
      bounded_integer_key<Uncertainty>("uncertainty.seed",
                                       "seed of the dispersions: sample s is a pure function of (seed, s)", "7",
                                       [](auto& u) -> auto& { return u.seed; }, 0,
                                       std::numeric_limits<std::int64_t>::max()),
      number_key<Uncertainty>("uncertainty.launch_position",
                              "sigma of each craft's launch offset, per axis [m]", "0.02",
                              [](auto& u) -> auto& { return u.launch_position; }, length_sigma),
      number_key<Uncertainty>("uncertainty.obstacle_position",
                              "sigma of each obstacle's initial position offset, per axis [m]", "0.5",
                              [](auto& u) -> auto& { return u.obstacle_position; }, length_sigma),
      number_key<Uncertainty>("uncertainty.obstacle_velocity",
                              "sigma added to each obstacle's velocity, per axis [m/s]", "0.02",
                              [](auto& u) -> auto& { return u.obstacle_velocity; }, speed_sigma),
  };
  for (KeyEntry<Uncertainty>& k : table)
    keys.push_back(in_optional_table(std::move(k), [](auto& s) -> auto& { return s.uncertainty; }));
}

}  // namespace swarmc::tomlio
