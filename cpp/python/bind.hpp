// The bindings by topic: a topic with a file of its own (bind_TOPIC.cpp)
// defines bind_TOPIC(m), declared here and called from bindings.cpp.
#pragma once

#include <pybind11/pybind11.h>

namespace swarmc_python {

void bind_checkpoint(pybind11::module_& m);  // bind_checkpoint.cpp

}  // namespace swarmc_python
