// CVODES's interpolant of the last step, for locating minima inside it.
#pragma once

#include <cstddef>
#include <vector>

#include "swarmc/simulate/cvodes_system.hpp"

namespace swarmc {

// The last step's interpolating polynomial, craft by craft: its Taylor
// coefficients at the step's end (CVODES's derivatives up to the order of the
// step, so the expansion is the interpolant exactly), fetched once per step
// and only when a refinement needs them: O(N q) a step, not O(N) a point.
class StepPolynomial {
 public:
  // scratch: a state-sized vector that fetching overwrites.
  StepPolynomial(void* cvode, N_Vector scratch, std::size_t dim, const OdeSystem& system)
      : cvode_(cvode), scratch_(scratch), dim_(dim), system_(system) {}

  // A new step ended at t: the coefficients are fetched again when next needed.
  void begin_step(double t) {
    t_ = t;
    ready_ = false;
  }

  // Position and velocity of craft i at s.
  void craft(std::size_t i, double s, double* x, double* v);

 private:
  void fetch();

  void* cvode_;
  N_Vector scratch_;
  std::size_t dim_;
  const OdeSystem& system_;
  double t_ = 0.0;
  int q_ = 0;
  bool ready_ = false;
  std::vector<double> coef_, factorial_;
};

}  // namespace swarmc
