// box_tree.cpp: the static bounding-box tree of box_tree.hpp.
#include "plc/box_tree.hpp"

#include <algorithm>
#include <numeric>

namespace incremesh {

Box3 Box3::of_points(const double* const* p, int n, int dim) {
  Box3 b;
  for (int k = 0; k < 3; ++k) b.lo[k] = b.hi[k] = 0;
  for (int k = 0; k < dim; ++k) {
    b.lo[k] = b.hi[k] = p[0][k];
    for (int i = 1; i < n; ++i) {
      b.lo[k] = std::min(b.lo[k], p[i][k]);
      b.hi[k] = std::max(b.hi[k], p[i][k]);
    }
  }
  return b;
}

BoxTree::BoxTree(std::vector<Box3> boxes) : boxes_(std::move(boxes)) {
  order_.resize(boxes_.size());
  std::iota(order_.begin(), order_.end(), 0);
  if (!boxes_.empty()) {
    nodes_.reserve(2 * boxes_.size() / kLeaf + 2);
    build(0, static_cast<int32_t>(boxes_.size()));
  }
}

int32_t BoxTree::build(int32_t begin, int32_t end) {
  const int32_t id = static_cast<int32_t>(nodes_.size());
  nodes_.push_back(Node{});
  Box3 box = boxes_[static_cast<size_t>(order_[static_cast<size_t>(begin)])];
  double clo[3], chi[3];  // bounds of the centres (doubled: lo + hi, no division)
  for (int k = 0; k < 3; ++k) clo[k] = chi[k] = box.lo[k] + box.hi[k];
  for (int32_t i = begin; i < end; ++i) {
    const Box3& b = boxes_[static_cast<size_t>(order_[static_cast<size_t>(i)])];
    for (int k = 0; k < 3; ++k) {
      box.lo[k] = std::min(box.lo[k], b.lo[k]);
      box.hi[k] = std::max(box.hi[k], b.hi[k]);
      clo[k] = std::min(clo[k], b.lo[k] + b.hi[k]);
      chi[k] = std::max(chi[k], b.lo[k] + b.hi[k]);
    }
  }
  Node node{box, begin, end, -1, -1};
  if (end - begin > kLeaf) {
    int axis = 0;
    for (int k = 1; k < 3; ++k)
      if (chi[k] - clo[k] > chi[axis] - clo[axis]) axis = k;
    const int32_t mid = begin + (end - begin) / 2;
    // The centre coordinate only orders the split (a rounded sum is fine: it chooses, never decides).
    auto key = [&](int32_t i) { return boxes_[static_cast<size_t>(i)].lo[axis] + boxes_[static_cast<size_t>(i)].hi[axis]; };
    std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end, [&](int32_t a, int32_t b) {
      const double ka = key(a), kb = key(b);
      return ka != kb ? ka < kb : a < b;
    });
    node.left = build(begin, mid);
    node.right = build(mid, end);
  }
  nodes_[static_cast<size_t>(id)] = node;
  return id;
}

void BoxTree::query(const Box3& q, std::vector<int32_t>* out) const {
  if (nodes_.empty()) return;
  const size_t first = out->size();
  int32_t stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[static_cast<size_t>(stack[--top])];
    if (!n.box.overlaps(q)) continue;
    if (n.left < 0) {
      for (int32_t i = n.begin; i < n.end; ++i) {
        const int32_t j = order_[static_cast<size_t>(i)];
        if (boxes_[static_cast<size_t>(j)].overlaps(q)) out->push_back(j);
      }
    } else {
      stack[top++] = n.left;
      stack[top++] = n.right;
    }
  }
  std::sort(out->begin() + static_cast<std::ptrdiff_t>(first), out->end());
}

}  // namespace incremesh
