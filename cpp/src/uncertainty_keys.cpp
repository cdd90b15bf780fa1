// The [uncertainty] keys (MODEL.md section 7). The table is optional as a
// whole: any of its keys (or an empty [uncertainty]) makes the scenario carry
// one, with the remaining keys at their defaults; without it, none is written
// or checked. Each key is built for the Uncertainty struct by the common
// builders and lifted onto the Scenario here.
#include <limits>
#include <ostream>

#include "key_builders.hpp"
#include "shaped_keys.hpp"

namespace swarmc::tomlio {

namespace {

// `k` (a key of the Uncertainty struct) as a key of the scenario's optional table.
ScenarioKey in_uncertainty_table(KeyEntry<Uncertainty> k) {
  ScenarioKey lifted = key_entry<Scenario>(k.path, k.type, k.help, k.example);
  lifted.presence = k.presence;
  lifted.invalid_examples = k.invalid_examples;
  lifted.read = [read = k.read](const toml::node* n, const toml::table* table, const std::string& key, Scenario& s) {
    if (!table) return;  // no [uncertainty] table: a deterministic scenario
    if (!s.uncertainty) s.uncertainty.emplace();
    read(n, table, key, *s.uncertainty);
  };
  lifted.write = [write = k.write](const Scenario& s, std::ostream& os) {
    if (s.uncertainty) write(*s.uncertainty, os);
  };
  if (k.check)
    lifted.check = [check = k.check](const Scenario& s, const std::string& key) {
      if (s.uncertainty) check(*s.uncertainty, key);
    };
  return lifted;
}

// An integer key of the table with the range [least, most].
template <class Field>
KeyEntry<Uncertainty> bounded_integer_key(std::string path, std::string help, std::string example, Field field,
                                          std::int64_t least, std::int64_t most) {
  KeyEntry<Uncertainty> k = integer_key<Uncertainty>(std::move(path), std::move(help), std::move(example), field);
  k.invalid_examples = {std::to_string(least - 1), "2.5"};
  if (most < std::numeric_limits<std::int64_t>::max()) k.invalid_examples.push_back(std::to_string(most + 1));
  k.check = [field, least, most](const Uncertainty& u, const std::string& key) {
    const std::int64_t value = field(u);
    if (value < least) fail(key, std::to_string(value), "must be at least " + std::to_string(least));
    if (value > most) fail(key, std::to_string(value), "must be at most " + std::to_string(most));
  };
  return k;
}

}  // namespace

void add_uncertainty_keys(std::vector<ScenarioKey>& keys) {
  const NumberDomain length_sigma = coordinate(Sign::NonNegative);
  const NumberDomain speed_sigma{Sign::NonNegative, kMaxSpeed};
  std::vector<KeyEntry<Uncertainty>> table = {
      bounded_integer_key("uncertainty.samples", "ensemble size S (samples 0..S-1)", "16",
                          [](auto& u) -> auto& { return u.samples; }, 1, kMaxSamples),
      bounded_integer_key("uncertainty.seed", "seed of the dispersions: sample s is a pure function of (seed, s)",
                          "7", [](auto& u) -> auto& { return u.seed; }, 0,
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
  for (KeyEntry<Uncertainty>& k : table) keys.push_back(in_uncertainty_table(std::move(k)));
}

}  // namespace swarmc::tomlio
