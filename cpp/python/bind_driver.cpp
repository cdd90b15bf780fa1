// The one optimisation driver (optimize/driver.hpp) and its evaluators: the
// engine's OpenMP evaluator as swarmc._core.Evaluator, whose Python
// subclasses may override evaluate(candidates) -> (fitness, violation,
// errors) through the trampoline below (swarmc.executor_pool's executor
// evaluator does), the gradient batches staying with the engine.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "bind.hpp"
#include "checked_def.hpp"
#include "convert.hpp"
#include "swarmc/analysis/evaluator.hpp"
#include "swarmc/io/report.hpp"
#include "swarmc/optimize/checkpoint.hpp"
#include "swarmc/optimize/driver.hpp"

namespace py = pybind11;
using namespace swarmc;

namespace swarmc_python {
namespace {

using Values = py::array_t<double, py::array::c_style | py::array::forcecast>;

// One column of a Python evaluate()'s answer: n numbers (TypeError/ValueError naming it).
std::vector<double> numbers_of(const py::handle& column, std::size_t n, const char* key) {
  const std::string what = std::string("Evaluator.evaluate() returned ") + key + " = " + shown(column);
  Values values;
  try {
    values = Values::ensure(column);
  } catch (const py::error_already_set&) {
    values = Values();
  }
  if (!values) throw py::type_error(what + ": expected numbers");
  if (values.ndim() != 1 || static_cast<std::size_t>(values.size()) != n)
    throw std::invalid_argument(what + ": expected " + std::to_string(n) + " values, one per candidate");
  return std::vector<double>(values.data(), values.data() + n);
}

// A Python evaluate()'s (fitness, violation, errors) as the batch's evaluations. A
// message (None or "" for none) marks its candidate failed whatever its values; a
// non-finite value without one gets a message saying so, so that the run's first
// failure and its count of failures agree.
std::vector<Evaluation> evaluations_of(const py::object& out, std::size_t n) {
  if (!py::isinstance<py::tuple>(out) || py::len(out) != 3)
    throw py::type_error("Evaluator.evaluate() returned " + shown(out) +
                         ": expected a tuple (fitness, violation, errors)");
  const auto parts = out.cast<py::tuple>();
  const std::vector<double> fitness = numbers_of(parts[0], n, "fitness");
  const std::vector<double> violation = numbers_of(parts[1], n, "violation");
  if (py::isinstance<py::str>(parts[2]) || !py::isinstance<py::sequence>(parts[2]) || py::len(parts[2]) != n)
    throw std::invalid_argument("Evaluator.evaluate() returned errors = " + shown(parts[2]) + ": expected " +
                                std::to_string(n) + " messages (None or \"\" where none failed)");
  const auto errors = parts[2].cast<py::sequence>();
  std::vector<Evaluation> evals(n);
  for (std::size_t k = 0; k < n; ++k) {
    Evaluation& e = evals[k];
    const py::object error = errors[k];
    if (!error.is_none() && !py::isinstance<py::str>(error))
      throw py::type_error("Evaluator.evaluate() returned errors[" + std::to_string(k) + "] = " + shown(error) +
                           ": expected a str or None");
    e.error = error.is_none() ? "" : error.cast<std::string>();
    e.failed = !e.error.empty() || !std::isfinite(fitness[k]) || !std::isfinite(violation[k]);
    if (e.failed && e.error.empty())
      e.error = "Evaluator.evaluate() gave candidate " + std::to_string(k) + " fitness " + show_number(fitness[k]) +
                ", violation " + show_number(violation[k]);
    // A failed candidate is told as failed (tell() reads the values only).
    e.fitness = e.failed ? std::numeric_limits<double>::infinity() : fitness[k];
    e.violation = e.failed ? std::numeric_limits<double>::infinity() : violation[k];
  }
  return evals;
}

// The trampoline: a Python override of evaluate() is called with the GIL
// (the driver runs without it), any other batch stays in the engine.
class PyEvaluator : public LocalEvaluator {
 public:
  using LocalEvaluator::LocalEvaluator;
  std::vector<Evaluation> evaluate(const std::vector<std::vector<double>>& batch) override {
    py::gil_scoped_acquire gil;
    const py::function override = py::get_override(static_cast<const LocalEvaluator*>(this), "evaluate");
    if (!override) {
      py::gil_scoped_release release;
      return LocalEvaluator::evaluate(batch);
    }
    // The rows' own width: the driver has checked it is this problem's (a wider row would not fit).
    return evaluations_of(override(matrix(batch, batch.empty() ? 0 : batch.front().size())), batch.size());
  }
};

}  // namespace

void bind_driver(py::module_& m) {
  py::class_<LocalEvaluator, PyEvaluator> evaluator(m, "Evaluator");
  // The problem is kept alive as long as its evaluator.
  def_init_checked(evaluator, [](const Problem& problem, Threads threads) { return PyEvaluator(problem, threads.value); },
                   py::arg("problem"), py::arg("threads") = py::none(), py::keep_alive<1, 2>());
  // The engine's own evaluation (what an override replaces, and may call as super().evaluate).
  def_checked(evaluator, "evaluate", [](LocalEvaluator& self, const Values& xs) {
    const std::vector<std::vector<double>> rows = rows_of(xs, self.problem().space().dimension(), "candidates");
    std::vector<Evaluation> evals;
    {
      py::gil_scoped_release release;
      evals = self.LocalEvaluator::evaluate(rows);
    }
    return evaluations_tuple(evals);
  }, py::arg("candidates"));
  evaluator.def_property_readonly("threads", &LocalEvaluator::threads);

  // The driver. The GIL is released while a generation is evaluated (an
  // override takes it back) and taken back for the callback, which is also
  // where Ctrl-C between generations is noticed.
  m.def("run", [](Optimizer& opt, LocalEvaluator& evaluator, py::object callback, const Checkpoint* checkpoint) {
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
    return run(opt, evaluator, on_generation, checkpoint);
  }, py::arg("optimizer"), py::arg("evaluator"), py::arg("callback") = py::none(), py::arg("checkpoint") = nullptr);

  // Runs side by side (run_many): callback(index, record) after each batch a run is told.
  m.def("run_many", [](const std::vector<Optimizer*>& optimizers, LocalEvaluator& evaluator, py::object callback) {
    for (const Optimizer* o : optimizers)
      if (o == nullptr) throw std::invalid_argument("optimizers: None is not an optimiser");
    GenerationCallback on_generation = [&](const Optimizer& opt, const GenerationRecord& rec) {
      py::gil_scoped_acquire acquire;
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();  // Ctrl-C: the caller stops the runs
      if (callback.is_none()) return true;
      const auto index = static_cast<long>(std::find(optimizers.begin(), optimizers.end(), &opt) - optimizers.begin());
      const py::object keep_going = callback(index, to_python(generation_json(rec, opt.space())));
      return keep_going.is_none() || py::bool_(keep_going);
    };
    py::gil_scoped_release release;
    return run_many(optimizers, evaluator, on_generation);
  }, py::arg("optimizers"), py::arg("evaluator"), py::arg("callback") = py::none());
}

}  // namespace swarmc_python
