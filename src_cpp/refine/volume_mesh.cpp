// volume_mesh.cpp: add-point3d (Figure 6) and the marking of the domain (volume_mesh.hpp).
#include "refine/volume_mesh.hpp"

#include <algorithm>

namespace incremesh {

namespace {
constexpr int8_t EDGE_I[6] = {0, 0, 0, 1, 1, 2};
constexpr int8_t EDGE_J[6] = {1, 2, 3, 2, 3, 3};
inline uint64_t pair_key(int32_t x, int32_t y) {
  if (x > y) std::swap(x, y);
  return (static_cast<uint64_t>(static_cast<uint32_t>(x)) << 32) | static_cast<uint32_t>(y);
}
}  // namespace

VolumeMesh::VolumeMesh(const PointStore& ps, const Features& feat, VertexTable& vt, const EdgeMeshes& em,
                       const std::vector<std::unique_ptr<FaceMesh>>& faces, const FacetTriangles& facet_tris)
    : ps_(ps), feat_(feat), vt_(vt), em_(em), faces_(faces), facet_tris_(facet_tris), tri_(ps) {
  tri_.track_vertex_simplices(true);
}

// ---------------------------------------------------------------------------------------------
// the constraint layer

bool VolumeMesh::facet_of(int a, int b, int c, int* face, int* slot) const {
  // The face meshes holding abc, not labelled outside there; of several, the first in a's list
  // of faces (VertexTable::faces).
  int n = 0, F = -1, S = -1;
  facet_tris_.for_each(a, b, c, [&](int32_t f, int32_t s) {
    if (faces_[static_cast<size_t>(f)]->label(s) == LABEL_OUT) return;
    if (n++ == 0 || rank_in_faces(a, f) < rank_in_faces(a, F)) F = f, S = s;
  });
  if (n == 0) return false;
  *face = F;
  *slot = S;
  return true;
}

int VolumeMesh::rank_in_faces(int v, int f) const {
  const FaceRef* r = vt_.faces(v);
  for (int k = 0, nf = vt_.nfaces(v); k < nf; ++k)
    if (r[k].face == f) return k;
  return vt_.nfaces(v);
}

bool VolumeMesh::facet_face(int32_t t, int f) const {
  const int a = tri_.vertex(t, FACE_VERTEX[f][0]), b = tri_.vertex(t, FACE_VERTEX[f][1]);
  const int c = tri_.vertex(t, FACE_VERTEX[f][2]);
  if (!may_be_facet(a, b, c)) return false;
  int F, s;
  return facet_of(a, b, c, &F, &s);
}

void VolumeMesh::check_facet(int face, int slot, Hits* hits, Triangulation3D::StarScratch* scratch) const {
  const FaceMesh& fm = *faces_[static_cast<size_t>(face)];
  const Triangulation2D& t2 = fm.tri();
  const int a = fm.store_of(t2.vertex(slot, 0)), b = fm.store_of(t2.vertex(slot, 1)), c = fm.store_of(t2.vertex(slot, 2));
  if (!vt_.in_top(a) || !vt_.in_top(b) || !vt_.in_top(c)) return;
  check_facet_found(face, slot, a, b, c, tri_.find_face(a, b, c, scratch), hits);
}

void VolumeMesh::check_facet(int face, int slot, const PieceIndex& ix, Hits* hits) const {
  const FaceMesh& fm = *faces_[static_cast<size_t>(face)];
  const Triangulation2D& t2 = fm.tri();
  const int a = fm.store_of(t2.vertex(slot, 0)), b = fm.store_of(t2.vertex(slot, 1)), c = fm.store_of(t2.vertex(slot, 2));
  if (!vt_.in_top(a) || !vt_.in_top(b) || !vt_.in_top(c)) return;
  check_facet_found(face, slot, a, b, c, piece_face(ix, face, slot), hits);
}

void VolumeMesh::check_facet_found(int face, int slot, int a, int b, int c, int32_t packed, Hits* hits) const {
  const uint32_t gen = faces_[static_cast<size_t>(face)]->tri().generation(slot);
  if (packed < 0) {
    hits->push_back(facet_hit(face, slot, gen, -1));
    return;
  }
  const int32_t t = packed >> 2;
  const int f = packed & 3;
  const int32_t apexes[2] = {tri_.vertex(t, f), tri_.vertex(tri_.neighbor(t, f), tri_.neighbor_face(t, f))};
  for (const int32_t w : apexes)
    if (w >= 0 && encroaches_triangle(ps_, a, b, c, w) > 0) {
      hits->push_back(facet_hit(face, slot, gen, w));
      return;
    }
}

void VolumeMesh::check_subsegment(int id, Hits* hits) const {
  const SubSeg& s = em_.sub(id);
  if (!vt_.in_top(s.a) || !vt_.in_top(s.b)) return;
  check_subsegment_found(id, tri_.find_edge(s.a, s.b), hits);
}

void VolumeMesh::check_subsegment(int id, const PieceIndex& ix, Hits* hits) const {
  const SubSeg& s = em_.sub(id);
  if (!vt_.in_top(s.a) || !vt_.in_top(s.b)) return;
  check_subsegment_found(id, piece_edge(ix, id), hits);
}

void VolumeMesh::check_subsegment_found(int id, int32_t t0, Hits* hits) const {
  const SubSeg& s = em_.sub(id);
  if (t0 == Triangulation3D::NO_TET) {
    hits->push_back(subsegment_hit(id, -1));
    return;
  }
  int32_t by = -1;
  tri_.around_edge(t0, s.a, s.b, [&](int32_t t) {
    for (int i = 0; i < 4; ++i) {
      const int32_t w = tri_.vertex(t, i);
      if (w < 0 || w == s.a || w == s.b) continue;
      if (encroaches_segment(ps_, s.a, s.b, w) > 0) {
        by = w;
        return false;
      }
    }
    return true;
  });
  if (by >= 0) hits->push_back(subsegment_hit(id, by));
}

int32_t VolumeMesh::piece_face(const PieceIndex& ix, int face, int slot) const {
  if (ix.built) return ix.tri_face[static_cast<size_t>(ix.face_base[static_cast<size_t>(face)] + slot)];
  const FaceMesh& fm = *faces_[static_cast<size_t>(face)];
  const Triangulation2D& t2 = fm.tri();
  return tri_.find_face(fm.store_of(t2.vertex(slot, 0)), fm.store_of(t2.vertex(slot, 1)), fm.store_of(t2.vertex(slot, 2)));
}

int32_t VolumeMesh::piece_edge(const PieceIndex& ix, int id) const {
  if (ix.built) return ix.sub_tet[static_cast<size_t>(id)];
  const SubSeg& s = em_.sub(id);
  return tri_.find_edge(s.a, s.b);
}

void VolumeMesh::index_pieces(PieceIndex* ix, bool always, const InParallel* in_parallel) const {
  ix->built = false;
  int64_t pieces = em_.size();
  for (const auto& fm : faces_) pieces += fm->tri().num_slots();
  // A star search is some hundreds of instructions; the scan a few tens per tetrahedron.
  if (!always && 16 * pieces < tri_.num_slots()) return;
  ix->built = true;
  ix->face_base.assign(faces_.size() + 1, 0);
  for (size_t f = 0; f < faces_.size(); ++f) ix->face_base[f + 1] = ix->face_base[f] + faces_[f]->tri().num_slots();
  ix->tri_face.assign(static_cast<size_t>(ix->face_base.back()), -1);
  ix->sub_tet.assign(static_cast<size_t>(em_.size()), Triangulation3D::NO_TET);
  if (!tri_.initialized()) return;
  // Each piece gets the first tetrahedron (in slot order) holding it: the scan of [lo, hi)
  // writes into tri_face and sub_tet where nothing lower has.
  auto scan = [&](int32_t lo, int32_t hi, std::vector<int32_t>& tri_face, std::vector<int32_t>& sub_tet) {
    for (int32_t t = lo; t < hi; ++t) {
      if (!tri_.is_finite(t)) continue;
      const int32_t tv[4] = {tri_.vertex(t, 0), tri_.vertex(t, 1), tri_.vertex(t, 2), tri_.vertex(t, 3)};
      uint32_t m[4];
      for (int i = 0; i < 4; ++i) m[i] = vt_.face_mask(tv[i]);
      if (((m[0] & m[1]) | (m[2] & m[3])) == 0) continue;  // no three vertices share a face mesh
      for (int f = 0; f < 4; ++f) {
        if ((m[FACE_VERTEX[f][0]] & m[FACE_VERTEX[f][1]] & m[FACE_VERTEX[f][2]]) == 0) continue;  // may_be_facet
        const int32_t n = tri_.neighbor(t, f);
        if (n < t && tri_.is_finite(n)) continue;  // each face once, from its lowest finite tetrahedron
        const int a = tv[FACE_VERTEX[f][0]], b = tv[FACE_VERTEX[f][1]], c = tv[FACE_VERTEX[f][2]];
        bool found = false;
        facet_tris_.for_each(a, b, c, [&](int32_t face, int32_t slot) {
          int32_t& x = tri_face[static_cast<size_t>(ix->face_base[static_cast<size_t>(face)] + slot)];
          if (x < 0) x = 4 * t + f;
          found = true;
        });
        if (!found) continue;
        // Its sides' subsegments are edges of t.
        const int w[3] = {a, b, c};
        for (int k = 0; k < 3; ++k) {
          const int id = em_.find(w[k], w[(k + 1) % 3]);
          if (id >= 0 && sub_tet[static_cast<size_t>(id)] == Triangulation3D::NO_TET) sub_tet[static_cast<size_t>(id)] = t;
        }
      }
    }
  };
  const int32_t n = tri_.num_slots();
  if (in_parallel == nullptr || n < 4096) {
    scan(0, n, ix->tri_face, ix->sub_tet);
  } else {
    const int32_t mid = n / 2;
    std::vector<int32_t> tri_face_hi(ix->tri_face.size(), -1), sub_tet_hi(ix->sub_tet.size(), Triangulation3D::NO_TET);
    (*in_parallel)([&] { scan(0, mid, ix->tri_face, ix->sub_tet); }, [&] { scan(mid, n, tri_face_hi, sub_tet_hi); });
    for (size_t i = 0; i < tri_face_hi.size(); ++i)
      if (ix->tri_face[i] < 0) ix->tri_face[i] = tri_face_hi[i];
    for (size_t i = 0; i < sub_tet_hi.size(); ++i)
      if (ix->sub_tet[i] == Triangulation3D::NO_TET) ix->sub_tet[i] = sub_tet_hi[i];
  }
  // The subsegments on no facet triangle of the mesh: a search of a vertex's star each.
  for (int id = 0; id < em_.size(); ++id) {
    if (!em_.alive(id) || ix->sub_tet[static_cast<size_t>(id)] != Triangulation3D::NO_TET) continue;
    const SubSeg& s = em_.sub(id);
    if (vt_.in_top(s.a) && vt_.in_top(s.b)) ix->sub_tet[static_cast<size_t>(id)] = tri_.find_edge(s.a, s.b);
  }
}

// ---------------------------------------------------------------------------------------------
// Figure 6, steps 4-6

CavityStatus VolumeMesh::find(int p, int32_t hint_tet, Hits* hits) {
  pending_ = p;
  if (!tri_.initialized()) return CavityStatus::NotInitialized;
  int32_t dup = -1;
  const CavityStatus cs = tri_.find_cavity(p, hint_tet, &dup);
  if (cs != CavityStatus::Ready || bulk_) return cs;
  label_safe_ = true;
  const auto& cav = tri_.cavity();
  // Step 5 for facets: faces between two cavity tetrahedra are deleted.
  for (const int32_t c : cav) {
    for (int f = 0; f < 4; ++f) {
      const int32_t n = tri_.neighbor(c, f);
      if (n < c || !tri_.in_cavity(n)) continue;
      const int a = tri_.vertex(c, FACE_VERTEX[f][0]), b = tri_.vertex(c, FACE_VERTEX[f][1]);
      const int d = tri_.vertex(c, FACE_VERTEX[f][2]);
      if (!may_be_facet(a, b, d)) continue;
      int F, s;
      if (!facet_of(a, b, d, &F, &s)) continue;
      hits->push_back(facet_hit(F, s, faces_[static_cast<size_t>(F)]->tri().generation(s), -1));
      if (vt_.local_in(p, F) < 0) label_safe_ = false;
    }
  }
  // Step 5 for subsegments: an edge of a cavity tetrahedron is deleted unless a tetrahedron
  // outside the cavity has it; a kept one is on the cavity's boundary (step 6: encroached?).
  // Each subsegment once, at its first edge in the cavity's order: a stamp per subsegment id
  // (a list searched linearly would cost quadratically in the cavity's subsegment edges, which
  // on a triangulated surface, where every vertex is on input edges, are most of its edges).
  if (++sub_stamp_now_ == 0) {
    std::fill(sub_stamp_.begin(), sub_stamp_.end(), 0u);
    sub_stamp_now_ = 1;
  }
  if (sub_stamp_.size() < static_cast<size_t>(em_.size())) sub_stamp_.resize(static_cast<size_t>(em_.size()) + sub_stamp_.size() / 2 + 16, 0u);
  for (const int32_t c : cav) {
    for (int k = 0; k < 6; ++k) {
      const int a = tri_.vertex(c, EDGE_I[k]), b = tri_.vertex(c, EDGE_J[k]);
      if (a < 0 || b < 0 || !em_.on_edge(a) || !em_.on_edge(b)) continue;
      const int id = em_.find(a, b);
      if (id < 0 || sub_stamp_[static_cast<size_t>(id)] == sub_stamp_now_) continue;
      sub_stamp_[static_cast<size_t>(id)] = sub_stamp_now_;
      bool kept = false;
      tri_.around_edge(c, a, b, [&](int32_t t) {
        if (tri_.in_cavity(t)) return true;
        kept = true;
        return false;
      });
      if (!kept) hits->push_back(subsegment_hit(id, -1));
      else if (encroaches_segment(ps_, a, b, p) > 0) hits->push_back(subsegment_hit(id, p));
    }
  }
  // Step 6 for facets on the cavity's boundary.
  for (const int32_t packed : tri_.cavity_boundary()) {
    const int32_t t = packed >> 2;
    const int f = packed & 3;
    const int a = tri_.vertex(t, FACE_VERTEX[f][0]), b = tri_.vertex(t, FACE_VERTEX[f][1]);
    const int d = tri_.vertex(t, FACE_VERTEX[f][2]);
    if (!may_be_facet(a, b, d)) continue;
    int F, s;
    if (facet_of(a, b, d, &F, &s) && encroaches_triangle(ps_, a, b, d, p) > 0)
      hits->push_back(facet_hit(F, s, faces_[static_cast<size_t>(F)]->tri().generation(s), p));
  }
  return cs;
}

// ---------------------------------------------------------------------------------------------
// Figure 6, steps 7-8

void VolumeMesh::commit(Hits* hits) {
  const int p = pending_;
  pending_ = -1;
  const auto& bnd = tri_.cavity_boundary();
  new_labels_.resize(bnd.size());
  ensure_labels();
  for (size_t i = 0; i < bnd.size(); ++i)
    new_labels_[i] = marked_ && label_safe_ ? labels_[static_cast<size_t>(bnd[i] >> 2)] : LABEL_UNKNOWN;
  tri_.commit();
  vt_.set_in_top(p);
  ensure_labels();
  const auto& cr = tri_.created();
  for (size_t i = 0; i < cr.size(); ++i) {
    const int32_t n = cr[i];
    if (tri_.is_ghost(n)) {
      labels_[static_cast<size_t>(n)] = LABEL_OUT;
      continue;
    }
    labels_[static_cast<size_t>(n)] = new_labels_[i];
    if (marked_ && new_labels_[i] == LABEL_UNKNOWN) unknown_.push_back(n);
  }
  if (bulk_) return;
  // The star of p is exactly the new tetrahedra.
  const bool on_face = vt_.nfaces(p) > 0;
  const auto& subs = em_.at(p);
  if (!on_face && subs.empty()) return;
  // The triangles at p of every face mesh holding p, in the order of p's faces: a face (p, x,
  // y) of the 3D mesh is a facet iff it is one of them with a label other than "out" (the
  // first such one is what facet_of(p, x, y) returns), so the faces through p are matched
  // against this short list instead of being asked one by one.
  star_tris_.clear();
  if (on_face) {
    std::vector<int32_t>& tris = stack_;
    const FaceRef* r = vt_.faces(p);
    for (int k = 0, nf = vt_.nfaces(p); k < nf; ++k) {
      const FaceMesh& fm = *faces_[static_cast<size_t>(r[k].face)];
      tris.clear();
      fm.triangles_at(p, &tris);
      for (const int32_t t : tris) {
        int x = -1, y = -1;
        for (int i = 0; i < 3; ++i) {
          const int w = fm.store_of(fm.tri().vertex(t, i));
          if (w == p) continue;
          (x < 0 ? x : y) = w;
        }
        star_tris_.push_back({pair_key(x, y), r[k].face, t, x, y, fm.label(t) != LABEL_OUT, false});
      }
    }
  }
  for (size_t i = 0; i < cr.size() && on_face; ++i) {
    const int32_t n = cr[i];
    const int fp = tri_.created_face(i);
    for (int j = 0; j < 4; ++j) {
      if (j == fp) continue;
      // Face j of n holds p; its other two vertices:
      int x = -1, y = -1;
      for (int r = 0; r < 3; ++r) {
        const int w = tri_.vertex(n, FACE_VERTEX[j][r]);
        if (w == p) continue;
        (x < 0 ? x : y) = w;
      }
      if (x < 0 || y < 0) continue;
      const uint64_t key = pair_key(x, y);
      StarTri* facet = nullptr;
      for (StarTri& st : star_tris_) {
        if (st.key != key) continue;
        st.present = true;  // a face of the 3D mesh (step 8 below)
        if (facet == nullptr && st.in) facet = &st;
      }
      const int32_t m = tri_.neighbor(n, j);
      if (m < n || facet == nullptr) continue;  // each face once (both sides are new)
      const int32_t apexes[2] = {tri_.vertex(n, j), tri_.vertex(m, tri_.neighbor_face(n, j))};
      for (const int32_t w : apexes)
        if (w >= 0 && encroaches_triangle(ps_, p, x, y, w) > 0) {
          hits->push_back(facet_hit(facet->face, facet->slot,
                                    faces_[static_cast<size_t>(facet->face)]->tri().generation(facet->slot), w));
          break;
        }
    }
  }
  // Step 8 for facets: every triangle at p of every face mesh holding p whose vertices are
  // all in the 3D mesh must be a face here.
  for (const StarTri& st : star_tris_) {
    if (!st.in || !vt_.in_top(st.x) || !vt_.in_top(st.y) || st.present) continue;
    hits->push_back(facet_hit(st.face, st.slot, faces_[static_cast<size_t>(st.face)]->tri().generation(st.slot), -1));
  }
  // Step 8 for subsegments at p, and step 7: their encroachment by the link of the edge.
  for (const int id : subs) {
    const SubSeg& s = em_.sub(id);
    const int q = s.a == p ? s.b : s.a;
    if (!vt_.in_top(q)) continue;
    bool present = false;
    int32_t by = -1;
    // Each link vertex of p-q is in two of the tetrahedra around it: tested once (the first
    // encroaching one in this order is the same).
    int32_t tested[32];
    int ntested = 0;
    for (const int32_t n : cr) {
      bool has_q = false;
      for (int i = 0; i < 4; ++i) has_q = has_q || tri_.vertex(n, i) == q;
      if (!has_q) continue;
      present = true;
      for (int i = 0; i < 4 && by < 0; ++i) {
        const int32_t w = tri_.vertex(n, i);
        if (w < 0 || w == p || w == q || std::find(tested, tested + ntested, w) != tested + ntested) continue;
        if (encroaches_segment(ps_, p, q, w) > 0) by = w;
        else if (ntested < 32) tested[ntested++] = w;
      }
      if (by >= 0) break;
    }
    if (!present) hits->push_back(subsegment_hit(id, -1));
    else if (by >= 0) hits->push_back(subsegment_hit(id, by));
  }
}

// ---------------------------------------------------------------------------------------------
// the first tetrahedron

bool VolumeMesh::buffer(int p) {
  waiting_.push_back(p);
  const size_t n = waiting_.size();
  if (n < 4) return false;
  // The first three not collinear (exactly), then the newest off their plane.
  const int a = waiting_[0], b = waiting_[1];
  int c = -1;
  for (size_t k = 2; k + 1 < n && c < 0; ++k) {
    const int w = waiting_[k];
    for (int axis = 0; axis < 3 && c < 0; ++axis)
      if (orient2d_projected(ps_, a, b, w, axis) != 0) c = w;
  }
  return c >= 0 && orient3d(ps_, a, b, c, waiting_.back()) != 0;
}

std::vector<int32_t> VolumeMesh::start(Hits* hits) {
  const int a = waiting_[0], b = waiting_[1], d = waiting_.back();
  int c = -1;
  size_t ci = 0;
  for (size_t k = 2; k + 1 < waiting_.size() && c < 0; ++k)
    for (int axis = 0; axis < 3 && c < 0; ++axis)
      if (orient2d_projected(ps_, a, b, waiting_[k], axis) != 0) c = waiting_[k], ci = k;
  tri_.init(a, b, c, d);
  for (const int v : {a, b, c, d}) vt_.set_in_top(v);
  labels_.assign(static_cast<size_t>(tri_.num_slots()), LABEL_UNKNOWN);
  for (int32_t t = 0; t < tri_.num_slots(); ++t)
    if (tri_.is_ghost(t)) labels_[static_cast<size_t>(t)] = LABEL_OUT;
  // Steps 7-8 for the first tetrahedron: its facets and subsegments against its vertices.
  for (int32_t t = 0; t < tri_.num_slots() && !bulk_; ++t) {
    if (!tri_.is_finite(t)) continue;
    for (int f = 0; f < 4; ++f) {
      const int x = tri_.vertex(t, FACE_VERTEX[f][0]), y = tri_.vertex(t, FACE_VERTEX[f][1]);
      const int z = tri_.vertex(t, FACE_VERTEX[f][2]);
      int F, s;
      if (may_be_facet(x, y, z) && facet_of(x, y, z, &F, &s)) check_facet(F, s, hits);
    }
    for (int k = 0; k < 6; ++k) {
      const int id = em_.find(tri_.vertex(t, EDGE_I[k]), tri_.vertex(t, EDGE_J[k]));
      if (id >= 0) check_subsegment(id, hits);
    }
  }
  for (const int v : {a, b, c, d}) {
    if (bulk_) break;
    for (const int id : em_.at(v)) check_subsegment(id, hits);  // missing ones
    const FaceRef* r = vt_.faces(v);
    for (int k = 0, nf = vt_.nfaces(v); k < nf; ++k) {
      std::vector<int32_t> tris;
      faces_[static_cast<size_t>(r[k].face)]->triangles_at(v, &tris);
      for (const int32_t t : tris)
        if (faces_[static_cast<size_t>(r[k].face)]->label(t) != LABEL_OUT) check_facet(r[k].face, t, hits);
    }
  }
  std::vector<int32_t> rest;
  for (size_t k = 2; k + 1 < waiting_.size(); ++k)
    if (k != ci) rest.push_back(waiting_[k]);
  waiting_.clear();
  waiting_.shrink_to_fit();
  return rest;
}

// ---------------------------------------------------------------------------------------------
// Section 6: marking the domain

void VolumeMesh::mark() {
  ++remarks_;
  const int32_t cap = tri_.num_slots();
  labels_.assign(static_cast<size_t>(cap), LABEL_UNKNOWN);
  unknown_.clear();
  auto flood = [&](int32_t seed, int32_t label, bool only_unknown) {
    if (labels_[static_cast<size_t>(seed)] == label) return;
    if (only_unknown && labels_[static_cast<size_t>(seed)] != LABEL_UNKNOWN) return;
    labels_[static_cast<size_t>(seed)] = label;
    stack_.clear();
    stack_.push_back(seed);
    while (!stack_.empty()) {
      const int32_t t = stack_.back();
      stack_.pop_back();
      for (int f = 0; f < 4; ++f) {
        const int32_t n = tri_.neighbor(t, f);
        int32_t& ln = labels_[static_cast<size_t>(n)];
        if (tri_.is_ghost(n) || ln == label) continue;
        if (only_unknown ? ln != LABEL_UNKNOWN : ln == LABEL_OUT) continue;
        if (facet_face(t, f)) continue;
        ln = label;
        stack_.push_back(n);
      }
    }
  };
  for (int32_t t = 0; t < cap; ++t)
    if (tri_.is_ghost(t)) labels_[static_cast<size_t>(t)] = LABEL_OUT;
  for (const int h : holes_) {
    const int32_t t = tri_.locate(h);
    if (tri_.is_finite(t)) flood(t, LABEL_OUT, true);
  }
  for (int32_t g = 0; g < cap; ++g) {
    if (!tri_.is_ghost(g) || facet_face(g, 3)) continue;
    const int32_t r = tri_.neighbor(g, 3);
    if (labels_[static_cast<size_t>(r)] == LABEL_UNKNOWN) flood(r, LABEL_OUT, true);
  }
  for (int32_t t = 0; t < cap; ++t)
    if (tri_.is_finite(t) && labels_[static_cast<size_t>(t)] == LABEL_UNKNOWN) labels_[static_cast<size_t>(t)] = 0;
  for (size_t k = 0; k < regions_.size(); ++k) {
    const int32_t t = tri_.locate(regions_[k]);
    if (tri_.is_finite(t) && labels_[static_cast<size_t>(t)] >= 0) flood(t, static_cast<int32_t>(k) + 1, false);
  }
  marked_ = true;
}

void VolumeMesh::relabel(std::vector<int32_t>* done) {
  ensure_labels();
  std::vector<int32_t> todo;
  todo.swap(unknown_);
  stack_.clear();
  for (const int32_t t : todo) {
    if (!tri_.is_finite(t) || labels_[static_cast<size_t>(t)] != LABEL_UNKNOWN) continue;
    for (int f = 0; f < 4; ++f) {
      const int32_t n = tri_.neighbor(t, f);
      const int32_t ln = labels_[static_cast<size_t>(n)];
      if (ln == LABEL_UNKNOWN || facet_face(t, f)) continue;
      labels_[static_cast<size_t>(t)] = ln;
      stack_.push_back(t);
      done->push_back(t);
      break;
    }
    while (!stack_.empty()) {
      const int32_t u = stack_.back();
      stack_.pop_back();
      for (int f = 0; f < 4; ++f) {
        const int32_t n = tri_.neighbor(u, f);
        if (!tri_.is_finite(n) || labels_[static_cast<size_t>(n)] != LABEL_UNKNOWN || facet_face(u, f)) continue;
        labels_[static_cast<size_t>(n)] = labels_[static_cast<size_t>(u)];
        stack_.push_back(n);
        done->push_back(n);
      }
    }
  }
  for (const int32_t t : todo) {
    if (tri_.is_finite(t) && labels_[static_cast<size_t>(t)] == LABEL_UNKNOWN) {
      // An enclosed chamber built entirely since the marking: mark everything again.
      mark();
      done->clear();
      for (int32_t u = 0; u < tri_.num_slots(); ++u)
        if (tri_.is_finite(u) && labels_[static_cast<size_t>(u)] >= 0) done->push_back(u);
      return;
    }
  }
}

}  // namespace incremesh
