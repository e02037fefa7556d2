// work_queue.hpp: the work queue of Definition 4.1 (Miller-Pav-Walkington 2002, Section 4.2).
//
// Owns: the queued simplex-polytope jobs (K, F) of the refinement, one level per dimension of
// F, and the order they are handed out in. Point-polytope jobs (p, F) never wait here: a new
// point is Force'd at once into the mesh of its containing dimension and then into every
// polytope containing it, in increasing dimension (Section 6), which is consistent with the
// partial order; so when a simplex job is taken, no point job is pending, as the first rule of
// Definition 4.1 requires.
//
// The levels (the scheduler of CGAL's Mesher_level, in the paper's terms):
//   level 1  subsegments of input edges to split: FIFO;
//   level 2  triangles of a 2D mesh to annihilate (facets of a face mesh in 3D, the triangles
//            of the domain in 2D): worst first;
//   level 3  tetrahedra to annihilate (3D): worst first.
// next() returns a job of the lowest non-empty level: simplices of lower dimension first (the
// third rule of Definition 4.1). "Worst first" is a bucket queue, like Triangle's queue of bad
// triangles: buckets by powers of two of key / bound (key: the squared radius-edge ratio),
// FIFO inside a bucket, O(1) push and pop. Jobs that must be done for conformity (a facet
// missing from the 3D mesh or encroached) go into the top bucket.
//
// Jobs name a simplex by (slot, generation): a job whose simplex has since died is stale and
// is dropped when taken (the erase-counter idea of CGAL's Mesh_3).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <vector>

namespace incremesh {

// What one refinement attempt did (DESIGN: an enum, never a bare bool).
enum class Attempt : int8_t {
  Inserted,         // the point went in: the simplex is gone
  Deferred,         // the point encroached lower-dimensional simplices, which were queued
  Stale,            // the simplex no longer exists (or is outside the domain, or good now)
  Excused,          // left alone: a small input angle forces it
  Unrepresentable,  // its refinement point cannot be represented (rounds onto a vertex...)
  Budget,           // out of Steiner points or time
};

struct CellJob {
  double key = 0;      // squared radius-edge ratio (priority; larger first)
  int32_t mesh = 0;    // the polytope: face mesh index at level 2, 0 at level 3
  int32_t slot = -1;   // the simplex's slot in that mesh
  uint32_t gen = 0;    // its generation when queued
};

class BucketQueue {
 public:
  static constexpr int NB = 64;
  static constexpr double TOP = 1e300;  // key of conformity jobs: the top bucket

  // bound2: the squared radius-edge bound the keys are measured against.
  void set_bound(double bound2) { bound2_ = bound2 > 0 ? bound2 : 1.0; }
  void push(const CellJob& q) {
    int k = 0;
    if (q.key >= TOP) {
      k = NB - 1;
    } else if (q.key > bound2_) {
      const int e = std::ilogb(q.key / bound2_);
      k = 1 + std::min(NB - 3, std::max(0, e));
    }
    b_[k].items.push_back(q);
    if (k > top_) top_ = k;
    ++size_;
  }
  bool empty() const { return size_ == 0; }
  size_t size() const { return size_; }
  CellJob pop() {
    while (b_[top_].head == b_[top_].items.size()) --top_;  // (emptied buckets are cleared)
    Bucket& b = b_[top_];
    const CellJob q = b.items[b.head++];
    if (b.head == b.items.size()) {
      release_if_large(&b);
      b.items.clear();
      b.head = 0;
    } else if (b.head > 4096 && 2 * b.head > b.items.size()) {
      b.items.erase(b.items.begin(), b.items.begin() + static_cast<std::ptrdiff_t>(b.head));
      b.head = 0;
    }
    --size_;
    return q;
  }

 private:
  struct Bucket {
    std::vector<CellJob> items;
    size_t head = 0;
  };
  // An emptied bucket gives its storage back when it is large: a refinement queues and drops
  // millions of jobs, and the buckets' capacities would otherwise stay allocated for the whole
  // run (measured on the cube at max volume 1e-6: 96 MiB, a third of the peak memory).
  static constexpr size_t kKeepBytes = size_t{64} << 10;
  static void release_if_large(Bucket* b) {
    if (b->items.capacity() * sizeof(CellJob) > kKeepBytes) std::vector<CellJob>().swap(b->items);
  }
  Bucket b_[NB];
  int top_ = 0;
  size_t size_ = 0;
  double bound2_ = 1.0;
};

class WorkQueue {
 public:
  void set_bounds(double bound2_level2, double bound2_level3) {
    cells_[0].set_bound(bound2_level2);
    cells_[1].set_bound(bound2_level3);
  }
  void push_subsegment(int32_t sub) {
    subs_.push_back(sub);
    ++pushes_;
  }
  // dim 2 or 3
  void push_cell(int dim, const CellJob& j) {
    cells_[dim - 2].push(j);
    ++pushes_;
  }
  // The lowest non-empty level (1, 2, 3), or 0 when everything is done.
  int lowest() const {
    if (!subs_.empty()) return 1;
    if (!cells_[0].empty()) return 2;
    if (!cells_[1].empty()) return 3;
    return 0;
  }
  bool empty_below(int dim) const {  // no job of dimension < dim
    return subs_.empty() && (dim <= 2 || cells_[0].empty());
  }
  int32_t pop_subsegment() {
    const int32_t s = subs_.front();
    subs_.pop_front();
    return s;
  }
  CellJob pop_cell(int dim) { return cells_[dim - 2].pop(); }
  size_t size(int dim) const { return dim == 1 ? subs_.size() : cells_[dim - 2].size(); }
  int64_t pushes() const { return pushes_; }
  // Drops every job and frees the storage; pushes() keeps counting from where it was.
  void release() {
    std::deque<int32_t>().swap(subs_);
    for (BucketQueue& c : cells_) c = BucketQueue();
  }

 private:
  std::deque<int32_t> subs_;
  BucketQueue cells_[2];
  int64_t pushes_ = 0;
};

}  // namespace incremesh
