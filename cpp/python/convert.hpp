// Python values to engine values and back, for the bindings: every argument
// is checked here or by the engine, so a wrong type or value gets the
// engine's one-line message ("key = value: why"), never pybind11's dump.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <toml++/toml.h>

#include <nlohmann/json.hpp>
#include <cstdint>
#include <optional>
#include <utility>
#include <string>
#include <vector>

#include "swarmc/optimize/optimizer.hpp"
#include "swarmc/scenario/scenario.hpp"
#include "swarmc/simulate/simulate.hpp"
#include "swarmc/scenario/solver_options.hpp"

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

// The one conversion of a numeric argument (numeric_args.hpp declares the
// kinds a binding takes): a Python int or a numpy integer within 64 bits; a
// real number is any of those or a Python/numpy float. Bools (numpy's too),
// strings and floats for an integer raise TypeError, a value beyond the type
// ValueError, each naming key and the value.
std::int64_t integer_value(const char* key, const py::handle& value);
double real_value(const char* key, const py::handle& value);
// None -> fallback, else integer_value.
long long integer_arg(const char* key, const py::object& value, long long fallback);
// None -> nullopt, else real_value.
std::optional<double> real_arg(const char* key, const py::object& value);
// A str; else TypeError naming key.
std::string string_arg(const char* key, const py::object& value);
// None -> OpenMP's default (0); an int in [1, kMaxThreads] (key names it).
int threads_arg(const py::object& threads, const char* key = "threads");
// `outputs`: None, a sample count, or a 1-D sequence of times, into options.
void outputs_arg(const py::object& outputs, swarmc::SolverOptions& options);
// simulate()'s solver keywords, described once (the table in convert.cpp):
// the functions that run simulations take them last, in the table's order and
// with its defaults (checked_def.hpp's def_with_solver_keywords), a dict of them converts
// through the same entries, and Python reads the list (_core.SOLVER_KEYWORDS).
struct SolverKeyword {
  const char* name;
  const char* kind;      // "real", "integer", "choice" or "outputs": how a command line reads it
  const char* fallback;  // Python's default: a name, or nullptr for None
  // Checks the value (the default where not given) and sets it.
  void (*set)(swarmc::SolverOptions&, const py::object& value);
};
const std::vector<SolverKeyword>& solver_keywords();
py::object fallback_of(const SolverKeyword& k);  // its default as a Python value
constexpr std::size_t kSolverKeywordCount = 10;  // the table's length, checked where it is written

// Which of them a function takes: an ensemble keeps no trajectories, so no `outputs`.
enum class SolverKeywords { all, without_outputs };
// The keyword at `position` of the list `which` takes.
const SolverKeyword& solver_keyword(SolverKeywords which, std::size_t position);
// The keywords' values in the list's order as the engine's options, each checked in that order.
swarmc::SolverOptions solver_options(SolverKeywords which, const std::vector<py::object>& values);
// A dict of keywords (absent: the default) as the engine's options; a key
// the list does not have raises TypeError ("unknown option KEY").
swarmc::SolverOptions solver_options(SolverKeywords which, const py::dict& options);

// The keyword at `position` of the list as pybind11's argument, with its default.
py::arg_v solver_keyword_arg(SolverKeywords which, std::size_t position);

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
// A batch's evaluations as (fitness, violation, errors): two arrays and a list of messages ("" where none failed).
py::tuple evaluations_tuple(const std::vector<swarmc::Evaluation>& evals);
// A numpy array's values, checked to hold `size` of them (`key` names it).
std::vector<double> values_of(const py::array_t<double, py::array::c_style | py::array::forcecast>& a,
                              std::size_t size, const char* key);

}  // namespace swarmc_python
