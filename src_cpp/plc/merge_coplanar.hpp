// merge_coplanar.hpp: merging the exactly coplanar triangles of a triangulated surface into
// polygonal facets, before meshing.
//
// A conforming mesh keeps every input facet's edges, so a flat face given as many triangles
// costs segment points along every edge between them; TetGen merges adjacent coplanar facets
// by default (within a tolerance). This is the exact version: two triangle facets (one
// polygon of three distinct vertices, no hole points) sharing an edge used by no other
// triangle facet are joined when they carry the same marker, the fourth point lies exactly on
// the plane of the first three (orient3d = 0) and the two triangles lie on opposite sides of
// the shared edge (orient2d_projected along an axis on which the first triangle projects
// non-degenerately), so that no fold is flattened. Each group joined so becomes one facet:
//   polygons  its boundary loops, the loop of largest projected area first, then the others
//             in the order found (by their smallest vertex id), each walked from its smallest
//             vertex towards the smaller neighbour; then every vertex of the group on no loop,
//             as a one-vertex polygon (no input vertex is lost);
//   holes     one point per inner loop: the centroid (in doubles) of the loop's ear of
//             largest area, an ear being a corner turning with the loop whose closed triangle
//             holds no other loop vertex;
//             the rounded centroid must still lie strictly inside the ear (exact test);
//   marker    the group's marker.
// A group whose boundary touches itself at a vertex (boundary degree other than 2), or with
// an inner loop without such a hole point, stays as its separate triangles.
// Every other facet is kept as it is. Every sign is decided exactly by the predicate layer
// (orient3d, orient2d_projected) and areas are compared in BigFloat, so the result is the one
// harness.io's independent Python merge computes on rationals; the tests compare the two on
// every surface of corpus/real.
#pragma once

#include <cstdint>
#include <vector>

#include "plc/plc.hpp"

namespace incremesh {

struct CoplanarMerge {
  std::vector<PlcFacet> facets;  // the output facets, in order of their first input facet
  // Per output facet f, its input facets (increasing): group_facets[group_ptr[f] ..
  // group_ptr[f + 1]).
  std::vector<int32_t> group_ptr{0}, group_facets;
};

// Precondition: every vertex index of every facet is in range (the binding checks it). A
// coordinate that is not finite or exceeds 2^100 in magnitude merges nothing (analyze_plc
// names it later). The second form takes the facets it keeps as they are from plc.
CoplanarMerge merge_coplanar(const Plc& plc);
CoplanarMerge merge_coplanar(Plc&& plc);

// The same merge of a triangulated surface given as arrays (nv vertices, 3 coordinates each;
// nf facets of one triangle each, 3 vertex ids each, valid, and a marker each), written
// straight into compressed rows (facet f's polygons poly_ptr[facet_ptr[f] .. facet_ptr[f + 1]],
// ... as analyze_plc's): the same facets, in the same order, as merge_coplanar on the Plc of
// those triangles, without a Plc's per-facet lists.
struct CoplanarRows {
  std::vector<int64_t> facet_ptr{0}, poly_ptr{0}, poly_verts, hole_ptr{0}, markers, group_ptr{0}, group_facets;
  std::vector<double> holes;  // 3 per hole point
  // Appends one output facet: its polygons, hole points (3 per point), marker and input facets.
  void add(const std::vector<std::vector<int32_t>>& polygons, const std::vector<double>& hole_xyz, int32_t marker,
           const int32_t* members, const int32_t* members_end);
  // ... a facet of one polygon and no holes, without the lists.
  void add(const int32_t* polygon, size_t n, int32_t marker, int32_t member);
};
CoplanarRows merge_coplanar_triangles(const double* xyz, int nv, const int32_t* tri, const int32_t* markers, int nf);
// A CoplanarMerge as rows (the binding's form of the Plc path).
CoplanarRows coplanar_rows(const CoplanarMerge& m);

}  // namespace incremesh
