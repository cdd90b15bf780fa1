#include "shaped_keys.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <map>
#include <ostream>

#include "key_builders.hpp"
#include "swarmc/scenario/obstacle_keys.hpp"
#include "swarmc/scenario/parameters.hpp"

namespace swarmc::tomlio {

namespace {
std::string indexed(const std::string& key, std::size_t i) { return key + "[" + std::to_string(i) + "]"; }
std::string too_many_craft() { return "too many craft (at most " + std::to_string(kMaxCraft) + ")"; }
}  // namespace

ScenarioKey swarm_count_key() {
  ScenarioKey k = key_entry<Scenario>("swarm.count", "integer",
                                      "number of craft, placed on the launch circle (exclusive with positions)", "3");
  k.invalid_examples = {"0", "1000001", "2.5"};
  k.read = [](const toml::node* n, const toml::table*, const std::string& key, Scenario& s) {
    if (!n) return;
    const std::int64_t count = read_integer(*n, key);
    if (count < 1) fail(key, std::to_string(count), "must be at least 1");
    if (count > kMaxCraft) fail(key, std::to_string(count), too_many_craft());
    s.positions.assign(static_cast<std::size_t>(count), Vec3::Zero());
    s.explicit_positions = false;
  };
  k.write = [](const Scenario& s, std::ostream& os) {
    if (!s.explicit_positions) os << "count = " << s.positions.size() << "\n";
  };
  k.check = [](const Scenario& s, const std::string& key) {
    if (s.positions.empty()) fail(key, "0", "must be at least 1");
  };
  return k;
}

ScenarioKey swarm_positions_key() {
  ScenarioKey k = key_entry<Scenario>("swarm.positions", "array of [x, y, z]",
                                      "initial positions of the craft (exclusive with count and [swarm.launch])",
                                      "[[0.0, 0.0, 0.0], [1.0, 0.5, 0.0]]");
  k.invalid_examples = {"[]", "[[0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]", "[[1.0, 2.0]]", "[1.0, 2.0, 3.0]"};
  k.read = [](const toml::node* n, const toml::table* swarm, const std::string& key, Scenario& s) {
    if (!n) return;
    if (swarm->contains("count") || swarm->contains("launch"))
      fail(key, show(*n), "exclusive with swarm.count and [swarm.launch]");
    const toml::array* a = n->as_array();
    if (!a) type_fail(key, *n, "expected an array of [x, y, z]");
    if (a->empty()) fail(key, show(*n), "needs at least one craft");
    if (a->size() > static_cast<std::size_t>(kMaxCraft))
      fail(key, "[... " + std::to_string(a->size()) + " craft]", too_many_craft());
    s.positions.clear();
    for (std::size_t i = 0; i < a->size(); ++i) s.positions.push_back(read_vec3(*a->get(i), indexed(key, i)));
    s.explicit_positions = true;
  };
  k.write = [](const Scenario& s, std::ostream& os) {
    if (!s.explicit_positions) return;
    os << "positions = [\n";
    for (const Vec3& p : s.positions) os << "  " << show(p) << ",\n";
    os << "]\n";
  };
  k.check = [](const Scenario& s, const std::string& key) {
    const std::vector<Vec3>& positions = s.positions;
    // Placed on the launch circle, they are as bounded as its centre and radius.
    const NumberDomain domain = s.explicit_positions ? coordinate() : unbounded();
    for (std::size_t i = 0; i < positions.size(); ++i) require_in(domain, indexed(key, i), positions[i]);
    // Coincident craft: sort and compare neighbours, O(n log n).
    std::vector<std::size_t> order(positions.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    auto coordinates = [&](std::size_t i) {
      return std::array<double, 3>{positions[i].x(), positions[i].y(), positions[i].z()};
    };
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return coordinates(a) < coordinates(b); });
    for (std::size_t k = 1; k < order.size(); ++k) {
      if (coordinates(order[k]) != coordinates(order[k - 1])) continue;
      const std::size_t i = std::min(order[k], order[k - 1]), j = std::max(order[k], order[k - 1]);
      if (s.explicit_positions) fail(indexed(key, j), show(positions[j]), "coincides with craft " + std::to_string(i));
      fail("swarm.launch.radius", show(s.launch.radius),
           "craft " + std::to_string(i) + " and " + std::to_string(j) + " coincide at launch");
    }
  };
  return k;
}

namespace {
// An [[path]] array of tables, one Element each, read, written and checked by
// its own key table; `elements` gives the scenario's vector of them.
template <class Element, class Elements>
ScenarioKey array_of_tables_key(const std::string& path, const std::string& element_name, std::string help,
                                std::string example,
                                const std::vector<KeyEntry<Element>>& (*element_keys)(), Elements elements) {
  ScenarioKey k = key_entry<Scenario>(path, "array of tables", std::move(help), std::move(example));
  k.shape = KeyShape::ArrayOfTables;
  k.read = [elements, element_keys, element_name](const toml::node* n, const toml::table*, const std::string& key, Scenario& s) {
    auto& out = elements(s);
    out.clear();
    if (!n) return;
    const toml::array* a = n->as_array();
    if (!a) type_fail(key, *n, "expected an array of tables ([[" + key + "]])");
    for (std::size_t i = 0; i < a->size(); ++i) {
      const std::string element_path = indexed(key, i);
      const toml::table* t = a->get(i)->as_table();
      if (!t) type_fail(element_path, *a->get(i), "expected a table");
      TableReader r(*t, element_path);
      Element e;
      for (const KeyEntry<Element>& ek : element_keys()) ek.read(r.get(ek.path), t, r.key(ek.path), e);
      r.reject_unknown();
      for (const KeyEntry<Element>& ek : element_keys())
        if (ek.presence == Presence::Required && !t->contains(ek.path))
          fail(r.key(ek.path), "(missing)", element_name + " needs a " + ek.path);
      out.push_back(e);
    }
  };
  k.write = [path, elements, element_keys](const Scenario& s, std::ostream& os) {
    for (const Element& e : elements(s)) {
      os << "\n[[" << path << "]]\n";
      for (const KeyEntry<Element>& ek : element_keys()) ek.write(e, os);
    }
  };
  k.check = [elements, element_keys](const Scenario& s, const std::string& key) {
    const auto& all = elements(s);
    for (std::size_t m = 0; m < all.size(); ++m)
      for (const KeyEntry<Element>& ek : element_keys())
        if (ek.check) ek.check(all[m], indexed(key, m) + "." + ek.path);
  };
  return k;
}
}  // namespace

ScenarioKey obstacles_key() {
  ScenarioKey k = array_of_tables_key<Obstacle>("obstacles", "an obstacle", "obstacles, one [[obstacles]] table each (none when missing)",
                                                "[{ position = [5.0, 1.0, 2.0], C = 3.0 }]", &obstacle_keys,
                                                [](auto& s) -> auto& { return s.field.obstacles; });
  // The paper's craft 0 starts at (0, 4, 0).
  k.invalid_examples = {"[{ position = [0.0, 4.0, 0.0] }]", "[{ L = 1.0 }]", "3"};
  // A craft that starts inside an obstacle (a negative clearance at t = 0,
  // docs/model.md#model-observables's |x_im| - R_m - rho) is refused rather than flown: no
  // flight starts inside a body, no parameter set can move it out (the launch
  // is not optimised), and under collisions model "lose" it would be lost at
  // t = 0, so that max_lost, not min_clearance, would judge it. Ensemble
  // draws and obstacle fields already redraw such a start (sections 7, 8).
  k.check = [check = std::move(k.check)](const Scenario& s, const std::string& key) {
    check(s, key);
    for (std::size_t m = 0; m < s.field.obstacles.size(); ++m) {
      const Obstacle& o = s.field.obstacles[m];
      for (std::size_t i = 0; i < s.positions.size(); ++i) {
        const double clearance = (s.positions[i] - o.position).norm() - o.radius - s.craft_radius;
        if (!(s.positions[i] == o.position) && !(clearance < 0.0)) continue;
        char depth[32];  // a derived number: six digits say it (the exact one would show the roundoff)
        std::snprintf(depth, sizeof depth, "%.6g", clearance);
        fail(indexed(key, m) + ".position", show(o.position),
             "craft " + std::to_string(i) +
                 (s.positions[i] == o.position ? " starts at the obstacle's centre"
                                               : std::string(" starts inside the obstacle (clearance ") + depth +
                                                     " m at t = 0)"));
      }
    }
  };
  return k;
}

ScenarioKey obstacle_fields_key() {
  ScenarioKey k = array_of_tables_key<ObstacleFieldSpec>(
      "obstacle_fields", "an obstacle field", "drawn fields of particles, one [[obstacle_fields]] table each (docs/model.md#model-obstacle-fields)",
      "[{ count = 4, seed = 2 }]", &obstacle_field_keys, [](auto& s) -> auto& { return s.obstacle_fields; });
  k.invalid_examples = {"[{ seed = 1 }]", "[{ count = 2, box_max = [8.0, 30.0, 30.0] }]", "3"};
  k.check = [check = std::move(k.check)](const Scenario& s, const std::string& key) {
    check(s, key);
    auto total = static_cast<std::int64_t>(s.field.obstacles.size());
    for (std::size_t f = 0; f < s.obstacle_fields.size(); ++f) {
      total += s.obstacle_fields[f].count;
      if (total > kMaxObstacles)
        fail(indexed(key, f) + ".count", std::to_string(s.obstacle_fields[f].count),
             "too many obstacles in all (at most " + std::to_string(kMaxObstacles) + ")");
    }
  };
  return k;
}

ScenarioKey simulation_outputs_key() {
  ScenarioKey k = key_entry<Scenario>("simulation.outputs", "integer or array of floats",
                                      "sample count, evenly spaced on [0, t_final], or a sorted list of times",
                                      "[0.0, 0.5, 60.0]");
  k.invalid_examples = {"1", "1000000000", "[]", "[0.0, 2.0, 1.0]", "[0.0, 61.0]", "[-1.0, 1.0]", "\"all\""};
  k.read = [](const toml::node* n, const toml::table*, const std::string& key, Scenario& s) {
    if (!n) return;
    SimulationSettings& sim = s.simulation;
    if (n->is_integer()) {
      sim.output_count = n->as_integer()->get();
      sim.output_times.clear();
    } else if (const toml::array* a = n->as_array()) {
      if (a->empty()) fail(key, show(*n), "needs at least one time");
      sim.output_times.clear();
      for (std::size_t i = 0; i < a->size(); ++i) sim.output_times.push_back(read_number(*a->get(i), indexed(key, i)));
    } else {
      type_fail(key, *n, "expected a sample count or a sorted list of times");
    }
  };
  k.write = [](const Scenario& s, std::ostream& os) {
    const SimulationSettings& sim = s.simulation;
    if (sim.output_times.empty()) {
      os << "outputs = " << sim.output_count << "\n";
      return;
    }
    os << "outputs = [";
    for (std::size_t i = 0; i < sim.output_times.size(); ++i) os << (i ? ", " : "") << show(sim.output_times[i]);
    os << "]\n";
  };
  k.check = [](const Scenario& s, const std::string& key) {
    const SimulationSettings& sim = s.simulation;
    if (sim.output_times.empty()) {
      if (sim.output_count < 2) fail(key, std::to_string(sim.output_count), "needs at least 2 samples");
      if (sim.output_count > kMaxOutputSamples)
        fail(key, std::to_string(sim.output_count),
             "too many samples (at most " + std::to_string(kMaxOutputSamples) + ")");
    }
    validate_output_times(sim.output_times, sim.t_final, key);
  };
  return k;
}

ScenarioKey fuel_metric_key() {
  ScenarioKey k = choice_key<Scenario>(
      "simulation.fuel_metric", "the fuel measure", fuel_metric_names(), show_quoted(to_string(FuelMetric::DeltaV)),
      [](auto& s) -> auto& { return s.simulation.fuel_metric; }, parse_fuel_metric,
      [](FuelMetric m) { return std::string(to_string(m)); });
  k.invalid_examples = {"\"joules\"", "3"};
  return k;
}

ScenarioKey collision_model_key() {
  ScenarioKey k = choice_key<Scenario>(
      "collisions.model", "what a contact does (docs/model.md#model-collisions)", collision_model_names(),
      show_quoted(to_string(CollisionModel::Lose)), [](auto& s) -> auto& { return s.collision_model; },
      parse_collision_model, [](CollisionModel m) { return std::string(to_string(m)); });
  k.invalid_examples = {"\"bounce\"", "1"};
  // The paper's "none" is not written, so that scenarios from before the key keep their text.
  return only_when(std::move(k), [](const Scenario& s) { return s.collision_model != CollisionModel::None; });
}

ScenarioKey min_separation_key() {
  ScenarioKey k = number_key<Scenario>(
      "constraints.min_separation", "smallest allowed distance between craft centres (default: twice swarm.radius)",
      "0.5", [](auto& s) -> auto& { return s.constraints.min_separation; }, unbounded(Sign::NonNegative));
  // Its default is not the paper's constant but follows the craft radius.
  k.read = [](const toml::node* n, const toml::table*, const std::string& key, Scenario& s) {
    s.constraints.min_separation = n ? read_number(*n, key) : 2.0 * s.craft_radius;
  };
  return k;
}

ScenarioKey optimizer_bounds_key() {
  ScenarioKey k = key_entry<Scenario>("optimizer.bounds", "table of [lower, upper]",
                                      "the free parameters and their bounds (default: the paper's seven)",
                                      "{ r = [4.0, 9.0], u_y = [-0.5, 0.5] }");
  k.shape = KeyShape::Table;
  k.invalid_examples = {"{}", "{ r = [5.0, 1.0] }", "{ zeta = [0.0, 1.0] }", "{ L_e = [0.0, 1.0] }", "3"};
  k.read = [](const toml::node* n, const toml::table*, const std::string& key, Scenario& s) {
    if (!n) return;
    if (!n->is_table()) type_fail(key, *n, "expected a table");
    std::map<std::string, std::pair<double, double>> given;
    for (auto&& [name_key, v] : *n->as_table()) {
      const std::string name(name_key.str());
      const std::string bound_key = key + "." + name;
      if (!find_parameter(name)) throw ScenarioError(unknown_parameter_message(bound_key, show(v)));
      const toml::array* a = v.as_array();
      if (!a) type_fail(bound_key, v, "expected [lower, upper]");
      if (a->size() != 2) fail(bound_key, show(v), "expected [lower, upper]");
      given[name] = {read_number(*a->get(0), bound_key), read_number(*a->get(1), bound_key)};
    }
    std::vector<Bound>& bounds = s.optimizer.bounds;
    bounds.clear();
    for (const ParameterInfo& p : parameter_table()) {
      auto it = given.find(p.name);
      if (it != given.end()) bounds.push_back({p.name, it->second.first, it->second.second});
    }
  };
  k.write = [](const Scenario& s, std::ostream& os) {
    for (const Bound& b : s.optimizer.bounds) os << b.name << " = [" << show(b.lower) << ", " << show(b.upper) << "]\n";
  };
  k.check = [](const Scenario& s, const std::string& key) {
    if (s.optimizer.bounds.empty()) fail(key, "{}", "needs at least one free parameter");
    for (const Bound& b : s.optimizer.bounds) {
      const std::string bound_key = key + "." + b.name;
      const std::string shown = "[" + show(b.lower) + ", " + show(b.upper) + "]";
      const ParameterInfo* p = find_parameter(b.name);
      if (!p) throw ScenarioError(unknown_parameter_message(bound_key, shown));
      check_parameter_value(*p, b.lower, bound_key, shown);
      check_parameter_value(*p, b.upper, bound_key, shown);
      if (b.lower > b.upper) fail(bound_key, shown, "empty bounds (lower > upper)");
    }
  };
  return k;
}

}  // namespace swarmc::tomlio
