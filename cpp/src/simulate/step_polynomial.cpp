#include "swarmc/simulate/step_polynomial.hpp"

#include <cvodes/cvodes.h>

#include <algorithm>

namespace swarmc {

void StepPolynomial::craft(std::size_t i, double s, double* x, double* v) {
  if (!ready_) fetch();
  const double dt = s - t_;
  for (int a = 0; a < 3; ++a) {
    const std::size_t c = 3 * i + static_cast<std::size_t>(a);
    double xa = coef_[static_cast<std::size_t>(q_) * dim_ + c] / factorial_[q_];
    double va = q_ >= 1 ? coef_[static_cast<std::size_t>(q_) * dim_ + c] / factorial_[q_ - 1] : 0.0;
    for (int k = q_ - 1; k >= 0; --k) {
      xa = xa * dt + coef_[static_cast<std::size_t>(k) * dim_ + c] / factorial_[k];
      if (k >= 1) va = va * dt + coef_[static_cast<std::size_t>(k) * dim_ + c] / factorial_[k - 1];
    }
    x[a] = xa;
    v[a] = va;
  }
}

void StepPolynomial::fetch() {
  check(CVodeGetLastOrder(cvode_, &q_), "CVodeGetLastOrder", system_);
  coef_.resize(static_cast<std::size_t>(q_ + 1) * dim_);
  factorial_.assign(static_cast<std::size_t>(q_ + 1), 1.0);
  for (int k = 0; k <= q_; ++k) {
    check(CVodeGetDky(cvode_, t_, k, scratch_), "CVodeGetDky", system_);
    const double* d = N_VGetArrayPointer(scratch_);
    std::copy(d, d + dim_, coef_.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(k) * dim_));
    if (k > 0) factorial_[static_cast<std::size_t>(k)] = factorial_[static_cast<std::size_t>(k - 1)] * k;
  }
  ready_ = true;
}

}  // namespace swarmc
