// A field kernel held at one point (t, x), evaluated again only when the point
// moves. CVODES's staggered corrector calls the sensitivities' right-hand side
// repeatedly at the same converged state, and the work gradient reads the
// step's end there too: the value sweep (every exp and sqrt) is done once.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

#include "swarmc/model.hpp"

namespace swarmc {

class KernelPoint {
 public:
  explicit KernelPoint(FieldKernel& kernel) : kernel_(kernel), x_(3 * kernel.craft()), v_(3 * kernel.craft()) {}

  // v = f(x, t), the kernel's point being (x, t) for derivative() afterwards.
  // Every move of the kernel's point goes through here (the cache would be stale otherwise).
  const double* velocity(double t, const double* x) {
    if (!(valid_ && t == t_ && std::equal(x_.begin(), x_.end(), x))) {
      kernel_.velocity(t, x, v_.data());
      std::copy(x, x + x_.size(), x_.begin());
      t_ = t;
      valid_ = true;
    }
    return v_.data();
  }
  const FieldKernel& kernel() const { return kernel_; }

 private:
  FieldKernel& kernel_;
  double t_ = 0.0;
  std::vector<double> x_, v_;
  bool valid_ = false;
};

}  // namespace swarmc
