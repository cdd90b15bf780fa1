// swarmc._core.sensitivity: the exact gradients (swarmc/sensitivity.hpp);
// python/swarmc/sensitivity.py wraps them.
#include <pybind11/stl.h>

#include "swarmc/sensitivity.hpp"

#include "bind.hpp"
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
  m.def(
      "sensitivity",
      [](const Scenario& scenario, const py::object& params, const py::object& wrt_obj, const py::object& rtol,
         const py::object& atol, const py::object& outputs, const py::object& integrator,
         const py::object& linear_solver, const py::object& max_steps, const py::object& pair_search,
         const py::object& pair_tolerance, const py::object& obstacle_search, const py::object& obstacle_tolerance) {
        const Scenario s = with_params(scenario, params);
        std::vector<std::string> wrt;
        if (wrt_obj.is_none()) {
          wrt = free_parameters(s);
        } else {
          if (py::isinstance<py::str>(wrt_obj) || !py::isinstance<py::iterable>(wrt_obj))
            throw py::type_error("wrt = " + shown(wrt_obj) + ": expected a list of parameter names");
          for (const py::handle& name : wrt_obj) wrt.push_back(string_arg("wrt", py::reinterpret_borrow<py::object>(name)));
        }
        SolverOptions o = solver_options(rtol, atol, outputs, integrator, linear_solver, max_steps, pair_search,
                                         pair_tolerance, obstacle_search, obstacle_tolerance);
        SensitivityResult r = interruptible(o, [&](const SolverOptions& run) { return sensitivity(s, wrt, run); });
        py::dict constraints;
        constraints["min_separation"] = derivatives(r.wrt, r.min_separation);
        constraints["min_clearance"] = derivatives(r.wrt, r.min_clearance);
        constraints["formation_error"] = derivatives(r.wrt, r.formation_error);
        constraints["max_craft_delta_v"] = derivatives(r.wrt, r.max_craft_delta_v);
        py::dict out;
        out["wrt"] = r.wrt;
        out["total_fuel"] = r.total_fuel;
        out["gradient"] = derivatives(r.wrt, r.gradient);
        out["constraint_gradients"] = constraints;
        out["seconds"] = r.seconds;
        return py::make_tuple(out, std::move(r.result), s);
      },
      py::arg("scenario"), py::arg("params") = py::none(), py::arg("wrt") = py::none(), py::arg("rtol") = py::none(),
      py::arg("atol") = py::none(), py::arg("outputs") = py::none(), py::arg("integrator") = "auto",
      py::arg("linear_solver") = "auto", py::arg("max_steps") = py::none(), py::arg("pair_search") = "auto",
      py::arg("pair_tolerance") = py::none(), py::arg("obstacle_search") = "auto",
      py::arg("obstacle_tolerance") = py::none());
}

}  // namespace swarmc_python
