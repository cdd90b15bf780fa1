// The command line's texts and JSON writer (command_text.hpp, report.hpp),
// for the runner of a --scheduler command (python/swarmc/cluster.py): it
// prints and writes what the local command does, through the same functions.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>

#include "bind.hpp"
#include "checked_def.hpp"
#include "swarmc/base/output_file.hpp"
#include "swarmc/io/command_text.hpp"
#include "swarmc/io/report.hpp"

namespace py = pybind11;
using namespace swarmc;

namespace swarmc_python {
namespace {

// A record as the engine's JSON, back from Python (to_python's inverse): numpy
// arrays and scalars by their tolist(), mappings in their order.
nlohmann::ordered_json to_json(const py::handle& v) {
  if (v.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>();
  if (py::isinstance<py::int_>(v)) return v.cast<long long>();
  if (py::isinstance<py::float_>(v)) return v.cast<double>();
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (py::hasattr(v, "items")) {
    nlohmann::ordered_json j = nlohmann::ordered_json::object();
    for (const py::handle item : v.attr("items")()) {
      const py::tuple pair = py::reinterpret_borrow<py::tuple>(item);
      j[py::str(pair[0]).cast<std::string>()] = to_json(pair[1]);
    }
    return j;
  }
  if (py::hasattr(v, "tolist")) return to_json(v.attr("tolist")());
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    nlohmann::ordered_json j = nlohmann::ordered_json::array();
    for (const py::handle item : v) j.push_back(to_json(item));
    return j;
  }
  throw py::type_error("a record holds " + py::repr(v).cast<std::string>() + ": not a JSON value");
}

}  // namespace

void bind_command_text(py::module_& m) {
  m.def("simulation_summary", &simulation_summary, py::arg("result"));
  // The numbers through checked_def.hpp's kinds: a bool or a string is refused by name.
  def_checked(m, "optimize_start", [](const Optimizer& optimizer, const Problem& problem, const std::string& file,
                                      Real initial_fuel, Real initial_violation, const Checkpoint* resumed) {
    return optimize_start(optimizer, problem, file, initial_fuel.value, initial_violation.value, resumed);
  }, py::arg("optimizer"), py::arg("problem"), py::arg("file"), py::arg("initial_fuel"),
     py::arg("initial_violation"), py::arg("resumed") = nullptr);
  def_checked(m, "generation_line", [](const py::object& record, Real initial_fuel) {
    return generation_line(to_json(record), initial_fuel.value);
  }, py::arg("record"), py::arg("initial_fuel"));
  m.def("optimize_end", [](const py::object& record, const SimulationResult* optimum) {
    return optimize_end(to_json(record), optimum);
  }, py::arg("record"), py::arg("optimum") = nullptr);
  // How an optimisation's message ends when its validation was interrupted (the runner's exit code reads it).
  m.attr("VALIDATION_INTERRUPTED") = kValidationInterrupted;
  // `swarmc_cli ... --json`'s writer: checked, whole or not at all.
  m.def("write_json", [](const std::string& path, const py::object& record) {
    check_output_path("path", path);
    write_json(to_json(record), path);
  }, py::arg("path"), py::arg("record"));
}

}  // namespace swarmc_python
