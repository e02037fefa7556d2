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

// NEW_FACE[f][r]: for a new tetrahedron whose vertex f is the new point, its r-th new face i
// (the r-th index other than f) and the positions j, k of the directed edge (v_j, v_k) that
// face i is paired through (EDGE_AFTER[i][f]).
struct NewFace {
  int8_t i, j, k;
};
struct NewFaceTable {
  NewFace t[4][3];
  const NewFace* operator[](int f) const { return t[f]; }
  NewFaceTable() {
    for (int f = 0; f < 4; ++f) {
      int r = 0;
      for (int i = 0; i < 4; ++i) {
        if (i == f) continue;
        t[f][r++] = NewFace{static_cast<int8_t>(i), EDGE_AFTER.j[i][f], EDGE_AFTER.k[i][f]};
      }
    }
  }
};
const NewFaceTable NEW_FACE;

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

}  // namespace

Triangulation3D::Triangulation3D(const PointStore& points) : ps_(points) {}

void Triangulation3D::set_static_filter_extent(double max_coordinate_difference, double lattice_quantum) {
  static_bounds_ = static_bounds_for_extent(max_coordinate_difference, lattice_quantum);
}

void Triangulation3D::set_box_filter(const double* xyz, int64_t n) {
  for (int k = 0; k < 3; ++k) {
    box_lo_[k] = box_hi_[k] = xyz[k];
    for (int64_t i = 1; i < n; ++i) {
      box_lo_[k] = std::min(box_lo_[k], xyz[3 * i + k]);
      box_hi_[k] = std::max(box_hi_[k], xyz[3 * i + k]);
    }
  }
  box_bounds_ = static_bounds_for_extent(coordinate_extent(xyz, n));
  in_box_.assign(static_cast<size_t>(ps_.size()), 0);  // the vertices already in (and the rest noted as they come)
  for (int32_t v = 0; v < ps_.size(); ++v) note_in_box(v);
}

void Triangulation3D::note_in_box(int32_t v) {
  if (!box_bounds_.valid) return;
  const size_t i = static_cast<size_t>(v);
  if (in_box_.size() <= i) in_box_.resize(std::max(i + 1, 2 * in_box_.size()), 0);
  bool in = ps_.is_explicit(v);
  const double* x = ps_.coords(v);
  for (int k = 0; k < 3 && in; ++k) in = box_lo_[k] <= x[k] && x[k] <= box_hi_[k];  // (false for NaN)
  in_box_[i] = in ? 1 : 0;
}

void Triangulation3D::reserve_vertices(int64_t n) {
  // About 6.7 tetrahedra per vertex for random points; reserve does not touch the pages,
  // so an over-estimate costs address space, not memory.
  const size_t slots = static_cast<size_t>(n) * 7 + 64;
  tets_.reserve(slots);
  if (track_generations_) tet_gen_.reserve(slots);
  tet_mark_.reserve(slots);
}

// --- geometry: every sign comes from the predicate layer -----------------------------
//
// Views of the same predicates: RawGeom while every vertex is an input point (the inlined
// raw-coordinate filters, no kind lookups), StoreGeom otherwise (the id-based predicates,
// which evaluate implicit points exactly from their definitions); StaticGeom and BoxGeom add
// the static filters to them where their bounds hold (set_static_filter_extent,
// set_box_filter). The search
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

// RawGeom with the static filters (set_static_filter_extent): identical signs. Built after
// init (the store holds points) for one search, during which the store does not grow: the
// coordinates' base address is read once, not after every mark store of the search loop.
struct StaticGeom {
  const PointStore& ps;
  const StaticBounds& sb;
  const double* xyz = ps.coords(0);
  const double* at(int32_t i) const { return xyz + 3 * static_cast<ptrdiff_t>(i); }
  int orient(int32_t a, int32_t b, int32_t c, int32_t d) const {
    return orient3d_static_hot(sb, at(a), at(b), at(c), at(d));
  }
  int in_sphere(int32_t a, int32_t b, int32_t c, int32_t d, int32_t e) const {
    return insphere_pos_static_simd(sb, at(a), at(b), at(c), at(d), at(e));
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

// StoreGeom with the static filters (set_box_filter) for the calls whose points are all
// explicit and in the box: identical signs.
struct BoxGeom {
  const PointStore& ps;
  const StaticBounds& sb;
  const uint8_t* in_box;
  const double* xyz = ps.coords(0);
  const double* at(int32_t i) const { return xyz + 3 * static_cast<ptrdiff_t>(i); }
  int orient(int32_t a, int32_t b, int32_t c, int32_t d) const {
    if (in_box[a] & in_box[b] & in_box[c] & in_box[d]) return orient3d_static_hot(sb, at(a), at(b), at(c), at(d));
    return orient3d(ps, a, b, c, d);
  }
  int in_sphere(int32_t a, int32_t b, int32_t c, int32_t d, int32_t e) const {
    if (in_box[a] & in_box[b] & in_box[c] & in_box[d] & in_box[e])
      return insphere_pos_static_simd(sb, at(a), at(b), at(c), at(d), at(e));
    return insphere_pos(ps, a, b, c, d, e);
  }
  int in_circle_coplanar(int32_t a, int32_t b, int32_t c, int32_t p) const {
    return encroaches_triangle(ps, a, b, c, p);
  }
};

}  // namespace

template <class Geom>
bool Triangulation3D::conflict_with(const Geom& g, int32_t t, int32_t v) const {
  const int32_t* tv = tet(t).v;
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

// Dead slots wait on a stack (last killed, first reused): a slot of the cavity just destroyed,
// whose record is still in cache, is the next to be filled, and taking one reads no record.
int32_t Triangulation3D::new_slot() {
  ++num_alive_;
  if (!free_slots_.empty()) {
    const int32_t t = free_slots_.back();
    free_slots_.pop_back();
    return t;
  }
  const int32_t t = num_slots();
  tets_.push_back(Tet{{DEAD, DEAD, DEAD, DEAD}, {-1, -1, -1, -1}});
  if (track_generations_) tet_gen_.push_back(0);
  tet_mark_.push_back(0);
  return t;
}

// new_slot() count times, into out[0..count): the same slots in the same order (the top of the
// dead stack first, then fresh slots at the end), taken in bulk.
void Triangulation3D::new_slots(int32_t* out, size_t count) {
  const size_t reused = std::min(count, free_slots_.size());
  const int32_t* top = free_slots_.data() + free_slots_.size();
  for (size_t i = 0; i < reused; ++i) out[i] = top[-1 - static_cast<std::ptrdiff_t>(i)];
  free_slots_.resize(free_slots_.size() - reused);
  num_alive_ += static_cast<int64_t>(reused);
  const size_t fresh = count - reused;
  if (fresh == 0) return;
  // The dead stack is empty now: the rest are fresh slots at the end, in order.
  const size_t first = tets_.size();
  tets_.resize(first + fresh, Tet{{DEAD, DEAD, DEAD, DEAD}, {-1, -1, -1, -1}});
  if (track_generations_) tet_gen_.resize(first + fresh, 0);
  tet_mark_.resize(first + fresh, 0);
  num_alive_ += static_cast<int64_t>(fresh);
  for (size_t i = 0; i < fresh; ++i) out[reused + i] = static_cast<int32_t>(first + i);
}

// Kills the cavity's slots (in cavity order, so the last one is reused first) and returns how
// many of them were ghosts.
int64_t Triangulation3D::kill_cavity() {
  free_slots_.append(cavity_.data(), cavity_.size());
  num_alive_ -= static_cast<int64_t>(cavity_.size());
  Tet* const tets = tets_.data();  // locals: the byte-sized mark stores may alias any member
  uint8_t* const marks = tet_mark_.data();
  uint32_t* const gens = track_generations_ ? tet_gen_.data() : nullptr;
  int64_t ghosts = 0;
  for (const int32_t t : cavity_) {
    ghosts += tets[t].v[3] == INFINITE_VERTEX ? 1 : 0;
    tets[t].v[0] = DEAD;
    if (gens != nullptr) ++gens[t];
    marks[t] = MARK_NONE;
  }
  return ghosts;
}

// Marks are set by find_cavity only on the cavity and on the tetrahedra tested outside it
// (the neighbours across the boundary faces); commit clears them as it kills the cavity and
// relinks the neighbours, and an abandoned search is cleared by the next one. So the array
// is all zero outside a pending insertion, and one byte per slot suffices.
void Triangulation3D::clear_marks() {
  for (int32_t t : cavity_) tet_mark_[static_cast<size_t>(t)] = MARK_NONE;
  for (int32_t packed : boundary_) {
    tet_mark_[static_cast<size_t>(adj_of(packed) >> 2)] = MARK_NONE;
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
  tets_.clear();
  tet_gen_.clear();
  tet_mark_.clear();
  free_slots_.clear();
  num_alive_ = num_ghosts_ = 0;
  const int32_t t = new_slot();
  const int32_t v[4] = {a, b, c, d};
  for (int i = 0; i < 4; ++i) tet(t).v[i] = v[i];
  // One ghost per face f of t: the face with its orientation reversed, so that the
  // infinite vertex is on the side away from v[f].
  int32_t ghost[4];
  for (int f = 0; f < 4; ++f) {
    const int32_t g = ghost[f] = new_slot();
    int32_t* gv = tet(g).v;
    gv[0] = v[FACE_VERTEX[f][0]];
    gv[1] = v[FACE_VERTEX[f][2]];
    gv[2] = v[FACE_VERTEX[f][1]];
    gv[3] = INFINITE_VERTEX;
    tet(t).adj[f] = 4 * g + 3;
    tet(g).adj[3] = 4 * t + f;
  }
  num_ghosts_ = 4;
  // Ghost to ghost: faces 0..2 of a ghost hold the infinite vertex and a hull edge; two
  // ghosts are neighbours across the face made of the same three vertices.
  for (int g1 = 0; g1 < 4; ++g1) {
    for (int f1 = 0; f1 < 3; ++f1) {
      const int32_t* v1 = tet(ghost[g1]).v;
      const int32_t x = v1[EDGE_AFTER.j[f1][3]], y = v1[EDGE_AFTER.k[f1][3]];
      for (int g2 = 0; g2 < 4; ++g2) {
        if (g2 == g1) continue;
        for (int f2 = 0; f2 < 3; ++f2) {
          const int32_t* v2 = tet(ghost[g2]).v;
          if (v2[EDGE_AFTER.j[f2][3]] == y && v2[EDGE_AFTER.k[f2][3]] == x) {
            tet(ghost[g1]).adj[f1] = 4 * ghost[g2] + f2;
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
  if (tet(t).v[3] == INFINITE_VERTEX) t = tet(t).adj[3] >> 2;
  const int64_t limit = num_alive_ + 64;
  for (int64_t step = 0; step < limit; ++step) {
    const int32_t* tv = tet(t).v;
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
    const int32_t nb = tet(t).adj[cross];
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
  if (box_bounds_.valid) {
    note_in_box(v);
    return locate_with(BoxGeom{ps_, box_bounds_, in_box_.data()}, v, hint);
  }
  if (all_input_ && ps_.is_explicit(v)) return locate_with(RawGeom{ps_}, v, hint);
  return locate_with(StoreGeom{ps_}, v, hint);
}

int32_t Triangulation3D::locate_by_scan(int32_t v) {
  for (int32_t t = 0; t < num_slots(); ++t) {
    if (!is_finite(t)) continue;
    const int32_t* tv = tet(t).v;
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
    const int32_t* tv = tet(t).v;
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
    const int32_t* tv = tet(t0).v;
    int32_t dup = -1;
    for (int f = 0; f < 4; ++f) {
      int32_t w[4] = {tv[0], tv[1], tv[2], tv[3]};
      w[f] = v;
      if (g.orient(w[0], w[1], w[2], w[3]) != 0) dup = tv[f];
    }
    if (duplicate_of != nullptr) *duplicate_of = dup;
    return CavityStatus::Duplicate;
  }
  // Breadth-first search of the open-ball conflicts from t0 (the conflict region is
  // connected). Marks: in the cavity, or tested outside it, so that each neighbour is tested
  // once. The queue (stack_) holds 4t + e for every cavity tetrahedron but t0, e the face
  // through which t was reached (its neighbour there is in the cavity: no need to look).
  // The search is bound by memory latency (the neighbours' records and points are rarely in
  // cache), so a tetrahedron's neighbours are prefetched when it joins the cavity, a whole
  // queue's length before they are read.
  constexpr uint8_t in_cavity = MARK_IN_CAVITY;
  constexpr uint8_t tested_out = MARK_TESTED_OUT;
  // The slot arrays do not move during the search; their addresses are held in locals so that
  // the byte-sized mark stores (which may alias anything) do not force them to be reloaded.
  const Tet* const tets = tets_.data();
  uint8_t* const marks = tet_mark_.data();
  auto prefetch_neighbours = [tets, marks](int32_t t) {
    const int32_t* adj = tets[t].adj;
    for (int f = 0; f < 4; ++f) {
      prefetch(&marks[adj[f] >> 2]);
      prefetch(&tets[adj[f] >> 2]);
    }
  };
  // The queue and the boundary are written through raw pointers into buffers that only grow
  // (room for the at most 4 entries of one tetrahedron is made before it is looked at), and are
  // copied into cavity_ and boundary_ at the end: the search loop has no call in it.
  size_t nq = 0, nbd = 0;
  int32_t* queue = stack_.data();
  int32_t* bnd = boundary_scratch_.data();
  size_t queue_room = stack_.size(), bnd_room = boundary_scratch_.size();
  marks[t0] = in_cavity;
  prefetch_neighbours(t0);
  // Looks at the neighbour across face f of cavity tetrahedron t (adj = t's neighbours).
  auto visit = [&](int32_t t, const int32_t* adj, int f) {
    const int32_t n = adj[f] >> 2;
    uint8_t& mark = marks[n];
    if (mark == in_cavity) return;
    if (mark != tested_out) {
      const int32_t* nv = tets[n].v;
      const bool in = nv[3] != INFINITE_VERTEX ? g.in_sphere(nv[0], nv[1], nv[2], nv[3], v) > 0
                                                : conflict_with(g, n, v);
      if (in) {
        mark = in_cavity;
        queue[nq++] = adj[f];  // 4n + (the face of n that faces t)
        prefetch_neighbours(n);
        return;
      }
      mark = tested_out;
    }
    bnd[nbd++] = 4 * t + f;
  };
  // Room for the at most 4 entries one tetrahedron adds to the queue and to the boundary.
  auto make_room = [&]() {
    if (nq + 4 > queue_room) {
      stack_.resize(2 * nq + 64);
      queue = stack_.data();
      queue_room = stack_.size();
    }
    if (nbd + 4 > bnd_room) {
      boundary_scratch_.resize(2 * nbd + 64);
      bnd = boundary_scratch_.data();
      bnd_room = boundary_scratch_.size();
    }
  };
  make_room();
  {
    const int32_t* adj = tets[t0].adj;
    for (int f = 0; f < 4; ++f) visit(t0, adj, f);
  }
  // Then the queue's tetrahedra, each through its three faces other than the one it was
  // reached by.
  for (size_t q = 0; q < nq; ++q) {
    make_room();
    const int32_t packed = queue[q];
    const int32_t t = packed >> 2;
    const int8_t* faces = OTHER[packed & 3];
    const int32_t* adj = tets[t].adj;
    visit(t, adj, faces[0]);
    visit(t, adj, faces[1]);
    visit(t, adj, faces[2]);
  }
  // The cavity in search order: t0, then the queue's tetrahedra.
  cavity_.resize(nq + 1);
  cavity_[0] = t0;
  for (size_t k = 0; k < nq; ++k) cavity_[k + 1] = stack_[k] >> 2;
  boundary_.assign(boundary_scratch_.data(), boundary_scratch_.data() + nbd);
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
  if (box_bounds_.valid) {
    note_in_box(v);
    return find_cavity_with(BoxGeom{ps_, box_bounds_, in_box_.data()}, v, hint, duplicate_of);
  }
  if (all_input_) return find_cavity_with(RawGeom{ps_}, v, hint, duplicate_of);
  return find_cavity_with(StoreGeom{ps_}, v, hint, duplicate_of);
}

// The tent: boundary face (t, f) of the cavity becomes the tetrahedron t with vertex f
// replaced by the new point (same orientation, see the header). Its face f keeps t's
// neighbour; its three other faces hold the new point and are paired among the new tetrahedra.
// New tetrahedra take slots freed by earlier insertions, never the cavity's own, so the
// cavity can be read while the tent is built and InsertResult's lists are disjoint.
//
// Pairing the new faces. The cavity boundary is a triangulated sphere (open balls, see the
// header), so each of its edges lies in exactly two boundary triangles, once in each direction.
// With the boundary triangle of face f listed as (x0, x1, x2) = the vertices at positions
// FACE_VERTEX[f] = (p0, p1, p2), the new face opposite p0 is (p, x1, x2) and its neighbour is the
// new tetrahedron over the other triangle of the edge (x1, x2), which holds it as x2 -> x1 (and
// likewise for p1 with (x2, x0) and p2 with (x0, x1); the table EDGE_AFTER gives the same
// directed edges). In the common case (dense): the boundary's vertices get local numbers
// 0..V-1 in order of appearance, in a pass over the new tetrahedra after the one that builds
// the tent (a per-vertex stamp, so nothing is cleared between insertions), and the new face
// opposite p0 is written at row x2, column x1 of a 64 x 64 matrix over local numbers; a second
// pass reads its partner at row x1, column x2. A triangulated sphere with F triangles has
// exactly V = F / 2 + 2 vertices, so whether V fits is known before the first number is given.
// When it does not (large cavities, mostly near the hull), or if the count of numbers given does
// not match (a boundary that were not a sphere), the faces are paired through the hash table
// instead (pair_new_faces_hashed; the numbers are masked so that no write leaves the matrix
// meanwhile).
namespace {
constexpr uint32_t DENSE_MAX_VERTICES = 64;  // the matrix side; local numbers are 6 bits
constexpr uint32_t DENSE_SHIFT = 6;
}  // namespace

void Triangulation3D::build_tent(int32_t v, int64_t* ghosts_created, int32_t* last_finite) {
  const size_t nb = boundary_.size();
  // Locals: the byte-sized mark stores may alias anything (members would be reloaded after each).
  Tet* const tets = tets_.data();
  uint8_t* const marks = tet_mark_.data();
  const int32_t* const bnd = boundary_.data();
  const int32_t* const cr = created_.data();
  int8_t* const cf = created_f_.data();
  int64_t ghosts = 0;
  int32_t finite = NO_TET;
  for (size_t b = 0; b < nb; ++b) {
    const int32_t packed = bnd[b];
    const int32_t t = packed >> 2;
    const int f = packed & 3;
    const int32_t n = cr[b];
    Tet& nt = tets[n];
    const Tet& ct = tets[t];
    const int32_t outside = ct.adj[f];
    marks[outside >> 2] = MARK_NONE;
    cf[b] = static_cast<int8_t>(f);
    for (int i = 0; i < 4; ++i) nt.v[i] = ct.v[i];
    nt.v[f] = v;
    if (nt.v[3] == INFINITE_VERTEX) {
      ++ghosts;
    } else {
      finite = n;
    }
    nt.adj[f] = outside;
    tets[outside >> 2].adj[outside & 3] = 4 * n + f;
  }
  *ghosts_created = ghosts;
  *last_finite = finite;
}

// The dense pairing's first pass (see above): numbers the boundary vertices, writes each new
// face at its directed edge's cell and notes the cells its partners will be read from. Returns
// how many local numbers were given.
uint32_t Triangulation3D::number_new_faces() {
  const size_t nb = created_.size();
  const Tet* const tets = tets_.data();
  const int32_t* const cr = created_.data();
  const int8_t* const cf = created_f_.data();
  uint32_t* const vl = vertex_local_.data();
  DenseKey* const keys = dense_keys_.data();
  int32_t* const m = edge_matrix_.data();
  const uint32_t stamp = local_round_ << 8;
  uint32_t count = 0;
  auto number = [&](int32_t w) -> uint32_t {  // w's local number (a new one if w is new)
    uint32_t& e = vl[static_cast<size_t>(static_cast<int64_t>(w) + 1)];
    const uint32_t old = e;
    const bool fresh = (old & ~uint32_t{0xFF}) != stamp;
    const uint32_t id = (fresh ? count : old) & (DENSE_MAX_VERTICES - 1);
    count += fresh ? 1u : 0u;
    e = stamp | id;
    return id;
  };
  for (size_t b = 0; b < nb; ++b) {
    const int32_t n = cr[b];
    const int32_t* nv = tets[n].v;
    const int8_t* fv = FACE_VERTEX[cf[b]];
    const int p0 = fv[0], p1 = fv[1], p2 = fv[2];
    const uint32_t l0 = number(nv[p0]), l1 = number(nv[p1]), l2 = number(nv[p2]);
    m[(l2 << DENSE_SHIFT) | l1] = 4 * n + p0;
    m[(l0 << DENSE_SHIFT) | l2] = 4 * n + p1;
    m[(l1 << DENSE_SHIFT) | l0] = 4 * n + p2;
    DenseKey& k = keys[b];
    k.cell[0] = static_cast<uint16_t>((l1 << DENSE_SHIFT) | l2);
    k.cell[1] = static_cast<uint16_t>((l2 << DENSE_SHIFT) | l0);
    k.cell[2] = static_cast<uint16_t>((l0 << DENSE_SHIFT) | l1);
  }
  return count;
}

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
  // The slots first (taking one may grow the arrays), then the records.
  new_slots(created_.data(), nb);
  build_tent(v, &ghosts_created, &last_finite);
  const size_t side = nb / 2 + 2;
  bool paired = false;
  if ((nb & 1) == 0 && side <= DENSE_MAX_VERTICES) {
    // Vertex w (INFINITE_VERTEX included) has its stamp at w + 1: (round << 8) | local number.
    const size_t need = static_cast<size_t>(ps_.size()) + 1;
    if (vertex_local_.size() < need) vertex_local_.resize(need, 0);
    if (++local_round_ == (uint32_t{1} << 24)) {  // wrap-around: forget every old stamp
      std::fill(vertex_local_.begin(), vertex_local_.end(), 0u);
      local_round_ = 1;
    }
    if (dense_keys_.size() < nb) dense_keys_.resize(2 * nb);
    if (edge_matrix_.empty()) edge_matrix_.resize(DENSE_MAX_VERTICES * DENSE_MAX_VERTICES);
    if (number_new_faces() == side) {
      Tet* const tets = tets_.data();
      const int32_t* const cr = created_.data();
      const int8_t* const cf = created_f_.data();
      const DenseKey* const keys = dense_keys_.data();
      const int32_t* const m = edge_matrix_.data();
      for (size_t b = 0; b < nb; ++b) {
        const DenseKey& k = keys[b];
        const int8_t* fv = FACE_VERTEX[cf[b]];
        int32_t* adj = tets[cr[b]].adj;
        adj[fv[0]] = m[k.cell[0]];
        adj[fv[1]] = m[k.cell[1]];
        adj[fv[2]] = m[k.cell[2]];
      }
      paired = true;
    }
  }
  if (!paired) pair_new_faces_hashed();
  const int64_t ghosts_removed = kill_cavity();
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
      if (tet(n).v[3] != INFINITE_VERTEX) note_vertices(n);
    }
    for (size_t b = 0; b < nb; ++b) {  // vertices on the hull only: any new tetrahedron
      const int32_t n = created_[b];
      for (int i = 0; i < 3; ++i) {
        const int32_t w = tet(n).v[i];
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

// Pairs the new faces (see commit) when the dense matrix does not apply: the new face of one
// tent tetrahedron over the directed edge (x, y) (EDGE_AFTER) is the new face of the other over
// (y, x). A small open-addressing table
// keyed by the directed edge (vertex ids) holds each new face; a second pass looks each reverse
// edge up. The table stays in the first-level cache and is never cleared (entries carry the
// round that wrote them); it is sized for a load of at most 3/16, so probe sequences are short
// and their branches predictable, and nothing per vertex is touched (no global array).
void Triangulation3D::pair_new_faces_hashed() {
  const size_t nb = created_.size();
  size_t size = 512;
  while (size < 16 * nb) size *= 2;
  if (edge_slots_.size() < size) {
    edge_slots_.assign(size, EdgeSlot{});
    edge_round_ = 0;
  }
  if (++edge_round_ == 0) {  // wrap-around: forget every old entry
    std::fill(edge_slots_.begin(), edge_slots_.end(), EdgeSlot{});
    edge_round_ = 1;
  }
  const uint32_t round = edge_round_;
  const uint64_t mask = size - 1;
  int shift = 64;
  for (size_t z = size; z > 1; z >>= 1) --shift;
  EdgeSlot* table = edge_slots_.data();
  auto key_of = [](int32_t x, int32_t y) {
    return (static_cast<uint64_t>(static_cast<uint32_t>(x)) << 32) | static_cast<uint32_t>(y);
  };
  auto home = [&](uint64_t key) { return (key * 0x9E3779B97F4A7C15ULL) >> shift; };
  for (size_t b = 0; b < nb; ++b) {
    const int32_t n = created_[b];
    const int f = created_f_[b];
    const int32_t* v = tet(n).v;
    for (int r = 0; r < 3; ++r) {
      const NewFace& nf = NEW_FACE[f][r];
      const uint64_t key = key_of(v[nf.j], v[nf.k]);
      uint64_t h = home(key);
      while (table[h].round == round) h = (h + 1) & mask;
      table[h] = EdgeSlot{key, 4 * n + nf.i, round};
    }
  }
  for (size_t b = 0; b < nb; ++b) {
    const int32_t n = created_[b];
    const int f = created_f_[b];
    Tet& nt = tet(n);
    for (int r = 0; r < 3; ++r) {
      const NewFace& nf = NEW_FACE[f][r];
      const uint64_t key = key_of(nt.v[nf.k], nt.v[nf.j]);  // the reverse edge
      uint64_t h = home(key);
      while (table[h].key != key || table[h].round != round) h = (h + 1) & mask;
      nt.adj[nf.i] = table[h].face;
    }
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
  const int32_t* tv = tet(t).v;
  if (vert_tet_.size() < static_cast<size_t>(ps_.size())) vert_tet_.resize(static_cast<size_t>(ps_.size()), NO_TET);
  for (int i = 0; i < 4; ++i) vert_tet_[static_cast<size_t>(tv[i])] = t;
}

// Depth-first search of the live tetrahedra having vertex a (its star, ghosts included),
// through the faces that hold a. f(t) returns false to stop. The visited slots carry MARK_STAR
// in tet_mark_ (beside any cavity mark) until the search ends, or, with `scratch`, a mark in
// the scratch's own array (the triangulation is then only read).
template <class F>
bool Triangulation3D::for_each_in_star(int32_t a, F&& f, StarScratch* scratch) const {
  const int32_t t0 = vertex_simplex(a);
  if (t0 == NO_TET || !is_alive(t0)) return false;
  // The triangulation's own scratch (the MARK_STAR bit of the slot marks), or the caller's.
  std::vector<int32_t>& stack = scratch ? scratch->stack : star_stack_;
  std::vector<int32_t>& seen = scratch ? scratch->seen : star_seen_;
  if (scratch && scratch->mark.size() < static_cast<size_t>(num_slots())) scratch->mark.resize(static_cast<size_t>(num_slots()), 0);
  uint8_t* const marks = scratch ? scratch->mark.data() : tet_mark_.data();
  const uint8_t bit = scratch ? 1 : MARK_STAR;
  stack.clear();
  seen.clear();
  auto visit = [&](int32_t t) {
    marks[t] |= bit;
    seen.push_back(t);
    stack.push_back(t);
  };
  visit(t0);
  while (!stack.empty()) {
    const int32_t t = stack.back();
    stack.pop_back();
    if (!f(t)) break;
    const int32_t* tv = tet(t).v;
    for (int i = 0; i < 4; ++i) {
      if (tv[i] == a) continue;  // the face opposite a does not hold it
      const int32_t n = tet(t).adj[i] >> 2;
      if ((marks[n] & bit) == 0) visit(n);
    }
  }
  for (int32_t t : seen) marks[t] &= static_cast<uint8_t>(~bit);
  return true;
}

int32_t Triangulation3D::find_face(int32_t a, int32_t b, int32_t c, StarScratch* scratch) const {
  // A tetrahedron on the edge ab first (a search of a's star), then the ring of tetrahedra
  // around ab: the face abc, if it exists, is in that ring. The ring is a few tetrahedra; the
  // star search ends at its first one instead of at the face.
  const int32_t t0 = find_edge(a, b, scratch);
  if (t0 == NO_TET) return -1;
  int32_t found = -1;
  around_edge(t0, a, b, [&](int32_t t) {
    const int32_t* tv = tet(t).v;
    for (int i = 0; i < 4; ++i)
      if (tv[i] == c) {
        // The face abc is opposite the vertex that is none of a, b, c.
        for (int j = 0; j < 4; ++j)
          if (tv[j] != a && tv[j] != b && tv[j] != c) found = 4 * t + j;
        return false;
      }
    return true;
  });
  return found;
}

int32_t Triangulation3D::find_edge(int32_t a, int32_t b, StarScratch* scratch) const {
  int32_t found = NO_TET;
  for_each_in_star(a, [&](int32_t t) {
    const int32_t* tv = tet(t).v;
    if (tv[0] == b || tv[1] == b || tv[2] == b || tv[3] == b) {
      found = t;
      return false;
    }
    return true;
  }, scratch);
  return found;
}

// --- output ------------------------------------------------------------------------------

void Triangulation3D::finite_tets(int64_t* out) const {
  const size_t slots = tets_.size();
  size_t row = 0;
  for (size_t t = 0; t < slots; ++t) {
    const int32_t* tv = tets_[t].v;
    if (tv[0] == DEAD || tv[3] == INFINITE_VERTEX) continue;
    for (int i = 0; i < 4; ++i) out[4 * row + i] = tv[i];
    ++row;
  }
}

void Triangulation3D::release_topology() {
  decltype(tet_gen_)().swap(tet_gen_);
  decltype(tet_mark_)().swap(tet_mark_);
  decltype(free_slots_)().swap(free_slots_);
  std::vector<int32_t>().swap(vert_tet_);
  std::vector<int32_t>().swap(star_stack_);
  std::vector<int32_t>().swap(star_seen_);
  std::vector<int32_t>().swap(stack_);
  std::vector<int32_t>().swap(boundary_scratch_);
  std::vector<EdgeSlot>().swap(edge_slots_);
  std::vector<uint32_t>().swap(vertex_local_);
  std::vector<DenseKey>().swap(dense_keys_);
  std::vector<int32_t>().swap(edge_matrix_);
  initialized_ = false;
}

void Triangulation3D::compact_finite_tets() {
  // Row r goes to record r / 2, and r <= the slot being read, so every record written has been
  // read already (slot 0 writes row 0 onto its own vertices, after reading them).
  const size_t slots = tets_.size();
  size_t row = 0;
  for (size_t t = 0; t < slots; ++t) {
    const Tet& rec = tets_[t];
    if (rec.v[0] == DEAD || rec.v[3] == INFINITE_VERTEX) continue;
    const int32_t v[4] = {rec.v[0], rec.v[1], rec.v[2], rec.v[3]};
    Tet& dst = tets_[row >> 1];
    int32_t* out = (row & 1) != 0 ? dst.adj : dst.v;
    for (int i = 0; i < 4; ++i) out[i] = v[i];
    ++row;
  }
  drop_pages_after((row + 1) / 2 * sizeof(Tet));
}

void Triangulation3D::drop_pages_after(size_t used) {
#if defined(__linux__)
  // Only for a mapped slot array (slot_array.hpp: 2 MiB aligned, a whole number of 2 MiB
  // pages): the pages after the last used record are dropped; reading them would give zeros.
  const size_t end = tets_.mapped_bytes();
  if (end != 0) {
    char* base = reinterpret_cast<char*>(tets_.data());
    const size_t page = 4096;
    const size_t from = (used + page - 1) / page * page;
    if (from < end) madvise(base + from, end - from, MADV_DONTNEED);
  }
#else
  (void)used;
#endif
}

std::shared_ptr<void> Triangulation3D::take_rows(int64_t count, int64_t** rows) {
  drop_pages_after(static_cast<size_t>(count) * sizeof(Tet));
  auto* held = new SlotArray<Tet>(std::move(tets_));
  *rows = reinterpret_cast<int64_t*>(held->data());
  num_alive_ = num_ghosts_ = 0;
  free_slots_.clear();
  last_ = NO_TET;
  return std::shared_ptr<void>(held, [](void* p) { delete static_cast<SlotArray<Tet>*>(p); });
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
    const int32_t* tv = tet(t).v;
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
      const int32_t packed = tet(t).adj[f];
      const int32_t n = packed >> 2, g = packed & 3;
      if (packed < 0 || n >= slots || !is_alive(n) || tet(n).adj[g] != 4 * t + f) {
        std::ostringstream s;
        s << "tet " << t << " face " << f << ": adjacency is not symmetric or hits a dead slot";
        return fail(s.str());
      }
      // Same three vertices, and the two apexes differ.
      const int32_t* nv = tet(n).v;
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
      const int32_t packed = tet(t).adj[3];
      const int32_t n = packed >> 2;
      const int32_t apex = tet(n).v[packed & 3];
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
    const int32_t* tv = tet(t).v;
    for (int f = 0; f < 4; ++f) {
      const int32_t packed = tet(t).adj[f];
      const int32_t n = packed >> 2;
      if (n < t && is_finite(n) == is_finite(t)) continue;  // each pair once
      const int32_t apex = tet(n).v[packed & 3];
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
