// Bindings of the uncertainty topic: samples of [uncertainty], the ensemble
// statistics (one implementation, statistics.hpp) and ensembles.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bind.hpp"
#include "checked_def.hpp"
#include "convert.hpp"
#include "swarmc/analysis/ensemble.hpp"
#include "swarmc/io/report.hpp"
#include "swarmc/base/statistics.hpp"
#include "swarmc/scenario/uncertainty.hpp"

#include <algorithm>
#include <iterator>

namespace swarmc_python {

namespace {
using namespace swarmc;

using Values = py::array_t<double, py::array::c_style | py::array::forcecast>;

std::vector<double> values_arg(const py::array_t<double, py::array::c_style | py::array::forcecast>& a) {
  if (a.ndim() != 1) throw std::invalid_argument("values: expected a 1-D array of numbers");
  return std::vector<double>(a.data(), a.data() + a.size());
}

// A sample's row as plain values (its pickled state, for rows that come back from executors).
py::tuple approach_state(const Approach& a) { return py::make_tuple(a.value, a.time, a.i, a.j); }
Approach approach_of(const py::handle& h) {
  const py::tuple t = h.cast<py::tuple>();
  return Approach{t[0].cast<double>(), t[1].cast<double>(), t[2].cast<int>(), t[3].cast<int>()};
}

// The observables travel by name (observable_table()), each as its approach
// (value, time, i, j): a new observable needs nothing here.
py::tuple sample_state(const EnsembleSample& s) {
  py::dict observed;
  for (const ObservableInfo& info : observable_table()) observed[info.name] = approach_state(info.get(s.observables));
  return py::make_tuple(s.fuel, s.delta_v, s.violation, s.feasible, s.failed, s.error, observed);
}

EnsembleSample sample_of(const py::tuple& t) {
  if (t.size() != 7) throw std::invalid_argument("EnsembleSample state: expected 7 values");
  EnsembleSample s;
  s.fuel = t[0].cast<double>();
  s.delta_v = t[1].cast<double>();
  s.violation = t[2].cast<double>();
  s.feasible = t[3].cast<bool>();
  s.failed = t[4].cast<bool>();
  s.error = t[5].cast<std::string>();
  const py::dict observed = t[6].cast<py::dict>();
  for (const ObservableInfo& info : observable_table())
    if (observed.contains(info.name)) info.set(s.observables, approach_of(observed[info.name]));
  return s;
}

// simulate()'s keyword options but `outputs` as a dict (absent: the default), each checked.
SolverOptions options_of(const py::dict& options) { return solver_options(SolverKeywords::without_outputs, options); }

std::vector<std::pair<std::string, double>> named_params(const Scenario& scenario, const py::object& params) {
  std::vector<std::pair<std::string, double>> named;
  if (params.is_none()) return named;
  // Checked like simulate(params=...): names and values through with_params.
  (void)with_params(scenario, params);
  for (auto&& [k, v] : params.cast<py::dict>()) named.emplace_back(k.cast<std::string>(), v.cast<double>());
  return named;
}

}  // namespace

void bind_ensemble(py::module_& m) {
  def_checked(m, "sample_scenario", [](const Scenario& s, Integer index, OptionalInteger seed) {
    return sample_scenario(s, index.value, seed.value);
  }, py::arg("scenario"), py::arg("index"), py::arg("seed") = py::none());
  def_checked(m, "validation_seed", [](Integer seed) { return validation_seed(seed.value); }, py::arg("seed"));

  using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;
  m.def("stat_mean", [](const Array& v) { return mean(values_arg(v)); }, py::arg("values"));
  m.def("stat_std", [](const Array& v) { return standard_deviation(values_arg(v)); }, py::arg("values"));
  def_checked(m, "stat_quantile", [](const Array& v, Real q) { return quantile(values_arg(v), q.value); },
              py::arg("values"), py::arg("q"));
  def_checked(m, "stat_cvar", [](const Array& v, Real alpha) { return cvar(values_arg(v), alpha.value); },
              py::arg("values"), py::arg("alpha"));
  def_checked(m, "wilson_interval", [](Integer k, Integer n, Real z) {
    const Proportion p = wilson_interval(k.value, n.value, z.value);
    return py::make_tuple(p.p, p.lower, p.upper);
  }, py::arg("k"), py::arg("n"), py::arg("z") = 1.959963984540054);

  // An ensemble as ensemble_json's dict, the batch run with the GIL released;
  // progress(done, total) is called between its parts with the GIL held, and
  // Ctrl-C (a pending KeyboardInterrupt) stops it there.
  def_with_solver_keywords<SolverKeywords::without_outputs>(
      m, "ensemble",
      [](SolverOptions o, const Scenario& scenario, OptionalInteger samples, OptionalInteger seed,
         const py::object& params, Threads threads, const py::object& progress) {
        const std::vector<std::pair<std::string, double>> named = named_params(scenario, params);
        const EnsembleProgress report = [&progress](std::int64_t done, std::int64_t total) {
          py::gil_scoped_acquire gil;
          if (!progress.is_none()) progress(done, total);
          if (PyErr_CheckSignals() != 0) throw py::error_already_set();
        };
        EnsembleResult e;
        {
          py::gil_scoped_release release;
          e = run_ensemble(scenario, samples.value, seed.value, named, o, threads.value, report);
        }
        return to_python(ensemble_json(e));
      },
      py::arg("scenario"), py::arg("samples") = py::none(), py::arg("seed") = py::none(),
      py::arg("params") = py::none(), py::arg("threads") = py::none(), py::arg("progress") = py::none());

  // The ensemble in pieces (ensemble.hpp), for executors: rows that travel
  // (pickled as plain values), run on a worker, and gathered where the
  // statistics are computed once.
  py::class_<EnsembleSample>(m, "EnsembleSample")
      .def_static("failure", [](const std::string& error) {
        EnsembleSample s;
        s.error = error;
        return s;
      }, py::arg("error"))
      .def_readonly("fuel", &EnsembleSample::fuel)
      .def_readonly("failed", &EnsembleSample::failed)
      .def_readonly("error", &EnsembleSample::error)
      .def(py::pickle([](const EnsembleSample& s) { return sample_state(s); },
                      [](const py::tuple& t) { return sample_of(t); }))
      .def("__eq__", [](const EnsembleSample& a, const EnsembleSample& b) {
        return sample_state(a).equal(sample_state(b));
      })
      .def("__repr__", [](const EnsembleSample& s) {
        return s.failed ? "EnsembleSample(failed: " + s.error + ")"
                        : "EnsembleSample(fuel=" + show_number(s.fuel) + ", feasible=" +
                              (s.feasible ? "True" : "False") + ")";
      });
  def_checked(m, "ensemble_rows", [](const Scenario& scenario, const std::vector<std::string>& names,
                                     const Values& rows, Integers samples, OptionalInteger sample_seed,
                                     Threads threads, const py::dict& options) {
    SimulationChunk chunk{scenario, names, rows_of(rows, names.size(), "params"), samples.value, sample_seed.value};
    const SolverOptions o = options_of(options);
    py::gil_scoped_release release;
    return ensemble_rows(chunk, o, threads.value);
  }, py::arg("scenario"), py::arg("names"), py::arg("rows"), py::arg("samples"), py::arg("sample_seed"),
        py::arg("threads"), py::arg("options"));
  // The ensemble's size S, every input checked as ensemble() checks it.
  def_checked(m, "ensemble_size", [](const Scenario& scenario, OptionalInteger samples, OptionalInteger seed,
                                     const py::object& params, const py::dict& options) {
    return prepare_ensemble(scenario, samples.value, seed.value, named_params(scenario, params), options_of(options))
        .scenario.uncertainty->samples;
  }, py::arg("scenario"), py::arg("samples"), py::arg("seed"), py::arg("params"), py::arg("options"));
  // The gathered rows (sample order) as ensemble_json's dict, the CLI's summary
  // text and the CLI's --json text (write_json's), so a cluster run prints and
  // writes what the local command does.
  def_checked(m, "ensemble_gather", [](const Scenario& scenario, OptionalInteger samples, OptionalInteger seed,
                                       const py::object& params, std::vector<EnsembleSample> rows, Real seconds,
                                       const py::dict& options) {
    EnsembleResult e =
        prepare_ensemble(scenario, samples.value, seed.value, named_params(scenario, params), options_of(options));
    if (static_cast<std::int64_t>(rows.size()) != e.scenario.uncertainty->samples)
      throw std::invalid_argument("ensemble_gather: " + std::to_string(rows.size()) + " rows for " +
                                  std::to_string(e.scenario.uncertainty->samples) + " samples");
    e.samples = std::move(rows);
    e.seconds = seconds.value;
    const nlohmann::ordered_json j = ensemble_json(e);
    return py::make_tuple(to_python(j), ensemble_summary(e), j.dump(2) + "\n");
  }, py::arg("scenario"), py::arg("samples"), py::arg("seed"), py::arg("params"), py::arg("rows"),
        py::arg("seconds"), py::arg("options"));
}

}  // namespace swarmc_python
