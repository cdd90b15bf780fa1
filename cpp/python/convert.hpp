// Python values to engine values and back, for the bindings: every argument
// is checked here or by the engine, so a wrong type or value gets the
// engine's one-line message ("key = value: why"), never pybind11's dump.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <toml++/toml.h>

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "swarmc/optimize/optimizer.hpp"
#include "swarmc/scenario.hpp"
#include "swarmc/simulate.hpp"
#include "swarmc/solver_options.hpp"

namespace swarmc_python {

namespace py = pybind11;

// A dict shaped like a scenario file as a TOML table, keeping each value's
// type so that the engine's validation sees exactly what a file would give it.
toml::table to_table(const py::dict& d, const std::string& path);

// A report's JSON as Python objects: arrays of numbers become numpy arrays
// (of integers, tuples), non-finite numbers stay inf/NaN.
py::object to_python(const nlohmann::ordered_json& j);

// repr(value), cut to a length a message can carry.
std::string shown(const py::handle& value);

// None -> fallback; an int in range; else TypeError/ValueError naming key.
long long integer_arg(const char* key, const py::object& value, long long fallback);
// None -> nullopt; a real number (not a bool); else TypeError naming key.
std::optional<double> real_arg(const char* key, const py::object& value);
// A str; else TypeError naming key.
std::string string_arg(const char* key, const py::object& value);
// None -> OpenMP's default (0); an int in [1, kMaxThreads].
int threads_arg(const py::object& threads);
// `outputs`: None, a sample count, or a 1-D sequence of times, into options.
void outputs_arg(const py::object& outputs, swarmc::SolverOptions& options);
// simulate()'s keyword options (None: not given) as the engine's options, each checked.
swarmc::SolverOptions solver_options(const py::object& rtol, const py::object& atol, const py::object& outputs,
                                     const py::object& integrator, const py::object& linear_solver,
                                     const py::object& max_steps, const py::object& pair_search,
                                     const py::object& pair_tolerance, const py::object& obstacle_search,
                                     const py::object& obstacle_tolerance);
// run(options) without the GIL, options asking Python's signal handlers
// between steps: Ctrl-C raises KeyboardInterrupt once the run unwinds. The
// handlers run in PyErr_CheckSignals, on the main thread and with the GIL, so
// the hook takes it briefly.
template <class Run>
auto interruptible(swarmc::SolverOptions& options, Run run) {
  options.interrupted = [] {
    py::gil_scoped_acquire gil;
    return PyErr_CheckSignals() != 0;
  };
  try {
    py::gil_scoped_release release;
    return run(options);
  } catch (const swarmc::SimulationInterrupted&) {
    throw py::error_already_set();
  }
}
// params {name: value} onto a scenario; messages say "params.NAME".
swarmc::Scenario with_params(const swarmc::Scenario& s, const py::object& params);

py::array_t<double> array(const std::vector<double>& v, std::vector<py::ssize_t> shape);
py::array_t<double> matrix(const std::vector<std::vector<double>>& rows, std::size_t cols);
std::vector<std::vector<double>> rows_of(const py::array_t<double, py::array::c_style | py::array::forcecast>& a,
                                         std::size_t cols, const std::string& key);
py::list history_list(const swarmc::Optimizer& o);
// A numpy array's values, checked to hold `size` of them (`key` names it).
std::vector<double> values_of(const py::array_t<double, py::array::c_style | py::array::forcecast>& a,
                              std::size_t size, const char* key);

}  // namespace swarmc_python
