// plc.hpp: the library's input model, a piecewise linear complex (Definition 2.1 of the
// paper), mirroring harness.plc.PLC, with the exact checks and the containment relations the
// meshers need, computed once. This is the library's own door: every geometric question is
// decided by the predicate layer (predicates/predicates.hpp), never with a tolerance. The
// harness validates inputs independently (harness/validate.py, exact rationals).
//
// analyze_plc checks, in this order (the first problem found is returned, with a status, a
// message naming the features and their ids):
//   1. coordinates finite and within the predicates' range (|x| <= 2^100); every index in
//      range; no empty facet or polygon;
//   2. no duplicate vertices (exact equality), no zero-length edge, no segment given twice,
//      no two facets with the same vertex set;
//   3. every facet with >= 3 distinct vertices, not all collinear, all of them exactly
//      coplanar (orient3d against the facet's frame);
//   4. no improper intersection (intersections.hpp): a vertex inside an edge or a facet that
//      does not list it, two edges crossing or overlapping, an edge crossing a facet or
//      running through its interior, two coplanar facets overlapping.
// Facets are TetGen's: a list of polygons (a loop of >= 3 vertices, a 2-vertex polygon is an
// edge inside the facet, a 1-vertex polygon an isolated vertex of the facet) and hole points;
// the region of a facet is described in facet_region.hpp.
//
// Relations: for every edge (input segment or facet polygon edge) the facets it bounds, for
// every vertex the edges and facets it belongs to, and for every facet its exact frame: three
// of its vertices, not collinear, chosen deterministically (the first vertex, then the
// farthest one from it, then the one farthest from their line, measured in doubles — the
// choice only affects conditioning; non-collinearity of the chosen triple is decided exactly)
// and the coordinate axis whose dropping projects the facet's plane one-to-one (the axis of
// the largest normal component; orient2d_projected with that axis is exact on the facet).
// Face points of a facet are defined on its frame (core/point_store.hpp).
//
// The input angles of Theorem 5.2 are classified by classify_angles (angles.hpp).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace incremesh {

struct PlcFacet {
  std::vector<std::vector<int32_t>> polygons;  // loops (>= 3), edges (2) or points (1)
  std::vector<double> holes;                   // 3 per hole point, in the facet's plane
  int32_t marker = 0;
  int32_t frame[3] = {-1, -1, -1};  // filled by analyze_plc
  int8_t axis = -1;                 // filled by analyze_plc: the coordinate dropped to project
};

struct Plc {
  int dim = 3;
  std::vector<double> xyz;        // dim doubles per vertex
  std::vector<int32_t> segments;  // 2 per segment
  std::vector<PlcFacet> facets;   // 3D only
  int n_vertices() const { return dim ? static_cast<int>(xyz.size()) / dim : 0; }
  const double* point(int32_t v) const { return &xyz[static_cast<size_t>(v) * static_cast<size_t>(dim)]; }
};

enum class PlcStatus {
  Ok = 0,
  NonFinite,
  OutOfRange,
  BadIndex,
  DuplicateVertex,
  ZeroLengthEdge,
  DegenerateFacet,
  NonPlanarFacet,
  DuplicateSegment,       // one segment given twice
  DuplicateFacet,         // two facets with the same vertex set
  VertexInEdge,           // a vertex in the relative interior of an edge
  VertexInFacet,          // a vertex in the interior of a facet that does not list it
  SegmentsIntersect,      // two input segments cross or overlap
  SegmentFacetIntersect,  // a segment meets a facet (its interior, or an edge of it) improperly
  FacetsIntersect,        // two facets (or one facet with itself) meet improperly, or overlap
};
const char* plc_status_name(PlcStatus s);

// The kinds of feature a failure names. An edge is reported as the input segment it is, or
// else as an edge of the (first) facet listing it.
enum class PlcFeatureKind : int8_t { None = 0, Vertex, Segment, Facet };
const char* plc_feature_kind_name(PlcFeatureKind k);

struct PlcFeature {
  PlcFeatureKind kind = PlcFeatureKind::None;
  int32_t id = -1;
};

struct PlcEdge {
  int32_t a, b;                 // a < b
  int32_t segment = -1;         // index of the input segment, or -1 (a facet edge only)
  std::vector<int32_t> facets;  // facets whose polygons contain this edge (sorted)
};

struct PlcRelations {
  std::vector<PlcEdge> edges;                          // sorted by (a, b)
  std::vector<std::vector<int32_t>> vertex_edges;      // per vertex: edge ids
  std::vector<std::vector<int32_t>> vertex_facets;     // per vertex: facet ids
  std::vector<int8_t> containing_dim;                  // per vertex (Definition 2.2): 0 for input vertices
};

struct PlcResult {
  PlcStatus status = PlcStatus::Ok;
  std::string message;  // names the offending element(s)
  // Ids involved, as in the message (vertices, segments, facets; see each status). For the
  // intersection statuses: element and other are the ids of features a and b.
  int32_t element = -1, other = -1, extra = -1;
  PlcFeature a, b;      // the two features of an intersection failure (kinds and ids)
  int32_t edge_a = -1, edge_b = -1;  // the relation edges involved, when edges are (index into rel.edges)
  // False when a time limit stopped the intersection check before it finished: the status is
  // then Ok but the input is not certified; `message` says where it stopped.
  bool complete = true;
};

struct PlcCheckOptions {
  bool intersections = true;  // stage 4 (the improper-intersection check)
  double time_limit = -1;     // seconds for stage 4; <= 0: none
};

class FacetRegions;  // plc/facet_region.hpp

// Checks `plc` exactly, fills the facets' frames and axes and `rel`. Stops at the first problem.
// `regions` (optional, made for this `plc`): the facet regions stage 4 builds are kept there
// for the caller's later queries (classify_angles, the mesher).
PlcResult analyze_plc(Plc& plc, PlcRelations* rel, const PlcCheckOptions& opt, FacetRegions* regions = nullptr);
inline PlcResult analyze_plc(Plc& plc, PlcRelations* rel) { return analyze_plc(plc, rel, PlcCheckOptions()); }

// Stage 4 alone, on a PLC that passed stages 1-3 (frames and axes filled) with its relations.
// `pause` (optional) is called between the tree builds and every few thousand pair tests: a
// caller's chance to do other work on the same thread (mesh3d serves the engine's shares of
// work there); it must not touch `plc`, `rel` or `regions`.
PlcResult check_intersections(const Plc& plc, const PlcRelations& rel, double time_limit = -1,
                              FacetRegions* regions = nullptr, const std::function<void()>* pause = nullptr);

}  // namespace incremesh
