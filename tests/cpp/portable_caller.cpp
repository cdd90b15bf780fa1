// Built for the baseline instruction set while the library is built with
// -march=native (when SWARMC_NATIVE is on): the kernel's buffers must be
// allocated and freed the same way on both sides, whatever the caller's flags.
#include <cstdio>
#include <vector>

#include "swarmc/model/model.hpp"

int main() {
  swarmc::Field f;
  f.obstacles.push_back({});
  const std::size_t n = 40;
  std::vector<double> x(3 * n), v(3 * n), a(3 * n);
  for (std::size_t k = 0; k < x.size(); ++k) x[k] = 0.37 * static_cast<double>(k % 17) - 2.0;
  double sum = 0.0;
  for (int round = 0; round < 3; ++round) {
    swarmc::FieldKernel kernel(f, n, round == 0 ? 1e300 : 6.0);  // all pairs, then a cutoff
    swarmc::FieldKernel copy = kernel;                            // copies the buffers too
    copy.velocity(0.5, x.data(), v.data());
    copy.derivative(v.data(), 1.0, a.data());
    for (double e : a) sum += e;
  }
  if (!(sum == sum)) {
    std::fprintf(stderr, "non-finite field\n");
    return 1;
  }
  std::printf("ok\n");
  return 0;
}
