// slot_array.hpp — the large flat arrays of the Delaunay kernels (per tetrahedron slot) and of
// the point store (per point), which grow one entry at a time.
//
// Owns: memory placement only (no geometry, no combinatorics). A tetrahedralization of 10^6
// points fills a few hundred megabytes and every insertion (paper Section 2.2: locate, cavity,
// tent) reads and writes a few dozen of its tetrahedra at scattered addresses, while the arrays
// grow one slot at a time up to a size nobody knows in advance. Two costs follow, and this
// array removes both:
//   - growth: a std::vector that doubles copies its old buffer into a new one, so that for a
//     moment it holds three times its size (two of them touched): the peak memory of a mesher
//     whose slot array ends just past a power of two is half again its final size. Here, on
//     Linux, an array of at least kHugePageBytes lives in its own anonymous mapping and grows
//     with mremap, which moves the pages to the larger range instead of copying them: the
//     memory in use never exceeds the touched part of one array;
//   - translation: with 4 KiB pages nearly every such access also misses the TLB, so the
//     mappings are aligned to 2 MiB and advised as transparent huge pages
//     (madvise(MADV_HUGEPAGE)); the kernel may decline the advice, and then only the speed
//     differs.
// Smaller arrays, other systems, and every case where mmap or mremap fails (an address-space
// limit, say) fall back to the ordinary allocation and copy.
//
// Only for trivially copyable element types (slots are moved with memcpy).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <new>
#include <type_traits>
#include <utility>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace incremesh {

constexpr size_t kHugePageBytes = size_t{2} << 20;

template <class T>
class SlotArray {
  static_assert(std::is_trivially_copyable<T>::value, "slots are moved with memcpy");

 public:
  SlotArray() = default;
  SlotArray(const SlotArray&) = delete;
  SlotArray& operator=(const SlotArray&) = delete;
  SlotArray(SlotArray&& o) noexcept { steal(&o); }
  SlotArray& operator=(SlotArray&& o) noexcept {
    if (this != &o) {
      release();
      steal(&o);
    }
    return *this;
  }
  ~SlotArray() { release(); }

  size_t size() const { return size_; }
  size_t capacity() const { return cap_; }
  bool empty() const { return size_ == 0; }
  T* data() { return data_; }
  const T* data() const { return data_; }
  T& operator[](size_t i) { return data_[i]; }
  T& back() { return data_[size_ - 1]; }
  void pop_back() { --size_; }
  const T& operator[](size_t i) const { return data_[i]; }
  T* begin() { return data_; }
  T* end() { return data_ + size_; }
  const T* begin() const { return data_; }
  const T* end() const { return data_ + size_; }

  void push_back(const T& x) {
    if (size_ == cap_) grow_to(size_ + 1);
    data_[size_++] = x;
  }
  void append(const T* p, size_t n) {
    if (size_ + n > cap_) grow_to(size_ + n);
    std::memcpy(static_cast<void*>(data_ + size_), static_cast<const void*>(p), n * sizeof(T));
    size_ += n;
  }
  void reserve(size_t n) {
    if (n > cap_) reallocate(n);
  }
  void resize(size_t n, const T& x = T()) {
    if (n > cap_) grow_to(n);
    for (size_t i = size_; i < n; ++i) data_[i] = x;
    size_ = n;
  }
  void assign(size_t n, const T& x) {
    size_ = 0;
    resize(n, x);
  }
  void clear() { size_ = 0; }
  void swap(SlotArray& o) noexcept {
    std::swap(data_, o.data_);
    std::swap(size_, o.size_);
    std::swap(cap_, o.cap_);
    std::swap(mapped_bytes_, o.mapped_bytes_);
  }

  // The storage is an anonymous mapping of mapped_bytes() bytes (2 MiB aligned), else 0.
  size_t mapped_bytes() const { return mapped_bytes_; }

 private:
  void grow_to(size_t need) {
    size_t c = cap_ != 0 ? cap_ : 16;
    while (c < need) c *= 2;
    reallocate(c);
  }

  void reallocate(size_t c) {
    const size_t bytes = c * sizeof(T);
#if defined(__linux__)
    if (bytes >= kHugePageBytes && remap(bytes)) return;
#endif
    T* p = static_cast<T*>(::operator new(bytes, std::align_val_t{alignof(T)}));
    const size_t n = size_;
    if (n != 0) std::memcpy(static_cast<void*>(p), static_cast<const void*>(data_), n * sizeof(T));
    release();
    data_ = p;
    size_ = n;
    cap_ = c;
  }

#if defined(__linux__)
  // Moves (or, the first time, copies) the contents to a new 2 MiB aligned mapping of at least
  // `bytes` bytes. False, with nothing changed, when the system refuses.
  bool remap(size_t bytes) {
    const size_t want = (bytes + kHugePageBytes - 1) / kHugePageBytes * kHugePageBytes;
    // An aligned range: reserve one huge page more than needed and trim both ends.
    void* area = mmap(nullptr, want + kHugePageBytes, PROT_NONE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
    if (area == MAP_FAILED) return false;
    char* lo = static_cast<char*>(area);
    char* at = reinterpret_cast<char*>((reinterpret_cast<uintptr_t>(lo) + kHugePageBytes - 1) / kHugePageBytes *
                                       kHugePageBytes);
    if (at > lo) munmap(lo, static_cast<size_t>(at - lo));
    const size_t tail = static_cast<size_t>(lo + want + kHugePageBytes - (at + want));
    if (tail != 0) munmap(at + want, tail);
    void* p = MAP_FAILED;
    if (mapped_bytes_ != 0) {
      // the reserved range is replaced by the old pages, moved (not copied)
      p = mremap(static_cast<void*>(data_), mapped_bytes_, want, MREMAP_MAYMOVE | MREMAP_FIXED, at);
    } else {
      p = mmap(at, want, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_FIXED, -1, 0);
      if (p != MAP_FAILED && size_ != 0)
        std::memcpy(p, static_cast<const void*>(data_), size_ * sizeof(T));
    }
    if (p == MAP_FAILED) {
      munmap(at, want);
      return false;
    }
    madvise(p, want, MADV_HUGEPAGE);  // advice only: failure changes nothing but speed
    const size_t n = size_;
    if (mapped_bytes_ == 0) release();  // the old heap block (a moved mapping is gone already)
    data_ = static_cast<T*>(p);
    size_ = n;
    mapped_bytes_ = want;
    cap_ = want / sizeof(T);
    return true;
  }
#endif

  void release() {
    if (data_ != nullptr) {
#if defined(__linux__)
      if (mapped_bytes_ != 0)
        munmap(static_cast<void*>(data_), mapped_bytes_);
      else
#endif
        ::operator delete(static_cast<void*>(data_), std::align_val_t{alignof(T)});
    }
    data_ = nullptr;
    size_ = cap_ = 0;
    mapped_bytes_ = 0;
  }

  void steal(SlotArray* o) {
    data_ = o->data_;
    size_ = o->size_;
    cap_ = o->cap_;
    mapped_bytes_ = o->mapped_bytes_;
    o->data_ = nullptr;
    o->size_ = o->cap_ = 0;
    o->mapped_bytes_ = 0;
  }

  T* data_ = nullptr;
  size_t size_ = 0, cap_ = 0;
  size_t mapped_bytes_ = 0;
};

}  // namespace incremesh
