// The bindings by topic: a topic with a file of its own (bind_TOPIC.cpp)
// defines bind_TOPIC(m), declared here and called from bindings.cpp.
#pragma once

#include <pybind11/pybind11.h>

namespace swarmc_python {

// Robust optimisation's statistics over samples (robust.hpp): bind_robust.cpp.
void bind_robust(pybind11::module_& m);

}  // namespace swarmc_python
