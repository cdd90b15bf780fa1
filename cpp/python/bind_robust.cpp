// Bindings of robust optimisation's sample statistics (robust.hpp).
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "swarmc/analysis/evaluate.hpp"
#include "swarmc/io/report.hpp"
#include "swarmc/analysis/robust.hpp"
#include "swarmc/base/statistics.hpp"
#include "swarmc/scenario/uncertainty.hpp"

#include "bind.hpp"
#include "convert.hpp"

namespace py = pybind11;

namespace swarmc_python {

void bind_robust(py::module_& m) {
  m.def("robust_objective_names", &swarmc::robust_objective_names);
  // validation_seed and wilson_interval are bound with the ensembles (bind_ensemble.cpp).
  // x on samples 0..samples-1 of the problem's [uncertainty] under `seed`
  // (None: the table's), one parallel batch with the GIL released: the
  // statistics' record (sample_statistics_json).
  m.def("sample_statistics", [](const swarmc::Problem& problem, const std::vector<double>& x,
                                long long samples, const py::object& seed, double alpha, const py::object& threads) {
    const int nthreads = threads_arg(threads);
    if (samples < 1) throw std::invalid_argument("samples = " + std::to_string(samples) + ": must be at least 1");
    if (!(alpha > 0.0 && alpha < 1.0))
      throw std::invalid_argument("alpha = " + swarmc::show_number(alpha) + ": must be in (0, 1)");
    std::optional<std::int64_t> chosen;
    if (!seed.is_none()) chosen = seed.cast<std::int64_t>();
    swarmc::SampleStatistics stats;
    {
      py::gil_scoped_release release;
      const auto evaluations = swarmc::evaluate_samples(problem, {x}, samples, chosen, nthreads);
      stats = swarmc::sample_statistics(evaluations.front(), alpha, problem.scenario().constraints);
    }
    return to_python(swarmc::sample_statistics_json(stats));
  }, py::arg("problem"), py::arg("x"), py::arg("samples"), py::arg("seed") = py::none(), py::arg("alpha") = 0.9,
     py::arg("threads") = py::none());
}

}  // namespace swarmc_python
