// Output paths checked before any work, as the CLI checks them (output_file.hpp).
#include <pybind11/pybind11.h>

#include <string>

#include "bind.hpp"
#include "swarmc/base/output_file.hpp"

namespace swarmc_python {

void bind_output(pybind11::module_& m) {
  m.def("check_output_path", &swarmc::check_output_path, pybind11::arg("key"), pybind11::arg("path"));
}

}  // namespace swarmc_python
