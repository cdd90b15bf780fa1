// Checkpoints (optimize/checkpoint.hpp): the file of one run, written by
// run() after every generation (its `checkpoint` argument) or on request.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "swarmc/optimize/checkpoint.hpp"

#include "bind.hpp"

namespace py = pybind11;
using namespace swarmc;

namespace swarmc_python {

void bind_checkpoint(py::module_& m) {
  py::register_exception<CheckpointError>(m, "CheckpointError", PyExc_ValueError);
  m.attr("MAX_CHECKPOINT_BYTES") = kMaxCheckpointBytes;
  py::class_<Checkpoint>(m, "Checkpoint")
      .def(py::init([](const std::string& path, const Optimizer& optimizer, const Problem& problem) {
        return Checkpoint(path, optimizer, problem, "checkpoint");
      }), py::arg("path"), py::arg("optimizer"), py::arg("problem"))
      .def("resume", &Checkpoint::resume, py::arg("optimizer"))
      .def("write", &Checkpoint::write, py::arg("optimizer"), py::arg("first_failure") = "")
      .def_property_readonly("path", &Checkpoint::path)
      .def_property_readonly("resumed_generations", &Checkpoint::resumed_generations)
      .def_property_readonly("first_failure", &Checkpoint::first_failure);
}

}  // namespace swarmc_python
