// Bindings of the drawn obstacle fields (obstacle_field.hpp).
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "swarmc/scenario/obstacle_field.hpp"
#include "swarmc/scenario/scenario.hpp"

#include "bind.hpp"
#include "checked_def.hpp"

namespace py = pybind11;

namespace swarmc_python {

void bind_fields(py::module_& m) {
  auto scenario = py::reinterpret_borrow<py::class_<swarmc::Scenario>>(m.attr("Scenario"));
  scenario.def("expanded", &swarmc::Scenario::expanded);
  scenario.def_property_readonly("obstacle_field_count",
                                 [](const swarmc::Scenario& s) { return s.obstacle_fields.size(); });
  def_checked(m, "power_law_radius", [](Real lo, Real hi, Real q, Real u) {
    return swarmc::power_law_radius(lo.value, hi.value, q.value, u.value);
  }, py::arg("lo"), py::arg("hi"), py::arg("q"), py::arg("u"));
}

}  // namespace swarmc_python
