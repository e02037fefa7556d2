// incremesh: the 2D Delaunay triangulation (Bowyer-Watson with open circumcircles).
//
// Owns: Triangulation2D, the one 2D triangulation class of the project (DESIGN.md section 3),
// used by the standalone `delaunay2d`, by the in-plane triangulation of a face embedded in 3D
// (Section 4.2 of Miller-Pav-Walkington 2002) and by the 2D mesher (Section 3, Figure 2).
// Geometry enters only through PlaneGeometry, a small policy over the predicate layer:
//   * planar:   PointStore of dim 2, orient2d and incircle;
//   * in face:  PointStore of dim 3 with exactly coplanar points, orient2d_projected onto the
//               coordinate plane `axis` (times a fixed sign, so that the face's reference
//               triangle is positive) and encroaches_triangle as the in-circle test.
//
// Local numbering (one triangle t, counterclockwise in the plane's convention):
//
//             v2
//            /  \            edge e is opposite vertex e and runs v[e+1] -> v[e+2]
//      e1   /    \   e0      (indices mod 3), with the triangle on its left;
//          /      \          adj[3t+e] = 3t'+e' : edge e of t is edge e' of t'.
//        v0 ------ v1
//             e2
//
// Hull: ghost triangles with the infinite vertex INFINITE_VERTEX (-1). A ghost (a, b, INF) lies
// to the left of a -> b, i.e. outside the hull; its real neighbour holds the edge as b -> a.
// Conflict rule (open balls): a real triangle conflicts with p iff p is strictly inside its
// circumcircle; a ghost (a, b, INF) iff p is strictly left of a -> b, or on the line ab strictly
// between a and b. With this rule the cavity is star-shaped from p and no flat triangle is
// ever created.
//
// Insertion is split in two so that the mesher can run Provisional insertions (cavity.hpp):
// find_cavity() only reads the triangulation and fills reusable buffers (cavity triangles,
// boundary edges, constraint edges inside the cavity or on its boundary); commit() then
// fills the cavity. The vocabulary is Triangulation3D's (num_slots, is_alive, is_ghost,
// neighbor, neighbor_slot, vertex_simplex, cavity, cavity_boundary, created).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/point_store.hpp"
#include "delaunay/cavity.hpp"

namespace incremesh {

// The geometry of the plane a triangulation lives in. Every sign it returns comes from the
// predicate layer; this class only chooses which predicate and fixes the orientation.
class PlaneGeometry {
 public:
  // Points of a dim-2 store, orient2d / incircle. With inputs_only the caller promises that
  // every vertex is an explicit (Input or Volume) point, and the raw-coordinate predicates
  // are called directly.
  static PlaneGeometry planar(const PointStore& store, bool inputs_only = false);
  // Exactly coplanar points of a dim-3 store: orient2d_projected(., axis) * sign, and
  // encroaches_triangle as the in-circle test. `axis` must be a coordinate whose projection is
  // injective on the plane (orient2d_projected of a reference triangle nonzero).
  static PlaneGeometry in_face(const PointStore& store, int axis, int sign);
  // The face's plane is exactly perpendicular to `axis` (its frame's coordinates on that axis
  // are equal): in-circle is then the projected incircle, exactly the same sign as
  // encroaches_triangle, at a lower degree.
  PlaneGeometry axis_aligned() const {
    PlaneGeometry g = *this;
    g.aligned_ = true;
    return g;
  }
  // The triangulation's vertex ids are local: vertex i is store id (*local_to_store)[i]. A
  // face mesh of the 3D mesher numbers its own vertices so that its memory grows with the
  // face, not with the whole store. The vector must outlive the geometry (it may grow).
  PlaneGeometry with_local_ids(const std::vector<int32_t>* local_to_store) const {
    PlaneGeometry g = *this;
    g.local_ = local_to_store;
    return g;
  }

  int orient(int a, int b, int c) const;            // +1: a, b, c counterclockwise
  int in_circle(int a, int b, int c, int p) const;  // +1: p strictly inside circle abc
  int in_diametral(int a, int b, int p) const;      // +1: p strictly inside open ball of ab
  const PointStore& store() const { return *store_; }
  int store_id(int v) const { return local_ ? (*local_)[static_cast<size_t>(v)] : v; }
  int axis() const { return axis_; }
  int sign() const { return sign_; }

 private:
  const PointStore* store_ = nullptr;
  const std::vector<int32_t>* local_ = nullptr;  // null: vertex ids are store ids
  int axis_ = -1;  // -1: planar
  int sign_ = 1;
  bool inputs_only_ = false;
  bool aligned_ = false;
};

class Triangulation2D {
 public:
  static constexpr int32_t INFINITE_VERTEX = -1;
  static constexpr int32_t DEAD = -2;  // v[3t] of a free slot

  explicit Triangulation2D(PlaneGeometry geometry);

  // Start with the triangle (a, b, c); they must not be collinear (returns false otherwise).
  bool init(int a, int b, int c);

  // --- insertion ---------------------------------------------------------------------
  // Dry run: locate p (walk from `hint` triangle or from the last insertion), then collect the
  // Delaunay cavity by a search over open-ball conflicts. With stop_at_constraints the search
  // does not cross constraint edges (they become cavity walls). Nothing is modified.
  CavityStatus find_cavity(int p, int hint = -1, bool stop_at_constraints = false);
  // Fill the cavity found by the last find_cavity (which must have returned Ready).
  void commit();
  // Both steps.
  InsertStatus insert(int p, int hint = -1);

  int cavity_point() const { return cav_p_; }
  int duplicate_of() const { return dup_of_; }
  // Triangles of the cavity (removed by commit); valid after find_cavity.
  const std::vector<int32_t>& cavity() const { return cavity_; }
  // Boundary edges of the cavity as slots 3t+e of cavity triangles; commit creates, for
  // boundary slot i, triangle created()[i] = (p, a, b) with (a, b) that edge.
  const std::vector<int32_t>& cavity_boundary() const { return boundary_; }
  // Constraint edges with both sides in the cavity (the insertion would delete them), as the
  // slot on the triangle with the smaller slot number; and constraint edges on the boundary.
  const std::vector<int32_t>& crossed_constraints() const { return crossed_; }
  const std::vector<int32_t>& boundary_constraints() const { return bconstr_; }
  // Triangles created by the last commit, in cavity_boundary() order (ghosts included).
  const std::vector<int32_t>& created() const { return created_; }

  // --- queries -------------------------------------------------------------------------
  int num_slots() const { return num_slots_; }  // triangle slots in use (live or free)
  // Reserve storage for about n vertices (2n triangles).
  void reserve_vertices(int n);
  bool is_alive(int t) const { return slots_.v[3 * t] != DEAD; }
  bool is_ghost(int t) const {
    return slots_.v[3 * t] == INFINITE_VERTEX || slots_.v[3 * t + 1] == INFINITE_VERTEX ||
           slots_.v[3 * t + 2] == INFINITE_VERTEX;
  }
  int vertex(int t, int i) const { return slots_.v[3 * t + i]; }
  // Across edge e of t: the packed slot 3t'+e' (edge e of t is edge e' of t'), the
  // neighbour t' and its edge e'.
  int neighbor_slot(int t, int e) const { return slots_.adj[3 * t + e]; }
  int neighbor(int t, int e) const { return slots_.adj[3 * t + e] / 3; }
  int neighbor_edge(int t, int e) const { return slots_.adj[3 * t + e] % 3; }
  uint32_t generation(int t) const { return slots_.gen[t]; }
  bool is_constraint(int t, int e) const { return (slots_.cons[t] >> e) & 1u; }
  // After find_cavity: is triangle t in the cavity?
  bool in_cavity(int t) const { return cav_ok_ && slots_.stamp[t] == 2 * epoch_; }
  // Mark / unmark the edge at slot 3t+e (and its twin) as a constraint.
  void set_constraint_slot(int slot, bool on);
  // Mark / unmark the edge (a, b) as a constraint on both its sides; false if not an edge.
  bool set_constraint(int a, int b, bool on);
  // The slot 3t+e of a triangle t having the edge a -> b (edge e), or -1 if ab is not an edge.
  int find_edge(int a, int b) const;
  // A live triangle incident to vertex v (real if v has any), or -1 if v is not inserted.
  int vertex_simplex(int v) const;
  int num_vertices() const { return num_vertices_; }
  int num_finite() const;
  // Locate: a triangle whose closure contains p (real) or a ghost whose open half-plane or
  // open hull edge contains p.
  int locate(int p, int hint = -1);
  int locate_by_scan(int p) const;  // every triangle in turn: the walk's fallback
  // All live finite triangles as vertex triples (ccw).
  std::vector<int32_t> finite_simplices() const;
  const PlaneGeometry& geometry() const { return geom_; }

  // Self-check. level 0: adjacency symmetry, vertex agreement across edges, ghost structure,
  // every real triangle strictly counterclockwise. level 1: also locally Delaunay (no vertex
  // across an edge strictly inside the open circumcircle), exactly, incl. ghost rule.
  bool is_valid(int level, std::string* why = nullptr) const;
  // Test hook for the self-check's own tests: 1 = reverse the first real triangle (breaks
  // level 0), 2 = flip the first flippable edge between real triangles (a valid triangulation
  // that breaks level 1 when the edge was strictly Delaunay). Returns false if nothing done.
  bool debug_corrupt(int mode);

 private:
  int new_triangle(int a, int b, int c);
  void free_triangle(int t);
  bool conflict(int t, int p) const;
  void ensure_vertex(int v);

  PlaneGeometry geom_;
  // The per-slot arrays in one allocation, grown together (a face of a 3D input's surface has
  // a mesh of its own, most of them one triangle: one allocation instead of five each).
  class Slots {
   public:
    Slots() = default;
    Slots(const Slots& o) { *this = o; }
    Slots& operator=(const Slots& o);
    Slots(Slots&& o) noexcept { *this = std::move(o); }
    Slots& operator=(Slots&& o) noexcept;
    size_t size() const { return n_; }
    void resize(size_t n);  // n >= size(): new slots DEAD, no neighbours, generation 0, unmarked
    int32_t* v = nullptr;      // 3 per slot: the vertices
    int32_t* adj = nullptr;    // 3 per slot: 3t' + e' across each edge
    uint32_t* gen = nullptr;   // generation
    uint32_t* stamp = nullptr; // cavity search marks (2*epoch: in, 2*epoch+1: rejected)
    uint8_t* cons = nullptr;   // bit e: edge e is a constraint

   private:
    // v, adj, gen and stamp, then cons four to a word (int32 and uint32 alias the words, bytes
    // any)
    static size_t words(size_t n) { return 8 * n + (n + 3) / 4; }
    void point(uint32_t* base, size_t n);
    std::unique_ptr<uint32_t[]> buf_;
    size_t n_ = 0;
  };
  Slots slots_;
  std::vector<int32_t> free_;
  std::vector<int32_t> vert_tri_;   // per vertex id: an incident triangle or -1
  uint32_t epoch_ = 1;
  int last_ = -1;
  int num_vertices_ = 0;
  int num_slots_ = 0;
  int walk_rot_ = 0;

  // reusable buffers of the last find_cavity / commit
  int cav_p_ = -1;
  int dup_of_ = -1;
  bool cav_ok_ = false;
  std::vector<int32_t> cavity_, boundary_, crossed_, bconstr_, created_, stack_;
  std::vector<int32_t> link_;  // per vertex id (+1 slot for INF): new triangle starting there
  struct BEdge { int32_t a, b, outside; uint8_t cons; };
  std::vector<BEdge> bedges_;
};

}  // namespace incremesh
