// Buffers of doubles on 64-byte boundaries (the widest vector register, a
// cache line), for the vectorised kernel's structure-of-arrays scratch.
//
// Why aligned: Eigen (where glibc's vector exp is not used) vectorises the
// exponentials from the first aligned element on, and the elements before it
// go through the scalar exp. With buffers aligned for the widest packet, which
// elements those are never depends on where the allocator put the buffer, so a
// result never depends on the thread or the run.
//
// Why not Eigen's aligned_allocator: its allocation depends on the including
// code's instruction set, so code built without -march=native would free
// differently what the library allocated. This one allocates the same way in
// every translation unit whatever its compiler flags.
#pragma once

#include <cstddef>
#include <new>
#include <vector>

namespace swarmc {

template <class T>
struct CacheLineAllocator {
  using value_type = T;
  static constexpr std::align_val_t kAlignment{64};
  CacheLineAllocator() = default;
  template <class U>
  CacheLineAllocator(const CacheLineAllocator<U>&) {}
  T* allocate(std::size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), kAlignment)); }
  void deallocate(T* p, std::size_t) { ::operator delete(p, kAlignment); }
  template <class U>
  bool operator==(const CacheLineAllocator<U>&) const { return true; }
  template <class U>
  bool operator!=(const CacheLineAllocator<U>&) const { return false; }
};

using AlignedBuffer = std::vector<double, CacheLineAllocator<double>>;

// n rounded up to whole cache lines of doubles (8): arrays laid end to end at
// this stride in an AlignedBuffer all start aligned.
constexpr std::size_t round_up8(std::size_t n) { return (n + 7) / 8 * 8; }

}  // namespace swarmc
