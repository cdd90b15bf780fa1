// The bindings by topic: a topic with a file of its own (bind_TOPIC.cpp)
// defines bind_TOPIC(m), declared here and called from bindings.cpp.
#pragma once

#include <pybind11/pybind11.h>

namespace swarmc_python {

void bind_output(pybind11::module_& m);  // check_output_path
// Samples of [uncertainty], the ensemble statistics and ensembles (bind_ensemble.cpp).
void bind_ensemble(pybind11::module_& m);
void bind_fields(pybind11::module_& m);  // bind_fields.cpp: Scenario.expanded, the power-law draw
// swarmc._core.sensitivity (bind_sensitivity.cpp).
void bind_sensitivity(pybind11::module_& m);
void bind_checkpoint(pybind11::module_& m);  // bind_checkpoint.cpp
// Robust optimisation's statistics over samples (robust.hpp): bind_robust.cpp.
void bind_robust(pybind11::module_& m);
void bind_hybrid(pybind11::module_& m);  // bind_hybrid.cpp: gradient batches of the ask/tell interface
// The optimisation driver and its evaluators, Python subclasses included (bind_driver.cpp).
void bind_driver(pybind11::module_& m);
// The command line's texts and JSON writer, for the --scheduler runner (bind_command_text.cpp).
void bind_command_text(pybind11::module_& m);
void bind_interrupt(pybind11::module_& m);  // bind_interrupt.cpp: Ctrl-C in the engine's batches
// The tables the documentation's reference is generated from (bind_reference.cpp).
void bind_reference(pybind11::module_& m);

}  // namespace swarmc_python
