// intersections.hpp: stage 4 of the input checks, improper intersections (Definition 2.1 of
// the paper asks the PLC to be closed under intersection: two features may meet only in
// features both of them contain). check_intersections (declared in plc.hpp) runs, in order:
//   A. a vertex in the relative interior of an edge (segment or facet polygon side);
//   B. two edges crossing at a point interior to both, or overlapping along a line;
//   C. a vertex in the interior of a facet that does not list it;
//   D. an edge crossing a facet (through its interior, ends strictly on opposite sides of its
//      plane), or lying in its plane between two of its vertices and running through its
//      interior without being listed by it;
//   E. two coplanar facets listing a common edge whose regions lie on the same side of it
//      (overlapping facets).
// Every other improper contact reduces to these: where two features meet improperly, the
// boundary of their intersection is made of points where an edge of one meets the other, and
// such a point is a vertex inside an edge or facet (A, C), a crossing of edges (B), or an edge
// passing through a facet (D) — unless the two facets share all of that boundary, which E
// catches. Candidates come from bounding-box trees (box_tree.hpp, exact boxes): a query per
// vertex (A, C), a join of the trees (B, D; on a failure, B or D runs again with a query per
// edge, so that the failure reported is the first in the edges' order); every decision is an
// exact predicate (orient2d, orient3d, orient2d_projected) or an exact comparison of
// coordinates.
//
// The pair tests below are the stage's building blocks, exposed for the self-test and for
// callers that need one answer (they assume 3D points unless dim says otherwise).
#pragma once

#include <cstdint>

#include "plc/plc.hpp"

namespace incremesh {

// x lies in the open segment (a, b) (x, a, b distinct points); dim 2 or 3.
bool in_open_segment(const double* x, const double* a, const double* b, int dim);

enum class EdgeContact : int8_t { None = 0, Cross, Overlap };
// Two edges with distinct end points: Cross when they meet at one point interior to both,
// Overlap when they share a piece of line (one of them ends inside the other: reported here
// only when they share an end point; otherwise stage A reports the end). Touching at an end
// (an end point inside the other edge) is None here, as stage A reports it.
EdgeContact edges_contact(const double* a, const double* b, const double* c, const double* d, int dim);
// Edges sharing the end point s, with other ends p and q: Overlap iff they run along one ray.
EdgeContact edges_contact_shared(const double* s, const double* p, const double* q, int dim);

}  // namespace incremesh
