// triangulation3d.hpp — the 3D Delaunay tetrahedralization kernel (Bowyer–Watson).
//
// Owns: the tetrahedra of a Delaunay tetrahedralization of vertices of a PointStore, and
// its incremental update by Bowyer–Watson insertion (paper Section 2.2): locate the new
// point, collect the cavity (every tetrahedron whose OPEN circumball holds the point),
// remove it and fill it with the "tent" of new tetrahedra joining the point to the cavity's
// boundary triangles. Balls are open (paper Section 2.3, Definition 4.1): a point on a
// circumsphere is not in conflict, so for degenerate (cospherical) sets the result depends
// on the insertion order, and never contains a flat tetrahedron.
//
// Combinatorics and geometry stay apart: this class moves vertex ids; every sign comes
// from the predicate layer (predicates/predicates.hpp) over the PointStore.
//
// Storage (DESIGN.md section 3): flat arrays over tetrahedron slots t,
//   tets_[t].v[i]   vertex i of t (INFINITE_VERTEX for the vertex at infinity),
//   tets_[t].adj[f] = 4t'+f' : t' is the neighbour across face f of t (face f is opposite
//                   vertex f) and f' is the same face seen from t',
//   tet_gen_[t]     generation of the slot, bumped whenever the slot dies, so that
//                   (slot, generation) handles queued elsewhere can be dropped lazily
//                   (unless track_generations(false): then not kept at all),
// and a stack of dead slots (v[0] = DEAD), the last killed reused first. A slot's vertices
// and neighbours are one 32-byte record aligned to 32 bytes, so that they share one cache line:
// every step of an insertion that reads a tetrahedron reads both, and the meshes are far larger
// than the caches.
//
// The convex hull is closed by "ghost" tetrahedra (a, b, c, INFINITE_VERTEX), one per hull
// triangle, with the infinite vertex always at local index 3. The ghosts are invisible
// outside: callers see finite tetrahedra only (is_finite(t)).
//
// Local numbering and orientation (the table is FACE_VERTEX, checked by the tests):
//
//              v3                  A tetrahedron (v0, v1, v2, v3) is positive when
//             /|`.                 orient3d(v0, v1, v2, v3) = +1, i.e. det[v1-v0; v2-v0;
//            / |  `.               v3-v0] > 0: seen from v3, v0 -> v1 -> v2 turns
//           /  |    `.             counterclockwise. Every finite tetrahedron is stored
//          /   |      `.           positive.
//         / f2 |  f0    `.
//        /     |          `.       Face f is the triangle opposite vertex f. FACE_VERTEX[f]
//      v0 -----|----------- v2     lists its vertices in the order that puts vertex f on
//        `.    |  f3     .'        the positive side:
//          `.  |      .'             orient3d(v[FV[f][0]], v[FV[f][1]], v[FV[f][2]], v[f]) = +1
//       f1   `.|   .'                f0 = (1,3,2)  f1 = (0,2,3)  f2 = (0,3,1)  f3 = (0,1,2)
//              v1                  (f1 is the face v0 v2 v3 at the back.) Seen from outside
//                                  the tetrahedron, each list turns clockwise.
//
// Replacing vertex f of a positive tetrahedron by a point p gives orient3d = the side of
// face f on which p lies (+1: the side of vertex f). Bowyer-Watson fills the cavity this
// way: each boundary face (t, f) becomes the tetrahedron t with vertex f replaced by the
// new point, which keeps the orientation.
//
// A ghost (a, b, c, INF): face 3 = (a, b, c) is a hull triangle, oriented so that the
// infinite vertex is on its positive side: orient3d(a, b, c, p) = +1 for p strictly outside
// the hull across that triangle.
//
// Ghost conflicts (the limit of the open ball as one vertex goes to infinity): p conflicts
// with (a, b, c, INF) when orient3d(a, b, c, p) = +1, or when p is on the plane of abc and
// strictly inside the circumcircle of abc (the open diametral ball of the triangle). With
// this rule no new tetrahedron is ever flat: a cavity boundary triangle coplanar with p
// would have p strictly inside the circumdisc and hence in conflict on both sides.
#pragma once

#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/point_store.hpp"
#include "delaunay/cavity.hpp"
#include "core/slot_array.hpp"

namespace incremesh {

// The vertices of face f (opposite vertex f), ordered so that vertex f is on the positive
// side (see the drawing above).
extern const int8_t FACE_VERTEX[4][3];

// What one insertion did (or, after find_cavity, would do).
struct InsertResult {
  InsertStatus status = InsertStatus::NotInitialized;
  int32_t duplicate_of = -1;      // for Duplicate: the vertex at the same position
  std::vector<int32_t> removed;   // slots of the cavity tetrahedra (ghosts included)
  std::vector<int32_t> created;   // slots of the new tetrahedra (ghosts included)
};

struct Triangulation3DStats {
  uint64_t inserted = 0;
  uint64_t walk_steps = 0;
  uint64_t walk_fallbacks = 0;  // walks that hit the step limit and scanned all slots
  uint64_t cavity_tets = 0;
  uint64_t created_tets = 0;
};

class Triangulation3D {
 public:
  static constexpr int32_t INFINITE_VERTEX = -1;
  static constexpr int32_t DEAD = -2;
  static constexpr int32_t NO_TET = -1;
  static constexpr uint8_t MARK_NONE = 0, MARK_IN_CAVITY = 1, MARK_TESTED_OUT = 2, MARK_STAR = 0x80;

  // The triangulation keeps a reference to the store; vertices are store ids.
  explicit Triangulation3D(const PointStore& points);

  // Reserves storage for about n vertices (about 6.7 n tetrahedra for random points).
  void reserve_vertices(int64_t n);

  // Promise that every coordinate difference between vertices this triangulation will ever
  // see is at most max_coordinate_difference in magnitude (e.g. all points lie in a known box
  // of that side). Input-point predicates then use the lead-in static filters of the
  // predicate layer (same signs, fewer operations). A promise that does not hold would make
  // signs wrong: callers pass a bound computed from all their points, rounded up.
  // lattice_quantum (0: none): a power of two that divides every coordinate of every such
  // point; on a fine enough lattice the predicates are then decided by the plain double
  // evaluation alone (the lattice rule of predicates.hpp, again the same signs).
  void set_static_filter_extent(double max_coordinate_difference, double lattice_quantum = 0.0);
  // Withdraws that promise (before a point beyond the extent, or off the lattice, comes): the
  // input-point predicates go back to the staged filters.
  void clear_static_filter() { static_bounds_ = StaticBounds(); }
  // The static filters again, without a promise: a predicate whose points are all explicit
  // and in the closed box spanned by the n points xyz[3 i .. 3 i + 2] (n >= 1; every coordinate
  // difference among such points is at most the box's largest side) takes them; any other
  // takes the store's staged path. Whether a vertex is such a point is decided as it is
  // located or inserted. The same signs; while the static promise above holds, it goes first.
  void set_box_filter(const double* xyz, int64_t n);

  // Starts with the single tetrahedron a, b, c, d (any orientation). Returns false if the
  // four points are coplanar (nothing is changed then).
  bool init(int32_t a, int32_t b, int32_t c, int32_t d);
  bool initialized() const { return initialized_; }

  // Bowyer–Watson insertion of store vertex v, in two steps so that a caller can inspect
  // the cavity and abandon the insertion without any change (cavity.hpp):
  //   find_cavity(v) locates v and collects the cavity (no change to the triangulation;
  //   returns Ready when a cavity is ready, Duplicate when v's point is a vertex);
  //   commit() then replaces the cavity by the tent of new tetrahedra.
  // Any other mutation between the two invalidates the cavity. hint: a live slot to start
  // the walk from (NO_TET: the last tetrahedron created).
  CavityStatus find_cavity(int32_t v, int32_t hint = NO_TET, int32_t* duplicate_of = nullptr);
  void commit(InsertResult* out = nullptr);
  // Both steps; a Duplicate is reported and nothing changes.
  InsertStatus insert(int32_t v, InsertResult* out = nullptr, int32_t hint = NO_TET);

  // The cavity found by the last find_cavity: its tetrahedra, and its boundary as packed
  // faces 4t+f (t in the cavity, the neighbour across face f is not).
  const std::vector<int32_t>& cavity() const { return cavity_; }
  const std::vector<int32_t>& cavity_boundary() const { return boundary_; }
  // After find_cavity (before commit): is slot t in the pending cavity?
  bool in_cavity(int32_t t) const { return tet_mark_[static_cast<size_t>(t)] == MARK_IN_CAVITY; }
  // The tetrahedra created by the last commit, in cavity_boundary() order (ghosts included);
  // created tetrahedron i replaced vertex created_face(i) of boundary face i by the new point.
  const std::vector<int32_t>& created() const { return created_; }
  int created_face(size_t i) const { return created_f_[i]; }

  // Keep, for every vertex, one live tetrahedron incident to it (vertex_simplex). Off by
  // default (the standalone Delaunay kernel does not need it); turn on before inserting.
  void track_vertex_simplices(bool on) { track_vertices_ = on; }
  // Generations (generation(t)) are tracked by default; a caller that never keeps slot handles
  // across insertions (the standalone Delaunay driver) turns them off before init, which saves
  // their array (4 bytes per slot) and the scattered write each killed slot costs.
  void track_generations(bool on) { track_generations_ = on; }
  // A live tetrahedron having v as a vertex (finite when v has one), or NO_TET.
  int32_t vertex_simplex(int32_t v) const {
    return static_cast<size_t>(v) < vert_tet_.size() ? vert_tet_[static_cast<size_t>(v)] : NO_TET;
  }
  // Queries through the star of a vertex (vertex_simplex must be tracked). find_face: the
  // packed face 4t+f of a live tetrahedron t whose face f is the triangle (a, b, c), or -1;
  // find_edge: a live tetrahedron having the edge (a, b), or NO_TET.
  // With `scratch` (the star search's stack and marks, the caller's), the same answers without
  // touching the triangulation's own scratch: calls on several threads may then run at once,
  // each with its scratch, on a triangulation that nothing changes meanwhile.
  struct StarScratch {
    std::vector<int32_t> stack, seen;
    std::vector<uint8_t> mark;  // per slot (grown to num_slots() when used; zero between searches)
  };
  int32_t find_face(int32_t a, int32_t b, int32_t c, StarScratch* scratch = nullptr) const;
  int32_t find_edge(int32_t a, int32_t b, StarScratch* scratch = nullptr) const;
  // Calls f(t) for every live tetrahedron t around the edge (a, b) (ghosts included), starting
  // with `t0`, which must have both as vertices; stops early when f returns false.
  template <class F>
  void around_edge(int32_t t0, int32_t a, int32_t b, F&& f) const;

  // Point location: a live slot whose closed tetrahedron holds v's point, or a ghost whose
  // hull triangle has the point strictly on its outer side.
  int32_t locate(int32_t v, int32_t hint = NO_TET);

  // Self-check. level 0: combinatorics (live slots, adjacency symmetric and on the same
  // three vertices, ghosts well formed) and orientation (every finite tetrahedron
  // positive, every hull triangle facing outwards). level 1: also Delaunay, exactly: no
  // interior face has the opposite vertex of its neighbour strictly inside the
  // circumsphere, and the hull is convex and locally Delaunay where two hull triangles are
  // coplanar. On failure returns false and, if why != nullptr, describes the witness.
  bool is_valid(int level, std::string* why = nullptr) const;

  // Slots and their contents.
  int32_t num_slots() const { return static_cast<int32_t>(tets_.size()); }
  bool is_alive(int32_t t) const { return tet(t).v[0] != DEAD; }
  bool is_finite(int32_t t) const { return is_alive(t) && tet(t).v[3] != INFINITE_VERTEX; }
  bool is_ghost(int32_t t) const { return is_alive(t) && tet(t).v[3] == INFINITE_VERTEX; }
  int32_t vertex(int32_t t, int i) const { return tet(t).v[i]; }
  int32_t neighbor(int32_t t, int f) const { return tet(t).adj[f] >> 2; }
  int neighbor_face(int32_t t, int f) const { return tet(t).adj[f] & 3; }
  int32_t neighbor_slot(int32_t t, int f) const { return tet(t).adj[f]; }
  // 0 for every slot when generations are not tracked.
  uint32_t generation(int32_t t) const {
    return track_generations_ ? tet_gen_[static_cast<size_t>(t)] : 0;
  }
  int64_t num_finite_tets() const { return num_alive_ - num_ghosts_; }
  int64_t num_ghost_tets() const { return num_ghosts_; }
  int64_t num_vertices() const { return num_vertices_; }
  const Triangulation3DStats& stats() const { return stats_; }

  // Writes the finite tetrahedra, 4 vertex ids each, in slot order (num_finite_tets()
  // rows). Deterministic.
  void finite_tets(int64_t* out) const;
  // Frees what output does not need (generations, marks, the vertex map, scratch) to lower
  // the peak memory before the caller copies out the tetrahedra; the triangulation is then
  // read-only (only vertex(), neighbor*(), is_alive(), is_finite(), is_ghost(), num_slots(),
  // finite_tets() and the counters remain valid).
  void release_topology();
  // After release_topology: moves the finite tetrahedra, in slot order, to the front of the
  // slot array, 4 vertex ids per row (row r is compacted_row(r), r < num_finite_tets()), and
  // returns the pages behind the last row to the system. A slot's vertices and neighbours
  // share one record (so the neighbours cannot be freed alone); compacting halves the memory
  // held while a caller copies the rows out. Afterwards only compacted_row(),
  // num_finite_tets() and the counters remain valid.
  void compact_finite_tets();
  // Row r lives in record r / 2 (its vertices for even r, its neighbours for odd r).
  const int32_t* compacted_row(int64_t r) const {
    const Tet& rec = tets_[static_cast<size_t>(r >> 1)];
    return (r & 1) != 0 ? rec.adj : rec.v;
  }
  // Output in place, for a caller that wants 64-bit rows (the mesher, mesh3d.cpp): a slot
  // record and a row of 4 int64_t are both 32 bytes, so the rows can be written over the slot
  // array itself instead of into a second array as large. For every finite slot t, in slot
  // order, calls row(t, v, out) with v = t's 4 vertex ids; when it returns true, the 4 values
  // it put in out[] become the next row r (stored in record r <= t, which has been read
  // already). Returns the number of rows. Afterwards only take_rows() remains valid.
  template <class F>
  int64_t write_rows_in_place(F&& row);
  // Hands over the slot array holding the `count` rows of write_rows_in_place (the pages after
  // them are returned to the system first): *rows points at row 0, and the storage lives as
  // long as a copy of the returned owner does. The triangulation is empty afterwards.
  std::shared_ptr<void> take_rows(int64_t count, int64_t** rows);

 private:
  template <class Geom>
  int32_t locate_with(const Geom& g, int32_t v, int32_t hint);
  template <class Geom>
  bool conflict_with(const Geom& g, int32_t t, int32_t v) const;
  template <class Geom>
  CavityStatus find_cavity_with(const Geom& g, int32_t v, int32_t hint, int32_t* duplicate_of);
  template <class F>
  bool for_each_in_star(int32_t a, F&& f, StarScratch* scratch = nullptr) const;
  void note_vertices(int32_t t);
  bool conflict(int32_t t, int32_t v) const;
  int orient(int32_t a, int32_t b, int32_t c, int32_t d) const;
  int32_t new_slot();
  void new_slots(int32_t* out, size_t count);
  int64_t kill_cavity();
  void build_tent(int32_t v, int64_t* ghosts_created, int32_t* last_finite);
  uint32_t number_new_faces();
  void pair_new_faces_hashed();
  int32_t locate_by_scan(int32_t v);
  void clear_marks();

  const PointStore& ps_;
  StaticBounds static_bounds_;  // valid once set_static_filter_extent was called
  bool all_input_ = true;  // every vertex so far is explicit (Input/Volume): raw-coordinate predicates
  // set_box_filter: the bounds for its box, the box, and per vertex id whether it is an
  // explicit point in the box (decided when the id is located or inserted: a store id can be
  // reused by another point after a truncation, and it is located again then).
  StaticBounds box_bounds_;
  double box_lo_[3] = {0, 0, 0}, box_hi_[3] = {0, 0, 0};
  std::vector<uint8_t> in_box_;
  void note_in_box(int32_t v);
  bool track_vertices_ = false;
  std::vector<int32_t> vert_tet_;             // per vertex: an incident live tetrahedron
  mutable std::vector<int32_t> star_stack_;   // star searches: slots to visit ...
  mutable std::vector<int32_t> star_seen_;    //   ... and slots marked MARK_STAR
  bool initialized_ = false;

  // One slot: its vertices and its packed neighbours (see the storage note at the top).
  struct alignas(32) Tet {
    int32_t v[4];
    int32_t adj[4];
  };
  const Tet& tet(int32_t t) const { return tets_[static_cast<size_t>(t)]; }
  Tet& tet(int32_t t) { return tets_[static_cast<size_t>(t)]; }
  // The adjacency entry of packed face 4t+f.
  int32_t& adj_of(int32_t packed) { return tets_[static_cast<size_t>(packed >> 2)].adj[packed & 3]; }

  // Returns to the system the whole pages of the slot array after its first used_bytes.
  void drop_pages_after(size_t used_bytes);
  SlotArray<Tet> tets_;
  SlotArray<uint32_t> tet_gen_;
  // cavity-search marks (MARK_*), zero between insertions, and the star searches' bit
  // (MARK_STAR), set only during one search
  mutable SlotArray<uint8_t> tet_mark_;
  SlotArray<int32_t> free_slots_;  // dead slots, the last killed on top
  bool track_generations_ = true;
  int64_t num_alive_ = 0;
  int64_t num_ghosts_ = 0;
  int64_t num_vertices_ = 0;
  int32_t last_ = NO_TET;    // walk start: a tetrahedron created by the last insertion
  uint32_t walk_rot_ = 0;    // rotates the first face tested by the walk (no cycling)

  // The pending cavity (find_cavity -> commit).
  int32_t cavity_vertex_ = -1;
  std::vector<int32_t> cavity_;
  std::vector<int32_t> boundary_;
  std::vector<int32_t> stack_;             // find_cavity's queue (only grows)
  std::vector<int32_t> boundary_scratch_;  // find_cavity's boundary, then copied (only grows)
  // The last commit: the new tetrahedra and the position of the new vertex in each.
  std::vector<int32_t> created_;
  std::vector<int8_t> created_f_;
  // pair_new_faces_hashed: directed edge (x, y) -> packed new face, valid when
  // round == edge_round_.
  struct EdgeSlot {
    uint64_t key = 0;
    int32_t face = -1;
    uint32_t round = 0;
  };
  std::vector<EdgeSlot> edge_slots_;
  uint32_t edge_round_ = 0;
  // The dense pairing (commit): per vertex + 1, (round << 8) | local number of the boundary
  // vertex, valid when round == local_round_; per new tetrahedron, the three matrix cells the
  // partners of its new faces opposite FACE_VERTEX[f][0..2] are read from; the directed-edge
  // matrix over local numbers (64 x 64).
  std::vector<uint32_t> vertex_local_;
  uint32_t local_round_ = 0;
  struct DenseKey {
    uint16_t cell[3];
  };
  std::vector<DenseKey> dense_keys_;
  std::vector<int32_t> edge_matrix_;

  Triangulation3DStats stats_;
};

// ---- templates ---------------------------------------------------------------------------

template <class F>
int64_t Triangulation3D::write_rows_in_place(F&& row) {
  const size_t slots = tets_.size();
  size_t r = 0;
  for (size_t t = 0; t < slots; ++t) {
    const Tet rec = tets_[t];  // a copy: row r may be written over record t itself (r == t)
    if (rec.v[0] == DEAD || rec.v[3] == INFINITE_VERTEX) continue;
    int64_t out[4];
    if (!row(static_cast<int32_t>(t), rec.v, out)) continue;
    std::memcpy(static_cast<void*>(&tets_[r]), out, sizeof(out));
    ++r;
  }
  static_assert(sizeof(Tet) == 4 * sizeof(int64_t), "a row of 4 int64_t fills one slot record");
  initialized_ = false;
  return static_cast<int64_t>(r);
}

template <class F>
void Triangulation3D::around_edge(int32_t t0, int32_t a, int32_t b, F&& f) const {
  // In t, the faces holding the edge ab are the two opposite its other vertices k and l.
  // Crossing the face opposite k leads to the next tetrahedron around the edge, which holds
  // a, b, l and a new apex; the walk goes on through the face opposite l there.
  int32_t t = t0;
  int k = -1, l = -1;
  for (int i = 0; i < 4; ++i) {
    const int32_t w = vertex(t, i);
    if (w == a || w == b) continue;
    (k < 0 ? k : l) = i;
  }
  int32_t lv = vertex(t, l);
  for (int guard = 0; guard < (1 << 24); ++guard) {
    if (!f(t)) return;
    const int32_t packed = tet(t).adj[k];
    const int32_t n = packed >> 2;
    const int apex = packed & 3;  // the new vertex of n, opposite the face we came through
    if (n == t0) return;
    int li = 0;
    while (vertex(n, li) != lv) ++li;
    t = n;
    k = li;
    lv = vertex(n, apex);
  }
}

}  // namespace incremesh
