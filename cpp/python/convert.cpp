#include "convert.hpp"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "swarmc/analysis/evaluate.hpp"
#include "swarmc/scenario/parameters.hpp"
#include "swarmc/io/report.hpp"

namespace swarmc_python {

using namespace swarmc;

namespace {
// Deeper than any scenario needs; a self-referencing list would recurse forever.
constexpr int kMaxDepth = 64;
}  // namespace

std::string shown(const py::handle& value) {
  std::string s;
  try {
    s = py::repr(value).cast<std::string>();
  } catch (const py::error_already_set&) {  // e.g. nested too deep for repr itself
    s = "<a " + py::str(py::type::handle_of(value).attr("__name__")).cast<std::string>() + " too deep to show>";
  }
  if (s.size() > 80) s = s.substr(0, 77) + "...";
  return s;
}

namespace {

std::unique_ptr<toml::node> to_node(const py::handle& obj, const std::string& key, int depth);

toml::table table_of(const py::dict& d, const std::string& path, int depth) {
  toml::table t;
  for (auto item : d) {
    if (!py::isinstance<py::str>(item.first))
      throw py::type_error((path.empty() ? "" : path + ".") + shown(item.first) + ": scenario keys must be strings");
    const std::string name = item.first.cast<std::string>();
    const std::string key = path.empty() ? name : path + "." + name;
    std::unique_ptr<toml::node> n = to_node(item.second, key, depth + 1);
    t.insert(name, std::move(*n));
  }
  return t;
}

std::unique_ptr<toml::node> to_node(const py::handle& obj, const std::string& key, int depth) {
  if (depth > kMaxDepth)
    throw ScenarioError(key.substr(0, 80) + (key.size() > 80 ? "..." : "") + " = " + shown(obj) +
                        ": nested more than " + std::to_string(kMaxDepth) + " levels deep");
  if (py::isinstance<py::bool_>(obj)) return std::make_unique<toml::value<bool>>(obj.cast<bool>());
  if (py::isinstance<py::int_>(obj)) {
    try {
      return std::make_unique<toml::value<int64_t>>(obj.cast<int64_t>());
    } catch (const py::cast_error&) {
      throw ScenarioError(key + " = " + shown(obj) + ": integer out of range");
    }
  }
  if (py::isinstance<py::float_>(obj)) return std::make_unique<toml::value<double>>(obj.cast<double>());
  if (py::isinstance<py::str>(obj)) return std::make_unique<toml::value<std::string>>(obj.cast<std::string>());
  if (py::isinstance<py::dict>(obj)) return std::make_unique<toml::table>(table_of(obj.cast<py::dict>(), key, depth));
  // numpy scalars and arrays: through their Python equivalents.
  if (py::hasattr(obj, "tolist")) return to_node(obj.attr("tolist")(), key, depth);
  if (py::isinstance<py::list>(obj) || py::isinstance<py::tuple>(obj)) {
    auto arr = std::make_unique<toml::array>();
    std::size_t i = 0;
    for (auto item : obj) {
      std::unique_ptr<toml::node> n = to_node(item, key + "[" + std::to_string(i++) + "]", depth + 1);
      arr->push_back(std::move(*n));
    }
    return arr;
  }
  throw ScenarioTypeError(key + " = " + shown(obj) + ": unsupported type " +
                          py::str(py::type::handle_of(obj).attr("__name__")).cast<std::string>());
}

// numpy's bool is no int subclass, but converts like one: refused by name.
bool is_bool(const py::handle& value) {
  static PyObject* const numpy_bool = py::object(py::module_::import("numpy").attr("bool_")).release().ptr();
  return py::isinstance<py::bool_>(value) || PyObject_IsInstance(value.ptr(), numpy_bool) == 1;
}

bool is_instance_of(const py::handle& value, const char* abc) {
  return py::isinstance(value, py::module_::import("numbers").attr(abc));
}

[[noreturn]] void refuse_type(const char* key, const py::handle& value, const char* expected) {
  throw py::type_error(std::string(key) + " = " + shown(value) + ": expected " + expected);
}

[[noreturn]] void refuse_range(const char* key, const py::handle& value) {
  throw std::invalid_argument(std::string(key) + " = " + shown(value) + ": out of range");
}

}  // namespace

toml::table to_table(const py::dict& d, const std::string& path) { return table_of(d, path, 0); }

py::array_t<double> array(const std::vector<double>& v, std::vector<py::ssize_t> shape) {
  py::array_t<double> a(shape);
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

// A JSON value of the engine's reports as Python objects: arrays of numbers
// become numpy arrays (arrays of integers, tuples), and non-finite numbers
// stay inf/NaN (JSON prints them as null).
py::object to_python(const nlohmann::ordered_json& j) {
  switch (j.type()) {
    case nlohmann::ordered_json::value_t::null: return py::none();
    case nlohmann::ordered_json::value_t::boolean: return py::bool_(j.get<bool>());
    case nlohmann::ordered_json::value_t::number_integer:
    case nlohmann::ordered_json::value_t::number_unsigned: return py::int_(j.get<long long>());
    case nlohmann::ordered_json::value_t::number_float: return py::float_(j.get<double>());
    case nlohmann::ordered_json::value_t::string: return py::str(j.get<std::string>());
    case nlohmann::ordered_json::value_t::object: {
      py::dict d;
      for (auto it = j.begin(); it != j.end(); ++it) d[py::str(it.key())] = to_python(it.value());
      return std::move(d);
    }
    default: break;
  }
  py::list items;
  bool integers = !j.empty(), numbers = true;
  for (const auto& v : j) {
    items.append(to_python(v));
    integers = integers && v.is_number_integer();
    numbers = numbers && (v.is_number() || (v.is_array() && !v.empty() && v[0].is_number()));
  }
  if (integers) return py::tuple(items);
  if (numbers && !j.empty()) return py::module_::import("numpy").attr("array")(items, "float64");
  return std::move(items);
}

// Numeric options from Python, checked here so that a wrong type or an
// out-of-range value gets the engine's one-line message, not pybind11's dump
// (and never a conversion after the GIL is released).
std::int64_t integer_value(const char* key, const py::handle& value) {
  if (is_bool(value) || !(py::isinstance<py::int_>(value) || is_instance_of(value, "Integral")))
    refuse_type(key, value, "an int");
  const py::object index = py::reinterpret_steal<py::object>(PyNumber_Index(value.ptr()));
  if (!index) {
    PyErr_Clear();
    refuse_type(key, value, "an int");
  }
  int overflow = 0;
  const long long n = PyLong_AsLongLongAndOverflow(index.ptr(), &overflow);
  if (overflow != 0) refuse_range(key, value);
  return n;
}

double real_value(const char* key, const py::handle& value) {
  if (is_bool(value) || !(py::isinstance<py::int_>(value) || py::isinstance<py::float_>(value) ||
                          is_instance_of(value, "Real")))
    refuse_type(key, value, "a number");
  const double x = PyFloat_AsDouble(value.ptr());
  if (PyErr_Occurred()) {  // an int beyond the doubles
    PyErr_Clear();
    refuse_range(key, value);
  }
  return x;
}

long long integer_arg(const char* key, const py::object& value, long long fallback) {
  return value.is_none() ? fallback : integer_value(key, value);
}

std::optional<double> real_arg(const char* key, const py::object& value) {
  if (value.is_none()) return std::nullopt;
  return real_value(key, value);
}

std::string string_arg(const char* key, const py::object& value) {
  if (!py::isinstance<py::str>(value)) throw py::type_error(std::string(key) + " = " + shown(value) + ": expected a str");
  return value.cast<std::string>();
}

void outputs_arg(const py::object& outputs, SolverOptions& options) {
  if (outputs.is_none()) return;
  if (!is_bool(outputs) && is_instance_of(outputs, "Integral")) {  // a count (a numpy integer too)
    options.output_count = integer_value("outputs", outputs);
    return;
  }
  const auto np = py::module_::import("numpy");
  py::array_t<double> times;
  try {
    // A lone number that is no count, or text, is neither a count nor a list of times.
    if (is_bool(outputs) || py::isinstance<py::str>(outputs) || py::isinstance<py::bytes>(outputs) ||
        is_instance_of(outputs, "Number"))
      throw py::type_error("");
    times = np.attr("asarray")(outputs, "float64");
  } catch (const py::error_already_set&) {
    throw py::type_error("outputs = " + shown(outputs) + ": expected a sample count or a sorted list of times");
  } catch (const py::type_error&) {
    throw py::type_error("outputs = " + shown(outputs) + ": expected a sample count or a sorted list of times");
  }
  if (times.ndim() != 1 || times.size() == 0)
    throw std::invalid_argument("outputs = " + shown(outputs) + ": expected a non-empty 1-D list of times");
  options.outputs = std::vector<double>(times.data(), times.data() + times.size());
}

// The rows' order is simulate()'s keyword order (a Python wrapper passes them
// by position) and the order in which values are checked.
const std::vector<SolverKeyword>& solver_keywords() {
  using V = const py::object&;
  static const std::vector<SolverKeyword> table = {
      {"rtol", "real", nullptr, [](SolverOptions& o, V v) { o.rtol = real_arg("rtol", v); }},
      {"atol", "real", nullptr, [](SolverOptions& o, V v) { o.atol = real_arg("atol", v); }},
      {"outputs", "outputs", nullptr, [](SolverOptions& o, V v) { outputs_arg(v, o); }},
      {"integrator", "choice", "auto",
       [](SolverOptions& o, V v) { o.integrator = parse_integrator(string_arg("integrator", v)); }},
      {"linear_solver", "choice", "auto",
       [](SolverOptions& o, V v) { o.linear_solver = parse_linear_solver(string_arg("linear_solver", v)); }},
      {"max_steps", "integer", nullptr,
       [](SolverOptions& o, V v) { o.max_steps = static_cast<long>(integer_arg("max_steps", v, kDefaultMaxSteps)); }},
      {"pair_search", "choice", "auto",
       [](SolverOptions& o, V v) { o.pair_search = parse_pair_search(string_arg("pair_search", v)); }},
      {"pair_tolerance", "real", nullptr,
       [](SolverOptions& o, V v) { o.pair_tolerance = real_arg("pair_tolerance", v); }},
      {"obstacle_search", "choice", "auto",
       [](SolverOptions& o, V v) { o.obstacle_search = parse_obstacle_search(string_arg("obstacle_search", v)); }},
      {"obstacle_tolerance", "real", nullptr,
       [](SolverOptions& o, V v) { o.obstacle_tolerance = real_arg("obstacle_tolerance", v); }},
  };
  if (table.size() != kSolverKeywordCount) throw std::logic_error("solver_keywords: kSolverKeywordCount is stale");
  return table;
}

namespace {
// The table's rows a list takes, in order.
const std::vector<const SolverKeyword*>& keyword_list(SolverKeywords which) {
  static const auto rows = [](bool with_outputs) {
    std::vector<const SolverKeyword*> out;
    for (const SolverKeyword& k : solver_keywords())
      if (with_outputs || std::string(k.name) != "outputs") out.push_back(&k);
    return out;
  };
  static const std::vector<const SolverKeyword*> all = rows(true), without_outputs = rows(false);
  return which == SolverKeywords::all ? all : without_outputs;
}

}  // namespace

py::object fallback_of(const SolverKeyword& k) { return k.fallback ? py::object(py::str(k.fallback)) : py::none(); }

const SolverKeyword& solver_keyword(SolverKeywords which, std::size_t position) {
  return *keyword_list(which).at(position);
}

py::arg_v solver_keyword_arg(SolverKeywords which, std::size_t position) {
  const SolverKeyword& k = solver_keyword(which, position);
  return py::arg(k.name) = fallback_of(k);
}

SolverOptions solver_options(SolverKeywords which, const std::vector<py::object>& values) {
  const std::vector<const SolverKeyword*>& list = keyword_list(which);
  if (values.size() != list.size()) throw std::logic_error("solver_options: a value for each keyword expected");
  SolverOptions o;
  for (std::size_t k = 0; k < list.size(); ++k) list[k]->set(o, values[k]);
  return o;
}

SolverOptions solver_options(SolverKeywords which, const py::dict& options) {
  const std::vector<const SolverKeyword*>& list = keyword_list(which);
  for (const auto& item : options) {
    const std::string key = item.first.cast<std::string>();
    if (std::none_of(list.begin(), list.end(), [&](const SolverKeyword* k) { return key == k->name; }))
      throw py::type_error("unknown option " + key);
  }
  std::vector<py::object> values;
  for (const SolverKeyword* k : list) values.push_back(options.contains(k->name) ? options[k->name] : fallback_of(*k));
  return solver_options(which, values);
}

Scenario with_params(const Scenario& s, const py::object& params) {
  Scenario copy = s;
  if (params.is_none()) return copy;
  if (!py::isinstance(params, py::module_::import("collections.abc").attr("Mapping")))
    throw py::type_error("params = " + shown(params) + ": expected a dict of name -> value");
  for (auto item : params.cast<py::dict>()) {
    if (!py::isinstance<py::str>(item.first))
      throw py::type_error("params key " + shown(item.first) + ": expected a parameter name (str)");
    const std::string key = "params." + item.first.cast<std::string>();
    const py::object value = py::reinterpret_borrow<py::object>(item.second);
    if (value.is_none()) throw py::type_error(key + " = None: expected a number");
    if (!find_parameter(item.first.cast<std::string>()))
      throw ScenarioError(unknown_parameter_message(key, shown(value)));
    set_parameter(copy, item.first.cast<std::string>(), *real_arg(key.c_str(), value), key);
  }
  copy.validate();
  return copy;
}

// A thread count from Python: None is OpenMP's default (0); the range is the engine's.
int threads_arg(const py::object& threads, const char* key) {
  if (threads.is_none()) return 0;
  long long n = -1;  // out of range (as shown)
  try {
    n = integer_value(key, threads);
  } catch (const std::invalid_argument&) {
  }
  return checked_threads(n, key, shown(threads));
}

py::list history_list(const Optimizer& o) {
  py::list l;
  for (const GenerationRecord& r : o.history()) l.append(to_python(generation_json(r, o.space())));
  return l;
}

py::array_t<double> matrix(const std::vector<std::vector<double>>& rows, std::size_t cols) {
  py::array_t<double> a({static_cast<py::ssize_t>(rows.size()), static_cast<py::ssize_t>(cols)});
  for (std::size_t i = 0; i < rows.size(); ++i) std::copy(rows[i].begin(), rows[i].end(), a.mutable_data(i, 0));
  return a;
}

std::vector<std::vector<double>> rows_of(const py::array_t<double, py::array::c_style | py::array::forcecast>& a,
                                         std::size_t cols, const std::string& key) {
  if (a.ndim() != 2 || static_cast<std::size_t>(a.shape(1)) != cols)
    throw py::value_error(key + ": expected an array of shape (k, " + std::to_string(cols) + ")");
  std::vector<std::vector<double>> rows(static_cast<std::size_t>(a.shape(0)));
  if (cols == 0) return rows;  // no element to index
  for (std::size_t i = 0; i < rows.size(); ++i) rows[i].assign(a.data(i, 0), a.data(i, 0) + cols);
  return rows;
}

std::vector<double> values_of(const py::array_t<double, py::array::c_style | py::array::forcecast>& a,
                              std::size_t size, const char* key) {
  if (static_cast<std::size_t>(a.size()) != size)
    throw py::value_error(std::string(key) + ": expected " + std::to_string(size) + " values, got " +
                          std::to_string(a.size()));
  return std::vector<double>(a.data(), a.data() + a.size());
}

py::tuple evaluations_tuple(const std::vector<swarmc::Evaluation>& evals) {
  std::vector<double> fitness, violation;
  std::vector<std::string> errors;
  for (const swarmc::Evaluation& e : evals) {
    fitness.push_back(e.fitness);
    violation.push_back(e.violation);
    errors.push_back(e.error);
  }
  const auto k = static_cast<py::ssize_t>(fitness.size());
  return py::make_tuple(array(fitness, {k}), array(violation, {k}), errors);
}

}  // namespace swarmc_python
