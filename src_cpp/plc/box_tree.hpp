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
// the typical case.
#pragma once

#include <cstddef>
#include <cstdint>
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
  std::vector<Box3> boxes_;
  std::vector<int32_t> order_;
  std::vector<Box3> leaf_boxes_;  // boxes_[order_[i]]: the leaves' boxes, contiguous
  std::vector<Node> nodes_;
};

}  // namespace incremesh
