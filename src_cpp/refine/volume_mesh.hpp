// volume_mesh.hpp: the 3D mesh: add-point3d (Figure 6 of Miller-Pav-Walkington 2002) and the
// domain's marking (Section 6).
//
// Owns: the Delaunay tetrahedralization of every vertex inserted so far (Triangulation3D, open
// balls), its constraint layer, and each tetrahedron's label (outside, or the region it
// belongs to). The constraint layer is not stored in the tetrahedra: a triangle of the 3D mesh
// is a facet when it is an "in" triangle of the 2D mesh of some input facet (face_mesh.hpp),
// and an edge is a subsegment when the 1D mesh of some input edge has it (edge_meshes.hpp).
// Both are asked through the vertices (VertexTable: the faces a vertex lies on, the
// subsegments at it), so a triangle with a vertex on no face costs one array read.
//
// add-point3d in two steps, like every mesh of the engine:
//   find()    steps 4-6: the Delaunay cavity of the point; the facets it would delete (faces
//             between two cavity tetrahedra), the subsegments it would delete (edges of cavity
//             tetrahedra that no tetrahedron outside the cavity keeps), and the facets and
//             subsegments on the cavity's boundary that the point encroaches; nothing changes;
//   commit()  step 7: fill the cavity; the facets and subsegments at the new point encroached
//             by a vertex of the new tetrahedra; step 8: the facets (of every face mesh holding
//             the point) and subsegments at the new point whose vertices are all in the mesh
//             but which are not in it; the labels of the new tetrahedra.
// The hits go to the engine, which queues them (Force) or abandons the insertion (Provisional).
// The input points are inserted in bulk (set_bulk): the two steps triangulate and label only,
// and steps 5-8 are done once on the Delaunay mesh of the inputs (Engine::check_inputs).
//
// Marking: ghosts are outside; flooding across faces that are not facets from the hull and
// from the volume hole seeds marks outside; the rest is region 0, and region seeds flood their
// label k + 1. A new tetrahedron inherits the label of the cavity tetrahedron it was built
// from; when the cavity deleted a facet of a face not holding the new point, the labels of the
// new tetrahedra are unknown until the lower levels are drained (relabel()).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "core/point_store.hpp"
#include "delaunay/triangulation3d.hpp"
#include "refine/edge_meshes.hpp"
#include "refine/face_mesh.hpp"
#include "refine/features.hpp"
#include "refine/hits.hpp"
#include "refine/vertex_table.hpp"

namespace incremesh {

class VolumeMesh {
 public:
  // facet_tris: the face meshes' live triangles, which they keep up to date.
  VolumeMesh(const PointStore& ps, const Features& feat, VertexTable& vt, const EdgeMeshes& em,
             const std::vector<std::unique_ptr<FaceMesh>>& faces, const FacetTriangles& facet_tris);

  Triangulation3D& tri() { return tri_; }
  const Triangulation3D& tri() const { return tri_; }
  bool initialized() const { return tri_.initialized(); }

  // --- Figure 6 ---------------------------------------------------------------------------------
  CavityStatus find(int p, int32_t hint_tet, Hits* hits);
  void abandon() { pending_ = -1; }
  void commit(Hits* hits);
  const std::vector<int32_t>& created() const { return tri_.created(); }
  bool buffer(int p);
  std::vector<int32_t> start(Hits* hits);

  // A live tetrahedron at store vertex v (a walk hint), or NO_TET.
  int32_t tet_at(int v) const { return tri_.vertex_simplex(v); }

  // --- the constraint layer ---------------------------------------------------------------------
  // Is the 3D triangle abc a facet ("in" or not yet marked triangle of a face mesh)? Then
  // *face and *slot name it.
  bool facet_of(int a, int b, int c, int* face, int* slot) const;
  // False when a, b, c certainly share no face mesh (then abc is no facet): one array read
  // per vertex (VertexTable::face_mask).
  bool may_be_facet(int a, int b, int c) const {
    return a >= 0 && b >= 0 && c >= 0 && (vt_.face_mask(a) & vt_.face_mask(b) & vt_.face_mask(c)) != 0;
  }
  // Checks a facet / subsegment that is an element of the mesh against the vertices of the
  // tetrahedra around it (a Delaunay face or edge is encroached iff one of them is inside its
  // diametral ball) and reports it when one is. Used at the start and by self-checks.
  // (check_facet with `scratch`: the face's star search in it, Triangulation3D::find_face, so
  // that checks on several threads may run at once on a mesh nothing changes meanwhile.)
  void check_facet(int face, int slot, Hits* hits, Triangulation3D::StarScratch* scratch = nullptr) const;
  void check_subsegment(int id, Hits* hits) const;
  // Every piece at once, for a mesh that stays as it is while many pieces are looked up (the
  // input points' checks, the final count of missing pieces, the output): one scan of the
  // tetrahedra finds, for every face-mesh triangle that is a face of the 3D mesh, a
  // tetrahedron face holding it (4t + f, the lowest such finite t), and for every subsegment
  // that is an edge, a tetrahedron on it (one of a facet triangle found on it, else a star
  // search's). A triangle or edge is found iff
  // Triangulation3D::find_face / find_edge would find it (every face and edge of a 3D mesh
  // that has a finite tetrahedron is on a finite one). The scan costs a few array reads per
  // tetrahedron, a star search some hundreds of instructions per piece: index_pieces builds the
  // index when the pieces are many for the tetrahedra (a surface's mesh; always when `always`),
  // and piece_face / piece_edge search the star of a vertex otherwise (a large volume mesh).
  struct PieceIndex {
    bool built = false;
    std::vector<int64_t> face_base;  // per face mesh: its first entry in tri_face
    std::vector<int32_t> tri_face;   // per face-mesh slot: 4t + f, or -1
    std::vector<int32_t> sub_tet;    // per subsegment id: t, or NO_TET
  };
  // index_pieces's scan over the tetrahedra may run in two halves at once: in_parallel(a, b)
  // runs a and b, on two threads or in turn (Engine::in_parallel); the index is the same.
  using InParallel = std::function<void(const std::function<void()>&, const std::function<void()>&)>;
  void index_pieces(PieceIndex* ix, bool always = false, const InParallel* in_parallel = nullptr) const;
  // The face 4t + f of the 3D mesh that is triangle `slot` of face mesh `face`, or -1; a
  // tetrahedron on subsegment id, or NO_TET.
  int32_t piece_face(const PieceIndex& ix, int face, int slot) const;
  int32_t piece_edge(const PieceIndex& ix, int id) const;
  // check_facet and check_subsegment with the piece looked up in ix (built on this mesh).
  void check_facet(int face, int slot, const PieceIndex& ix, Hits* hits) const;
  void check_subsegment(int id, const PieceIndex& ix, Hits* hits) const;
  // Bulk insertion: while set, find() and commit() (and start()) only triangulate and keep the
  // labels, with no hits; the caller checks the subsegments and facets afterwards, once, with
  // check_subsegment and check_facet (Engine::check_inputs).
  void set_bulk(bool bulk) { bulk_ = bulk; }
  bool bulk() const { return bulk_; }

  // --- marking ------------------------------------------------------------------------------------
  void set_seeds(std::vector<int32_t> holes, std::vector<int32_t> regions) {
    holes_ = std::move(holes);
    regions_ = std::move(regions);
  }
  void mark();
  bool marked() const { return marked_; }
  bool has_unknown() const { return !unknown_.empty(); }
  // Labels every tetrahedron created since the marking with an unknown label, by flooding
  // from labelled neighbours across non-facet faces; appends the ones it labelled to `done`.
  // Falls back to mark() when some cannot be reached.
  void relabel(std::vector<int32_t>* done);
  int32_t label(int32_t t) const { return labels_[static_cast<size_t>(t)]; }
  int64_t remarks() const { return remarks_; }

 private:
  void push_face_hits(int32_t t, int f, int by_point, Hits* hits);
  bool facet_face(int32_t t, int f) const;  // is face f of t a facet?
  int rank_in_faces(int v, int f) const;     // position of face f in v's list (nfaces if absent)
  // The checks of check_facet / check_subsegment once the piece is looked up: packed is the
  // face 4t + f holding the triangle (or -1), t0 a tetrahedron on the subsegment (or NO_TET).
  void check_facet_found(int face, int slot, int a, int b, int c, int32_t packed, Hits* hits) const;
  void check_subsegment_found(int id, int32_t t0, Hits* hits) const;
  void ensure_labels() {
    if (labels_.size() < static_cast<size_t>(tri_.num_slots())) labels_.resize(static_cast<size_t>(tri_.num_slots()), LABEL_UNKNOWN);
  }

  const PointStore& ps_;
  const Features& feat_;
  VertexTable& vt_;
  const EdgeMeshes& em_;
  const std::vector<std::unique_ptr<FaceMesh>>& faces_;
  const FacetTriangles& facet_tris_;
  Triangulation3D tri_;
  std::vector<int32_t> waiting_;
  int pending_ = -1;
  bool label_safe_ = true;
  bool bulk_ = false;

  SlotArray<int32_t> labels_;  // per slot of tri_ (grows with it, without copies: slot_array.hpp)
  std::vector<int32_t> holes_, regions_;  // store ids of the seeds
  std::vector<int32_t> unknown_;          // tetrahedra created with an unknown label
  bool marked_ = false;
  int64_t remarks_ = 0;
  std::vector<int32_t> stack_, new_labels_;
  std::vector<uint32_t> sub_stamp_;  // find(): per subsegment id, the find() that met it last
  uint32_t sub_stamp_now_ = 0;
  // commit(): the triangles at the new point p of the face meshes holding it.
  struct StarTri {
    uint64_t key;      // the pair (x, y) of its other vertices
    int32_t face, slot, x, y;
    bool in;           // labelled other than "out" (a facet of the 3D mesh when present)
    bool present;      // a face of the 3D mesh
  };
  std::vector<StarTri> star_tris_;
};

}  // namespace incremesh
