// The engine's tables as data for the documentation's generated reference
// (docs/_ext/swarmc_reference.py): the scenario keys, the optimiser methods
// and their options, the potential parameters, the solver keywords' choices
// and the input limits. Nothing here is described by hand but the limits'
// one-line meanings, which sit next to the constants they name.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <sstream>
#include <string>

#include "bind.hpp"
#include "swarmc/optimize/checkpoint.hpp"
#include "swarmc/scenario/optimizer_methods.hpp"
#include "swarmc/scenario/parameters.hpp"
#include "swarmc/scenario/run_budget.hpp"
#include "swarmc/scenario/scenario.hpp"
#include "swarmc/scenario/scenario_keys.hpp"
#include "swarmc/scenario/solver_options.hpp"
#include "swarmc/scenario/uncertainty.hpp"
#include "swarmc/scenario/obstacle_field.hpp"
#include "swarmc/simulate/batch.hpp"

namespace py = pybind11;
using namespace swarmc;

namespace swarmc_python {
namespace {

const char* presence_name(Presence p) {
  switch (p) {
    case Presence::Defaulted: return "defaulted";
    case Presence::Optional: return "optional";
    case Presence::Required: return "required";
  }
  return "";
}

const char* shape_name(KeyShape s) {
  switch (s) {
    case KeyShape::Value: return "value";
    case KeyShape::Table: return "table";
    case KeyShape::ArrayOfTables: return "array of tables";
  }
  return "";
}

// One key as a dict; `written` is the key's TOML as its writer writes it for
// `defaults` ("" when the writer writes nothing there).
template <class Owner>
py::dict key_row(const KeyEntry<Owner>& k, const Owner& defaults) {
  py::dict d;
  d["path"] = k.path;
  d["table"] = k.table();
  d["name"] = k.name();
  d["type"] = k.type;
  d["help"] = k.help;
  d["presence"] = presence_name(k.presence);
  d["shape"] = shape_name(k.shape);
  d["example"] = k.example;
  d["invalid_examples"] = k.invalid_examples;
  std::ostringstream written;
  if (k.write) k.write(defaults, written);
  d["written"] = written.str();
  return d;
}

const char* sign_name(NumberDomain::Sign s) {
  switch (s) {
    case NumberDomain::Sign::Any: return "any";
    case NumberDomain::Sign::Positive: return "positive";
    case NumberDomain::Sign::NonNegative: return "non-negative";
  }
  return "";
}

py::dict limit(const char* name, py::object value, const char* unit, const char* what) {
  py::dict d;
  d["name"] = name;
  d["value"] = value;
  d["unit"] = unit;
  d["what"] = what;
  return d;
}

}  // namespace

void bind_reference(py::module_& m) {
  // Every scenario key. "written" is the key's TOML for a scenario of the
  // defaults with its optional tables present ([uncertainty],
  // [optimizer.robust]); two keys are not written at their default (so that
  // older scenarios keep their text), and "default" gives theirs from the struct.
  m.def("scenario_key_table", [] {
    const Scenario defaults = parse_scenario("[uncertainty]\n[optimizer.robust]\n", "<defaults>");
    py::list out;
    for (const ScenarioKey& k : scenario_keys()) {
      py::dict d = key_row(k, defaults);
      if (k.path == "constraints.max_lost") d["default"] = std::to_string(defaults.constraints.max_lost);
      if (k.path == "collisions.model") d["default"] = std::string("\"") + to_string(defaults.collision_model) + "\"";
      out.append(d);
    }
    return out;
  });
  m.def("obstacle_key_table", [] {
    py::list out;
    for (const ObstacleKey& k : obstacle_keys()) out.append(key_row(k, Obstacle{}));
    return out;
  });
  m.def("obstacle_field_key_table", [] {
    py::list out;
    for (const ObstacleFieldKey& k : obstacle_field_keys()) out.append(key_row(k, ObstacleFieldSpec{}));
    return out;
  });

  // The methods in the table's order (the first is the default), with the
  // options each reads and its default as the docs show it ("16", "1/n", "none").
  m.def("optimizer_method_table", [] {
    py::list out;
    for (const OptimizerMethod& method : optimizer_methods()) {
      py::list options;
      for (const OptionDefault& o : method.options) options.append(py::make_tuple(o.key, describe_default(o)));
      py::dict d;
      d["name"] = method.name;
      d["summary"] = method.summary;
      d["options"] = options;
      out.append(d);
    }
    return out;
  });
  // Every [optimizer] option: its type, inclusive range (inf: none) and help.
  m.def("optimizer_option_table", [] {
    py::list out;
    for (const OptimizerOption& o : optimizer_options()) {
      py::dict d;
      d["key"] = o.key;
      d["type"] = o.type == OptionType::integer ? "integer" : "real";
      d["lower"] = o.lower;
      d["upper"] = o.upper;
      d["help"] = o.help;
      out.append(d);
    }
    return out;
  });
  // The potential parameters (parameter_list.hpp through the scenario's table).
  m.def("parameter_table", [] {
    const Scenario defaults;
    py::list out;
    for (const ParameterInfo& p : parameter_table()) {
      py::dict d;
      d["name"] = p.name;
      d["key"] = p.key;
      d["meaning"] = p.meaning;
      d["default"] = p.get(defaults);
      d["sign"] = sign_name(p.domain.sign);
      d["most"] = p.domain.most;
      d["least"] = p.domain.least;
      d["default_bound"] = p.default_bound ? py::object(py::make_tuple(p.default_bound->first, p.default_bound->second))
                                           : py::object(py::none());
      out.append(d);
    }
    return out;
  });
  // The names each choice keyword of the solver takes.
  py::dict choices;
  choices["integrator"] = integrator_names();
  choices["linear_solver"] = linear_solver_names();
  choices["pair_search"] = pair_search_names();
  choices["obstacle_search"] = obstacle_search_names();
  m.attr("SOLVER_CHOICES") = choices;

  // The input limits (scenario.hpp, run_budget.hpp, checkpoint.hpp, batch.hpp, ...).
  py::list limits;
  limits.append(limit("kMaxCraft", py::int_(kMaxCraft), "", "craft: swarm.count and the swarm.positions list"));
  limits.append(limit("kMaxObstacles", py::int_(kMaxObstacles), "",
                      "obstacles in all: [[obstacles]] plus every field's count"));
  limits.append(limit("kMaxOutputSamples", py::int_(kMaxOutputSamples), "", "a scenario's or a run's output samples"));
  limits.append(limit("kRunMemoryBudget", py::float_(kRunMemoryBudget), "bytes",
                      "memory one run may need, estimated before allocating"));
  limits.append(limit("kMaxSamples", py::int_(kMaxSamples), "", "uncertainty.samples: an ensemble's size"));
  limits.append(limit("kMaxSampleAttempts", py::int_(kMaxSampleAttempts), "",
                      "draws of one uncertainty sample before it is refused"));
  limits.append(limit("kMaxFieldRedraws", py::int_(kMaxFieldRedraws), "",
                      "redraws of one obstacle-field particle before the field is refused"));
  limits.append(limit("kMaxCoordinate", py::float_(kMaxCoordinate), "m",
                      "magnitude of each component of positions, centres, radii and distances"));
  limits.append(limit("kMaxSpeed", py::float_(kMaxSpeed), "m/s",
                      "magnitude of each component of the travel and obstacle velocities"));
  limits.append(limit("kMaxFieldParameter", py::float_(kMaxFieldParameter), "",
                      "magnitude of potential parameters, obstacle strengths and length scales"));
  limits.append(limit("kMinLengthScale", py::float_(kMinLengthScale), "m", "smallest L_e, L_r or obstacle L"));
  limits.append(limit("kMaxMass", py::float_(kMaxMass), "kg", "largest craft mass"));
  limits.append(limit("kMinFinalTime", py::float_(kMinFinalTime), "s", "smallest simulation.t_final"));
  limits.append(limit("kMaxFinalTime", py::float_(kMaxFinalTime), "s", "largest simulation.t_final"));
  limits.append(limit("kMinRelativeTolerance", py::float_(kMinRelativeTolerance), "", "smallest rtol"));
  limits.append(limit("kMinAbsoluteTolerance", py::float_(kMinAbsoluteTolerance), "", "smallest atol"));
  limits.append(limit("kMaxScenarioFileBytes", py::int_(kMaxScenarioFileBytes), "bytes", "largest scenario file"));
  limits.append(limit("kMaxCheckpointBytes", py::int_(kMaxCheckpointBytes), "bytes", "largest checkpoint file"));
  limits.append(limit("kMaxCheckpointDepth", py::int_(kMaxCheckpointDepth), "levels",
                      "nesting of a checkpoint's JSON"));
  limits.append(limit("kMaxThreads", py::int_(kMaxThreads), "", "threads= and --threads"));
  m.attr("LIMITS") = py::tuple(limits);
}

}  // namespace swarmc_python
