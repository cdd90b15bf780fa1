#include "swarmc/scenario/scenario_keys.hpp"

#include "key_builders.hpp"
#include "shaped_keys.hpp"
#include "swarmc/scenario/optimizer_methods.hpp"
#include "swarmc/scenario/parameters.hpp"

namespace swarmc {

namespace {
using namespace tomlio;

bool on_launch_circle(const Scenario& s) { return !s.explicit_positions; }

// The domain checks of the parameters stored at `key` (the [potential]
// entries, and the three components of motion.velocity).
void check_parameters_at(const Scenario& s, const std::string& key) {
  for (const ParameterInfo& p : parameter_table()) {
    if (p.key != key) continue;
    const double x = p.get(s);
    const std::string why = p.domain_violation(x);
    if (!why.empty()) fail(key, show(x), why);
  }
}

// One [potential] entry per parameter the table keeps there.
void add_potential_keys(std::vector<ScenarioKey>& keys) {
  const Scenario defaults;
  for (const ParameterInfo& p : parameter_table()) {
    if (p.key.rfind("potential.", 0) != 0) continue;
    const std::string help = "potential parameter " + p.name + ": " + p.meaning + " (docs/model.md#model-dynamics)";
    ScenarioKey k = key_entry<Scenario>(p.key, "float", help, show(p.get(defaults) + 0.5));
    k.invalid_examples = domain_counterexamples(p.domain);
    const auto field = p.field;
    k.read = [field](const toml::node* n, const toml::table*, const std::string& key, Scenario& s) {
      if (n) field(s) = read_number(*n, key);
    };
    k.write = [&p](const Scenario& s, std::ostream& os) { os << p.name << " = " << show(p.get(s)) << "\n"; };
    k.check = check_parameters_at;
    keys.push_back(std::move(k));
  }
}

// A per-craft propellant budget; unset means no limit.
ScenarioKey max_craft_delta_v_key() {
  ScenarioKey k = optional_number_key<Scenario>(
      "constraints.max_craft_delta_v", "largest delta-v any one craft may spend [m/s] (default: no limit)", "2.5",
      [](auto& s) -> auto& { return s.constraints.max_craft_delta_v; });
  k.check = [](const Scenario& s, const std::string& key) {
    const auto& budget = s.constraints.max_craft_delta_v;
    if (budget) require_in(unbounded(Sign::NonNegative), key, *budget);
  };
  k.invalid_examples.push_back("-1.0");
  return k;
}

// Losses allowed under collisions model "lose"; 0 (the default) makes any loss infeasible.
ScenarioKey max_lost_key() {
  ScenarioKey k = integer_key<Scenario>("constraints.max_lost",
                                        "most craft that may be lost (collisions model \"lose\")", "2",
                                        [](auto& s) -> auto& { return s.constraints.max_lost; });
  k.check = [](const Scenario& s, const std::string& key) {
    if (s.constraints.max_lost < 0) fail(key, show_integer(s.constraints.max_lost), "must not be negative");
  };
  k.invalid_examples = {"-1", "1.5"};
  // Written only when set, so that scenarios from before the key keep their text.
  return only_when(std::move(k), [](const Scenario& s) { return s.constraints.max_lost != 0; });
}

std::vector<ScenarioKey> make_scenario_keys() {
  std::vector<ScenarioKey> keys = {
      number_key<Scenario>("swarm.mass", "mass of each craft", "2.0", [](auto& s) -> auto& { return s.mass; },
                           NumberDomain{Sign::Positive, kMaxMass}),
      number_key<Scenario>("swarm.radius", "radius of each craft", "0.25",
                           [](auto& s) -> auto& { return s.craft_radius; }, coordinate(Sign::NonNegative)),
      swarm_count_key(),
      only_when(vec3_key<Scenario>("swarm.launch.center", "centre of the launch circle", "[1.0, 2.0, 3.0]",
                                   [](auto& s) -> auto& { return s.launch.center; }, coordinate()),
                on_launch_circle),
      only_when(number_key<Scenario>("swarm.launch.radius", "radius of the launch circle", "3.0",
                                     [](auto& s) -> auto& { return s.launch.radius; }, coordinate(Sign::NonNegative)),
                on_launch_circle),
  };
  // A direction: any non-zero length within the coordinates' bound (it is normalised without overflow).
  ScenarioKey normal =
      vec3_key<Scenario>("swarm.launch.normal", "normal of the launch circle's plane", "[0.0, 0.0, 1.0]",
                         [](auto& s) -> auto& { return s.launch.normal; }, coordinate());
  normal.invalid_examples.push_back("[0.0, 0.0, 0.0]");
  normal.check = [check = std::move(normal.check)](const Scenario& s, const std::string& key) {
    check(s, key);
    if (s.launch.normal == Vec3::Zero()) fail(key, show(s.launch.normal), "must not be zero");
  };
  keys.push_back(only_when(std::move(normal), on_launch_circle));
  keys.push_back(swarm_positions_key());

  add_potential_keys(keys);

  keys.push_back(vec3_key<Scenario>("motion.center", "c_0, the virtual leader at t = 0", "[1.0, 0.0, 0.0]",
                                    [](auto& s) -> auto& { return s.field.center; }, coordinate()));
  ScenarioKey velocity =
      vec3_key<Scenario>("motion.velocity", "u_c, the swarm's travel velocity", "[0.5, 0.0, 0.0]",
                         [](auto& s) -> auto& { return s.field.velocity; }, speed());
  velocity.check = check_parameters_at;  // its components are the parameters u_x, u_y, u_z
  keys.push_back(std::move(velocity));

  keys.push_back(obstacles_key());
  keys.push_back(obstacle_fields_key());

  ScenarioKey rtol = number_key<Scenario>("simulation.rtol", "relative tolerance of the integrator", "1e-06",
                                          [](auto& s) -> auto& { return s.simulation.rtol; },
                                          NumberDomain{Sign::Positive, 1.0, kMinRelativeTolerance});
  rtol.invalid_examples.push_back("1.0");
  rtol.check = [check = std::move(rtol.check)](const Scenario& s, const std::string& key) {
    check(s, key);
    if (s.simulation.rtol >= 1.0) fail(key, show(s.simulation.rtol), "must be below 1");
  };
  keys.insert(keys.end(), {
      number_key<Scenario>("simulation.t_final", "the horizon t_f", "30.0",
                           [](auto& s) -> auto& { return s.simulation.t_final; },
                           NumberDomain{Sign::Positive, kMaxFinalTime, kMinFinalTime}),
      std::move(rtol),
      number_key<Scenario>("simulation.atol", "absolute tolerance of the integrator", "1e-09",
                           [](auto& s) -> auto& { return s.simulation.atol; },
                           NumberDomain{Sign::Positive, unbounded().most, kMinAbsoluteTolerance}),
      simulation_outputs_key(),
      fuel_metric_key(),
      boolean_key<Scenario>("simulation.launch_from_rest", "craft start at rest instead of on the field", "true",
                            [](auto& s) -> auto& { return s.simulation.launch_from_rest; }),
      collision_model_key(),
      min_separation_key(),
      number_key<Scenario>("constraints.min_clearance", "smallest allowed clearance from the obstacles", "0.25",
                           [](auto& s) -> auto& { return s.constraints.min_clearance; }, unbounded()),
      number_key<Scenario>("constraints.formation_tolerance", "largest allowed final formation error", "0.25",
                           [](auto& s) -> auto& { return s.constraints.formation_tolerance; },
                           unbounded(Sign::NonNegative)),
      max_craft_delta_v_key(),
      max_lost_key(),
  });

  add_uncertainty_keys(keys);

  ScenarioKey method = string_key<Scenario>("optimizer.method", "the optimiser (docs/model.md#model-optimisation)",
                                            "\"paper-ga\"", [](auto& s) -> auto& { return s.optimizer.method; });
  method.invalid_examples = {"\"annealing\"", "1"};
  // The checks of every [optimizer] key depend on the method, so they live with the methods.
  method.check = [](const Scenario& s, const std::string&) { validate_optimizer_settings(s.optimizer); };
  auto with_invalid = [](ScenarioKey k, std::vector<std::string> invalid) {
    k.invalid_examples.insert(k.invalid_examples.end(), invalid.begin(), invalid.end());
    return k;
  };
  keys.insert(keys.end(), {
      std::move(method),
      with_invalid(integer_key<Scenario>("optimizer.seed", "random seed", "7",
                                         [](auto& s) -> auto& { return s.optimizer.seed; }),
                   {"-1"}),
      with_invalid(integer_key<Scenario>("optimizer.max_evaluations", "simulation budget", "500",
                                         [](auto& s) -> auto& { return s.optimizer.max_evaluations; }),
                   {"0"}),
      with_invalid(optional_integer_key<Scenario>("optimizer.population", "population size", "9",
                                                  [](auto& s) -> auto& { return s.optimizer.population; }),
                   {"1"}),
      with_invalid(optional_integer_key<Scenario>("optimizer.bits", "bits per parameter (paper-ga)", "12",
                                                  [](auto& s) -> auto& { return s.optimizer.bits; }),
                   {"0", "33"}),
      with_invalid(optional_number_key<Scenario>("optimizer.mutation_rate", "mutation probability", "0.05",
                                                 [](auto& s) -> auto& { return s.optimizer.mutation_rate; }),
                   {"1.5"}),
      with_invalid(optional_integer_key<Scenario>("optimizer.elitism", "members kept each generation", "2",
                                                  [](auto& s) -> auto& { return s.optimizer.elitism; }),
                   {"-1"}),
      with_invalid(optional_integer_key<Scenario>("optimizer.max_generations", "generation limit", "50",
                                                  [](auto& s) -> auto& { return s.optimizer.max_generations; }),
                   {"0"}),
      with_invalid(optional_number_key<Scenario>("optimizer.tolerance", "convergence tolerance", "0.001",
                                                 [](auto& s) -> auto& { return s.optimizer.tolerance; }),
                   {"-1.0"}),
      with_invalid(optional_number_key<Scenario>("optimizer.ga_fraction",
                                                 "share of max_evaluations for the GA phase (hybrid)", "0.2",
                                                 [](auto& s) -> auto& { return s.optimizer.ga_fraction; }),
                   {"1.5"}),
      with_invalid(optional_integer_key<Scenario>("optimizer.local_runs", "local searches at most (hybrid)", "3",
                                                  [](auto& s) -> auto& { return s.optimizer.local_runs; }),
                   {"0"}),
      with_invalid(optional_integer_key<Scenario>("optimizer.local_parallel",
                                                  "local searches at once, their points one batch (hybrid)", "2",
                                                  [](auto& s) -> auto& { return s.optimizer.local_parallel; }),
                   {"0"}),
      optimizer_bounds_key(),
  });
  add_robust_keys(keys);
  return keys;
}

}  // namespace

const std::vector<ScenarioKey>& scenario_keys() {
  static const std::vector<ScenarioKey> keys = make_scenario_keys();
  return keys;
}

}  // namespace swarmc
