// The clock behind SolverStats's seconds.
#pragma once

#include <chrono>

namespace swarmc {

using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace swarmc
