// Bindings of robust optimisation's sample statistics (robust.hpp).
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "swarmc/analysis/evaluate.hpp"
#include "swarmc/io/report.hpp"
#include "swarmc/analysis/robust.hpp"
#include "swarmc/base/statistics.hpp"
#include "swarmc/scenario/uncertainty.hpp"

#include "bind.hpp"
#include "checked_def.hpp"
#include "convert.hpp"

namespace py = pybind11;

namespace swarmc_python {

void bind_robust(py::module_& m) {
  m.def("robust_objective_names", &swarmc::robust_objective_names);
  // validation_seed and wilson_interval are bound with the ensembles (bind_ensemble.cpp).
  // x on samples 0..samples-1 of the problem's [uncertainty] under `seed`
  // (None: the table's), one parallel batch with the GIL released: the
  // statistics' record (sample_statistics_json).
  def_checked(m, "sample_statistics", [](const swarmc::Problem& problem, const std::vector<double>& x,
                                         Integer samples, OptionalInteger seed, Real alpha, Threads threads) {
    if (samples.value < 1 || samples.value > swarmc::kMaxSamples)  // the ensembles' bound: what can be held
      throw std::invalid_argument("samples = " + std::to_string(samples.value) + ": must be in [1, " +
                                  std::to_string(swarmc::kMaxSamples) + "]");
    if (!(alpha.value > 0.0 && alpha.value < 1.0))
      throw std::invalid_argument("alpha = " + swarmc::show_number(alpha.value) + ": must be in (0, 1)");
    swarmc::SampleStatistics stats;
    {
      py::gil_scoped_release release;
      const auto evaluations = swarmc::evaluate_samples(problem, {x}, samples.value, seed.value, threads.value);
      stats = swarmc::sample_statistics(evaluations.front(), alpha.value, problem.scenario().constraints);
    }
    return to_python(swarmc::sample_statistics_json(stats));
  }, py::arg("problem"), py::arg("x"), py::arg("samples"), py::arg("seed") = py::none(), py::arg("alpha") = 0.9,
     py::arg("threads") = py::none());
}

}  // namespace swarmc_python
