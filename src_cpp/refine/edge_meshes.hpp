// edge_meshes.hpp: the 1D meshes, one per input edge (Section 4.2 of the paper).
//
// Owns: the subsegments (the "segments" S of Section 3) of every input edge, their lookup by
// end points, the alive subsegments at each vertex, and the split of a subsegment: the
// paper's annihilation of a 1-simplex, whose "circumcentre" is its midpoint. Split points are
// exact SegmentPoints of their input edge (core/point_store.hpp): the parameter is the mean
// of the end points' parameters, exact in binary, or, next to an acute input vertex
// (features.hpp), a power-of-two distance from that vertex (Ruppert's concentric shells), so
// that subsegments of different edges around a small angle have equal lengths. A subsegment
// whose end parameters have no double strictly between them is unsplittable: reported, never
// looped on.
#pragma once

#include <cstdint>
#include <deque>
#include <vector>

#include "core/point_store.hpp"
#include "refine/features.hpp"
#include "refine/pair_table.hpp"
#include "refine/vertex_table.hpp"

namespace incremesh {

struct SubSeg {
  int32_t a, b, edge;
  bool alive;
};

class EdgeMeshes {
 public:
  // One subsegment per input edge to start with.
  void init(const Features& feat, int nverts);
  // An input edge added later (2D convex hull edges): one subsegment.
  void add_input_edge(int e) { add(feat_->edges()[static_cast<size_t>(e)].v0, feat_->edges()[static_cast<size_t>(e)].v1, e); }

  int size() const { return static_cast<int>(subs_.size()); }
  const SubSeg& sub(int id) const { return subs_[static_cast<size_t>(id)]; }
  bool alive(int id) const { return subs_[static_cast<size_t>(id)].alive; }
  bool unsplittable(int id) const { return unsplittable_[static_cast<size_t>(id)] != 0; }
  // The alive subsegment with end points a, b, or -1.
  int find(int a, int b) const {
    if (!on_edge(a) || !on_edge(b)) return -1;
    const Star& s = stars_[static_cast<size_t>(list_of_[static_cast<size_t>(a)])];
    if (s.n > Star::K) return by_ends_.find(a, b);
    for (int i = 0; i < s.n; ++i)
      if (s.other[i] == b) return s.id[i];
    return -1;
  }
  // Alive subsegments at vertex v (empty for vertices on no edge).
  const std::vector<int32_t>& at(int v) const {
    static const std::vector<int32_t> none;
    return static_cast<size_t>(v) < list_of_.size() && list_of_[static_cast<size_t>(v)] >= 0
               ? lists_[static_cast<size_t>(list_of_[static_cast<size_t>(v)])]
               : none;
  }
  // Is v an end point of some alive subsegment? (one byte per vertex: the hot test)
  bool on_edge(int v) const { return static_cast<size_t>(v) < count_.size() && count_[static_cast<size_t>(v)] != 0; }

  // The parameter of vertex v (an end point of a subsegment of `edge`) along that edge.
  SegParam param(const VertexTable& vt, int v, int edge) const;
  // The split point of subsegment `id`: a new SegmentPoint in `ps` (registered in `vt` with
  // the faces `faces` of its edge), the subsegment replaced by its two halves. Returns the
  // new id, or -1 when no double parameter lies strictly between the ends (the subsegment is
  // then marked unsplittable and nothing else changes).
  int split(int id, PointStore& ps, VertexTable& vt);
  int64_t unsplittable_count() const { return unsplittable_count_; }

 private:
  void add(int a, int b, int edge);
  void kill(int id);
  void grow(int n) {
    if (static_cast<int>(list_of_.size()) < n) {
      list_of_.resize(static_cast<size_t>(n), -1);
      count_.resize(static_cast<size_t>(n), 0);
    }
  }

  const Features* feat_ = nullptr;
  std::vector<SubSeg> subs_;
  std::vector<uint8_t> unsplittable_;
  PairTable by_ends_;  // alive subsegments by end points
  // The alive subsegments at each vertex: lists_[list_of_[v]] (list_of_[v] = -1: none yet; only
  // vertices on input edges get a list, so a vertex costs 4 bytes here, not a vector's 24).
  std::vector<int32_t> list_of_;
  std::deque<std::vector<int32_t>> lists_;  // (a deque: a new list moves no other)
  std::vector<int32_t>& list_at(int v) {
    int32_t& k = list_of_[static_cast<size_t>(v)];
    if (k < 0) {
      k = static_cast<int32_t>(lists_.size());
      lists_.emplace_back();
      stars_.emplace_back();
    }
    return lists_[static_cast<size_t>(k)];
  }
  // The same alive subsegments inline, for the vertices that have a list (stars_[list_of_[v]]):
  // their other ends and ids in one cache line, so that find() on the vertices of a cavity
  // reads memory the cavity search already touched. A vertex with more than K of them is
  // looked up in by_ends_ (n still counts them all).
  struct alignas(64) Star {
    static constexpr int K = 7;
    int32_t other[K];
    int32_t id[K];
    int32_t n = 0;
  };
  std::vector<Star> stars_;
  void star_add(int v, int other, int id);
  void star_remove(int v, int id);
  std::vector<uint8_t> count_;  // per vertex: at(v) is not empty
  int64_t unsplittable_count_ = 0;
};

}  // namespace incremesh
