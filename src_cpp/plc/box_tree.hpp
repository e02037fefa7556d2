// box_tree.hpp: candidate pairs for the exact intersection tests (intersections.cpp), a static
// bounding-box tree over closed axis-aligned boxes.
//
// Why no pair that could intersect is ever dropped: a feature's box is the componentwise
// min and max of its vertices' own coordinates, so computing it involves no arithmetic and no
// rounding; a segment, and a planar polygon, lie inside the convex hull of their vertices and
// hence inside that box. Two features that share a point have boxes that share it too, and
// the overlap test compares doubles exactly with closed inequalities (lo <= hi), as does the
// descent through the tree (each node's box is the exact min/max of its children's). So the
// tree reports every pair of overlapping boxes, and the exact tests decide each candidate.
//
// Build: recursive median split along the longest side of the box centres' bounds (ties by
// index: deterministic), leaves of at most kLeaf boxes. Query: O(log n + k) for k hits in
// the typical case. Join: every overlapping pair of two trees (or of one tree with itself)
// by a simultaneous descent, which shares the descent that a query per box repeats; the
// same closed tests, so the same pairs as a query per box.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace incremesh {

struct Box3 {
  double lo[3], hi[3];
  bool overlaps(const Box3& o) const {
    return lo[0] <= o.hi[0] && o.lo[0] <= hi[0] && lo[1] <= o.hi[1] && o.lo[1] <= hi[1] && lo[2] <= o.hi[2] &&
           o.lo[2] <= hi[2];
  }
  // The box of points p[0..n) (dim 2 or 3; z = 0 in 2D).
  static Box3 of_points(const double* const* p, int n, int dim);
};

class BoxTree {
 public:
  explicit BoxTree(std::vector<Box3> boxes);
  // Appends to `out` the ids of every box overlapping `q` (closed boxes), in the tree's
  // (deterministic) order.
  void query(const Box3& q, std::vector<int32_t>* out) const;
  // Calls f(i, j) for every box i of this tree and j of `other` whose boxes overlap, in a
  // deterministic order (not the order of a query per box); stops as soon as f returns true,
  // and then returns true.
  template <class F>
  bool join(const BoxTree& other, F&& f) const;
  // Calls f(i, j), i < j, once for every pair of overlapping boxes of this tree, as join().
  template <class F>
  bool self_join(F&& f) const;
  int size() const { return static_cast<int>(boxes_.size()); }
  const Box3& box(int32_t i) const { return boxes_[static_cast<size_t>(i)]; }

 private:
  static constexpr int kLeaf = 8;
  struct alignas(64) Node {  // one cache line
    Box3 box;
    int32_t begin, end;   // range in order_ (leaves)
    int32_t left, right;  // children, -1 for a leaf
  };
  int32_t build(void* items, int32_t begin, int32_t end);  // items: the build's scratch array
  template <bool Self, class F>
  bool descend(const BoxTree& other, F& f) const;  // join (Self: other is this tree, self_join)
  std::vector<Box3> boxes_;
  std::vector<int32_t> order_;
  std::vector<Box3> leaf_boxes_;  // boxes_[order_[i]]: the leaves' boxes, contiguous
  std::vector<Node> nodes_;
};

template <class F>
bool BoxTree::join(const BoxTree& other, F&& f) const {
  return descend<false>(other, f);
}

template <class F>
bool BoxTree::self_join(F&& f) const {
  return descend<true>(*this, f);
}

template <bool Self, class F>
bool BoxTree::descend(const BoxTree& other, F& f) const {
  if (nodes_.empty() || other.nodes_.empty()) return false;
  // Self (other is this tree): (a, a) stands for the pairs inside subtree a, (a, b) with a != b
  // for the pairs across two disjoint subtrees; each pair once, as (lower id, higher id).
  auto report = [&](int32_t i, int32_t j) {
    const int32_t x = order_[static_cast<size_t>(i)], y = other.order_[static_cast<size_t>(j)];
    if constexpr (Self) return x < y ? f(x, y) : f(y, x);
    return f(x, y);
  };
  std::vector<std::pair<int32_t, int32_t>> stack{{0, 0}};
  while (!stack.empty()) {
    const auto [ia, ib] = stack.back();
    stack.pop_back();
    const Node& a = nodes_[static_cast<size_t>(ia)];
    const Node& b = other.nodes_[static_cast<size_t>(ib)];
    const bool leaf_a = a.left < 0, leaf_b = b.left < 0;
    if constexpr (Self) {
      if (ia == ib) {
        if (leaf_a) {
          for (int32_t i = a.begin; i < a.end; ++i)
            for (int32_t j = i + 1; j < a.end; ++j)
              if (leaf_boxes_[static_cast<size_t>(i)].overlaps(leaf_boxes_[static_cast<size_t>(j)]) && report(i, j))
                return true;
        } else {
          stack.emplace_back(a.left, a.right);
          stack.emplace_back(a.right, a.right);
          stack.emplace_back(a.left, a.left);
        }
        continue;
      }
    }
    if (!a.box.overlaps(b.box)) continue;
    if (leaf_a && leaf_b) {
      for (int32_t i = a.begin; i < a.end; ++i) {
        const Box3& bi = leaf_boxes_[static_cast<size_t>(i)];
        if (!bi.overlaps(b.box)) continue;
        for (int32_t j = b.begin; j < b.end; ++j)
          if (bi.overlaps(other.leaf_boxes_[static_cast<size_t>(j)]) && report(i, j)) return true;
      }
    } else if (leaf_b || (!leaf_a && a.end - a.begin >= b.end - b.begin)) {  // split the larger
      stack.emplace_back(a.right, ib);
      stack.emplace_back(a.left, ib);
    } else {
      stack.emplace_back(ia, b.right);
      stack.emplace_back(ia, b.left);
    }
  }
  return false;
}

}  // namespace incremesh
