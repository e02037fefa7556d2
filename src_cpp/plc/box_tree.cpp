// box_tree.cpp: the static bounding-box tree of box_tree.hpp.
#include "plc/box_tree.hpp"

#include <algorithm>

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

namespace {
struct Item {
  double c[3];  // the box's centre, doubled (lo + hi: no division; it only orders the split)
  int32_t id;
};
}  // namespace

BoxTree::BoxTree(std::vector<Box3> boxes) : boxes_(std::move(boxes)) {
  std::vector<Item> items(boxes_.size());
  for (size_t i = 0; i < boxes_.size(); ++i) {
    for (int k = 0; k < 3; ++k) items[i].c[k] = boxes_[i].lo[k] + boxes_[i].hi[k];
    items[i].id = static_cast<int32_t>(i);
  }
  order_.resize(boxes_.size());
  if (!boxes_.empty()) {
    nodes_.reserve(2 * boxes_.size() / kLeaf + 2);
    build(items.data(), 0, static_cast<int32_t>(boxes_.size()));
  }
  leaf_boxes_.reserve(order_.size());
  for (const int32_t i : order_) leaf_boxes_.push_back(boxes_[static_cast<size_t>(i)]);
}

int32_t BoxTree::build(void* items_ptr, int32_t begin, int32_t end) {
  Item* items = static_cast<Item*>(items_ptr);
  const int32_t id = static_cast<int32_t>(nodes_.size());
  nodes_.push_back(Node{});
  Node node;
  node.begin = begin, node.end = end, node.left = node.right = -1;
  node.box = boxes_[static_cast<size_t>(items[begin].id)];
  double clo[3], chi[3];
  for (int k = 0; k < 3; ++k) clo[k] = chi[k] = items[begin].c[k];
  for (int32_t i = begin; i < end; ++i) {
    const Box3& b = boxes_[static_cast<size_t>(items[i].id)];
    for (int k = 0; k < 3; ++k) {
      node.box.lo[k] = std::min(node.box.lo[k], b.lo[k]);
      node.box.hi[k] = std::max(node.box.hi[k], b.hi[k]);
      clo[k] = std::min(clo[k], items[i].c[k]);
      chi[k] = std::max(chi[k], items[i].c[k]);
    }
  }
  if (end - begin > kLeaf) {
    int axis = 0;
    for (int k = 1; k < 3; ++k)
      if (chi[k] - clo[k] > chi[axis] - clo[axis]) axis = k;
    const int32_t mid = begin + (end - begin) / 2;
    std::nth_element(items + begin, items + mid, items + end, [axis](const Item& a, const Item& b) {
      return a.c[axis] != b.c[axis] ? a.c[axis] < b.c[axis] : a.id < b.id;
    });
    node.left = build(items, begin, mid);
    node.right = build(items, mid, end);
  } else {
    for (int32_t i = begin; i < end; ++i) order_[static_cast<size_t>(i)] = items[i].id;
  }
  nodes_[static_cast<size_t>(id)] = node;
  return id;
}

void BoxTree::query(const Box3& q, std::vector<int32_t>* out) const {
  if (nodes_.empty()) return;
  int32_t stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[static_cast<size_t>(stack[--top])];
    if (!n.box.overlaps(q)) continue;
    if (n.left < 0) {
      for (int32_t i = n.begin; i < n.end; ++i)
        if (leaf_boxes_[static_cast<size_t>(i)].overlaps(q)) out->push_back(order_[static_cast<size_t>(i)]);
    } else {
      stack[top++] = n.left;
      stack[top++] = n.right;
    }
  }
}

}  // namespace incremesh
