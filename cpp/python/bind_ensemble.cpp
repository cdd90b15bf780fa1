// Bindings of the uncertainty topic: samples of [uncertainty], the ensemble
// statistics (one implementation, statistics.hpp) and ensembles.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bind.hpp"
#include "convert.hpp"
#include "swarmc/ensemble.hpp"
#include "swarmc/report.hpp"
#include "swarmc/statistics.hpp"
#include "swarmc/uncertainty.hpp"

namespace swarmc_python {

namespace {
using namespace swarmc;

std::vector<double> values_arg(const py::array_t<double, py::array::c_style | py::array::forcecast>& a) {
  if (a.ndim() != 1) throw std::invalid_argument("values: expected a 1-D array of numbers");
  return std::vector<double>(a.data(), a.data() + a.size());
}

std::optional<std::int64_t> optional_integer(const char* key, const py::object& value) {
  if (value.is_none()) return std::nullopt;
  return integer_arg(key, value, 0);
}

}  // namespace

void bind_ensemble(py::module_& m) {
  m.def("sample_scenario", [](const Scenario& s, const py::object& index, const py::object& seed) {
    return sample_scenario(s, integer_arg("index", index, 0), optional_integer("seed", seed));
  }, py::arg("scenario"), py::arg("index"), py::arg("seed") = py::none());
  m.def("validation_seed", [](const py::object& seed) { return validation_seed(integer_arg("seed", seed, 0)); },
        py::arg("seed"));

  using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;
  m.def("stat_mean", [](const Array& v) { return mean(values_arg(v)); }, py::arg("values"));
  m.def("stat_std", [](const Array& v) { return standard_deviation(values_arg(v)); }, py::arg("values"));
  m.def("stat_quantile", [](const Array& v, double q) { return quantile(values_arg(v), q); }, py::arg("values"),
        py::arg("q"));
  m.def("stat_cvar", [](const Array& v, double alpha) { return cvar(values_arg(v), alpha); }, py::arg("values"),
        py::arg("alpha"));
  m.def("wilson_interval", [](std::int64_t k, std::int64_t n, double z) {
    const Proportion p = wilson_interval(k, n, z);
    return py::make_tuple(p.p, p.lower, p.upper);
  }, py::arg("k"), py::arg("n"), py::arg("z") = 1.959963984540054);

  // An ensemble as ensemble_json's dict, the batch run with the GIL released;
  // progress(done, total) is called between its parts with the GIL held, and
  // Ctrl-C (a pending KeyboardInterrupt) stops it there.
  m.def(
      "ensemble",
      [](const Scenario& scenario, const py::object& samples, const py::object& seed, const py::object& params,
         const py::object& rtol, const py::object& atol, const py::object& integrator,
         const py::object& linear_solver, const py::object& max_steps, const py::object& pair_search,
         const py::object& pair_tolerance, const py::object& obstacle_search, const py::object& obstacle_tolerance,
         const py::object& threads_obj, const py::object& progress) {
        const SolverOptions o = solver_options(rtol, atol, py::none(), integrator, linear_solver, max_steps,
                                               pair_search, pair_tolerance, obstacle_search, obstacle_tolerance);
        const int threads = threads_arg(threads_obj);
        std::vector<std::pair<std::string, double>> named;
        if (!params.is_none()) {
          // Checked like simulate(params=...): names and values through with_params.
          const Scenario checked = with_params(scenario, params);
          (void)checked;
          for (auto&& [k, v] : params.cast<py::dict>()) named.emplace_back(k.cast<std::string>(), v.cast<double>());
        }
        const EnsembleProgress report = [&progress](std::int64_t done, std::int64_t total) {
          py::gil_scoped_acquire gil;
          if (!progress.is_none()) progress(done, total);
          if (PyErr_CheckSignals() != 0) throw py::error_already_set();
        };
        EnsembleResult e;
        {
          py::gil_scoped_release release;
          e = run_ensemble(scenario, optional_integer("samples", samples), optional_integer("seed", seed), named, o,
                           threads, report);
        }
        return to_python(ensemble_json(e));
      },
      py::arg("scenario"), py::arg("samples") = py::none(), py::arg("seed") = py::none(),
      py::arg("params") = py::none(), py::arg("rtol") = py::none(), py::arg("atol") = py::none(),
      py::arg("integrator") = "auto", py::arg("linear_solver") = "auto", py::arg("max_steps") = py::none(),
      py::arg("pair_search") = "auto", py::arg("pair_tolerance") = py::none(),
      py::arg("obstacle_search") = "auto", py::arg("obstacle_tolerance") = py::none(), py::arg("threads") = py::none(),
      py::arg("progress") = py::none());
}

}  // namespace swarmc_python
