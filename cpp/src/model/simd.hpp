// The generic loops of the vectorised field kernel (model.cpp): blocks of
// indices, optionally over OpenMP threads; transposes between craft-major
// 3-vectors and arrays by axis; and the exponential over a block.
// Internal to the kernel's sources, which are all compiled with the kernel's
// flags (CMakeLists.txt, swarmc_field_kernel).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cstddef>

#include "swarmc/base/aligned_buffer.hpp"

#if defined(SWARMC_HAVE_LIBMVEC) && (defined(__AVX512F__) || defined(__AVX2__))
#define SWARMC_USE_LIBMVEC_EXP 1
#include <immintrin.h>
// glibc's vector math library (libmvec): exp on 8 (AVX-512) or 4 (AVX2) lanes.
extern "C" __m512d _ZGVeN8v_exp(__m512d);
extern "C" __m256d _ZGVdN4v_exp(__m256d);
#endif

namespace swarmc::simd {

// body(k) for k in [0, count): over OpenMP threads when parallel, else a plain
// loop (an OpenMP region has a fixed cost even when it runs on one thread).
template <class Body>
void for_each(bool parallel, std::size_t count, Body&& body) {
  const auto n = static_cast<long>(count);
  if (parallel) {
#pragma omp parallel for schedule(static)
    for (long k = 0; k < n; ++k) body(static_cast<std::size_t>(k));
  } else {
    for (long k = 0; k < n; ++k) body(static_cast<std::size_t>(k));
  }
}

// body(lo, hi) for the blocks [lo, hi) of `size` elements (`block` each, the last shorter).
template <class Body>
void for_blocks(bool parallel, std::size_t size, std::size_t block, Body&& body) {
  for_each(parallel, (size + block - 1) / block,
           [&](std::size_t b) { body(b * block, std::min(size, (b + 1) * block)); });
}

// Craft [lo, hi) between craft-major 3-vectors (x[3 i + a]) and axes (axes[a * stride + i]).
inline void to_axes(const double* x, std::size_t stride, std::size_t lo, std::size_t hi, double* axes) {
  for (std::size_t i = lo; i < hi; ++i)
    for (std::size_t a = 0; a < 3; ++a) axes[a * stride + i] = x[3 * i + a];
}
inline void from_axes(const double* axes, std::size_t stride, std::size_t lo, std::size_t hi, double* x) {
  for (std::size_t i = lo; i < hi; ++i)
    for (std::size_t a = 0; a < 3; ++a) x[3 * i + a] = axes[a * stride + i];
}

// a[k] = scale * exp(a[k]) for k in [0, len), a aligned for the widest packet
// and with room for len rounded up to 8 (the rest is overwritten). With glibc's
// vector math library every element takes the same vector path, whatever the
// block's length and alignment (BENCHMARKS.md#bench-build compares it with Eigen's exp);
// otherwise Eigen's exp.
inline void scaled_exp(double* a, std::size_t len, double scale) {
#if defined(SWARMC_USE_LIBMVEC_EXP)
  const std::size_t padded = round_up8(len);
  for (std::size_t k = len; k < padded; ++k) a[k] = 0.0;
#if defined(__AVX512F__)
  const __m512d s = _mm512_set1_pd(scale);
  for (std::size_t k = 0; k < padded; k += 8)
    _mm512_store_pd(a + k, _mm512_mul_pd(s, _ZGVeN8v_exp(_mm512_load_pd(a + k))));
#else
  const __m256d s = _mm256_set1_pd(scale);
  for (std::size_t k = 0; k < padded; k += 4)
    _mm256_store_pd(a + k, _mm256_mul_pd(s, _ZGVdN4v_exp(_mm256_load_pd(a + k))));
#endif
#else
  Eigen::Map<Eigen::ArrayXd> m(a, static_cast<Eigen::Index>(len));
  m = scale * m.exp();
#endif
}

}  // namespace swarmc::simd
