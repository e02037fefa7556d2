// vertex_table.hpp: what the refinement knows about each vertex beyond its exact position.
//
// Owns, per point-store id: the vertex's role (input vertex, segment point, facet point,
// volume point, or an auxiliary seed point that is never inserted), the input edge and the
// canonical parameter of a segment point, the input facet of a facet point, the face meshes
// the vertex belongs to with its local id in each (face meshes number their own vertices,
// face_mesh.hpp), the subsegment a segment point split (a walk hint), and whether it is in the
// top mesh (the volume mesh in 3D, the domain's mesh in 2D). The exact definitions themselves
// live in the point store (core/point_store.hpp); this table never holds a coordinate.
#pragma once

#include <cstdint>
#include <vector>

namespace incremesh {

enum class VertexRole : int8_t { Input = 0, Segment = 1, Face = 2, Volume = 3, Aux = 4 };

// A position on an input edge (v0, v1): V[e] + s (V[1-e] - V[e]), canonical with s <= 1/2
// (s < 1/2 when e = 1), so that points near either end keep full relative precision.
struct SegParam {
  int8_t e = 0;
  double s = 0;
};

inline SegParam canon(SegParam p) {
  if (p.e == 1 && p.s >= 0.5) return {0, 1.0 - p.s};  // exact (Sterbenz)
  if (p.e == 0 && p.s > 0.5) return {1, 1.0 - p.s};
  return p;
}

// Strict order along the edge from V0 to V1.
inline bool before(SegParam p, SegParam q) {
  if (p.e == q.e) return p.e == 0 ? p.s < q.s : p.s > q.s;
  return p.e == 0;  // canonical: every base-0 point precedes every base-1 point
}

struct FaceRef {
  int32_t face;
  int32_t local;  // local id in that face mesh, -1 until inserted there
};

class VertexTable {
 public:
  // Adds the entry for store id v (ids are added in order); `faces` lists the face meshes
  // the vertex belongs to (their local ids start at -1).
  void add(int32_t v, VertexRole role, const int32_t* faces, int nfaces) {
    if (static_cast<size_t>(v) != role_.size()) grow_to(v);
    role_.push_back(role);
    face_.push_back(-1);
    seg_.push_back(-1);
    in_top_.push_back(0);
    fbegin_.push_back(static_cast<int32_t>(frefs_.size()));
    fcount_.push_back(static_cast<int16_t>(nfaces));
    uint32_t mask = 0;
    for (int i = 0; i < nfaces; ++i) {
      frefs_.push_back({faces[i], -1});
      mask |= face_bit(faces[i]);
    }
    fmask_.push_back(mask);
  }
  // Forget entries from store id n on (abandoned Provisional points are the last ones).
  void truncate(int32_t n) {
    if (static_cast<size_t>(n) >= role_.size()) return;
    frefs_.resize(static_cast<size_t>(fbegin_[static_cast<size_t>(n)]));
    for (auto* v : {&face_, &seg_, &fbegin_}) v->resize(static_cast<size_t>(n));
    role_.resize(static_cast<size_t>(n));
    in_top_.resize(static_cast<size_t>(n));
    // (entries of the forgotten vertices not at the back stay unreferenced: harmless)
    while (!segs_.empty() && segs_.back().vertex >= n) segs_.pop_back();
    fcount_.resize(static_cast<size_t>(n));
    fmask_.resize(static_cast<size_t>(n));
  }
  int32_t size() const { return static_cast<int32_t>(role_.size()); }

  VertexRole role(int32_t v) const { return role_[static_cast<size_t>(v)]; }
  int32_t edge(int32_t v) const { return seg(v) != nullptr ? seg(v)->edge : -1; }
  int32_t face(int32_t v) const { return face_[static_cast<size_t>(v)]; }
  SegParam param(int32_t v) const { return seg(v) != nullptr ? seg(v)->param : SegParam{}; }
  int32_t parent_a(int32_t v) const { return seg(v) != nullptr ? seg(v)->parent_a : -1; }
  int32_t parent_b(int32_t v) const { return seg(v) != nullptr ? seg(v)->parent_b : -1; }
  bool in_top(int32_t v) const { return in_top_[static_cast<size_t>(v)] != 0; }
  void set_in_top(int32_t v) { in_top_[static_cast<size_t>(v)] = 1; }
  void set_segment(int32_t v, int32_t edge, SegParam p, int32_t pa, int32_t pb) {
    int32_t& k = seg_[static_cast<size_t>(v)];
    if (k < 0) {
      k = static_cast<int32_t>(segs_.size());
      segs_.emplace_back();
    }
    segs_[static_cast<size_t>(k)] = SegInfo{edge, pa, pb, v, p};
  }
  void set_face(int32_t v, int32_t face) { face_[static_cast<size_t>(v)] = face; }

  // The face meshes of v.
  int nfaces(int32_t v) const { return fcount_[static_cast<size_t>(v)]; }
  const FaceRef* faces(int32_t v) const { return frefs_.data() + fbegin_[static_cast<size_t>(v)]; }
  // A 32-bit signature of the face meshes of v: one bit per face (a hash of its id), so
  // that three vertices whose signatures have no common bit certainly share no face mesh
  // (a filter on ids: it never hides a common face; 0 iff v is on no face).
  static uint32_t face_bit(int32_t f) {
    return uint32_t{1} << ((static_cast<uint64_t>(static_cast<uint32_t>(f)) * 0x9E3779B97F4A7C15ULL) >> 59);
  }
  uint32_t face_mask(int32_t v) const { return fmask_[static_cast<size_t>(v)]; }
  // Local id of v in face mesh f (-1: not inserted there, or not on it).
  int32_t local_in(int32_t v, int32_t f) const {
    const FaceRef* r = faces(v);
    for (int i = 0, n = nfaces(v); i < n; ++i)
      if (r[i].face == f) return r[i].local;
    return -1;
  }
  void set_local(int32_t v, int32_t f, int32_t local) {
    FaceRef* r = frefs_.data() + fbegin_[static_cast<size_t>(v)];
    for (int i = 0, n = nfaces(v); i < n; ++i)
      if (r[i].face == f) r[i].local = local;
  }

 private:
  void grow_to(int32_t v) {
    while (static_cast<int32_t>(role_.size()) < v) add(static_cast<int32_t>(role_.size()), VertexRole::Aux, nullptr, 0);
  }
  // What only segment points have (most vertices are volume points): one entry per segment
  // point, found through seg_ (-1: none), so that a vertex costs 20 bytes here (4 of them the
  // face signature), not 40.
  struct SegInfo {
    int32_t edge, parent_a, parent_b, vertex;
    SegParam param;
  };
  const SegInfo* seg(int32_t v) const {
    const int32_t k = seg_[static_cast<size_t>(v)];
    return k < 0 ? nullptr : &segs_[static_cast<size_t>(k)];
  }
  std::vector<VertexRole> role_;
  std::vector<int32_t> face_, seg_;
  std::vector<SegInfo> segs_;
  std::vector<uint8_t> in_top_;
  std::vector<int32_t> fbegin_;
  std::vector<int16_t> fcount_;
  std::vector<uint32_t> fmask_;  // face_mask(): 4 bytes per vertex
  std::vector<FaceRef> frefs_;
};

}  // namespace incremesh
