// Ctrl-C in the engine's batches (simulate/batch.hpp): their own thread asks
// Python's signal handlers, which run only on the main thread and with the
// GIL; a batch they stop unwinds as SimulationInterrupted, which becomes the
// exception the handler left pending (KeyboardInterrupt for Ctrl-C).
#include <pybind11/pybind11.h>

#include "swarmc/simulate/batch.hpp"

#include "bind.hpp"

namespace py = pybind11;

namespace swarmc_python {

void bind_interrupt(py::module_&) {
  const auto main_thread = py::module_::import("threading").attr("main_thread")().attr("ident").cast<unsigned long>();
  swarmc::set_batch_interrupt([main_thread] {
    // Elsewhere there is nothing to ask (Python's handlers run on its main thread only), and the GIL to wait for.
    if (PyThread_get_thread_ident() != main_thread) return false;
    py::gil_scoped_acquire gil;
    return PyErr_CheckSignals() != 0;
  });
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const swarmc::SimulationInterrupted& e) {
      if (!PyErr_Occurred()) PyErr_SetString(PyExc_KeyboardInterrupt, e.what());
    }
  });
}

}  // namespace swarmc_python
