#include "swarmc/scenario.hpp"

#include <algorithm>
#include <array>
#include <Eigen/Geometry>
#include <charconv>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include "swarmc/optimize/methods.hpp"
#include "swarmc/scenario_toml.hpp"

namespace swarmc {

std::string show_number(double x) {
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, x);
  std::string s(buf, res.ptr);
  if (s.find_first_of(".eEna") == std::string::npos) s += ".0";
  return s;
}

namespace {

[[noreturn]] void fail(const std::string& key, const std::string& value, const std::string& why) {
  throw ScenarioError(key + " = " + value + ": " + why);
}

std::string show(double x) { return show_number(x); }

std::string show(const Vec3& v) {
  return "[" + show(v.x()) + ", " + show(v.y()) + ", " + show(v.z()) + "]";
}

// A TOML value, compactly, for error messages.
std::string show(const toml::node& node) {
  std::string s;
  if (const auto* a = node.as_array()) {
    s = "[";
    for (std::size_t i = 0; i < a->size(); ++i) s += (i ? ", " : "") + show(*a->get(i));
    s += "]";
  } else if (const auto* t = node.as_table()) {
    s = "{";
    bool first = true;
    for (auto&& [k, v] : *t) {
      s += (first ? "" : ", ") + std::string(k.str()) + " = " + show(v);
      first = false;
    }
    s += "}";
  } else if (const auto* str = node.as_string()) {
    s = "\"" + str->get() + "\"";
  } else if (const auto* f = node.as_floating_point()) {
    s = show(f->get());
  } else if (const auto* i = node.as_integer()) {
    s = std::to_string(i->get());
  } else if (const auto* b = node.as_boolean()) {
    s = b->get() ? "true" : "false";
  } else {
    std::ostringstream os;
    node.visit([&](auto&& v) { os << v; });
    s = os.str();
  }
  if (s.size() > 80) s = s.substr(0, 77) + "...";
  return s;
}

// Reads the keys of one table, remembering which were read so that the rest
// can be reported as unknown.
class TableReader {
 public:
  TableReader(const toml::table& table, std::string path) : table_(table), path_(std::move(path)) {}

  std::string key(const std::string& name) const { return path_.empty() ? name : path_ + "." + name; }

  const toml::node* get(const std::string& name) {
    seen_.insert(name);
    return table_.get(name);
  }

  bool has(const std::string& name) const { return table_.contains(name); }

  void number(const std::string& name, double& out) {
    if (const toml::node* n = get(name)) out = as_number(*n, key(name));
  }
  void number(const std::string& name, std::optional<double>& out) {
    if (const toml::node* n = get(name)) out = as_number(*n, key(name));
  }
  void integer(const std::string& name, std::int64_t& out) {
    if (const toml::node* n = get(name)) out = as_integer(*n, key(name));
  }
  void integer(const std::string& name, std::optional<std::int64_t>& out) {
    if (const toml::node* n = get(name)) out = as_integer(*n, key(name));
  }
  void boolean(const std::string& name, bool& out) {
    if (const toml::node* n = get(name)) {
      if (!n->is_boolean()) type_fail(key(name), *n, "expected true or false");
      out = n->as_boolean()->get();
    }
  }
  void string(const std::string& name, std::string& out) {
    if (const toml::node* n = get(name)) {
      if (!n->is_string()) type_fail(key(name), *n, "expected a string");
      out = n->as_string()->get();
    }
  }
  void vec3(const std::string& name, Vec3& out) {
    if (const toml::node* n = get(name)) out = as_vec3(*n, key(name));
  }
  const toml::table* table(const std::string& name) {
    const toml::node* n = get(name);
    if (!n) return nullptr;
    if (!n->is_table()) type_fail(key(name), *n, "expected a table");
    return n->as_table();
  }

  void reject_unknown() const {
    for (auto&& [k, v] : table_) {
      const std::string name(k.str());
      if (!seen_.count(name)) fail(key(name), show(v), "unknown key");
    }
  }

  [[noreturn]] static void type_fail(const std::string& key, const toml::node& n,
                                     const std::string& why) {
    throw ScenarioTypeError(key + " = " + show(n) + ": " + why);
  }

  static double as_number(const toml::node& n, const std::string& key) {
    double x;
    if (n.is_integer())
      x = static_cast<double>(n.as_integer()->get());
    else if (n.is_floating_point())
      x = n.as_floating_point()->get();
    else
      type_fail(key, n, "expected a number");
    if (!std::isfinite(x)) fail(key, show(n), "must be finite");
    return x;
  }
  static std::int64_t as_integer(const toml::node& n, const std::string& key) {
    if (!n.is_integer()) type_fail(key, n, "expected an integer");
    return n.as_integer()->get();
  }
  static Vec3 as_vec3(const toml::node& n, const std::string& key) {
    const toml::array* a = n.as_array();
    if (!a) type_fail(key, n, "expected an array of 3 numbers");
    if (a->size() != 3) fail(key, show(n), "expected an array of 3 numbers");
    Vec3 v;
    for (int i = 0; i < 3; ++i) v[i] = as_number(*a->get(i), key);
    return v;
  }

 private:
  const toml::table& table_;
  std::string path_;
  std::set<std::string> seen_;
};

struct ParameterRef {
  const char* name;
  std::function<double&(Scenario&)> ref;
};

const std::vector<ParameterRef>& parameter_refs() {
  static const std::vector<ParameterRef> refs = {
      {"a", [](Scenario& s) -> double& { return s.field.potential.a; }},
      {"b", [](Scenario& s) -> double& { return s.field.potential.b; }},
      {"c", [](Scenario& s) -> double& { return s.field.potential.c; }},
      {"C_h", [](Scenario& s) -> double& { return s.field.potential.C_h; }},
      {"C_e", [](Scenario& s) -> double& { return s.field.potential.C_e; }},
      {"L_e", [](Scenario& s) -> double& { return s.field.potential.L_e; }},
      {"r", [](Scenario& s) -> double& { return s.field.potential.r; }},
      {"mu", [](Scenario& s) -> double& { return s.field.potential.mu; }},
      {"C_r", [](Scenario& s) -> double& { return s.field.potential.C_r; }},
      {"L_r", [](Scenario& s) -> double& { return s.field.potential.L_r; }},
      {"u_x", [](Scenario& s) -> double& { return s.field.velocity[0]; }},
      {"u_y", [](Scenario& s) -> double& { return s.field.velocity[1]; }},
      {"u_z", [](Scenario& s) -> double& { return s.field.velocity[2]; }},
  };
  return refs;
}

// The first entries of parameter_refs() are the [potential] table's keys.
constexpr std::size_t kPotentialParameters = 10;

// Reading through a ParameterRef from a const scenario: the reference is only read.
double read_parameter(const ParameterRef& p, const Scenario& s) { return p.ref(const_cast<Scenario&>(s)); }

std::string unknown_parameter(const std::string& key, const std::string& value) {
  std::string names;
  for (const ParameterRef& p : parameter_refs()) names += (names.empty() ? "" : ", ") + std::string(p.name);
  return key + " = " + value + ": unknown parameter (expected one of " + names + ")";
}

// The domain of a parameter's values (finite; length scales positive).
void check_parameter_value(const std::string& name, double value, const std::string& key, const std::string& shown) {
  if (!std::isfinite(value)) fail(key, shown, "must be finite");
  if ((name == "L_e" || name == "L_r") && !(value > 0.0)) fail(key, shown, name + " must be positive");
}

const ParameterRef* find_parameter(const std::string& name) {
  for (const ParameterRef& p : parameter_refs())
    if (name == p.name) return &p;
  return nullptr;
}

void read_swarm(TableReader& top, Scenario& s) {
  const toml::table* t = top.table("swarm");
  if (!t) return;
  TableReader r(*t, "swarm");
  r.number("mass", s.mass);
  r.number("radius", s.craft_radius);
  std::int64_t count = static_cast<std::int64_t>(s.positions.size());
  const bool has_count = r.has("count");
  r.integer("count", count);
  if (count < 1) fail("swarm.count", std::to_string(count), "must be at least 1");
  if (count > 1'000'000) fail("swarm.count", std::to_string(count), "too many craft (at most 1000000)");
  const bool has_launch = r.has("launch");
  if (const toml::table* lt = r.table("launch")) {
    TableReader lr(*lt, "swarm.launch");
    lr.vec3("center", s.launch.center);
    lr.number("radius", s.launch.radius);
    lr.vec3("normal", s.launch.normal);
    lr.reject_unknown();
  }
  if (const toml::node* pn = r.get("positions")) {
    if (has_count || has_launch)
      fail("swarm.positions", show(*pn), "exclusive with swarm.count and [swarm.launch]");
    const toml::array* a = pn->as_array();
    if (!a) TableReader::type_fail("swarm.positions", *pn, "expected an array of [x, y, z]");
    if (a->empty()) fail("swarm.positions", show(*pn), "needs at least one craft");
    s.positions.clear();
    for (std::size_t i = 0; i < a->size(); ++i)
      s.positions.push_back(
          TableReader::as_vec3(*a->get(i), "swarm.positions[" + std::to_string(i) + "]"));
    s.explicit_positions = true;
  } else {
    s.explicit_positions = false;
    s.positions.assign(static_cast<std::size_t>(count), Vec3::Zero());
  }
  r.reject_unknown();
}

void read_potential(TableReader& top, Scenario& s) {
  const toml::table* t = top.table("potential");
  if (!t) return;
  TableReader r(*t, "potential");
  for (std::size_t i = 0; i < kPotentialParameters; ++i) {
    const ParameterRef& p = parameter_refs()[i];
    r.number(p.name, p.ref(s));
  }
  r.reject_unknown();
}

void read_obstacles(TableReader& top, Scenario& s) {
  const toml::node* n = top.get("obstacles");
  if (!n) return;
  const toml::array* a = n->as_array();
  if (!a) TableReader::type_fail("obstacles", *n, "expected an array of tables ([[obstacles]])");
  for (std::size_t i = 0; i < a->size(); ++i) {
    const std::string path = "obstacles[" + std::to_string(i) + "]";
    const toml::table* t = a->get(i)->as_table();
    if (!t) TableReader::type_fail(path, *a->get(i), "expected a table");
    TableReader r(*t, path);
    Obstacle o;
    r.vec3("position", o.position);
    r.vec3("velocity", o.velocity);
    r.number("C", o.C);
    r.number("L", o.L);
    r.number("radius", o.radius);
    r.reject_unknown();
    if (!t->contains("position")) fail(path + ".position", "(missing)", "an obstacle needs a position");
    s.field.obstacles.push_back(o);
  }
}

void read_simulation(TableReader& top, Scenario& s) {
  const toml::table* t = top.table("simulation");
  if (!t) return;
  TableReader r(*t, "simulation");
  SimulationSettings& sim = s.simulation;
  r.number("t_final", sim.t_final);
  r.number("rtol", sim.rtol);
  r.number("atol", sim.atol);
  if (const toml::node* n = r.get("outputs")) {
    if (n->is_integer()) {
      sim.output_count = n->as_integer()->get();
      sim.output_times.clear();
    } else if (const toml::array* a = n->as_array()) {
      if (a->empty()) fail("simulation.outputs", show(*n), "needs at least one time");
      sim.output_times.clear();
      for (std::size_t i = 0; i < a->size(); ++i)
        sim.output_times.push_back(TableReader::as_number(
            *a->get(i), "simulation.outputs[" + std::to_string(i) + "]"));
    } else {
      TableReader::type_fail("simulation.outputs", *n,
                             "expected a sample count or a sorted list of times");
    }
  }
  std::string metric = sim.fuel_metric == FuelMetric::Work ? "work" : "delta_v";
  r.string("fuel_metric", metric);
  if (metric == "work")
    sim.fuel_metric = FuelMetric::Work;
  else if (metric == "delta_v")
    sim.fuel_metric = FuelMetric::DeltaV;
  else
    fail("simulation.fuel_metric", "\"" + metric + "\"", "expected \"work\" or \"delta_v\"");
  r.boolean("launch_from_rest", sim.launch_from_rest);
  r.reject_unknown();
}

void read_constraints(TableReader& top, Scenario& s) {
  const toml::table* t = top.table("constraints");
  if (!t) return;
  TableReader r(*t, "constraints");
  r.number("min_separation", s.constraints.min_separation);
  r.number("min_clearance", s.constraints.min_clearance);
  r.number("formation_tolerance", s.constraints.formation_tolerance);
  r.reject_unknown();
}

void read_optimizer(TableReader& top, Scenario& s) {
  const toml::table* t = top.table("optimizer");
  if (!t) return;
  TableReader r(*t, "optimizer");
  OptimizerSettings& o = s.optimizer;
  r.string("method", o.method);
  r.integer("seed", o.seed);
  r.integer("max_evaluations", o.max_evaluations);
  r.integer("population", o.population);
  r.integer("bits", o.bits);
  r.number("mutation_rate", o.mutation_rate);
  r.integer("elitism", o.elitism);
  r.integer("max_generations", o.max_generations);
  r.number("tolerance", o.tolerance);
  if (const toml::table* bt = r.table("bounds")) {
    std::map<std::string, std::pair<double, double>> given;
    for (auto&& [k, v] : *bt) {
      const std::string name(k.str());
      const std::string key = "optimizer.bounds." + name;
      if (!find_parameter(name)) throw ScenarioError(unknown_parameter(key, show(v)));
      const toml::array* a = v.as_array();
      if (!a) TableReader::type_fail(key, v, "expected [lower, upper]");
      if (a->size() != 2) fail(key, show(v), "expected [lower, upper]");
      given[name] = {TableReader::as_number(*a->get(0), key), TableReader::as_number(*a->get(1), key)};
    }
    o.bounds.clear();
    for (const ParameterRef& p : parameter_refs()) {
      auto it = given.find(p.name);
      if (it != given.end()) o.bounds.push_back({p.name, it->second.first, it->second.second});
    }
  }
  r.reject_unknown();
}

void require_positive(const std::string& key, double x) {
  if (!(x > 0.0)) fail(key, show(x), "must be positive");
}
void require_non_negative(const std::string& key, double x) {
  if (!(x >= 0.0)) fail(key, show(x), "must not be negative");
}

void emit(std::ostringstream& os, const std::string& key, double x) {
  os << key << " = " << show(x) << "\n";
}
void emit(std::ostringstream& os, const std::string& key, const Vec3& x) {
  os << key << " = " << show(x) << "\n";
}

}  // namespace

std::vector<Vec3> launch_positions(const Launch& launch, std::size_t n) {
  const Vec3 nh = launch.normal.normalized();
  Vec3 e1 = Vec3::UnitZ().cross(nh);
  e1 = e1.norm() > 1e-12 ? Vec3(e1.normalized()) : Vec3(Vec3::UnitX());
  const Vec3 e2 = nh.cross(e1);
  std::vector<Vec3> out(n);
  const double pi = std::acos(-1.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double th = 2.0 * pi * static_cast<double>(i) / static_cast<double>(n);
    out[i] = launch.center + launch.radius * (std::cos(th) * e1 + std::sin(th) * e2);
  }
  return out;
}

std::vector<double> Scenario::output_times() const {
  if (!simulation.output_times.empty()) return simulation.output_times;
  const std::int64_t n = simulation.output_count;
  std::vector<double> t(static_cast<std::size_t>(n));
  for (std::int64_t i = 0; i < n; ++i)
    t[static_cast<std::size_t>(i)] =
        i == n - 1 ? simulation.t_final
                   : simulation.t_final * static_cast<double>(i) / static_cast<double>(n - 1);
  return t;
}

void Scenario::validate() const {
  require_positive("swarm.mass", mass);
  require_non_negative("swarm.radius", craft_radius);
  if (positions.empty()) fail("swarm.count", "0", "must be at least 1");
  if (!explicit_positions) {
    if (launch.normal.norm() == 0.0) fail("swarm.launch.normal", show(launch.normal), "must not be zero");
    require_non_negative("swarm.launch.radius", launch.radius);
  }
  for (std::size_t i = 0; i < positions.size(); ++i)
    if (!positions[i].allFinite())
      fail("swarm.positions[" + std::to_string(i) + "]", show(positions[i]), "must be finite");
  {
    // Coincident craft: sort and compare neighbours, O(n log n).
    std::vector<std::size_t> order(positions.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    auto key = [&](std::size_t i) {
      return std::array<double, 3>{positions[i].x(), positions[i].y(), positions[i].z()};
    };
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return key(a) < key(b); });
    for (std::size_t k = 1; k < order.size(); ++k) {
      if (key(order[k]) == key(order[k - 1])) {
        const std::size_t i = std::min(order[k], order[k - 1]), j = std::max(order[k], order[k - 1]);
        if (explicit_positions)
          fail("swarm.positions[" + std::to_string(j) + "]", show(positions[j]),
               "coincides with craft " + std::to_string(i));
        fail("swarm.launch.radius", show(launch.radius),
             "craft " + std::to_string(i) + " and " + std::to_string(j) + " coincide at launch");
      }
    }
  }
  const Potential& p = field.potential;
  for (const ParameterRef& ref : parameter_refs()) {
    const double x = read_parameter(ref, *this);
    const std::string name = ref.name;
    const std::string key = name.rfind("u_", 0) == 0 ? "motion.velocity" : "potential." + name;
    if (!std::isfinite(x)) fail(key, show(x), "must be finite");
  }
  require_positive("potential.L_e", p.L_e);
  require_positive("potential.L_r", p.L_r);
  if (!field.center.allFinite()) fail("motion.center", show(field.center), "must be finite");
  for (std::size_t m = 0; m < field.obstacles.size(); ++m) {
    const Obstacle& o = field.obstacles[m];
    const std::string path = "obstacles[" + std::to_string(m) + "]";
    if (!o.position.allFinite()) fail(path + ".position", show(o.position), "must be finite");
    if (!o.velocity.allFinite()) fail(path + ".velocity", show(o.velocity), "must be finite");
    if (!std::isfinite(o.C)) fail(path + ".C", show(o.C), "must be finite");
    require_positive(path + ".L", o.L);
    require_non_negative(path + ".radius", o.radius);
    for (std::size_t i = 0; i < positions.size(); ++i)
      if (positions[i] == o.position)
        fail(path + ".position", show(o.position),
             "craft " + std::to_string(i) + " starts at the obstacle's centre");
  }
  const SimulationSettings& sim = simulation;
  require_positive("simulation.t_final", sim.t_final);
  require_positive("simulation.rtol", sim.rtol);
  require_positive("simulation.atol", sim.atol);
  if (sim.rtol >= 1.0) fail("simulation.rtol", show(sim.rtol), "must be below 1");
  if (sim.output_times.empty()) {
    if (sim.output_count < 2)
      fail("simulation.outputs", std::to_string(sim.output_count), "needs at least 2 samples");
    if (sim.output_count > 100'000'000)
      fail("simulation.outputs", std::to_string(sim.output_count), "too many samples (at most 100000000)");
  }
  validate_output_times(sim.output_times, sim.t_final, "simulation.outputs");
  require_non_negative("constraints.min_separation", constraints.min_separation);
  if (!std::isfinite(constraints.min_clearance))
    fail("constraints.min_clearance", show(constraints.min_clearance), "must be finite");
  require_non_negative("constraints.formation_tolerance", constraints.formation_tolerance);

  validate_optimizer_settings(optimizer);
  const OptimizerSettings& o = optimizer;
  if (o.bounds.empty()) fail("optimizer.bounds", "{}", "needs at least one free parameter");
  for (const Bound& b : o.bounds) {
    const std::string key = "optimizer.bounds." + b.name;
    const std::string val = "[" + show(b.lower) + ", " + show(b.upper) + "]";
    if (!find_parameter(b.name)) throw ScenarioError(unknown_parameter(key, val));
    check_parameter_value(b.name, b.lower, key, val);
    check_parameter_value(b.name, b.upper, key, val);
    if (b.lower > b.upper) fail(key, val, "empty bounds (lower > upper)");
  }
}

void validate_output_times(const std::vector<double>& times, double t_final, const std::string& key) {
  for (std::size_t i = 0; i < times.size(); ++i) {
    const double ti = times[i];
    const std::string key_i = key + "[" + std::to_string(i) + "]";
    if (!std::isfinite(ti)) fail(key_i, show(ti), "must be finite");
    if (ti < 0.0 || ti > t_final) fail(key_i, show(ti), "outside [0, t_final = " + show(t_final) + "]");
    if (i > 0 && !(ti > times[i - 1]))
      fail(key_i, show(ti), "output times must be strictly increasing (previous " + show(times[i - 1]) + ")");
  }
}

Scenario Scenario::paper() {
  Scenario s;
  s.positions = launch_positions(s.launch, 20);
  s.field.obstacles = {
      {Vec3(10, 0, 9.5), Vec3::Zero(), 10, 2, 1.5},
      {Vec3(18, -9, -3), Vec3::Zero(), 10, 2, 1.5},
      {Vec3(26, 5, -8.5), Vec3::Zero(), 10, 2, 1.5},
  };
  s.optimizer.bounds = default_bounds();
  return s;
}

Scenario scenario_from_table(const toml::table& table) {
  Scenario s = Scenario::paper();
  s.field.obstacles.clear();  // no [[obstacles]] means no obstacles
  TableReader top(table, "");
  read_swarm(top, s);
  read_potential(top, s);
  if (const toml::table* t = top.table("motion")) {
    TableReader r(*t, "motion");
    r.vec3("center", s.field.center);
    r.vec3("velocity", s.field.velocity);
    r.reject_unknown();
  }
  read_obstacles(top, s);
  read_simulation(top, s);
  // min_separation defaults to twice the craft radius.
  s.constraints.min_separation = 2.0 * s.craft_radius;
  read_constraints(top, s);
  read_optimizer(top, s);
  top.reject_unknown();
  if (!s.explicit_positions) {
    // Validate the circle before placing craft on it.
    if (s.launch.normal.norm() == 0.0 || !s.launch.normal.allFinite())
      fail("swarm.launch.normal", show(s.launch.normal), "must be a non-zero vector");
    s.positions = launch_positions(s.launch, s.positions.size());
  }
  s.validate();
  return s;
}

Scenario parse_scenario(std::string_view text, std::string_view source) {
  toml::table table;
  try {
    table = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << source << ":" << e.source().begin.line << ":" << e.source().begin.column
       << ": TOML syntax error: " << e.description();
    throw ScenarioError(os.str());
  }
  return scenario_from_table(table);
}

Scenario load_scenario(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(path + ": cannot open the scenario file");
  std::ostringstream buf;
  buf << in.rdbuf();
  return parse_scenario(buf.str(), path);
}

std::string to_toml(const Scenario& s) {
  std::ostringstream os;
  os << "[swarm]\n";
  emit(os, "mass", s.mass);
  emit(os, "radius", s.craft_radius);
  if (s.explicit_positions) {
    os << "positions = [\n";
    for (const Vec3& p : s.positions) os << "  " << show(p) << ",\n";
    os << "]\n";
  } else {
    os << "count = " << s.positions.size() << "\n[swarm.launch]\n";
    emit(os, "center", s.launch.center);
    emit(os, "radius", s.launch.radius);
    emit(os, "normal", s.launch.normal);
  }
  os << "\n[potential]\n";
  for (std::size_t i = 0; i < kPotentialParameters; ++i) {
    const ParameterRef& p = parameter_refs()[i];
    emit(os, p.name, read_parameter(p, s));
  }
  os << "\n[motion]\n";
  emit(os, "center", s.field.center);
  emit(os, "velocity", s.field.velocity);
  for (const Obstacle& o : s.field.obstacles) {
    os << "\n[[obstacles]]\n";
    emit(os, "position", o.position);
    emit(os, "velocity", o.velocity);
    emit(os, "C", o.C);
    emit(os, "L", o.L);
    emit(os, "radius", o.radius);
  }
  const SimulationSettings& sim = s.simulation;
  os << "\n[simulation]\n";
  emit(os, "t_final", sim.t_final);
  emit(os, "rtol", sim.rtol);
  emit(os, "atol", sim.atol);
  if (sim.output_times.empty()) {
    os << "outputs = " << sim.output_count << "\n";
  } else {
    os << "outputs = [";
    for (std::size_t i = 0; i < sim.output_times.size(); ++i)
      os << (i ? ", " : "") << show(sim.output_times[i]);
    os << "]\n";
  }
  os << "fuel_metric = \"" << (sim.fuel_metric == FuelMetric::Work ? "work" : "delta_v") << "\"\n";
  os << "launch_from_rest = " << (sim.launch_from_rest ? "true" : "false") << "\n";
  os << "\n[constraints]\n";
  emit(os, "min_separation", s.constraints.min_separation);
  emit(os, "min_clearance", s.constraints.min_clearance);
  emit(os, "formation_tolerance", s.constraints.formation_tolerance);
  const OptimizerSettings& o = s.optimizer;
  os << "\n[optimizer]\nmethod = \"" << o.method << "\"\n";
  os << "seed = " << o.seed << "\nmax_evaluations = " << o.max_evaluations << "\n";
  if (o.population) os << "population = " << *o.population << "\n";
  if (o.bits) os << "bits = " << *o.bits << "\n";
  if (o.mutation_rate) emit(os, "mutation_rate", *o.mutation_rate);
  if (o.elitism) os << "elitism = " << *o.elitism << "\n";
  if (o.max_generations) os << "max_generations = " << *o.max_generations << "\n";
  if (o.tolerance) emit(os, "tolerance", *o.tolerance);
  os << "[optimizer.bounds]\n";
  for (const Bound& b : o.bounds) os << b.name << " = [" << show(b.lower) << ", " << show(b.upper) << "]\n";
  return os.str();
}

const std::vector<std::string>& parameter_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const ParameterRef& p : parameter_refs()) v.emplace_back(p.name);
    return v;
  }();
  return names;
}

double get_parameter(const Scenario& s, const std::string& name) {
  const ParameterRef* p = find_parameter(name);
  if (!p) throw ScenarioError(unknown_parameter("parameter " + name, "?"));
  return read_parameter(*p, s);
}

void set_parameter(Scenario& s, const std::string& name, double value) {
  const ParameterRef* p = find_parameter(name);
  if (!p) throw ScenarioError(unknown_parameter("parameter " + name, show(value)));
  check_parameter_value(name, value, "parameter " + name, show(value));
  p->ref(s) = value;
}

std::vector<Bound> default_bounds() {
  return {{"a", -1, 1}, {"b", -1, 1}, {"c", -1, 1}, {"C_h", 0.1, 3},
          {"C_e", 0, 3}, {"L_e", 0.1, 3}, {"r", 5, 15}};
}

}  // namespace swarmc
