// pybind11 bindings: thin wrappers over the C++ engine. The Python-facing API
// (docstrings, reprs, dict handling) lives in python/swarmc/.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <limits>

#include "swarmc/analysis/evaluate.hpp"
#include "swarmc/optimize/checkpoint.hpp"
#include "swarmc/scenario/optimizer_methods.hpp"
#include "swarmc/optimize/optimizer.hpp"
#include "swarmc/optimize/registry.hpp"
#include "swarmc/base/output_file.hpp"
#include "swarmc/io/report.hpp"
#include "swarmc/scenario/scenario.hpp"
#include "swarmc/scenario/scenario_toml.hpp"
#include "swarmc/simulate/observables.hpp"
#include "swarmc/simulate/simulate.hpp"

#include "bind.hpp"
#include "checked_def.hpp"
#include "convert.hpp"

namespace py = pybind11;
using namespace swarmc;
using namespace swarmc_python;


PYBIND11_MODULE(_core, m) {
  m.doc() = "swarmc's C++ engine (use the swarmc package, not this module)";
  m.attr("version") = SWARMC_VERSION;

  // Translators run last-registered first: the subclass goes after its base.
  py::register_exception<ScenarioError>(m, "ScenarioError", PyExc_ValueError);
  py::register_exception<ScenarioTypeError>(m, "ScenarioTypeError", PyExc_TypeError);
  py::register_exception<SimulationError>(m, "SimulationError", PyExc_RuntimeError);
  // The observable table (observables.hpp), which the package's columns, reports and plots loop over.
  py::list observables;
  for (const ObservableInfo& o : observable_table()) {
    py::dict d;
    d["name"] = o.name;
    d["unit"] = o.unit;
    d["description"] = o.description;
    d["label"] = o.label;
    d["larger_is_worse"] = o.larger_is_worse;
    d["in_summary"] = o.in_summary;
    d["differentiable"] = o.differentiable;
    d["bound_key"] = o.bound_key ? py::object(py::str(o.bound_key)) : py::object(py::none());
    observables.append(d);
  }
  m.attr("OBSERVABLES") = py::tuple(observables);
  m.attr("MAX_THREADS") = kMaxThreads;
  def_checked(m, "check_threads", [](Threads threads) { return threads.value; }, py::arg("threads"));
  // Python's saves go through the engine's writer: checked first, written whole or not at all.
  m.def("write_file", [](const std::string& path, const py::bytes& data) {
    check_output_path("path", path);
    const std::string bytes = data;
    write_file_atomically(path, "output", [&](std::ostream& out) { out << bytes; });
  }, py::arg("path"), py::arg("data"));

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
      .def("with_parameters", &with_params, py::arg("params"));

  m.def("parameter_names", &parameter_names);
  m.def("optimizer_method_names", &optimizer_method_names);
  // The [optimizer] option table's keys and types ("integer" or "real"), in its order.
  m.def("optimizer_options", [] {
    py::list out;
    for (const OptimizerOption& o : optimizer_options())
      out.append(py::make_tuple(o.key, o.type == OptionType::integer ? "integer" : "real"));
    return out;
  });
  // The solver keywords (convert.hpp's table): (name, kind, default), in simulate()'s order.
  py::list solver_keyword_rows;
  for (const SolverKeyword& k : solver_keywords())
    solver_keyword_rows.append(py::make_tuple(k.name, k.kind, fallback_of(k)));
  m.attr("SOLVER_KEYWORDS") = py::tuple(solver_keyword_rows);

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
      .def("write_csv", py::overload_cast<const SimulationResult&, const std::string&>(&write_csv), py::arg("path"));

  // A result's report with the scenario and the options it ran with
  // (simulation_json): as Python objects, or as JSON text.
  m.def("simulation_report", [](const SimulationResult& r, const Scenario& s, const py::object& rtol,
                                const py::object& atol, const py::object& max_steps, bool as_text) -> py::object {
    py::dict given;
    given["rtol"] = rtol;
    given["atol"] = atol;
    given["max_steps"] = max_steps;
    const SolverOptions o = solver_options(SolverKeywords::all, given);
    const nlohmann::ordered_json j = simulation_json(r, s, o);
    return as_text ? py::object(py::str(j.dump())) : to_python(j);
  }, py::arg("result"), py::arg("scenario"), py::arg("rtol"), py::arg("atol"), py::arg("max_steps"),
     py::arg("as_text") = false);

  // The CSV of series held in Python (a loaded result): the engine's one CSV format.
  using Values = py::array_t<double, py::array::c_style | py::array::forcecast>;
  m.def("write_series_csv", [](const std::string& path, const Values& t, const Values& positions,
                               const Values& velocities, const Values& fuel, const Values& delta_v,
                               const std::optional<Values>& loss_times) {
    const std::size_t samples = static_cast<std::size_t>(t.size());
    const std::size_t craft = samples == 0 ? 0 : static_cast<std::size_t>(fuel.size()) / samples;
    const std::vector<double> tv = values_of(t, samples, "t");
    const std::vector<double> x = values_of(positions, samples * craft * 3, "positions");
    const std::vector<double> v = values_of(velocities, samples * craft * 3, "velocities");
    const std::vector<double> f = values_of(fuel, samples * craft, "fuel");
    const std::vector<double> dv = values_of(delta_v, samples * craft, "delta_v");
    const std::vector<double> lost_at = loss_times ? values_of(*loss_times, craft, "loss_times") : std::vector<double>();
    write_csv(SeriesView{tv, x, v, f, dv, craft, loss_times ? &lost_at : nullptr}, path);
  }, py::arg("path"), py::arg("t"), py::arg("positions"), py::arg("velocities"), py::arg("fuel"), py::arg("delta_v"),
     py::arg("loss_times") = py::none());

  // Every argument is checked here or by the engine (convert.hpp): Python
  // passes them through. The solver keywords follow each function's own.
  def_with_solver_keywords(
      m, "simulate",
      [](SolverOptions o, const Scenario& scenario, const py::object& params) {
        const Scenario s = with_params(scenario, params);
        return std::make_pair(interruptible(o, [&](const SolverOptions& run) { return simulate(s, run); }), s);
      },
      py::arg("scenario"), py::arg("params") = py::none());

  // A batch: chunks (scenario, parameter names, rows) simulated in parallel
  // with the GIL released; a (result, scenario, error) tuple a row, in order.
  def_with_solver_keywords(
      m, "simulate_many",
      [](SolverOptions o, const py::list& chunks, Threads threads) {
        std::vector<SimulationChunk> batch;
        for (const py::handle chunk : chunks) {
          const py::tuple c = chunk.cast<py::tuple>();
          SimulationChunk sc{c[0].cast<Scenario>(), c[1].cast<std::vector<std::string>>(), {}};
          sc.rows = rows_of(c[2].cast<Values>(), sc.names.size(), "params");
          batch.push_back(std::move(sc));
        }
        std::vector<BatchOutcome> outcomes;
        {
          py::gil_scoped_release release;
          outcomes = simulate_batch(batch, o, threads.value);
        }
        py::list out;
        for (BatchOutcome& b : outcomes)
          out.append(py::make_tuple(b.result ? py::cast(std::move(*b.result)) : py::none(),
                                    b.scenario ? py::cast(std::move(*b.scenario)) : py::none(), b.error));
        return out;
      },
      py::arg("chunks"), py::arg("threads") = py::none());

  py::class_<Problem> problem(m, "Problem");
  def_init_checked(problem, [](const Scenario& s, OptionalInteger max_steps) {
    SolverOptions o;
    o.max_steps = static_cast<long>(max_steps.value.value_or(kDefaultMaxSteps));
    return Problem(s, o);
  }, py::arg("scenario"), py::arg("max_steps") = py::none());
  problem.def_property_readonly("names", [](const Problem& p) { return p.space().names; })
      .def_property_readonly("lower", [](const Problem& p) { return p.space().lower; })
      .def_property_readonly("upper", [](const Problem& p) { return p.space().upper; })
      .def_property_readonly("initial", [](const Problem& p) { return p.space().initial; })
      .def("scenario_at", &Problem::scenario_at);
  def_checked(problem, "evaluate_batch", [](const Problem& p, const Values& xs, Threads threads) {
    const std::vector<std::vector<double>> rows = rows_of(xs, p.space().dimension(), "candidates");
    std::vector<Evaluation> evals;
    {
      py::gil_scoped_release release;
      evals = evaluate_batch(p, rows, threads.value);
    }
    return evaluations_tuple(evals);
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

  // The run's one serialisation (report.hpp's optimize_json), the initial set
  // and the incumbent evaluated with the GIL released. Ctrl-C in a robust
  // incumbent's validation leaves the record without it (the message says
  // so): the KeyboardInterrupt the handler left is taken as that stop.
  def_checked(m, "optimize_record", [](const Optimizer& opt, const Problem& problem, const std::string& failure,
                                        Real seconds, Threads threads) {
    OptimizeReport report;
    {
      py::gil_scoped_release release;
      report = evaluate_report(opt, problem, failure, seconds.value, threads.value);
    }
    if (report.validation_interrupted && PyErr_Occurred()) {
      if (!PyErr_ExceptionMatches(PyExc_KeyboardInterrupt)) throw py::error_already_set();
      PyErr_Clear();
    }
    return to_python(optimize_json(opt, problem, report));
  }, py::arg("optimizer"), py::arg("problem"), py::arg("failure"), py::arg("seconds"),
     py::arg("threads") = py::none());

  m.def("make_optimizer", [](const Problem& p, const Scenario& s) {
    std::unique_ptr<Optimizer> opt = make_optimizer(p.space(), s.optimizer);
    opt->check_problem(p);  // before any work
    return opt;
  },
        py::arg("problem"), py::arg("scenario"));

  // Topics with a file of their own (bind.hpp).
  bind_output(m);
  bind_ensemble(m);
  bind_fields(m);
  bind_sensitivity(m);
  bind_checkpoint(m);
  bind_robust(m);
  bind_hybrid(m);
  bind_driver(m);
  bind_command_text(m);
  bind_interrupt(m);
  bind_reference(m);
}
