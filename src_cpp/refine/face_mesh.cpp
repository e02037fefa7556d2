// face_mesh.cpp: add-point2d (Figure 2) and the marking of Section 6 (face_mesh.hpp).
#include "refine/face_mesh.hpp"

#include <algorithm>

namespace incremesh {

FaceMesh::FaceMesh(int index, const PointStore& ps, const PlaneGeometry& geom, bool local_ids,
                   const Features& feat, VertexTable& vt, const EdgeMeshes& em)
    : index_(index),
      ps_(ps),
      feat_(feat),
      vt_(vt),
      em_(em),
      local_ids_(local_ids),
      tri_(local_ids ? geom.with_local_ids(&local_) : geom) {
  all_edges_ = feat.dim() == 2;
  if (local_ids_ && static_cast<size_t>(index) < feat.facets().size()) {
    // A facet's mesh starts with its polygons' vertices: room for them at once (most facets
    // of a triangulated surface never get another point).
    size_t n = 0;
    for (const auto& poly : feat.facets()[static_cast<size_t>(index)].polygons) n += poly.size();
    local_.reserve(n);
    inserted_.reserve(n);
    waiting_.reserve(std::min<size_t>(n, 4));
  }
}

int32_t FaceMesh::assign_local(int v) {
  if (!local_ids_) {
    if (static_cast<size_t>(v) >= inserted_.size()) inserted_.resize(static_cast<size_t>(v) + 1 + inserted_.size() / 2, 0);
    return v;
  }
  int32_t l = vt_.local_in(v, index_);
  if (l >= 0) return l;
  l = static_cast<int32_t>(local_.size());
  local_.push_back(v);
  inserted_.push_back(0);
  vt_.set_local(v, index_, l);
  return l;
}

bool FaceMesh::subseg_owned(int id) const { return id >= 0 && owns_edge(em_.sub(id).edge); }

int FaceMesh::add_seed(int store_id) {
  if (!local_ids_) return store_id;
  const int32_t l = static_cast<int32_t>(local_.size());
  local_.push_back(store_id);
  inserted_.push_back(0);
  return l;
}

// ---------------------------------------------------------------------------------------------
// Figure 2, steps 4-5

CavityStatus FaceMesh::find(int p, int hint_vertex, Hits* hits) {
  if (!initialized_) return CavityStatus::NotInitialized;
  const bool had_local = !local_ids_ || vt_.local_in(p, index_) >= 0;
  const int lp = assign_local(p);
  pending_ = p;
  pending_new_local_ = !had_local;
  int hint = -1;
  if (hint_vertex >= 0) {
    const int lh = local_of(hint_vertex);
    if (lh >= 0 && static_cast<size_t>(lh) < inserted_.size() && inserted_[static_cast<size_t>(lh)])
      hint = tri_.vertex_simplex(lh);
  }
  const CavityStatus cs = tri_.find_cavity(lp, hint);
  if (cs != CavityStatus::Ready) return cs;
  // 5a: subsegments the insertion would delete; 5b: boundary subsegments p encroaches.
  for (const int slot : tri_.crossed_constraints()) {
    const int t = slot / 3, e = slot % 3;
    const int id = em_.find(store_of(tri_.vertex(t, (e + 1) % 3)), store_of(tri_.vertex(t, (e + 2) % 3)));
    if (subseg_owned(id)) hits->push_back(subsegment_hit(id, -1));
  }
  for (const int slot : tri_.boundary_constraints()) {
    const int t = slot / 3, e = slot % 3;
    const int a = tri_.vertex(t, (e + 1) % 3), b = tri_.vertex(t, (e + 2) % 3);
    if (a < 0 || b < 0) continue;
    const int id = em_.find(store_of(a), store_of(b));
    if (subseg_owned(id) && tri_.geometry().in_diametral(a, b, lp) > 0) hits->push_back(subsegment_hit(id, p));
  }
  return cs;
}

void FaceMesh::abandon() {
  if (pending_ >= 0 && pending_new_local_ && local_ids_) {
    vt_.set_local(pending_, index_, -1);
    local_.pop_back();
    inserted_.pop_back();
  }
  pending_ = -1;
  pending_new_local_ = false;
}

// ---------------------------------------------------------------------------------------------
// Figure 2, step 6-7, and the labels of the new triangles

void FaceMesh::commit(Hits* hits) {
  const int p = pending_;
  const int lp = local_of(p);
  // Labels (Section 6): each new triangle inherits the label of the cavity triangle on its
  // boundary edge. Exact unless the cavity holds two labels across an edge other than the
  // subsegment p splits; then the marking is redone once the lower levels are drained.
  const auto& cav = tri_.cavity();
  const auto& bnd = tri_.cavity_boundary();
  new_labels_.clear();
  if (marked_) {
    const int pa = vt_.role(p) == VertexRole::Segment ? vt_.parent_a(p) : -1;
    const int pb = vt_.role(p) == VertexRole::Segment ? vt_.parent_b(p) : -1;
    for (const int slot : bnd) new_labels_.push_back(labels_[static_cast<size_t>(slot / 3)]);
    for (const int c : cav) {
      for (int e = 0; e < 3 && !needs_remark_; ++e) {
        const int n = tri_.neighbor(c, e);
        if (!tri_.in_cavity(n) || labels_[static_cast<size_t>(n)] == labels_[static_cast<size_t>(c)]) continue;
        const int a = store_of(tri_.vertex(c, (e + 1) % 3)), b = store_of(tri_.vertex(c, (e + 2) % 3));
        if (!((a == pa && b == pb) || (a == pb && b == pa))) needs_remark_ = true;
      }
    }
  }
  if (table_)
    for (const int c : cav) table_erase(c);
  tri_.commit();
  inserted_[static_cast<size_t>(lp)] = 1;
  pending_ = -1;
  pending_new_local_ = false;
  const auto& cr = tri_.created();
  if (static_cast<int>(labels_.size()) < tri_.num_slots()) labels_.resize(static_cast<size_t>(tri_.num_slots()), LABEL_UNKNOWN);
  for (size_t i = 0; i < cr.size(); ++i) {
    const int n = cr[i];
    labels_[static_cast<size_t>(n)] = tri_.is_ghost(n) ? LABEL_OUT : (marked_ ? new_labels_[i] : LABEL_UNKNOWN);
    table_insert(n);
  }
  const auto& subs_at_p = em_.at(p);
  if (subs_at_p.empty()) return;
  // Step 6: new edges p-a that are subsegments get their constraint flag; report them when
  // the opposite vertex encroaches them.
  for (const int n : cr) {
    const int a = tri_.vertex(n, 1), b = tri_.vertex(n, 2);  // n = (p, a, b)
    if (a >= 0) {
      const int id = em_.find(p, store_of(a));
      if (subseg_owned(id)) {
        tri_.set_constraint_slot(3 * n + 2, true);
        if (b >= 0 && tri_.geometry().in_diametral(lp, a, b) > 0) hits->push_back(subsegment_hit(id, store_of(b)));
      }
    }
    if (a >= 0 && b >= 0) {
      const int id = em_.find(p, store_of(b));
      if (subseg_owned(id) && tri_.geometry().in_diametral(lp, b, a) > 0) hits->push_back(subsegment_hit(id, store_of(a)));
    }
  }
  // Step 7: a subsegment p-q whose other end is in this mesh but which is not an edge.
  for (const int id : subs_at_p) {
    if (!subseg_owned(id)) continue;
    const SubSeg& s = em_.sub(id);
    const int q = s.a == p ? s.b : s.a;
    if (!has_vertex(q)) continue;
    const int lq = local_of(q);
    bool present = false;
    for (const int n : cr) present = present || tri_.vertex(n, 1) == lq || tri_.vertex(n, 2) == lq;
    if (!present) hits->push_back(subsegment_hit(id, -1));
  }
}

// ---------------------------------------------------------------------------------------------
// Before the first triangle

bool FaceMesh::buffer(int p) {
  waiting_.push_back(p);
  if (waiting_.size() < 3) return false;
  // Is some waiting point off the line of the first two? (decided exactly)
  const int a = assign_local(waiting_[0]), b = assign_local(waiting_[1]);
  const int c = assign_local(waiting_.back());
  return tri_.geometry().orient(a, b, c) != 0;
}

std::vector<int32_t> FaceMesh::start(Hits* hits) {
  const int a = waiting_[0], b = waiting_[1], c = waiting_.back();
  const int la = assign_local(a), lb = assign_local(b), lc = assign_local(c);
  tri_.init(la, lb, lc);
  initialized_ = true;
  for (const int l : {la, lb, lc}) inserted_[static_cast<size_t>(l)] = 1;
  labels_.assign(static_cast<size_t>(tri_.num_slots()), LABEL_UNKNOWN);
  for (int t = 0; t < tri_.num_slots(); ++t) {
    if (tri_.is_alive(t) && tri_.is_ghost(t)) labels_[static_cast<size_t>(t)] = LABEL_OUT;
    if (tri_.is_alive(t)) table_insert(t);
  }
  // The three edges: constraint flags, encroachment by the opposite vertex (step 6).
  const int v[3] = {a, b, c};
  for (int i = 0; i < 3; ++i) {
    const int u = v[i], w = v[(i + 1) % 3], o = v[(i + 2) % 3];
    const int id = em_.find(u, w);
    if (!subseg_owned(id)) continue;
    tri_.set_constraint(local_of(u), local_of(w), true);
    if (tri_.geometry().in_diametral(local_of(u), local_of(w), local_of(o)) > 0) hits->push_back(subsegment_hit(id, o));
  }
  std::vector<int32_t> rest(waiting_.begin() + 2, waiting_.end() - 1);
  waiting_.clear();
  waiting_.shrink_to_fit();
  return rest;
}

void FaceMesh::unset_constraint(int a, int b) {
  if (!initialized_ || !has_vertex(a) || !has_vertex(b)) return;
  tri_.set_constraint(local_of(a), local_of(b), false);
}

// ---------------------------------------------------------------------------------------------
// Section 6: in/out marking

void FaceMesh::remark() {
  ++remarks_;
  needs_remark_ = false;
  const int cap = tri_.num_slots();
  labels_.assign(static_cast<size_t>(cap), LABEL_UNKNOWN);
  auto flood = [&](int seed, int32_t label, bool only_unknown) {
    if (labels_[static_cast<size_t>(seed)] == label) return;
    if (only_unknown && labels_[static_cast<size_t>(seed)] != LABEL_UNKNOWN) return;
    labels_[static_cast<size_t>(seed)] = label;
    flood_stack_.clear();
    flood_stack_.push_back(seed);
    while (!flood_stack_.empty()) {
      const int t = flood_stack_.back();
      flood_stack_.pop_back();
      for (int e = 0; e < 3; ++e) {
        if (tri_.is_constraint(t, e)) continue;
        const int n = tri_.neighbor(t, e);
        int32_t& ln = labels_[static_cast<size_t>(n)];
        if (tri_.is_ghost(n) || ln == label) continue;
        if (only_unknown ? ln != LABEL_UNKNOWN : ln == LABEL_OUT) continue;
        ln = label;
        flood_stack_.push_back(n);
      }
    }
  };
  for (int t = 0; t < cap; ++t)
    if (tri_.is_alive(t) && tri_.is_ghost(t)) labels_[static_cast<size_t>(t)] = LABEL_OUT;
  for (const int h : holes_) {
    const int t = tri_.locate(h);
    if (!tri_.is_ghost(t)) flood(t, LABEL_OUT, true);
  }
  // The exterior: from every hull edge that is not a constraint (an input without any edge
  // would have everything outside; the 2D mesher then makes the hull edges segments first).
  for (int g = 0; g < cap; ++g) {
    if (!tri_.is_alive(g) || !tri_.is_ghost(g)) continue;
    int e = 0;
    while (tri_.vertex(g, e) != Triangulation2D::INFINITE_VERTEX) ++e;
    if (tri_.is_constraint(g, e)) continue;
    const int r = tri_.neighbor(g, e);
    if (labels_[static_cast<size_t>(r)] == LABEL_UNKNOWN) flood(r, LABEL_OUT, true);
  }
  for (int t = 0; t < cap; ++t)
    if (tri_.is_alive(t) && labels_[static_cast<size_t>(t)] == LABEL_UNKNOWN) labels_[static_cast<size_t>(t)] = 0;
  for (size_t k = 0; k < regions_.size(); ++k) {
    const int t = tri_.locate(regions_[k]);
    if (!tri_.is_ghost(t) && labels_[static_cast<size_t>(t)] >= 0) flood(t, static_cast<int32_t>(k) + 1, false);
  }
  marked_ = true;
}

// ---------------------------------------------------------------------------------------------
// queries

int FaceMesh::find_triangle(int a, int b, int c) const {
  if (!initialized_) return -1;
  const int la = local_of(a), lb = local_of(b), lc = local_of(c);
  if (la < 0 || lb < 0 || lc < 0) return -1;
  return find_triangle_local(la, lb, lc);
}

int FaceMesh::find_triangle_local(int la, int lb, int lc) const {
  if (!initialized_) return -1;
  const int s = tri_.find_edge(la, lb);  // slot of edge la -> lb, in a triangle with it on its left
  if (s >= 0) {
    const int t = s / 3;
    if (tri_.vertex(t, s % 3) == lc) return t;
    const int u = tri_.neighbor(t, s % 3);
    if (tri_.vertex(u, tri_.neighbor_edge(t, s % 3)) == lc) return u;
  }
  return -1;
}

void FaceMesh::triangles_at(int v, std::vector<int32_t>* out) const {
  const int lv = local_of(v);
  if (lv < 0 || !initialized_) return;
  const int t0 = tri_.vertex_simplex(lv);
  if (t0 < 0) return;
  int t = t0;
  for (int guard = 0; guard < (1 << 22); ++guard) {
    const int i = tri_.vertex(t, 0) == lv ? 0 : (tri_.vertex(t, 1) == lv ? 1 : 2);
    if (!tri_.is_ghost(t)) out->push_back(t);
    t = tri_.neighbor(t, (i + 2) % 3);  // across the edge lv -> v[i+1]: the next triangle around lv
    if (t == t0) break;
  }
}

}  // namespace incremesh
