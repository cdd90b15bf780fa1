// The bindings by topic: a topic with a file of its own (bind_TOPIC.cpp)
// defines bind_TOPIC(m), declared here and called from bindings.cpp.
#pragma once

#include <pybind11/pybind11.h>

namespace swarmc_python {

// swarmc._core.sensitivity (bind_sensitivity.cpp).
void bind_sensitivity(pybind11::module_& m);

}  // namespace swarmc_python
