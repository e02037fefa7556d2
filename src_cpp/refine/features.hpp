// features.hpp: the input's polytopes as the refinement sees them (Definition 2.1), and the
// protection of small input angles.
//
// Owns: the input edges (segments and facet polygon edges, each once) with the facets that
// contain them, the input facets with their exact frames and projection planes, the
// per-vertex incidences, and the small-angle classification that keeps the refinement
// finite on inputs outside Theorem 5.2's hypotheses (Section 6, "inputs with small angles").
//
// Small angles. Two non-disjoint features A and B "meet at a small angle" when
//   - A and B are input edges sharing an input vertex z, and the angle between them at z is
//     below the threshold;
//   - (3D) A is an input edge and B a facet sharing an input vertex z, A not in B's plane
//     (decided exactly), and the angle between A and B's plane is below the threshold;
//   - (3D) A and B are facets sharing an input edge, and the dihedral angle between them
//     there (between the half-planes holding their material) is below the threshold.
// "Below the threshold" is decided exactly (predicates/angle_threshold.hpp; for thresholds that
// are not multiples of 30 or 45 degrees, an angle within about 1e-15 of cos^2 of the threshold
// is undecided and counted as not small, the conservative side), and so is the side of an edge
// a facet's material lies on (plc/facet_region.hpp). The policy (the rule the harness re-checks
// independently, with rationals):
//   - a cell (triangle, tetrahedron, facet) over its radius-edge bound is not refined when its
//     shortest edge uw has u on a feature A, w on a feature B, u not on B, w not on A, and A, B
//     meet at a small angle (its shape is forced by that angle; Ruppert's concentric shells
//     make such cells isosceles and refining them would not end); size bounds are never
//     excused;
//   - a subsegment or (3D) a facet that is present in the mesh but encroached by a vertex lying
//     on a feature that meets its input edge or face at a small angle is left encroached: two
//     features at a small angle keep encroaching each other's pieces however fine they are cut
//     (two edges 1e-7 radians apart would need pieces as short as their distance, all along
//     them). A piece missing from the mesh is always refined: conformity is never traded;
//   - a cell (triangle, facet, tetrahedron) whose circumcentre, inserted Provisionally,
//     encroaches a subsegment of an edge that meets another feature at a small angle is not
//     refined when splitting that subsegment could only make pieces shorter than the cell's
//     shortest edge: 3/4 of its length, the longest piece a split in its middle half leaves,
//     is below that edge (Shewchuk's "terminator" for small angles, 2000). Around a small
//     angle the cluster's pieces set the local size; cutting them because of a cell they
//     already bound only feeds the cascade the angle forces (the lengths are compared exactly:
//     predicates longer_than, circumradius_below). The piece that stopped a cell
//     may be split later for another reason: the cells left this way are tried again once
//     the queue is empty (Engine::requeue_terminated), until a round inserts nothing, so the
//     excuse holds on the mesh returned;
//   - input vertices where two edges, or an edge and a facet, meet at a small angle are
//     "acute": subsegments ending there are split on concentric shells (powers of two of the
//     distance from the vertex), so that pieces of different edges around it have equal
//     lengths.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "core/point_store.hpp"
#include "refine/pair_table.hpp"
#include "refine/vertex_table.hpp"

namespace incremesh {

struct InputEdge {
  int32_t v0 = -1, v1 = -1;       // input vertex ids
  std::vector<int32_t> facets;    // facets containing the edge (3D), sorted
  // (3D) per facet of `facets`: where that facet's region lies next to the edge, in the
  // facet's region projection (InputFacet::region_axis): bit 1 on the left of v0 -> v1
  // (orient2d_projected(v0, v1, x) > 0 for x beside the edge), bit 2 on the right. Decided
  // exactly (plc/facet_region.hpp, FacetRegion::edge_sides); used for dihedral angles.
  std::vector<uint8_t> sides;
  bool in_facet(int32_t f) const {
    for (const int32_t g : facets)
      if (g == f) return true;
    return false;
  }
};

struct InputFacet {
  std::vector<std::vector<int32_t>> polygons;  // loops (>= 3), edges (2), points (1)
  std::vector<double> holes;                   // 3 per hole point in the plane
  int32_t frame[3] = {-1, -1, -1};             // three input vertices, exactly not collinear
  int axis = 2, sign = 1;                      // projection plane of its 2D mesh (triangulation2d.hpp)
  int region_axis = 2;                         // the projection InputEdge::sides are given in
  int32_t marker = 0;
};

class Features {
 public:
  // dim 2: edges are the segments, no facets. Vertices 0 .. nverts-1 of `ps` are the input.
  void build(const PointStore& ps, int dim, int nverts, std::vector<InputEdge> edges,
             std::vector<InputFacet> facets, double small_angle_deg);
  // build() in its two parts. build_structure: the edges, facets, incidences, facet frames and
  // projection planes (all that the meshes need to take the input points). classify: the
  // small-angle pairs and the acute vertices (the policy below), from the input vertices'
  // coordinates xyz (3 per vertex, the point store's values for them); it reads only what
  // build_structure wrote and writes only its own results, so it may run on another thread
  // while the meshes take the input points, as long as nothing asks the policy meanwhile.
  void build_structure(const PointStore& ps, int dim, int nverts, std::vector<InputEdge> edges,
                       std::vector<InputFacet> facets, double small_angle_deg);
  // sides (if given, one list per edge): the edges' InputEdge::sides, taken over first when
  // build_structure got the edges without them (only classify reads them).
  void classify(const double* xyz, std::vector<std::vector<uint8_t>>* sides = nullptr);
  bool classified() const { return classified_; }

  int dim() const { return dim_; }
  int nverts() const { return nverts_; }
  const std::vector<InputEdge>& edges() const { return edges_; }
  const std::vector<InputFacet>& facets() const { return facets_; }
  const std::vector<int32_t>& vertex_edges(int v) const { return vedges_[static_cast<size_t>(v)]; }
  const std::vector<int32_t>& vertex_facets(int v) const { return vfacets_[static_cast<size_t>(v)]; }
  bool acute(int v) const { return acute_[static_cast<size_t>(v)] != 0; }
  double small_angle_deg() const { return small_deg_; }

  // Feature ids: edges 0 .. E-1, facets E .. E+F-1. Fills `out` (capacity cap) with the
  // features vertex v lies on, exactly (its role tells: an input vertex lies on the edges and
  // facets listing it, a segment point on its edge and the edge's facets, a facet point on its
  // facet). Returns the count.
  int features_of(const VertexTable& vt, int v, int32_t* out, int cap) const;
  int facet_feature(int f) const { return static_cast<int>(edges_.size()) + f; }
  // 2D, Triangle's -c: a convex hull edge becomes an input edge after the input is inserted
  // (facet feature ids move up by one; there are no facets in 2D). Returns its id.
  int add_edge(int v0, int v1);

  // The policy above.
  bool any_small() const { return !partners_.empty(); }
  // How many feature pairs meet at a small angle, and how many input vertices are acute.
  int64_t num_small_pairs() const { return static_cast<int64_t>(partners_.size() / 2); }
  int64_t num_acute() const {
    int64_t k = 0;
    for (const uint8_t a : acute_) k += a;
    return k;
  }
  // Does input edge e meet another feature at a small angle?
  bool edge_in_small_pair(int e) const { return has_small_[static_cast<size_t>(e)] != 0; }
  // Does input facet f meet another feature at a small angle (a small dihedral or edge-facet
  // angle)?
  bool facet_in_small_pair(int f) const {
    return has_small_[static_cast<size_t>(facet_feature(f))] != 0;
  }
  bool small_pair(int32_t a, int32_t b) const;
  // u, w: the shortest edge. A function of the two vertices' features only (fixed once the
  // features are classified and the vertices exist), remembered per edge: a sliver's shortest
  // edge is asked about again and again (on fandisk 13,306 calls, 3,449 edges). The memo makes
  // it a writer: one thread at a time (the engine's own).
  bool excused_edge(const VertexTable& vt, int u, int w) const;
  // Vertices from n on are gone (rejected points, Engine::truncate_store): their answers are
  // forgotten, as a later vertex of the same id may lie on other features.
  void forget_vertices_from(int n) {
    if (excused_max_vertex_ >= n) excused_memo_.clear(), excused_max_vertex_ = -1;
  }
  bool excused_encroachment(const VertexTable& vt, int face, int v) const;
  bool excused_segment_encroachment(const VertexTable& vt, int edge, int v) const;

 private:
  bool excused_by_feature(const VertexTable& vt, int32_t F, int v) const;
  bool excused_edge_uncached(const VertexTable& vt, int u, int w) const;
  void add_pair(int32_t a, int32_t b) {
    pending_pairs_.push_back({a, b});
    pending_pairs_.push_back({b, a});
    has_small_[static_cast<size_t>(a)] = has_small_[static_cast<size_t>(b)] = 1;
  }
  void finish_pairs();  // pending_pairs_ -> partners_
  // The features meeting feature a at a small angle, sorted.
  const int32_t* partners_begin(int32_t a) const { return partners_.data() + partner_ptr_[static_cast<size_t>(a)]; }
  const int32_t* partners_end(int32_t a) const { return partners_.data() + partner_ptr_[static_cast<size_t>(a) + 1]; }
  int dim_ = 2, nverts_ = 0;
  double small_deg_ = 60;
  bool classified_ = false;
  std::vector<InputEdge> edges_;
  std::vector<InputFacet> facets_;
  std::vector<std::vector<int32_t>> vedges_, vfacets_;
  std::vector<uint8_t> acute_;
  std::vector<uint8_t> has_small_;  // per feature: in some small pair
  mutable PairTable excused_memo_;  // excused_edge's answers: {u, w} -> 0 or 1
  mutable int excused_max_vertex_ = -1;
  // The small pairs, both ways, as sorted adjacency lists (CSR): the partners of feature a
  // are partners_[partner_ptr_[a] .. partner_ptr_[a + 1]).
  std::vector<int32_t> partner_ptr_, partners_;
  std::vector<std::pair<int32_t, int32_t>> pending_pairs_;  // during build()
};

}  // namespace incremesh
