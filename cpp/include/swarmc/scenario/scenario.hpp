// A scenario (docs/model.md#model-paper-scenario and #model-scenario-file): the swarm, the field, the horizon,
// the constraints and the optimiser's settings. Defaults are the paper's.
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "swarmc/model/model.hpp"
#include "swarmc/scenario/input_limits.hpp"
#include "swarmc/scenario/obstacle_field.hpp"
#include "swarmc/scenario/scenario_error.hpp"

namespace swarmc {

enum class FuelMetric { Work, DeltaV };
// Its name in scenarios and reports (one table of names, in fuel_metric.cpp).
const char* to_string(FuelMetric metric);
// std::nullopt for an unknown name.
std::optional<FuelMetric> parse_fuel_metric(std::string_view name);
// Every metric's name, in declaration order.
std::vector<std::string> fuel_metric_names();

// What a contact does (docs/model.md#model-collisions): nothing (the paper's), or the craft
// touching an obstacle or another craft is lost. Names: collision_model.cpp.
enum class CollisionModel { None, Lose };
const char* to_string(CollisionModel model);
std::optional<CollisionModel> parse_collision_model(std::string_view name);
std::vector<std::string> collision_model_names();

struct Launch {
  Vec3 center = Vec3::Zero();
  double radius = 4.0;
  Vec3 normal = Vec3(1.0, 0.0, 0.0);
};

// The values a number may take: finite, of a sign, and of a bounded magnitude.
struct NumberDomain {
  enum class Sign { Any, Positive, NonNegative };
  Sign sign = Sign::Any;
  double most = std::numeric_limits<double>::infinity();  // the largest magnitude
  double least = 0;  // the smallest magnitude of a positive value (0: any)

  // Why x lies outside ("must be finite", "must be at most 1e+06 in magnitude", ...), or "".
  std::string violation(double x) const;
  // The same for each component of v.
  std::string violation(const Vec3& v) const;
};

struct SimulationSettings {
  double t_final = 60.0;
  double rtol = 1e-8;
  double atol = 1e-10;
  std::int64_t output_count = 601;   // evenly spaced samples on [0, t_final] ...
  std::vector<double> output_times;  // ... unless this explicit sorted list is given
  FuelMetric fuel_metric = FuelMetric::Work;
  bool launch_from_rest = false;
};

struct Constraints {
  double min_separation = 1.0;  // defaults to twice the craft radius
  double min_clearance = 0.0;
  double formation_tolerance = 0.5;
  std::optional<double> max_craft_delta_v;  // each craft's delta-v budget [m/s]; none: no limit
  std::int64_t max_lost = 0;  // craft that may be lost (collisions model "lose")
};

struct Bound {
  std::string name;
  double lower, upper;
};

// What a robust candidate's fitness is over its training samples (docs/model.md#model-uncertainty).
enum class RobustObjective { Mean, Quantile, Cvar };
// Its name in scenarios and reports (one table of names, in robust_keys.cpp).
const char* to_string(RobustObjective objective);
// std::nullopt for an unknown name.
std::optional<RobustObjective> parse_robust_objective(std::string_view name);
// Every objective's name, in declaration order.
std::vector<std::string> robust_objective_names();

// The [optimizer.robust] table (docs/model.md#model-uncertainty): each candidate is
// simulated on the training samples 0..samples-1 of the scenario's
// [uncertainty] and judged by their statistics.
struct RobustSettings {
  RobustObjective objective = RobustObjective::Mean;
  double alpha = 0.9;                      // the quantile's level and CVaR's, in (0, 1)
  std::int64_t samples = 16;               // training samples, each a simulation
  double chance = 0.05;                    // feasible when the fraction of violating samples <= chance
  std::int64_t validation_samples = 256;   // the optimum's out-of-sample check after the run (0: none)
};

// The [optimizer] table; unset method options take the method's own defaults.
struct OptimizerSettings {
  std::string method = "ga";
  std::int64_t seed = 1;
  std::int64_t max_evaluations = 2000;
  std::optional<std::int64_t> population, bits, elitism, max_generations;
  std::optional<double> mutation_rate, tolerance;
  std::optional<double> ga_fraction;      // hybrid: the GA phase's share of max_evaluations
  std::optional<std::int64_t> local_runs;  // hybrid: local searches at most
  std::optional<std::int64_t> local_parallel;  // hybrid: local searches at once (one batch of their points)
  std::vector<Bound> bounds;  // the free parameters, in parameter_names() order
  std::optional<RobustSettings> robust;  // none: nominal optimisation (no [optimizer.robust] table)
};

// The [uncertainty] table (docs/model.md#model-uncertainty): an ensemble's size and seed,
// and the standard deviations of the dispersions (per axis, N(0, sigma^2)).
struct Uncertainty {
  std::int64_t samples = 64;
  std::int64_t seed = 1;
  double launch_position = 0, obstacle_position = 0, obstacle_velocity = 0;  // [m], [m], [m/s]
};

struct Scenario {
  double mass = 1.0;
  double craft_radius = 0.5;
  bool explicit_positions = false;  // true: positions given; false: count + launch circle
  Launch launch;
  std::vector<Vec3> positions;  // initial positions, always filled
  Field field;  // field.obstacles: the explicit [[obstacles]]
  std::vector<ObstacleFieldSpec> obstacle_fields;  // drawn particles, added by expanded()
  SimulationSettings simulation;
  CollisionModel collision_model = CollisionModel::None;
  Constraints constraints;
  OptimizerSettings optimizer;
  std::optional<Uncertainty> uncertainty;  // none: a deterministic scenario (no [uncertainty] table)

  std::size_t count() const { return positions.size(); }
  // The obstacles a run integrates: the explicit ones and every field's particles.
  std::size_t obstacle_count() const {
    std::size_t m = field.obstacles.size();
    for (const ObstacleFieldSpec& f : obstacle_fields) m += static_cast<std::size_t>(std::max<std::int64_t>(f.count, 0));
    return m;
  }
  // The output times: the explicit list, or output_count even samples.
  std::vector<double> output_times() const;
  // Throws ScenarioError naming the first invalid key and its value (every
  // key's check, in the key table's order: scenario_validation.cpp).
  void validate() const;
  // This scenario with every field's particles drawn and appended to
  // field.obstacles (its own obstacles first, then each field's in draw
  // order) and no fields left; itself when it has none. Throws ScenarioError
  // when a field cannot be drawn (obstacle_field.hpp).
  Scenario expanded() const;

  static Scenario paper();
};

// count samples evenly spaced on [0, t_final], the last one t_final exactly.
std::vector<double> even_output_times(double t_final, std::int64_t count);

// Craft i of n on the launch circle (docs/model.md#model-paper-scenario).
std::vector<Vec3> launch_positions(const Launch& launch, std::size_t n);

// Throws ScenarioError unless the times are finite, strictly increasing and in
// [0, t_final]; `key` names them in the message (key[i] = value: why).
void validate_output_times(const std::vector<double>& times, double t_final, const std::string& key);

// Reading and writing a scenario walk the key table (scenario_toml.cpp).
// Parses scenario TOML text; `source` names it in error messages.
Scenario parse_scenario(std::string_view text, std::string_view source = "<string>");
// The text of a scenario file; throws ScenarioError naming the path for
// anything but a regular file of at most kMaxScenarioFileBytes.
std::string read_scenario_file(const std::string& path);
Scenario load_scenario(const std::string& path);
// Full TOML text of a scenario; parse_scenario(to_toml(s)) gives s back.
std::string to_toml(const Scenario& s);

// A number as TOML writes it: shortest round-trip digits, and a ".0" on integral values.
std::string show_number(double x);
// Text for a message: itself when short, else its first characters and "..."
// (keys, values and paths in messages go through it, so none is echoed whole).
std::string abbreviated(std::string_view text, std::size_t max_chars = 80);

// Parameters that can be overridden by name and optimised (their table: parameters.hpp).
const std::vector<std::string>& parameter_names();
double get_parameter(const Scenario& s, const std::string& name);
// Throws ScenarioError for an unknown name or an invalid value.
// `key` names the value in messages (default "parameter NAME"; Python says "params.NAME").
void set_parameter(Scenario& s, const std::string& name, double value, const std::string& key = "");
// The paper's seven free parameters with their bounds (docs/model.md#model-optimisation).
std::vector<Bound> default_bounds();

}  // namespace swarmc
