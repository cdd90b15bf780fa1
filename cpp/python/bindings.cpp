// pybind11 bindings: thin wrappers over the C++ engine. The Python-facing API
// (docstrings, reprs, dict handling) lives in python/swarmc/.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <limits>

#include "swarmc/evaluate.hpp"
#include "swarmc/optimize/methods.hpp"
#include "swarmc/optimize/optimizer.hpp"
#include "swarmc/optimize/registry.hpp"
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
                          py::str(py::type::handle_of(obj).attr("__name__")).cast<std::string>());
}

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

// An integer option from Python, checked here so that a wrong type or an
// out-of-range value gets the engine's one-line message, not pybind11's dump.
long long integer_arg(const char* key, const py::object& value, long long fallback) {
  if (value.is_none()) return fallback;
  const std::string shown = py::repr(value).cast<std::string>();
  if (py::isinstance<py::bool_>(value) || !py::isinstance<py::int_>(value))
    throw py::type_error(std::string(key) + " = " + shown + ": expected an int");
  int overflow = 0;
  const long long n = PyLong_AsLongLongAndOverflow(value.ptr(), &overflow);
  if (overflow != 0) throw std::invalid_argument(std::string(key) + " = " + shown + ": out of range");
  return n;
}

// A thread count from Python: None is OpenMP's default (0); the range is the engine's.
int threads_arg(const py::object& threads) {
  if (threads.is_none()) return 0;
  long long n = -1;  // out of range, shown as given
  try {
    n = integer_arg("threads", threads, 0);
  } catch (const std::invalid_argument&) {
  }
  if (n < 1 || n > kMaxThreads)
    throw std::invalid_argument("threads = " + py::repr(threads).cast<std::string>() + ": must be in [1, " +
                                std::to_string(kMaxThreads) + "]");
  return static_cast<int>(n);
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
                                         std::size_t cols) {
  if (a.ndim() != 2 || static_cast<std::size_t>(a.shape(1)) != cols)
    throw py::value_error("candidates: expected an array of shape (k, " + std::to_string(cols) + ")");
  std::vector<std::vector<double>> rows(static_cast<std::size_t>(a.shape(0)));
  for (std::size_t i = 0; i < rows.size(); ++i) rows[i].assign(a.data(i, 0), a.data(i, 0) + cols);
  return rows;
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "swarmc's C++ engine (use the swarmc package, not this module)";
  m.attr("version") = SWARMC_VERSION;

  // Translators run last-registered first: the subclass goes after its base.
  py::register_exception<ScenarioError>(m, "ScenarioError", PyExc_ValueError);
  py::register_exception<ScenarioTypeError>(m, "ScenarioTypeError", PyExc_TypeError);
  py::register_exception<SimulationError>(m, "SimulationError", PyExc_RuntimeError);
  m.attr("MAX_THREADS") = kMaxThreads;
  m.def("check_threads", &threads_arg, py::arg("threads"));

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
  m.def("optimizer_method_names", &optimizer_method_names);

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
      .def_property_readonly("fuel", [](const SimulationResult& r) {
        std::vector<double> fuel(r.work.size());
        for (std::size_t k = 0; k < fuel.size(); ++k) fuel[k] = r.fuel(r.work[k], r.delta_v[k]);
        return array(fuel, {static_cast<py::ssize_t>(r.t.size()), static_cast<py::ssize_t>(r.craft)});
      })
      .def("summary", [](const SimulationResult& r) { return to_python(summary_json(r)); })
      .def("summary_json", [](const SimulationResult& r) { return summary_json(r).dump(); })
      .def("write_csv", &write_csv, py::arg("path"));

  m.def(
      "simulate",
      [](const Scenario& s, std::optional<double> rtol, std::optional<double> atol,
         std::optional<std::vector<double>> outputs, const std::string& integrator,
         const std::string& linear_solver, const py::object& max_steps, const std::string& pair_search,
         std::optional<double> pair_tolerance) {
        SolverOptions o;
        o.rtol = rtol;
        o.atol = atol;
        o.outputs = std::move(outputs);
        o.integrator = parse_integrator(integrator);
        o.linear_solver = parse_linear_solver(linear_solver);
        o.max_steps = static_cast<long>(integer_arg("max_steps", max_steps, kDefaultMaxSteps));
        o.pair_search = parse_pair_search(pair_search);
        o.pair_tolerance = pair_tolerance;
        py::gil_scoped_release release;
        return simulate(s, o);
      },
      py::arg("scenario"), py::arg("rtol") = py::none(), py::arg("atol") = py::none(),
      py::arg("outputs") = py::none(), py::arg("integrator") = "auto", py::arg("linear_solver") = "auto",
      py::arg("max_steps") = py::none(), py::arg("pair_search") = "auto", py::arg("pair_tolerance") = py::none());

  py::class_<Problem>(m, "Problem")
      .def(py::init([](const Scenario& s, const py::object& max_steps) {
        SolverOptions o;
        o.max_steps = static_cast<long>(integer_arg("max_steps", max_steps, kDefaultMaxSteps));
        return Problem(s, o);
      }), py::arg("scenario"), py::arg("max_steps") = py::none())
      .def_property_readonly("names", [](const Problem& p) { return p.space().names; })
      .def_property_readonly("lower", [](const Problem& p) { return p.space().lower; })
      .def_property_readonly("upper", [](const Problem& p) { return p.space().upper; })
      .def_property_readonly("initial", [](const Problem& p) { return p.space().initial; })
      .def("scenario_at", &Problem::scenario_at)
      .def("evaluate_batch", [](const Problem& p, const py::array_t<double, py::array::c_style | py::array::forcecast>& xs,
                                const py::object& threads_obj) {
        const int threads = threads_arg(threads_obj);
        const std::vector<std::vector<double>> rows = rows_of(xs, p.space().dimension());
        std::vector<Evaluation> evals;
        {
          py::gil_scoped_release release;
          evals = evaluate_batch(p, rows, threads);
        }
        std::vector<double> fitness, violation;
        std::vector<std::string> errors;
        for (const Evaluation& e : evals) {
          fitness.push_back(e.fitness);
          violation.push_back(e.violation);
          errors.push_back(e.error);
        }
        return py::make_tuple(array(fitness, {static_cast<py::ssize_t>(fitness.size())}),
                              array(violation, {static_cast<py::ssize_t>(violation.size())}), errors);
      }, py::arg("candidates"), py::arg("threads") = py::none());

  py::class_<Optimizer>(m, "Optimizer")
      .def_property_readonly("name", &Optimizer::name)
      .def("ask", [](Optimizer& o) { return matrix(o.ask(), o.space().dimension()); })
      .def("tell", &Optimizer::tell, py::arg("fitness"), py::arg("violation"))
      .def("stop", &Optimizer::stop, py::arg("why"))
      .def_property_readonly("done", &Optimizer::done)
      .def_property_readonly("converged", &Optimizer::converged)
      .def_property_readonly("message", &Optimizer::message)
      .def_property_readonly("best_x", [](const Optimizer& o) { return o.best().x; })
      .def_property_readonly("best_fitness", [](const Optimizer& o) { return o.best().fitness; })
      .def_property_readonly("best_violation", [](const Optimizer& o) { return o.best().violation; })
      .def_property_readonly("evaluations", &Optimizer::evaluations)
      .def_property_readonly("generations", &Optimizer::generations)
      .def_property_readonly("failures", &Optimizer::failures)
      .def_property_readonly("names", [](const Optimizer& o) { return o.space().names; })
      .def_property_readonly("history", &history_list);

  m.def("make_optimizer", [](const Problem& p, const Scenario& s) { return make_optimizer(p.space(), s.optimizer); },
        py::arg("problem"), py::arg("scenario"));

  // The OpenMP driver. The GIL is released while a generation is evaluated and
  // taken back for the callback, which is also where Ctrl-C is noticed.
  m.def("run", [](Optimizer& opt, const Problem& problem, py::object callback, const py::object& threads_obj) {
    const int threads = threads_arg(threads_obj);
    GenerationCallback on_generation = [&](const Optimizer&, const GenerationRecord& rec) {
      py::gil_scoped_acquire acquire;
      if (PyErr_CheckSignals() != 0) {
        if (!PyErr_ExceptionMatches(PyExc_KeyboardInterrupt)) throw py::error_already_set();
        PyErr_Clear();
        opt.stop("interrupted (Ctrl-C) after generation " + std::to_string(rec.generation));
        return false;
      }
      if (callback.is_none()) return true;
      // None continues; anything else by its truth value (np.False_ and 0 stop too).
      const py::object keep_going = callback(to_python(generation_json(rec, opt.space())));
      return keep_going.is_none() || py::bool_(keep_going);
    };
    py::gil_scoped_release release;
    return run(opt, problem, on_generation, threads);
  }, py::arg("optimizer"), py::arg("problem"), py::arg("callback") = py::none(), py::arg("threads") = py::none());
}
