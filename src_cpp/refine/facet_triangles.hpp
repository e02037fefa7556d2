// facet_triangles.hpp: every live triangle of the 3D engine's face meshes by its three store
// vertices. The constraint layer (volume_mesh.hpp) asks "is this triangle of the 3D mesh a
// facet?" thousands of times per insertion pass; through the vertices that is a walk in each
// face mesh holding all three, here it is one probe. The face meshes keep the table up to date
// as their triangulations change (FaceMesh::start and commit).
//
// Open addressing with linear probing on the sorted triple; a triangle that several face meshes
// hold (coplanar facets whose hulls overlap) has an entry for each. Deletion moves the entries
// after the removed one back where their probe sequence allows (no tombstones), so every probe
// ends at the first empty slot. The table only answers membership: what is done with an answer
// never depends on the order of the entries.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

namespace incremesh {

class FacetTriangles {
 public:
  void insert(int32_t a, int32_t b, int32_t c, int32_t face, int32_t slot) {
    if (2 * (size_ + 1) > table_.size()) grow();
    Entry e = key(a, b, c);
    e.face = face, e.slot = slot;
    size_t h = home(e);
    while (table_[h].x >= 0) h = (h + 1) & mask_;
    table_[h] = e;
    ++size_;
  }
  // Removes the entry of (face, slot) with these vertices (if present).
  void erase(int32_t a, int32_t b, int32_t c, int32_t face, int32_t slot) {
    if (table_.empty()) return;
    const Entry k = key(a, b, c);
    size_t i = home(k);
    for (; table_[i].x >= 0; i = (i + 1) & mask_)
      if (same(table_[i], k) && table_[i].face == face && table_[i].slot == slot) break;
    if (table_[i].x < 0) return;
    // Backward shift: an entry at j may fill the hole at i unless its home lies cyclically in
    // (i, j] (then a probe for it would stop at the hole before reaching it).
    for (size_t j = (i + 1) & mask_; table_[j].x >= 0; j = (j + 1) & mask_) {
      const size_t h = home(table_[j]);
      const bool stays = i <= j ? (i < h && h <= j) : (i < h || h <= j);
      if (stays) continue;
      table_[i] = table_[j];
      i = j;
    }
    table_[i] = Entry();
    --size_;
  }
  // Calls fn(face, slot) for every entry with these vertices (any order of a, b, c).
  template <class F>
  void for_each(int32_t a, int32_t b, int32_t c, F&& fn) const {
    if (table_.empty()) return;
    const Entry k = key(a, b, c);
    for (size_t h = home(k); table_[h].x >= 0; h = (h + 1) & mask_)
      if (same(table_[h], k)) fn(table_[h].face, table_[h].slot);
  }
  size_t size() const { return size_; }
  void reserve(size_t n) {
    while (2 * n > table_.size()) grow();
  }

 private:
  struct Entry {
    int32_t x = -1, y = 0, z = 0, face = 0, slot = 0;
  };
  static Entry key(int32_t a, int32_t b, int32_t c) {
    if (a > b) std::swap(a, b);
    if (b > c) std::swap(b, c);
    if (a > b) std::swap(a, b);
    Entry e;
    e.x = a, e.y = b, e.z = c;
    return e;
  }
  static bool same(const Entry& e, const Entry& k) { return e.x == k.x && e.y == k.y && e.z == k.z; }
  size_t home(const Entry& e) const {
    const uint32_t h = static_cast<uint32_t>(e.x) * 0x9E3779B1u ^ static_cast<uint32_t>(e.y) * 0x85EBCA77u ^
                       static_cast<uint32_t>(e.z) * 0xC2B2AE3Du;
    return (h ^ (h >> 15)) & mask_;
  }
  void grow() {
    std::vector<Entry> old;
    old.swap(table_);
    table_.assign(old.empty() ? 64 : 2 * old.size(), Entry());
    mask_ = table_.size() - 1;
    size_ = 0;
    for (const Entry& e : old)
      if (e.x >= 0) {
        size_t h = home(e);
        while (table_[h].x >= 0) h = (h + 1) & mask_;
        table_[h] = e;
        ++size_;
      }
  }
  std::vector<Entry> table_;
  size_t mask_ = 0;
  size_t size_ = 0;
};

}  // namespace incremesh
