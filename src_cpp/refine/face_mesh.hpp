// face_mesh.hpp: the 2D mesh of one polytope: add-point2d (Figure 2 of Miller-Pav-Walkington
// 2002) and the in/out marking of Section 6.
//
// Owns: a Triangulation2D of the vertices lying on one input face (in 3D: a facet, in its
// plane; in 2D: the whole domain), with the subsegments of the face's edges as constraint
// edges (flags, so that marking floods stop there), the label of every triangle (outside,
// inside, or a region), and the two steps of a Force or Provisional insertion:
//   find()    steps 4-5: the Delaunay cavity (open circles, the same search as Delaunay
//             insertion: the mesh is a conforming Delaunay triangulation, not a constrained
//             one) and the subsegments the insertion would delete (5a) or that the new point
//             encroaches (5b); nothing changes;
//   commit()  step 6: fill the cavity, flag the new subsegment edges at the new point and
//             report those encroached by the opposite vertex; step 7: report the subsegments at
//             the new point whose other end is in the mesh but which are not edges; label the
//             new triangles.
// Whether the hits are queued (Force) or the insertion is abandoned (Provisional) is the
// engine's decision (engine.hpp), one routine for every dimension.
//
// Geometry is the plane's (PlaneGeometry): in a facet, orient2d_projected for orientation and
// the 3D diametral-ball test encroaches_triangle for in-circle, as Section 6 says (no mapping
// to the plane and back); encroachment of a subsegment is encroaches_segment, in 3D.
//
// Vertex ids: a facet's mesh numbers its own vertices (local ids, VertexTable keeps the map),
// so its memory grows with its own vertices; the domain's mesh in 2D uses store ids.
//
// Marking (Section 6): ghosts are outside; flooding across non-constraint edges from the hull
// and from the hole seeds marks outside; the rest is inside (label 0), and region seeds flood
// their label (k + 1) across non-constraint edges. A new triangle inherits the label of the
// cavity triangle on its boundary edge; when the cavity held two labels across an edge other
// than the subsegment the new point splits, the labels are recomputed (needs_remark()).
#pragma once

#include <cstdint>
#include <vector>

#include "core/point_store.hpp"
#include "delaunay/triangulation2d.hpp"
#include "refine/edge_meshes.hpp"
#include "refine/facet_triangles.hpp"
#include "refine/features.hpp"
#include "refine/hits.hpp"
#include "refine/vertex_table.hpp"

namespace incremesh {

constexpr int32_t LABEL_OUT = -1;      // outside the domain (exterior, hole, ghost)
constexpr int32_t LABEL_UNKNOWN = -2;  // not marked yet

class FaceMesh {
 public:
  // index: the input facet (3D) or 0 (the 2D domain). local_ids: number vertices locally.
  FaceMesh(int index, const PointStore& ps, const PlaneGeometry& geom, bool local_ids, const Features& feat,
           VertexTable& vt, const EdgeMeshes& em);
  FaceMesh(const FaceMesh&) = delete;
  FaceMesh& operator=(const FaceMesh&) = delete;

  int index() const { return index_; }
  Triangulation2D& tri() { return tri_; }
  const Triangulation2D& tri() const { return tri_; }
  bool initialized() const { return initialized_; }
  // Store id of local vertex l, and local id of store vertex v in this mesh (-1: none).
  int store_of(int l) const { return local_ids_ ? local_[static_cast<size_t>(l)] : l; }
  int local_of(int v) const { return local_ids_ ? vt_.local_in(v, index_) : v; }
  bool has_vertex(int v) const {
    const int l = local_of(v);
    return l >= 0 && static_cast<size_t>(l) < inserted_.size() && inserted_[static_cast<size_t>(l)];
  }
  // Does this face contain input edge e (its subsegments are constraints here)?
  bool owns_edge(int e) const { return all_edges_ || feat_.edges()[static_cast<size_t>(e)].in_facet(index_); }

  // --- Figure 2 ---------------------------------------------------------------------------
  // Dry run of inserting store point p; hint: a store vertex near p (or -1).
  CavityStatus find(int p, int hint_vertex, Hits* hits);
  void abandon();  // forget the pending point of a find() that will not be committed
  void commit(Hits* hits);
  const std::vector<int32_t>& created() const { return tri_.created(); }
  int pending_point() const { return pending_; }

  // Before the first triangle exists: points wait in order; once three are not collinear the
  // mesh starts with them (their edges flagged and checked as step 6 would) and returns the
  // other waiting points, to be inserted next in their order.
  bool buffer(int p);
  std::vector<int32_t> start(Hits* hits);

  // The subsegment a-b is gone (split): clear its flag if it is an edge here.
  void unset_constraint(int a, int b);

  // --- marking (Section 6) -----------------------------------------------------------------
  int add_seed(int store_id);  // a hole or region seed (an auxiliary store point)
  void set_holes(std::vector<int32_t> seeds) { holes_ = std::move(seeds); }
  void set_regions(std::vector<int32_t> seeds) { regions_ = std::move(seeds); }
  int32_t label(int t) const { return labels_[static_cast<size_t>(t)]; }
  bool marked() const { return marked_; }
  bool needs_remark() const { return needs_remark_; }
  void remark();
  int64_t remarks() const { return remarks_; }

  // --- queries --------------------------------------------------------------------------------
  // Slot of the live triangle with store vertices a, b, c (any order), or -1.
  int find_triangle(int a, int b, int c) const;
  // The same for local ids la, lb, lc (each >= 0) of store vertices in this mesh.
  int find_triangle_local(int la, int lb, int lc) const;
  // The live triangles at store vertex v, appended to out (ghosts excluded).
  void triangles_at(int v, std::vector<int32_t>* out) const;
  // The table of every face mesh's live triangles (3D) that this mesh keeps its own in, from
  // its first triangle on.
  void set_triangle_table(FacetTriangles* table) { table_ = table; }

 private:
  int32_t assign_local(int v);
  bool subseg_owned(int id) const;

  const int index_;
  const PointStore& ps_;
  const Features& feat_;
  VertexTable& vt_;
  const EdgeMeshes& em_;
  const bool local_ids_;
  bool all_edges_ = false;  // the 2D domain: every input edge is its own
  std::vector<int32_t> local_;    // local id -> store id (local_ids_ only)
  std::vector<uint8_t> inserted_; // per local id
  Triangulation2D tri_;
  bool initialized_ = false;
  std::vector<int32_t> waiting_;  // store ids before the first triangle
  int pending_ = -1;              // store id of the point of the last find()
  bool pending_new_local_ = false;

  std::vector<int32_t> labels_;
  std::vector<int32_t> holes_, regions_;  // local ids of the seeds
  bool marked_ = false, needs_remark_ = false;
  int64_t remarks_ = 0;
  std::vector<int32_t> new_labels_, flood_stack_, star_;
  FacetTriangles* table_ = nullptr;
  void table_insert(int t) {
    if (table_ && !tri_.is_ghost(t))
      table_->insert(store_of(tri_.vertex(t, 0)), store_of(tri_.vertex(t, 1)), store_of(tri_.vertex(t, 2)), index_, t);
  }
  void table_erase(int t) {
    if (table_ && !tri_.is_ghost(t))
      table_->erase(store_of(tri_.vertex(t, 0)), store_of(tri_.vertex(t, 1)), store_of(tri_.vertex(t, 2)), index_, t);
  }
};

}  // namespace incremesh
