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
// O(1) push and pop. Inside a bucket level 2 is FIFO. Level 3 is ordered for locality (any
// order inside a level is consistent with Definition 4.1): LIFO, since the tetrahedra queued
// last were made by the last insertion and are still in the caches, and a bucket most of
// whose jobs arrived since it was last sorted is sorted along a Z-order curve of the cells'
// centroids before it is taken from, so that the refinement sweeps the domain instead of
// jumping across it (a bucket of a size-driven refinement holds cells from everywhere).
// Measured (CPU time, the cube at radius-edge 2): LIFO 0.96x of FIFO at max volume 1e-6; the
// sorting then 0.76x of LIFO alone at 1e-6 and 0.67x at 1e-7 (18 M tetrahedra); vertex counts
// within 1.3% of FIFO's.
// Jobs that must be done for conformity (a facet missing from the 3D mesh or encroached) go
// into the top bucket.
//
// Jobs name a simplex by (slot, generation): a job whose simplex has since died is stale and
// is dropped when taken (the erase-counter idea of CGAL's Mesh_3).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <type_traits>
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
  uint64_t where = 0;  // level 3: the Morton index of the cell's centroid (the order in a bucket)
};

// One queued tetrahedron: level 3 has a single polytope (the volume, mesh 0), and once its
// bucket is chosen the key is not kept, so 16 bytes.
struct TetJob {
  uint64_t where = 0;
  int32_t slot = -1;
  uint32_t gen = 0;
};

// The bucket queue's constants, and its levels' common name.
struct BucketQueue {
  static constexpr int NB = 64;
  static constexpr double TOP = 1e300;  // key of conformity jobs: the top bucket
};

// A bucket queue. Item: what a bucket stores, CellJob (level 2) or TetJob (level 3); push and
// pop speak CellJob.
template <class Item>
class Buckets : public BucketQueue {
 public:
  // Level 3 hands out the last queued job of the top bucket first (see the header).
  static constexpr bool kLifo = std::is_same_v<Item, TetJob>;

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
    b_[k].push_back(pack(q));
    if (k > top_) top_ = k;
    ++size_;
    if (kLifo) ++unsorted_[k];
  }
  bool empty() const { return size_ == 0; }
  size_t size() const { return size_; }
  CellJob pop() {
    while (b_[top_].empty()) --top_;
    std::deque<Item>& b = b_[top_];
    if (kLifo && unsorted_[top_] > kSortMin && 2 * unsorted_[top_] > b.size()) {
      // Most of the bucket arrived in push order: sort it along the Z-order curve, so that
      // the refinement sweeps the domain instead of jumping (deterministic: slot breaks ties).
      std::sort(b.begin(), b.end(), [](const Item& x, const Item& y) {
        return sort_key(x) != sort_key(y) ? sort_key(x) > sort_key(y) : x.slot > y.slot;
      });
      unsorted_[top_] = 0;
    }
    const CellJob q = unpack(kLifo ? b.back() : b.front());
    if (kLifo) b.pop_back();
    else b.pop_front();
    --size_;
    return q;
  }

 private:
  static constexpr size_t kSortMin = 64;
  static uint64_t sort_key(const CellJob& q) { return q.where; }
  static uint64_t sort_key(const TetJob& t) { return t.where; }
  static CellJob pack(const CellJob& q, CellJob*) { return q; }
  static TetJob pack(const CellJob& q, TetJob*) {
    TetJob t;
    t.where = q.where;
    t.slot = q.slot;
    t.gen = q.gen;
    return t;
  }
  static Item pack(const CellJob& q) { return pack(q, static_cast<Item*>(nullptr)); }
  static CellJob unpack(const CellJob& q) { return q; }
  static CellJob unpack(const TetJob& t) {
    CellJob q;
    q.key = 0;  // not kept: a level-3 job pushed again (Engine::rm_tet's deferral) goes to bucket 0
    q.where = t.where;
    q.mesh = 0;
    q.slot = t.slot;
    q.gen = t.gen;
    return q;
  }

  // Buckets as deques: their storage follows the jobs waiting (a refinement queues and
  // drops millions of them; measured on the cube at max volume 1e-6, up to 1.2 million at once),
  // where vectors would keep their largest capacity for the whole run.
  std::deque<Item> b_[NB];
  size_t unsorted_[NB] = {};  // level 3: jobs pushed into each bucket since its last sort
  int top_ = 0;
  size_t size_ = 0;
  double bound2_ = 1.0;
};

class WorkQueue {
 public:
  void set_bounds(double bound2_level2, double bound2_level3) {
    level2_.set_bound(bound2_level2);
    level3_.set_bound(bound2_level3);
  }
  void push_subsegment(int32_t sub) {
    subs_.push_back(sub);
    ++pushes_;
  }
  // dim 2 or 3
  void push_cell(int dim, const CellJob& j) {
    if (dim == 2) level2_.push(j);
    else level3_.push(j);
    ++pushes_;
  }
  // The lowest non-empty level (1, 2, 3), or 0 when everything is done.
  int lowest() const {
    if (!subs_.empty()) return 1;
    if (!level2_.empty()) return 2;
    if (!level3_.empty()) return 3;
    return 0;
  }
  bool empty_below(int dim) const {  // no job of dimension < dim
    return subs_.empty() && (dim <= 2 || level2_.empty());
  }
  int32_t pop_subsegment() {
    const int32_t s = subs_.front();
    subs_.pop_front();
    return s;
  }
  CellJob pop_cell(int dim) { return dim == 2 ? level2_.pop() : level3_.pop(); }
  size_t size(int dim) const { return dim == 1 ? subs_.size() : dim == 2 ? level2_.size() : level3_.size(); }
  int64_t pushes() const { return pushes_; }
  // Drops every job and frees the storage; pushes() keeps counting from where it was.
  void release() {
    std::deque<int32_t>().swap(subs_);
    level2_ = Buckets<CellJob>();
    level3_ = Buckets<TetJob>();
  }

 private:
  std::deque<int32_t> subs_;
  Buckets<CellJob> level2_;
  Buckets<TetJob> level3_;
  int64_t pushes_ = 0;
};

}  // namespace incremesh
