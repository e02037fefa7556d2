// triangulation3d.cpp — Bowyer–Watson insertion into a tetrahedralization with ghosts.
//
// See triangulation3d.hpp for the storage, the local numbering and the conflict rules.
// Paper: Miller, Pav, Walkington 2002, Section 2.2 (the incremental algorithm), Section 2.3
// (degeneracy: open balls).
#include "delaunay/triangulation3d.hpp"

#include <algorithm>
#include <climits>
#include <sstream>

#include "predicates/predicates.hpp"

namespace incremesh {

const int8_t FACE_VERTEX[4][3] = {{1, 3, 2}, {0, 2, 3}, {0, 3, 1}, {0, 1, 2}};

namespace {

// EDGE_AFTER[i][f] = (j, k): in FACE_VERTEX[i] (i != f) rotated to start at f, the two
// positions that follow f. Face i of a tetrahedron whose vertex f is the new point p is
// the triangle (p, v_j, v_k), and its neighbour across that face lists the same triangle
// as (p, v_k, v_j): the directed edge (v_j, v_k) pairs the two faces.
struct EdgeAfterTable {
  int8_t j[4][4];
  int8_t k[4][4];
  EdgeAfterTable() {
    for (int i = 0; i < 4; ++i) {
      for (int f = 0; f < 4; ++f) {
        j[i][f] = k[i][f] = -1;
        for (int r = 0; r < 3; ++r) {
          if (FACE_VERTEX[i][r] == f) {
            j[i][f] = FACE_VERTEX[i][(r + 1) % 3];
            k[i][f] = FACE_VERTEX[i][(r + 2) % 3];
          }
        }
      }
    }
  }
};
const EdgeAfterTable EDGE_AFTER;

// OTHER[f]: the three local indices other than f.
constexpr int8_t OTHER[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};
constexpr int8_t ALL_FACES[4] = {0, 1, 2, 3};

inline void prefetch(const void* p) {
#if defined(__GNUC__) || defined(__clang__)
  __builtin_prefetch(p);
#else
  (void)p;
#endif
}

inline uint64_t edge_key(int32_t x, int32_t y) {
  return (static_cast<uint64_t>(static_cast<uint32_t>(x)) << 32) | static_cast<uint32_t>(y);
}

}  // namespace

Triangulation3D::Triangulation3D(const PointStore& points) : ps_(points) {}

void Triangulation3D::set_static_filter_extent(double max_coordinate_difference, double lattice_quantum) {
  static_bounds_ = static_bounds_for_extent(max_coordinate_difference, lattice_quantum);
}

void Triangulation3D::reserve_vertices(int64_t n) {
  // About 6.7 tetrahedra per vertex for random points; reserve does not touch the pages,
  // so an over-estimate costs address space, not memory.
  const size_t slots = static_cast<size_t>(n) * 7 + 64;
  tet_v_.reserve(4 * slots);
  tet_adj_.reserve(4 * slots);
  tet_gen_.reserve(slots);
  tet_mark_.reserve(slots);
}

// --- geometry: every sign comes from the predicate layer -----------------------------
//
// Two views of the same predicates: RawGeom while every vertex is an input point (the
// inlined raw-coordinate filters, no kind lookups), StoreGeom otherwise (the id-based
// predicates, which evaluate implicit points exactly from their definitions). The search
// routines are templates over the view so that the hot path is one inlined loop.

namespace {

struct RawGeom {
  const PointStore& ps;
  int orient(int32_t a, int32_t b, int32_t c, int32_t d) const {
    return orient3d(ps.coords(a), ps.coords(b), ps.coords(c), ps.coords(d));
  }
  // a, b, c, d is a positive tetrahedron.
  int in_sphere(int32_t a, int32_t b, int32_t c, int32_t d, int32_t e) const {
    return insphere_pos(ps.coords(a), ps.coords(b), ps.coords(c), ps.coords(d), ps.coords(e));
  }
  // p is on the plane of abc: +1 if strictly inside the circumcircle of abc (the open
  // diametral ball of the triangle meets that plane in the open circumdisc).
  int in_circle_coplanar(int32_t a, int32_t b, int32_t c, int32_t p) const {
    return encroaches_triangle(ps.coords(a), ps.coords(b), ps.coords(c), ps.coords(p));
  }
};

// RawGeom with the static filters (set_static_filter_extent): identical signs.
struct StaticGeom {
  const PointStore& ps;
  const StaticBounds& sb;
  int orient(int32_t a, int32_t b, int32_t c, int32_t d) const {
    return orient3d_static(sb, ps.coords(a), ps.coords(b), ps.coords(c), ps.coords(d));
  }
  int in_sphere(int32_t a, int32_t b, int32_t c, int32_t d, int32_t e) const {
    return insphere_pos_static(sb, ps.coords(a), ps.coords(b), ps.coords(c), ps.coords(d), ps.coords(e));
  }
  int in_circle_coplanar(int32_t a, int32_t b, int32_t c, int32_t p) const {
    return encroaches_triangle(ps.coords(a), ps.coords(b), ps.coords(c), ps.coords(p));
  }
};

struct StoreGeom {
  const PointStore& ps;
  int orient(int32_t a, int32_t b, int32_t c, int32_t d) const { return orient3d(ps, a, b, c, d); }
  int in_sphere(int32_t a, int32_t b, int32_t c, int32_t d, int32_t e) const {
    return insphere_pos(ps, a, b, c, d, e);
  }
  int in_circle_coplanar(int32_t a, int32_t b, int32_t c, int32_t p) const {
    return encroaches_triangle(ps, a, b, c, p);
  }
};

}  // namespace

template <class Geom>
bool Triangulation3D::conflict_with(const Geom& g, int32_t t, int32_t v) const {
  const int32_t* tv = &tet_v_[4 * static_cast<size_t>(t)];
  if (tv[3] != INFINITE_VERTEX) return g.in_sphere(tv[0], tv[1], tv[2], tv[3], v) > 0;
  const int o = g.orient(tv[0], tv[1], tv[2], v);
  if (o != 0) return o > 0;
  return g.in_circle_coplanar(tv[0], tv[1], tv[2], v) > 0;
}

bool Triangulation3D::conflict(int32_t t, int32_t v) const {
  if (all_input_ && static_bounds_.valid) return conflict_with(StaticGeom{ps_, static_bounds_}, t, v);
  if (all_input_) return conflict_with(RawGeom{ps_}, t, v);
  return conflict_with(StoreGeom{ps_}, t, v);
}

int Triangulation3D::orient(int32_t a, int32_t b, int32_t c, int32_t d) const {
  if (all_input_ && static_bounds_.valid) return StaticGeom{ps_, static_bounds_}.orient(a, b, c, d);
  if (all_input_) return RawGeom{ps_}.orient(a, b, c, d);
  return StoreGeom{ps_}.orient(a, b, c, d);
}

// --- slots ---------------------------------------------------------------------------

int32_t Triangulation3D::new_slot() {
  ++num_alive_;
  if (free_head_ != NO_TET) {
    const int32_t t = free_head_;
    free_head_ = tet_v_[4 * static_cast<size_t>(t) + 1];
    return t;
  }
  const int32_t t = static_cast<int32_t>(tet_gen_.size());
  tet_v_.insert(tet_v_.end(), 4, DEAD);
  tet_adj_.insert(tet_adj_.end(), 4, -1);
  tet_gen_.push_back(0);
  tet_mark_.push_back(0);
  return t;
}

void Triangulation3D::kill_slot(int32_t t) {
  --num_alive_;
  tet_v_[4 * static_cast<size_t>(t)] = DEAD;
  tet_v_[4 * static_cast<size_t>(t) + 1] = free_head_;
  free_head_ = t;
  ++tet_gen_[static_cast<size_t>(t)];
  tet_mark_[static_cast<size_t>(t)] = MARK_NONE;
}

// Marks are set by find_cavity only on the cavity and on the tetrahedra tested outside it
// (the neighbours across the boundary faces); commit clears them as it kills the cavity and
// relinks the neighbours, and an abandoned search is cleared by the next one. So the array
// is all zero outside a pending insertion, and one byte per slot suffices.
void Triangulation3D::clear_marks() {
  for (int32_t t : cavity_) tet_mark_[static_cast<size_t>(t)] = MARK_NONE;
  for (int32_t packed : boundary_) {
    tet_mark_[static_cast<size_t>(tet_adj_[static_cast<size_t>(packed)] >> 2)] = MARK_NONE;
  }
}

// --- initial tetrahedron ---------------------------------------------------------------

bool Triangulation3D::init(int32_t a, int32_t b, int32_t c, int32_t d) {
  for (int32_t v : {a, b, c, d}) {
    if (!ps_.is_explicit(v)) all_input_ = false;
  }
  const int o = orient(a, b, c, d);
  if (o == 0) return false;
  if (o < 0) std::swap(b, c);
  tet_v_.clear();
  tet_adj_.clear();
  tet_gen_.clear();
  tet_mark_.clear();
  free_head_ = NO_TET;
  num_alive_ = num_ghosts_ = 0;
  const int32_t t = new_slot();
  const int32_t v[4] = {a, b, c, d};
  for (int i = 0; i < 4; ++i) tet_v_[4 * static_cast<size_t>(t) + i] = v[i];
  // One ghost per face f of t: the face with its orientation reversed, so that the
  // infinite vertex is on the side away from v[f].
  int32_t ghost[4];
  for (int f = 0; f < 4; ++f) {
    const int32_t g = ghost[f] = new_slot();
    int32_t* gv = &tet_v_[4 * static_cast<size_t>(g)];
    gv[0] = v[FACE_VERTEX[f][0]];
    gv[1] = v[FACE_VERTEX[f][2]];
    gv[2] = v[FACE_VERTEX[f][1]];
    gv[3] = INFINITE_VERTEX;
    tet_adj_[4 * static_cast<size_t>(t) + f] = 4 * g + 3;
    tet_adj_[4 * static_cast<size_t>(g) + 3] = 4 * t + f;
  }
  num_ghosts_ = 4;
  // Ghost to ghost: faces 0..2 of a ghost hold the infinite vertex and a hull edge; two
  // ghosts are neighbours across the face made of the same three vertices.
  for (int g1 = 0; g1 < 4; ++g1) {
    for (int f1 = 0; f1 < 3; ++f1) {
      const int32_t* v1 = &tet_v_[4 * static_cast<size_t>(ghost[g1])];
      const int32_t x = v1[EDGE_AFTER.j[f1][3]], y = v1[EDGE_AFTER.k[f1][3]];
      for (int g2 = 0; g2 < 4; ++g2) {
        if (g2 == g1) continue;
        for (int f2 = 0; f2 < 3; ++f2) {
          const int32_t* v2 = &tet_v_[4 * static_cast<size_t>(ghost[g2])];
          if (v2[EDGE_AFTER.j[f2][3]] == y && v2[EDGE_AFTER.k[f2][3]] == x) {
            tet_adj_[4 * static_cast<size_t>(ghost[g1]) + f1] = 4 * ghost[g2] + f2;
          }
        }
      }
    }
  }
  num_vertices_ = 4;
  last_ = t;
  initialized_ = true;
  if (track_vertices_) note_vertices(t);
  cavity_vertex_ = -1;
  return true;
}

// --- point location --------------------------------------------------------------------

// Visibility walk: from a finite tetrahedron, cross a face whose plane separates it
// strictly from the point, until none does (the point is in the closed tetrahedron) or the
// walk crosses a hull triangle (the point is strictly outside it: that ghost conflicts).
// The first face tested rotates from step to step, a deterministic stand-in for the
// stochastic walk; visibility walks terminate in Delaunay triangulations, and a step limit
// with an exhaustive scan guards the degenerate remainder.
template <class Geom>
int32_t Triangulation3D::locate_with(const Geom& g, int32_t v, int32_t hint) {
  int32_t t = hint;
  if (t < 0 || t >= num_slots() || !is_alive(t)) t = last_;
  if (t < 0 || t >= num_slots() || !is_alive(t)) {
    for (t = 0; t < num_slots() && !is_alive(t); ++t) {
    }
  }
  int entry = -1;  // face of t the walk came through (the point is on its inner side)
  if (tet_v_[4 * static_cast<size_t>(t) + 3] == INFINITE_VERTEX) {
    t = tet_adj_[4 * static_cast<size_t>(t) + 3] >> 2;
  }
  const int64_t limit = num_alive_ + 64;
  for (int64_t step = 0; step < limit; ++step) {
    const int32_t* tv = &tet_v_[4 * static_cast<size_t>(t)];
    if (tv[3] == INFINITE_VERTEX) return t;
    ++stats_.walk_steps;
    int cross = -1;
    if (entry < 0) {
      const unsigned start = (walk_rot_++) & 3u;
      for (unsigned r = 0; r < 4 && cross < 0; ++r) {
        const int f = static_cast<int>((start + r) & 3u);
        int32_t w[4] = {tv[0], tv[1], tv[2], tv[3]};
        w[f] = v;
        if (g.orient(w[0], w[1], w[2], w[3]) < 0) cross = f;
      }
    } else {  // the three faces other than the entry face, from a rotating start
      const unsigned start = (walk_rot_++) % 3u;
      for (unsigned r = 0; r < 3 && cross < 0; ++r) {
        const int f = OTHER[entry][(start + r) % 3u];
        int32_t w[4] = {tv[0], tv[1], tv[2], tv[3]};
        w[f] = v;
        if (g.orient(w[0], w[1], w[2], w[3]) < 0) cross = f;
      }
    }
    if (cross < 0) return t;
    const int32_t nb = tet_adj_[4 * static_cast<size_t>(t) + cross];
    t = nb >> 2;
    entry = nb & 3;
  }
  ++stats_.walk_fallbacks;
  return locate_by_scan(v);
}

int32_t Triangulation3D::locate(int32_t v, int32_t hint) {
  if (all_input_ && ps_.is_explicit(v) && static_bounds_.valid) {
    return locate_with(StaticGeom{ps_, static_bounds_}, v, hint);
  }
  if (all_input_ && ps_.is_explicit(v)) return locate_with(RawGeom{ps_}, v, hint);
  return locate_with(StoreGeom{ps_}, v, hint);
}

int32_t Triangulation3D::locate_by_scan(int32_t v) {
  for (int32_t t = 0; t < num_slots(); ++t) {
    if (!is_finite(t)) continue;
    const int32_t* tv = &tet_v_[4 * static_cast<size_t>(t)];
    bool inside = true;
    for (int f = 0; f < 4 && inside; ++f) {
      int32_t w[4] = {tv[0], tv[1], tv[2], tv[3]};
      w[f] = v;
      inside = orient(w[0], w[1], w[2], w[3]) >= 0;
    }
    if (inside) return t;
  }
  for (int32_t t = 0; t < num_slots(); ++t) {
    if (!is_alive(t) || is_finite(t)) continue;
    const int32_t* tv = &tet_v_[4 * static_cast<size_t>(t)];
    if (orient(tv[0], tv[1], tv[2], v) > 0) return t;
  }
  return last_;  // unreachable for a valid triangulation
}

// --- insertion ---------------------------------------------------------------------------

template <class Geom>
CavityStatus Triangulation3D::find_cavity_with(const Geom& g, int32_t v, int32_t hint,
                                               int32_t* duplicate_of) {
  const int32_t t0 = locate_with(g, v, hint);
  if (!conflict_with(g, t0, v)) {
    // The closed tetrahedron t0 holds the point but its open ball does not: the point is a
    // vertex of t0, the one whose replacement by the point leaves a non-flat tetrahedron.
    const int32_t* tv = &tet_v_[4 * static_cast<size_t>(t0)];
    int32_t dup = -1;
    for (int f = 0; f < 4; ++f) {
      int32_t w[4] = {tv[0], tv[1], tv[2], tv[3]};
      w[f] = v;
      if (g.orient(w[0], w[1], w[2], w[3]) != 0) dup = tv[f];
    }
    if (duplicate_of != nullptr) *duplicate_of = dup;
    return CavityStatus::Duplicate;
  }
  // Depth-first search of the open-ball conflicts from t0 (the conflict region is
  // connected). Marks: in the cavity, or tested outside it, so that each neighbour is
  // tested once.
  constexpr uint8_t in_cavity = MARK_IN_CAVITY;
  constexpr uint8_t tested_out = MARK_TESTED_OUT;
  // The stack holds 4t + e, e the face through which t was reached (its neighbour there is
  // in the cavity: no need to look), or ~t0 for the first tetrahedron (all four faces).
  stack_.clear();
  stack_.push_back(~t0);
  tet_mark_[static_cast<size_t>(t0)] = in_cavity;
  while (!stack_.empty()) {
    const int32_t top = stack_.back();
    stack_.pop_back();
    const int32_t t = top < 0 ? ~top : top >> 2;
    const int entry = top < 0 ? -1 : top & 3;
    cavity_.push_back(t);
    const int32_t* adj = &tet_adj_[4 * static_cast<size_t>(t)];
    // The neighbours' rows are usually not in cache: ask for all four at once.
    for (int f = 0; f < 4; ++f) {
      prefetch(&tet_mark_[static_cast<size_t>(adj[f] >> 2)]);
      prefetch(&tet_v_[4 * static_cast<size_t>(adj[f] >> 2)]);
    }
    const int8_t* faces = entry < 0 ? ALL_FACES : OTHER[entry];
    const int nfaces = entry < 0 ? 4 : 3;
    for (int r = 0; r < nfaces; ++r) {
      const int f = faces[r];
      const int32_t n = adj[f] >> 2;
      uint8_t& mark = tet_mark_[static_cast<size_t>(n)];
      if (mark == in_cavity) continue;
      if (mark != tested_out) {
        const int32_t* nv = &tet_v_[4 * static_cast<size_t>(n)];
        const bool in = nv[3] != INFINITE_VERTEX ? g.in_sphere(nv[0], nv[1], nv[2], nv[3], v) > 0
                                                  : conflict_with(g, n, v);
        if (in) {
          mark = in_cavity;
          stack_.push_back(adj[f]);  // 4n + (the face of n that faces t)
          continue;
        }
        mark = tested_out;
      }
      boundary_.push_back(4 * t + f);
    }
  }
  cavity_vertex_ = v;
  return CavityStatus::Ready;
}

CavityStatus Triangulation3D::find_cavity(int32_t v, int32_t hint, int32_t* duplicate_of) {
  if (cavity_vertex_ >= 0) clear_marks();  // an abandoned cavity
  cavity_vertex_ = -1;
  cavity_.clear();
  boundary_.clear();
  if (!initialized_) return CavityStatus::NotInitialized;
  if (all_input_ && !ps_.is_explicit(v)) all_input_ = false;
  if (all_input_ && static_bounds_.valid) {
    return find_cavity_with(StaticGeom{ps_, static_bounds_}, v, hint, duplicate_of);
  }
  if (all_input_) return find_cavity_with(RawGeom{ps_}, v, hint, duplicate_of);
  return find_cavity_with(StoreGeom{ps_}, v, hint, duplicate_of);
}

// The tent: boundary face (t, f) of the cavity becomes the tetrahedron t with vertex f
// replaced by the new point (same orientation, see the header). Its face f keeps t's
// neighbour; its three other faces hold the new point and are paired by pair_new_faces.
// New tetrahedra take slots freed by earlier insertions, never the cavity's own, so the
// cavity can be read while the tent is built and InsertResult's lists are disjoint.
void Triangulation3D::commit(InsertResult* out) {
  const int32_t v = cavity_vertex_;
  if (v < 0) {
    if (out != nullptr) out->status = InsertStatus::NotInitialized;
    return;
  }
  const size_t nb = boundary_.size();
  created_.resize(nb);
  created_f_.resize(nb);
  int64_t ghosts_created = 0;
  int32_t last_finite = NO_TET;
  for (size_t b = 0; b < nb; ++b) {
    const int32_t packed = boundary_[b];
    const size_t t = static_cast<size_t>(packed >> 2);
    const int f = packed & 3;
    const int32_t outside = tet_adj_[static_cast<size_t>(packed)];
    tet_mark_[static_cast<size_t>(outside >> 2)] = MARK_NONE;
    const int32_t n = new_slot();
    created_[b] = n;
    created_f_[b] = static_cast<int8_t>(f);
    int32_t* nv = &tet_v_[4 * static_cast<size_t>(n)];
    for (int i = 0; i < 4; ++i) nv[i] = tet_v_[4 * t + static_cast<size_t>(i)];
    nv[f] = v;
    if (nv[3] == INFINITE_VERTEX) {
      ++ghosts_created;
    } else {
      last_finite = n;
    }
    tet_adj_[4 * static_cast<size_t>(n) + static_cast<size_t>(f)] = outside;
    tet_adj_[static_cast<size_t>(outside)] = 4 * n + f;
  }
  pair_new_faces();
  int64_t ghosts_removed = 0;
  for (int32_t t : cavity_) {
    if (tet_v_[4 * static_cast<size_t>(t) + 3] == INFINITE_VERTEX) ++ghosts_removed;
    kill_slot(t);
  }
  num_ghosts_ += ghosts_created - ghosts_removed;
  ++num_vertices_;
  ++stats_.inserted;
  stats_.cavity_tets += cavity_.size();
  stats_.created_tets += nb;
  last_ = last_finite != NO_TET ? last_finite : created_.back();
  if (track_vertices_) {
    if (vert_tet_.size() < static_cast<size_t>(ps_.size())) vert_tet_.resize(static_cast<size_t>(ps_.size()), NO_TET);
    // Every vertex of a removed tetrahedron is on the cavity's boundary (no vertex is inside
    // an empty ball), so it is a vertex of some new tetrahedron: its entry is renewed here.
    for (size_t b = 0; b < nb; ++b) {
      const int32_t n = created_[b];
      if (tet_v_[4 * static_cast<size_t>(n) + 3] != INFINITE_VERTEX) note_vertices(n);
    }
    for (size_t b = 0; b < nb; ++b) {  // vertices on the hull only: any new tetrahedron
      const int32_t n = created_[b];
      for (int i = 0; i < 3; ++i) {
        const int32_t w = tet_v_[4 * static_cast<size_t>(n) + static_cast<size_t>(i)];
        if (w >= 0 && !is_alive(vert_tet_[static_cast<size_t>(w)])) vert_tet_[static_cast<size_t>(w)] = n;
      }
    }
  }
  if (out != nullptr) {
    out->status = InsertStatus::Inserted;
    out->duplicate_of = -1;
    out->removed.assign(cavity_.begin(), cavity_.end());
    out->created.assign(created_.begin(), created_.end());
  }
  cavity_vertex_ = -1;
}

// Pairs the faces through the new point. The cavity boundary is a triangulated sphere, so
// each of its edges (x, y) lies in exactly two boundary triangles, once as x -> y and once
// as y -> x (EDGE_AFTER): the new face of one tent tetrahedron over directed edge (x, y)
// is the new face of the other over (y, x). The boundary vertices get small local ids
// (0 for the infinite vertex) and a dense table indexed by (local x, local y) holds each
// directed edge's face; every entry read was written in the same round, so the table is
// never cleared. Cavities with more than MAX_LOCAL boundary vertices (rare: degenerate or
// early insertions) sort the directed edges instead.
void Triangulation3D::pair_new_faces() {
  constexpr int MAX_LOCAL = 64;
  const size_t nb = created_.size();
  // The boundary is a triangulated sphere: nb triangles have nb / 2 + 2 vertices, which take
  // local ids 1 .. nb / 2 + 2 when the infinite vertex (id 0) is not among them: every id must
  // stay below MAX_LOCAL.
  if (nb / 2 + 3 > static_cast<size_t>(MAX_LOCAL)) {
    pair_new_faces_by_sorting();
    return;
  }
  if (vert_local_.size() < static_cast<size_t>(ps_.size())) {
    vert_local_.resize(static_cast<size_t>(ps_.size()), 0);
  }
  if (++vert_round_ >= (1u << 24)) {  // wrap-around: forget every old local id
    std::fill(vert_local_.begin(), vert_local_.end(), 0u);
    vert_round_ = 1;
  }
  const uint32_t round = vert_round_ << 8;
  local_.resize(4 * nb);
  uint32_t count = 1;  // local id 0 is the infinite vertex; count stays <= MAX_LOCAL
  // Loops run over the three positions other than the new point's (OTHER[f]): no
  // data-dependent branch in the inner loops.
  for (size_t b = 0; b < nb; ++b) {
    const int32_t* nv = &tet_v_[4 * static_cast<size_t>(created_[b])];
    const int f = created_f_[b];
    local_[4 * b + static_cast<size_t>(f)] = -1;  // the new point: not on the boundary
    for (int r = 0; r < 3; ++r) {
      const int i = OTHER[f][r];
      const int32_t w = nv[i];
      int32_t id = 0;
      if (w != INFINITE_VERTEX) {
        uint32_t& slot = vert_local_[static_cast<size_t>(w)];
        if ((slot & ~0xFFu) != round) slot = round | count++;
        id = static_cast<int32_t>(slot & 0xFFu);
      }
      local_[4 * b + static_cast<size_t>(i)] = id;
    }
  }
  edge_table_.resize(MAX_LOCAL * MAX_LOCAL);
  for (size_t b = 0; b < nb; ++b) {
    const int f = created_f_[b];
    const int32_t* loc = &local_[4 * b];
    for (int r = 0; r < 3; ++r) {
      const int i = OTHER[f][r];
      const int32_t x = loc[EDGE_AFTER.j[i][f]], y = loc[EDGE_AFTER.k[i][f]];
      edge_table_[static_cast<size_t>(x * MAX_LOCAL + y)] = 4 * created_[b] + i;
    }
  }
  for (size_t b = 0; b < nb; ++b) {
    const int f = created_f_[b];
    const int32_t* loc = &local_[4 * b];
    int32_t* nadj = &tet_adj_[4 * static_cast<size_t>(created_[b])];
    for (int r = 0; r < 3; ++r) {
      const int i = OTHER[f][r];
      const int32_t x = loc[EDGE_AFTER.j[i][f]], y = loc[EDGE_AFTER.k[i][f]];
      nadj[i] = edge_table_[static_cast<size_t>(y * MAX_LOCAL + x)];
    }
  }
}

// Large cavity: sort the directed edges (by vertex ids) and look each reverse edge up.
void Triangulation3D::pair_new_faces_by_sorting() {
  const size_t nb = created_.size();
  edge_list_.clear();
  for (size_t b = 0; b < nb; ++b) {
    const int f = created_f_[b];
    const int32_t* nv = &tet_v_[4 * static_cast<size_t>(created_[b])];
    for (int i = 0; i < 4; ++i) {
      if (i == f) continue;
      const int32_t x = nv[EDGE_AFTER.j[i][f]], y = nv[EDGE_AFTER.k[i][f]];
      edge_list_.emplace_back(edge_key(x, y), 4 * created_[b] + i);
    }
  }
  std::sort(edge_list_.begin(), edge_list_.end());
  for (const auto& e : edge_list_) {
    const int32_t x = static_cast<int32_t>(e.first >> 32);
    const int32_t y = static_cast<int32_t>(e.first & 0xFFFFFFFFu);
    const auto it = std::lower_bound(edge_list_.begin(), edge_list_.end(),
                                     std::make_pair(edge_key(y, x), INT32_MIN));
    tet_adj_[static_cast<size_t>(e.second)] = it->second;
  }
}

InsertStatus Triangulation3D::insert(int32_t v, InsertResult* out, int32_t hint) {
  int32_t dup = -1;
  const CavityStatus s = find_cavity(v, hint, &dup);
  if (s == CavityStatus::Ready) {
    commit(out);
  } else if (out != nullptr) {
    out->status = insert_status(s);
    out->duplicate_of = dup;
    out->removed.clear();
    out->created.clear();
  }
  return insert_status(s);
}

// --- vertex-to-tetrahedron map and star queries -----------------------------------------

// Finite t only; vert_tet_ is sized to the store.
void Triangulation3D::note_vertices(int32_t t) {
  const int32_t* tv = &tet_v_[4 * static_cast<size_t>(t)];
  if (vert_tet_.size() < static_cast<size_t>(ps_.size())) vert_tet_.resize(static_cast<size_t>(ps_.size()), NO_TET);
  for (int i = 0; i < 4; ++i) vert_tet_[static_cast<size_t>(tv[i])] = t;
}

// Depth-first search of the live tetrahedra having vertex a (its star, ghosts included),
// through the faces that hold a. f(t) returns false to stop.
template <class F>
bool Triangulation3D::for_each_in_star(int32_t a, F&& f) const {
  const int32_t t0 = vertex_simplex(a);
  if (t0 == NO_TET || !is_alive(t0)) return false;
  if (star_mark_.size() < tet_gen_.size()) star_mark_.resize(tet_gen_.size(), 0);
  if (++star_round_ == 0) {
    std::fill(star_mark_.begin(), star_mark_.end(), 0u);
    star_round_ = 1;
  }
  star_stack_.clear();
  star_stack_.push_back(t0);
  star_mark_[static_cast<size_t>(t0)] = star_round_;
  while (!star_stack_.empty()) {
    const int32_t t = star_stack_.back();
    star_stack_.pop_back();
    if (!f(t)) return true;
    const int32_t* tv = &tet_v_[4 * static_cast<size_t>(t)];
    for (int i = 0; i < 4; ++i) {
      if (tv[i] == a) continue;  // the face opposite a does not hold it
      const int32_t n = tet_adj_[4 * static_cast<size_t>(t) + static_cast<size_t>(i)] >> 2;
      if (star_mark_[static_cast<size_t>(n)] == star_round_) continue;
      star_mark_[static_cast<size_t>(n)] = star_round_;
      star_stack_.push_back(n);
    }
  }
  return true;
}

int32_t Triangulation3D::find_face(int32_t a, int32_t b, int32_t c) const {
  int32_t found = -1;
  for_each_in_star(a, [&](int32_t t) {
    const int32_t* tv = &tet_v_[4 * static_cast<size_t>(t)];
    int hits = 0, other = -1;
    for (int i = 0; i < 4; ++i) {
      if (tv[i] == a || tv[i] == b || tv[i] == c) ++hits;
      else other = i;
    }
    if (hits == 3) {
      found = 4 * t + other;
      return false;
    }
    return true;
  });
  return found;
}

int32_t Triangulation3D::find_edge(int32_t a, int32_t b) const {
  int32_t found = NO_TET;
  for_each_in_star(a, [&](int32_t t) {
    const int32_t* tv = &tet_v_[4 * static_cast<size_t>(t)];
    if (tv[0] == b || tv[1] == b || tv[2] == b || tv[3] == b) {
      found = t;
      return false;
    }
    return true;
  });
  return found;
}

// --- output ------------------------------------------------------------------------------

void Triangulation3D::finite_tets(int64_t* out) const {
  const size_t slots = tet_v_.size() / 4;
  size_t row = 0;
  for (size_t t = 0; t < slots; ++t) {
    const int32_t* tv = &tet_v_[4 * t];
    if (tv[0] == DEAD || tv[3] == INFINITE_VERTEX) continue;
    for (int i = 0; i < 4; ++i) out[4 * row + i] = tv[i];
    ++row;
  }
}

void Triangulation3D::release_topology() {
  std::vector<int32_t>().swap(tet_adj_);
  std::vector<uint32_t>().swap(tet_gen_);
  std::vector<uint8_t>().swap(tet_mark_);
  std::vector<int32_t>().swap(local_);
  std::vector<int32_t>().swap(edge_table_);
  std::vector<std::pair<uint64_t, int32_t>>().swap(edge_list_);
  std::vector<uint32_t>().swap(vert_local_);
  initialized_ = false;
}

// --- self-check ----------------------------------------------------------------------------

bool Triangulation3D::is_valid(int level, std::string* why) const {
  auto fail = [&](const std::string& msg) {
    if (why != nullptr) *why = msg;
    return false;
  };
  if (!initialized_) return fail("not initialized");
  const int32_t slots = num_slots();
  int64_t alive = 0, ghosts = 0;
  for (int32_t t = 0; t < slots; ++t) {
    if (!is_alive(t)) continue;
    ++alive;
    const int32_t* tv = &tet_v_[4 * static_cast<size_t>(t)];
    int infinite = 0;
    for (int i = 0; i < 4; ++i) {
      if (tv[i] == INFINITE_VERTEX) ++infinite;
      else if (tv[i] < 0 || tv[i] >= static_cast<int32_t>(ps_.size())) {
        std::ostringstream s;
        s << "tet " << t << " has vertex id " << tv[i] << " outside the point store";
        return fail(s.str());
      }
      for (int j = 0; j < i; ++j) {
        if (tv[i] == tv[j]) {
          std::ostringstream s;
          s << "tet " << t << " repeats vertex " << tv[i];
          return fail(s.str());
        }
      }
    }
    if (infinite > 1 || (infinite == 1 && tv[3] != INFINITE_VERTEX)) {
      std::ostringstream s;
      s << "tet " << t << " is a malformed ghost (the infinite vertex must be vertex 3 only)";
      return fail(s.str());
    }
    if (infinite == 1) ++ghosts;
    for (int f = 0; f < 4; ++f) {
      const int32_t packed = tet_adj_[4 * static_cast<size_t>(t) + f];
      const int32_t n = packed >> 2, g = packed & 3;
      if (packed < 0 || n >= slots || !is_alive(n) ||
          tet_adj_[static_cast<size_t>(packed)] != 4 * t + f) {
        std::ostringstream s;
        s << "tet " << t << " face " << f << ": adjacency is not symmetric or hits a dead slot";
        return fail(s.str());
      }
      // Same three vertices, and the two apexes differ.
      const int32_t* nv = &tet_v_[4 * static_cast<size_t>(n)];
      for (int i = 0; i < 4; ++i) {
        if (i == f) continue;
        bool found = false;
        for (int j = 0; j < 4; ++j) found = found || (j != g && nv[j] == tv[i]);
        if (!found) {
          std::ostringstream s;
          s << "tet " << t << " face " << f << " and tet " << n << " face " << g
            << " do not share the same three vertices";
          return fail(s.str());
        }
      }
      if (nv[g] == tv[f]) {
        std::ostringstream s;
        s << "tets " << t << " and " << n << " are the same tetrahedron twice";
        return fail(s.str());
      }
    }
    if (infinite == 0) {
      if (orient(tv[0], tv[1], tv[2], tv[3]) != 1) {
        std::ostringstream s;
        s << "tet " << t << " (" << tv[0] << ", " << tv[1] << ", " << tv[2] << ", " << tv[3]
          << ") is not positively oriented";
        return fail(s.str());
      }
    } else {
      // The hull triangle faces outwards: the apex of the finite tet behind it is on its
      // negative side.
      const int32_t packed = tet_adj_[4 * static_cast<size_t>(t) + 3];
      const int32_t n = packed >> 2;
      const int32_t apex = tet_v_[4 * static_cast<size_t>(n) + (packed & 3)];
      if (apex == INFINITE_VERTEX || orient(tv[0], tv[1], tv[2], apex) != -1) {
        std::ostringstream s;
        s << "ghost " << t << ": hull triangle (" << tv[0] << ", " << tv[1] << ", " << tv[2]
          << ") does not face outwards";
        return fail(s.str());
      }
    }
  }
  if (alive != num_alive_ || ghosts != num_ghosts_) return fail("slot counters are wrong");
  if (level < 1) return true;
  for (int32_t t = 0; t < slots; ++t) {
    if (!is_alive(t)) continue;
    const int32_t* tv = &tet_v_[4 * static_cast<size_t>(t)];
    for (int f = 0; f < 4; ++f) {
      const int32_t packed = tet_adj_[4 * static_cast<size_t>(t) + f];
      const int32_t n = packed >> 2;
      if (n < t && is_finite(n) == is_finite(t)) continue;  // each pair once
      const int32_t apex = tet_v_[4 * static_cast<size_t>(n) + (packed & 3)];
      if (apex == INFINITE_VERTEX) continue;  // t finite, n its ghost: nothing to check
      if (conflict(t, apex)) {
        std::ostringstream s;
        s << "not Delaunay: vertex " << apex << " of tet " << n << " is inside the open "
          << (tv[3] == INFINITE_VERTEX ? "half-space of hull triangle of ghost " : "ball of tet ")
          << t;
        return fail(s.str());
      }
    }
  }
  return true;
}

}  // namespace incremesh
