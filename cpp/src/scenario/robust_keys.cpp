// The [optimizer.robust] keys (docs/model.md#model-uncertainty) and the robust objectives'
// names. Like [uncertainty], the table is optional as a whole (absent:
// nominal optimisation); its keys are built for the RobustSettings struct and
// lifted onto the scenario's optimizer.robust.
#include <utility>

#include "key_builders.hpp"
#include "name_table.hpp"
#include "shaped_keys.hpp"

namespace swarmc {

namespace {
// The one list of the objectives' names, for the reader, the writer and the reports.
constexpr std::pair<RobustObjective, const char*> kRobustObjectiveNames[] = {
    {RobustObjective::Mean, "mean"},
    {RobustObjective::Quantile, "quantile"},
    {RobustObjective::Cvar, "cvar"},
};
}  // namespace

const char* to_string(RobustObjective objective) {
  return name_in(kRobustObjectiveNames, objective, "robust objective");
}
std::optional<RobustObjective> parse_robust_objective(std::string_view name) {
  return value_in(kRobustObjectiveNames, name);
}
std::vector<std::string> robust_objective_names() { return names_in(kRobustObjectiveNames); }

namespace tomlio {
namespace {

KeyEntry<RobustSettings> objective_key() {
  KeyEntry<RobustSettings> k = choice_key<RobustSettings>(
      "optimizer.robust.objective", "a candidate's fitness over its training samples", robust_objective_names(),
      show_quoted(to_string(RobustObjective::Cvar)), [](auto& r) -> auto& { return r.objective; },
      parse_robust_objective, [](RobustObjective o) { return std::string(to_string(o)); });
  k.invalid_examples = {"\"median\"", "3"};
  return k;
}

// A float key in [0, 1] (or (0, 1) when `open`).
template <class Field>
KeyEntry<RobustSettings> fraction_key(std::string path, std::string help, std::string example, Field field,
                                      bool open) {
  KeyEntry<RobustSettings> k =
      value_key<RobustSettings>(std::move(path), "float", std::move(help), std::move(example), field, read_number,
                                show_float);
  k.invalid_examples = {"nan", "-0.5", "1.5"};
  if (open) k.invalid_examples.insert(k.invalid_examples.end(), {"0.0", "1.0"});
  k.check = [field, open](const RobustSettings& r, const std::string& key) {
    const double x = field(r);
    const bool inside = open ? (x > 0.0 && x < 1.0) : (x >= 0.0 && x <= 1.0);
    if (!inside) fail(key, show(x), open ? "must be in (0, 1)" : "must be in [0, 1]");
  };
  return k;
}

}  // namespace

void add_robust_keys(std::vector<ScenarioKey>& keys) {
  std::vector<KeyEntry<RobustSettings>> table = {
      objective_key(),
      fraction_key("optimizer.robust.alpha", "level of the quantile and CVaR objectives", "0.75",
                   [](auto& r) -> auto& { return r.alpha; }, true),
      bounded_integer_key<RobustSettings>("optimizer.robust.samples",
                                          "training samples 0..S-1 of [uncertainty], the same for every candidate",
                                          "8", [](auto& r) -> auto& { return r.samples; }, 1, kMaxSamples),
      fraction_key("optimizer.robust.chance", "feasible when the fraction of violating training samples <= chance",
                   "0.1", [](auto& r) -> auto& { return r.chance; }, false),
      bounded_integer_key<RobustSettings>("optimizer.robust.validation_samples",
                                          "the optimum's independent validation samples after the run (0: none)",
                                          "64", [](auto& r) -> auto& { return r.validation_samples; }, 0,
                                          kMaxSamples),
  };
  for (KeyEntry<RobustSettings>& k : table) {
    ScenarioKey lifted = in_optional_table(std::move(k), [](auto& s) -> auto& { return s.optimizer.robust; });
    keys.push_back(std::move(lifted));
  }
  // The table samples the scenario's dispersions: its first key checks that there are some.
  ScenarioKey& first = keys[keys.size() - table.size()];
  first.check = [](const Scenario& s, const std::string&) {
    if (s.optimizer.robust && !s.uncertainty)
      fail("optimizer.robust", "{ samples = " + std::to_string(s.optimizer.robust->samples) + ", ... }",
           "needs an [uncertainty] table (the dispersions its samples draw)");
  };
}

}  // namespace tomlio
}  // namespace swarmc
