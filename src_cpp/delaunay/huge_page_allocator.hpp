// huge_page_allocator.hpp — the allocator of the Delaunay kernels' large flat arrays.
//
// Owns: memory placement only (no geometry, no combinatorics). A tetrahedralization of 10^6
// points fills a few hundred megabytes and every insertion (paper Section 2.2: locate, cavity,
// tent) reads and writes a few dozen of its tetrahedra at scattered addresses. With 4 KiB pages
// nearly every such access also misses the TLB. On Linux, allocations of at least
// kHugePageBytes are therefore aligned to 2 MiB and advised as transparent huge pages
// (madvise(MADV_HUGEPAGE)); the kernel may decline the advice, and then only the speed differs.
// Smaller allocations, and every allocation elsewhere, use the ordinary aligned operator new.
#pragma once

#include <cstddef>
#include <cstdlib>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace incremesh {

constexpr size_t kHugePageBytes = size_t{2} << 20;

template <class T>
class HugePageAllocator {
 public:
  using value_type = T;

  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) {}  // NOLINT: converting, as allocators are

  T* allocate(size_t n) {
    const size_t bytes = n * sizeof(T);
#if defined(__linux__)
    if (bytes >= kHugePageBytes) {
      const size_t rounded = (bytes + kHugePageBytes - 1) / kHugePageBytes * kHugePageBytes;
      void* p = nullptr;
      if (posix_memalign(&p, kHugePageBytes, rounded) != 0) throw std::bad_alloc();
      madvise(p, rounded, MADV_HUGEPAGE);  // advice only: failure changes nothing but speed
      return static_cast<T*>(p);
    }
#endif
    return static_cast<T*>(::operator new(bytes, std::align_val_t{alignof(T)}));
  }

  void deallocate(T* p, size_t n) {
#if defined(__linux__)
    if (n * sizeof(T) >= kHugePageBytes) {
      std::free(p);
      return;
    }
#endif
    ::operator delete(p, std::align_val_t{alignof(T)});
  }

  template <class U>
  bool operator==(const HugePageAllocator<U>&) const {
    return true;
  }
  template <class U>
  bool operator!=(const HugePageAllocator<U>&) const {
    return false;
  }
};

}  // namespace incremesh
