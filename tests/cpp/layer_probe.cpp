// A file that includes a header of the optimize layer. Built against the
// scenario layer's view of the headers it must fail (an upward include);
// against the optimize layer's view it builds (CMakeLists.txt: layers_*_view).
#include "swarmc/optimize/registry.hpp"
