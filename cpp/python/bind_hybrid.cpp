// Gradient batches for the ask/tell interface (optimizer.hpp's wants_gradients):
// method "hybrid"'s local phase.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bind.hpp"
#include "checked_def.hpp"
#include "convert.hpp"
#include "swarmc/analysis/gradient_evaluation.hpp"
#include "swarmc/optimize/optimizer.hpp"

namespace py = pybind11;
using namespace swarmc;

namespace swarmc_python {

void bind_hybrid(py::module_& m) {
  py::class_<Optimizer> optimizer = py::reinterpret_borrow<py::class_<Optimizer>>(m.attr("Optimizer"));
  optimizer.def_property_readonly("wants_gradients", &Optimizer::wants_gradients);
  // Evaluates the pending batch by sensitivity runs and hands their gradients to
  // the optimiser (tell() is still due): (fitness, violation, errors, seconds).
  def_checked(m, "evaluate_gradients", [](Optimizer& opt, const Problem& problem,
                                          const py::array_t<double, py::array::c_style | py::array::forcecast>& xs,
                                          Threads threads) {
    const std::vector<std::vector<double>> rows = rows_of(xs, problem.space().dimension(), "candidates");
    std::vector<GradientEvaluation> evals;
    {
      py::gil_scoped_release release;
      evals = evaluate_gradients(problem, rows, threads.value);
    }
    opt.tell_gradients(evals);
    std::vector<double> fitness, violation, seconds;
    std::vector<std::string> errors;
    for (const GradientEvaluation& g : evals) {
      fitness.push_back(g.evaluation.fitness);
      violation.push_back(g.evaluation.violation);
      errors.push_back(g.evaluation.error);
      seconds.push_back(g.seconds);
    }
    const auto k = static_cast<py::ssize_t>(fitness.size());
    return py::make_tuple(array(fitness, {k}), array(violation, {k}), errors, array(seconds, {k}));
  }, py::arg("optimizer"), py::arg("problem"), py::arg("candidates"), py::arg("threads") = py::none());
}

}  // namespace swarmc_python
