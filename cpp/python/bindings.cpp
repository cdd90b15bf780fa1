// pybind11 bindings: thin wrappers over the C++ engine. The Python-facing API
// (docstrings, reprs, dict handling) lives in python/swarmc/.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <limits>

#include "swarmc/report.hpp"
#include "swarmc/scenario.hpp"
#include "swarmc/scenario_toml.hpp"
#include "swarmc/simulate.hpp"

namespace py = pybind11;
using namespace swarmc;

namespace {

// A Python value (from a dict) as a TOML node, keeping its type so that the
// C++ validation sees exactly what a file would give it.
std::unique_ptr<toml::node> to_node(const py::handle& obj, const std::string& key);

toml::table to_table(const py::dict& d, const std::string& path) {
  toml::table t;
  for (auto item : d) {
    if (!py::isinstance<py::str>(item.first))
      throw py::type_error((path.empty() ? "" : path + ".") + py::repr(item.first).cast<std::string>() +
                           ": scenario keys must be strings");
    const std::string name = item.first.cast<std::string>();
    const std::string key = path.empty() ? name : path + "." + name;
    std::unique_ptr<toml::node> n = to_node(item.second, key);
    t.insert(name, std::move(*n));
  }
  return t;
}

std::unique_ptr<toml::node> to_node(const py::handle& obj, const std::string& key) {
  if (py::isinstance<py::bool_>(obj)) return std::make_unique<toml::value<bool>>(obj.cast<bool>());
  if (py::isinstance<py::int_>(obj)) {
    try {
      return std::make_unique<toml::value<int64_t>>(obj.cast<int64_t>());
    } catch (const py::cast_error&) {
      throw ScenarioError(key + " = " + py::repr(obj).cast<std::string>() + ": integer out of range");
    }
  }
  if (py::isinstance<py::float_>(obj)) return std::make_unique<toml::value<double>>(obj.cast<double>());
  if (py::isinstance<py::str>(obj)) return std::make_unique<toml::value<std::string>>(obj.cast<std::string>());
  if (py::isinstance<py::dict>(obj)) return std::make_unique<toml::table>(to_table(obj.cast<py::dict>(), key));
  // numpy scalars and arrays: through their Python equivalents.
  if (py::hasattr(obj, "tolist") && !py::isinstance<py::str>(obj)) return to_node(obj.attr("tolist")(), key);
  if (py::isinstance<py::list>(obj) || py::isinstance<py::tuple>(obj)) {
    auto arr = std::make_unique<toml::array>();
    std::size_t i = 0;
    for (auto item : obj) {
      std::unique_ptr<toml::node> n = to_node(item, key + "[" + std::to_string(i++) + "]");
      arr->push_back(std::move(*n));
    }
    return arr;
  }
  throw ScenarioTypeError(key + " = " + py::repr(obj).cast<std::string>() + ": unsupported type " +
                          py::str(obj.get_type().attr("__name__")).cast<std::string>());
}

py::array_t<double> array(const std::vector<double>& v, std::vector<py::ssize_t> shape) {
  py::array_t<double> a(shape);
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

py::dict approach_dict(const Approach& a) {
  py::dict d;
  d["value"] = a.value;
  d["time"] = a.time;
  d["i"] = a.i;
  d["j"] = a.j;
  return d;
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "swarmc's C++ engine (use the swarmc package, not this module)";

  // Translators run last-registered first: the subclass goes after its base.
  py::register_exception<ScenarioError>(m, "ScenarioError", PyExc_ValueError);
  py::register_exception<ScenarioTypeError>(m, "ScenarioTypeError", PyExc_TypeError);
  py::register_exception<SimulationError>(m, "SimulationError", PyExc_RuntimeError);

  py::class_<Scenario>(m, "Scenario")
      .def_static("paper", &Scenario::paper)
      .def_static("parse", [](const std::string& text, const std::string& source) {
        return parse_scenario(text, source);
      }, py::arg("text"), py::arg("source") = "<string>")
      .def_static("load", &load_scenario, py::arg("path"))
      .def_static("from_dict", [](const py::dict& d) { return scenario_from_table(to_table(d, "")); })
      .def("to_toml", &to_toml)
      .def("__copy__", [](const Scenario& s) { return Scenario(s); })
      .def_property_readonly("count", &Scenario::count)
      .def_property_readonly("positions", [](const Scenario& s) {
        py::array_t<double> a({static_cast<py::ssize_t>(s.count()), py::ssize_t(3)});
        for (std::size_t i = 0; i < s.count(); ++i)
          for (int k = 0; k < 3; ++k) a.mutable_at(i, k) = s.positions[i][k];
        return a;
      })
      .def_property_readonly("output_times", [](const Scenario& s) {
        std::vector<double> t = s.output_times();
        return array(t, {static_cast<py::ssize_t>(t.size())});
      })
      .def("get_parameter", &get_parameter)
      .def("with_parameters", [](const Scenario& s, const std::map<std::string, double>& params) {
        Scenario copy = s;
        for (const auto& [name, value] : params) set_parameter(copy, name, value);
        copy.validate();
        return copy;
      });

  m.def("parameter_names", &parameter_names);

  py::class_<SimulationResult>(m, "SimulationResult")
      .def_property_readonly("t", [](const SimulationResult& r) {
        return array(r.t, {static_cast<py::ssize_t>(r.t.size())});
      })
      .def_property_readonly("positions", [](const SimulationResult& r) {
        return array(r.positions, {static_cast<py::ssize_t>(r.t.size()), static_cast<py::ssize_t>(r.craft), 3});
      })
      .def("velocities", [](const SimulationResult& r) {
        return array(r.velocities(), {static_cast<py::ssize_t>(r.t.size()), static_cast<py::ssize_t>(r.craft), 3});
      })
      .def_property_readonly("work", [](const SimulationResult& r) {
        return array(r.work, {static_cast<py::ssize_t>(r.t.size()), static_cast<py::ssize_t>(r.craft)});
      })
      .def_property_readonly("delta_v", [](const SimulationResult& r) {
        return array(r.delta_v, {static_cast<py::ssize_t>(r.t.size()), static_cast<py::ssize_t>(r.craft)});
      })
      .def_property_readonly("final_positions", [](const SimulationResult& r) {
        return array(r.final_positions, {static_cast<py::ssize_t>(r.craft), 3});
      })
      .def_property_readonly("final_velocities", [](const SimulationResult& r) {
        return array(r.final_velocities, {static_cast<py::ssize_t>(r.craft), 3});
      })
      .def_property_readonly("final_work", [](const SimulationResult& r) {
        return array(r.final_work, {static_cast<py::ssize_t>(r.craft)});
      })
      .def_property_readonly("final_delta_v", [](const SimulationResult& r) {
        return array(r.final_delta_v, {static_cast<py::ssize_t>(r.craft)});
      })
      .def_readonly("mass", &SimulationResult::mass)
      .def_property_readonly("fuel_metric", [](const SimulationResult& r) {
        return r.fuel_metric == FuelMetric::Work ? "work" : "delta_v";
      })
      .def_readonly("total_work", &SimulationResult::total_work)
      .def_readonly("total_delta_v", &SimulationResult::total_delta_v)
      .def_readonly("total_fuel", &SimulationResult::total_fuel)
      .def_property_readonly("min_separation", [](const SimulationResult& r) { return approach_dict(r.min_separation); })
      .def_property_readonly("min_clearance", [](const SimulationResult& r) { return approach_dict(r.min_clearance); })
      .def_readonly("formation_error", &SimulationResult::formation_error)
      .def_readonly("violation", &SimulationResult::violation)
      .def_readonly("feasible", &SimulationResult::feasible)
      .def_property_readonly("stats", [](const SimulationResult& r) {
        return py::module_::import("json").attr("loads")(summary_json(r)["stats"].dump());
      })
      .def("summary_json", [](const SimulationResult& r) { return summary_json(r).dump(); })
      .def("write_csv", &write_csv, py::arg("path"));

  m.def(
      "simulate",
      [](const Scenario& s, std::optional<double> rtol, std::optional<double> atol,
         std::optional<std::vector<double>> outputs, const std::string& method,
         const std::string& linear_solver, long max_steps) {
        SolverOptions o;
        o.rtol = rtol;
        o.atol = atol;
        o.outputs = std::move(outputs);
        o.method = parse_method(method);
        o.linear_solver = parse_linear_solver(linear_solver);
        o.max_steps = max_steps;
        py::gil_scoped_release release;
        return simulate(s, o);
      },
      py::arg("scenario"), py::arg("rtol") = py::none(), py::arg("atol") = py::none(),
      py::arg("outputs") = py::none(), py::arg("method") = "auto", py::arg("linear_solver") = "auto",
      py::arg("max_steps") = 1'000'000);
}
