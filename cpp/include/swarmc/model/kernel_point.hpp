// A field kernel held at one point (t, x), evaluated again only when the point
// moves, with what follows from the point computed once there. In a
// sensitivity run CVODES evaluates the right-hand side, the fuel quadrature
// and the sensitivities' right-hand side (repeatedly, in the staggered
// corrector) at each step's converged state, and the work gradient reads the
// step's end there too: one value sweep (every exp and sqrt) and one
// acceleration serve them all.
#pragma once

#include <algorithm>
#include <cstddef>
#include <stdexcept>
#include <vector>

#include "swarmc/model/model.hpp"

namespace swarmc {

class KernelPoint {
 public:
  explicit KernelPoint(FieldKernel& kernel) : kernel_(kernel), x_(3 * kernel.craft()), v_(3 * kernel.craft()) {}
  KernelPoint(const KernelPoint&) = delete;
  KernelPoint& operator=(const KernelPoint&) = delete;

  // v = f(x, t), the kernel's point being (x, t) for derivative() afterwards.
  // Every velocity() of the kernel goes through here, and every
  // velocity_only() is followed by forget() (the cache would be stale otherwise).
  const double* velocity(double t, const double* x) {
    if (!(valid_ && t == t_ && std::equal(x_.begin(), x_.end(), x))) {
      kernel_.velocity(t, x, v_.data());
      std::copy(x, x + x_.size(), x_.begin());
      t_ = t;
      valid_ = true;
      ++generation_;
    }
    return v_.data();
  }
  // The kernel's point has moved without velocity(): what was derived from it goes too.
  void forget() {
    valid_ = false;
    ++generation_;
  }

  // a = (df/dx) v + df/dt at the point (the acceleration along the flow).
  const double* acceleration() {
    if (!valid_) throw std::logic_error("KernelPoint::acceleration: no point (velocity() first)");
    if (acceleration_generation_ != generation_) {
      a_.resize(v_.size());
      kernel_.derivative(v_.data(), 1.0, a_.data());
      acceleration_generation_ = generation_;
    }
    return a_.data();
  }
  // Changes whenever the point moves: what is derived from the point is current while it holds.
  unsigned long generation() const { return generation_; }

  const FieldKernel& kernel() const { return kernel_; }

 private:
  FieldKernel& kernel_;
  double t_ = 0.0;
  std::vector<double> x_, v_, a_;
  bool valid_ = false;
  unsigned long generation_ = 0, acceleration_generation_ = 0;
};

}  // namespace swarmc
