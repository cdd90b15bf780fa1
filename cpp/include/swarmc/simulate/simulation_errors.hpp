// How a run ends without a result: failed, or interrupted. Apart from the
// driver (simulate.hpp), so that CVODES's set-up and a batch's stop can throw them.
#pragma once

#include <stdexcept>

namespace swarmc {

// The integration failed (CVODES error, too much work, non-finite values).
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// SolverOptions::interrupted said stop. Not a SimulationError: an interrupted
// run is not a failed one (an optimiser must not score it).
class SimulationInterrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace swarmc
