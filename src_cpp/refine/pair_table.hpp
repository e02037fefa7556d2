// pair_table.hpp: a flat hash table keyed by unordered pairs of non-negative ids.
//
// Owns: the map {a, b} -> int32 value behind the subsegment with two given end points
// (edge_meshes.hpp, for vertices with more subsegments than their inline star holds). One
// array of (key, value) slots, linear probing, deletion by backward shift (no tombstones), so
// a lookup is one cache line in the common case instead of the bucket and node of
// std::unordered_map. Purely combinatorial: ids in, ids out; the iteration order is
// never exposed, so nothing of the mesh depends on the hash.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace incremesh {

class PairTable {
 public:
  static constexpr int32_t NONE = -1;

  // The canonical key of the unordered pair {a, b} (a, b >= 0).
  static uint64_t key(int32_t a, int32_t b) {
    if (a > b) std::swap(a, b);
    return (static_cast<uint64_t>(static_cast<uint32_t>(a)) << 32) | static_cast<uint32_t>(b);
  }

  void clear() {
    slots_.clear();
    mask_ = 0;
    size_ = 0;
  }
  // Room for n entries without growing.
  void reserve(size_t n) {
    size_t cap = 16;
    while (cap < 2 * n) cap *= 2;
    if (cap > slots_.size()) rehash(cap);
  }
  size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }

  // The value of {a, b}, or NONE.
  int32_t find(int32_t a, int32_t b) const {
    if (size_ == 0) return NONE;
    const uint64_t k = key(a, b);
    for (size_t i = home(k);; i = (i + 1) & mask_) {
      const Slot& s = slots_[i];
      if (s.key == k) return s.value;
      if (s.key == EMPTY) return NONE;
    }
  }
  bool contains(int32_t a, int32_t b) const { return find(a, b) != NONE; }

  // Sets the value of {a, b} (value >= 0).
  void put(int32_t a, int32_t b, int32_t value) {
    if (2 * (size_ + 1) > slots_.size()) rehash(slots_.empty() ? 16 : 2 * slots_.size());
    const uint64_t k = key(a, b);
    for (size_t i = home(k);; i = (i + 1) & mask_) {
      Slot& s = slots_[i];
      if (s.key == k) {
        s.value = value;
        return;
      }
      if (s.key == EMPTY) {
        s.key = k;
        s.value = value;
        ++size_;
        return;
      }
    }
  }

  // Removes {a, b} if present (backward-shift deletion keeps every probe chain unbroken).
  void erase(int32_t a, int32_t b) {
    if (size_ == 0) return;
    const uint64_t k = key(a, b);
    size_t i = home(k);
    while (slots_[i].key != k) {
      if (slots_[i].key == EMPTY) return;
      i = (i + 1) & mask_;
    }
    --size_;
    for (size_t j = (i + 1) & mask_;; j = (j + 1) & mask_) {
      if (slots_[j].key == EMPTY) break;
      const size_t h = home(slots_[j].key);
      // Slot j may move to the hole i when its home is not cyclically in (i, j].
      if (((j - h) & mask_) >= ((j - i) & mask_)) {
        slots_[i] = slots_[j];
        i = j;
      }
    }
    slots_[i].key = EMPTY;
  }

 private:
  static constexpr uint64_t EMPTY = ~static_cast<uint64_t>(0);  // never a key: ids are >= 0
  struct Slot {
    uint64_t key = EMPTY;
    int32_t value = NONE;
  };
  size_t home(uint64_t k) const {
    k ^= k >> 33;  // the finalizer of MurmurHash3: every input bit reaches the low bits
    k *= 0xff51afd7ed558ccdULL;
    k ^= k >> 33;
    return static_cast<size_t>(k) & mask_;
  }
  void rehash(size_t cap) {
    std::vector<Slot> old;
    old.swap(slots_);
    slots_.assign(cap, Slot{});
    mask_ = cap - 1;
    size_ = 0;
    for (const Slot& s : old)
      if (s.key != EMPTY) put(static_cast<int32_t>(s.key >> 32), static_cast<int32_t>(s.key & 0xffffffffu), s.value);
  }

  std::vector<Slot> slots_;
  size_t mask_ = 0;
  size_t size_ = 0;
};

}  // namespace incremesh
