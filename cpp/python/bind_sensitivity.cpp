// swarmc._core.sensitivity: the exact gradients (swarmc/sensitivity.hpp);
// python/swarmc/sensitivity.py wraps them.
#include <pybind11/stl.h>

#include "swarmc/analysis/sensitivity.hpp"

#include "bind.hpp"
#include "checked_def.hpp"
#include "convert.hpp"

namespace swarmc_python {

namespace {
// An observable's derivatives by name, or None where it has nothing to measure.
py::object derivatives(const std::vector<std::string>& wrt, const std::vector<double>& d) {
  if (d.empty() && !wrt.empty()) return py::none();
  py::dict out;
  for (std::size_t k = 0; k < wrt.size(); ++k) out[py::str(wrt[k])] = d[k];
  return std::move(out);
}
}  // namespace

void bind_sensitivity(py::module_& m) {
  using namespace swarmc;
  def_with_solver_keywords(
      m, "sensitivity",
      [](SolverOptions o, const Scenario& scenario, const py::object& params, const py::object& wrt_obj) {
        const Scenario s = with_params(scenario, params);
        std::vector<std::string> wrt;
        if (wrt_obj.is_none()) {
          wrt = free_parameters(s);
        } else {
          if (py::isinstance<py::str>(wrt_obj) || !py::isinstance<py::iterable>(wrt_obj))
            throw py::type_error("wrt = " + shown(wrt_obj) + ": expected a list of parameter names");
          for (const py::handle& name : wrt_obj) wrt.push_back(string_arg("wrt", py::reinterpret_borrow<py::object>(name)));
        }
        SensitivityResult r = interruptible(o, [&](const SolverOptions& run) { return sensitivity(s, wrt, run); });
        py::dict constraints;
        for (const ObservableInfo& info : observable_table())
          if (info.differentiable) constraints[info.name] = derivatives(r.wrt, r.gradient_of(info.name));
        py::dict out;
        out["wrt"] = r.wrt;
        out["total_fuel"] = r.total_fuel;
        out["gradient"] = derivatives(r.wrt, r.gradient);
        out["constraint_gradients"] = constraints;
        out["seconds"] = r.seconds;
        return py::make_tuple(out, std::move(r.result), s);
      },
      py::arg("scenario"), py::arg("params") = py::none(), py::arg("wrt") = py::none());
}

}  // namespace swarmc_python
