// angles.hpp: the input angles of Theorem 5.2 (Section 5 of the paper) and whether the input
// meets its hypotheses. The theorem bounds the local feature size of the output when
//   - any two non-disjoint input segments meet at an angle theta > 60 degrees,
//   - a non-disjoint face and segment meet at an angle phi > arccos(1 / (2 sqrt 2)) (about
//     69.295 degrees),
//   - two faces meeting at a point x make, between any rays from x into each, an angle
//     > arccos(1 / (2 sqrt 2)),
//   - the dihedral angle between non-disjoint faces is at least 90 degrees.
// "Segments" are all input edges (segments and facet polygon sides), "faces" the facets.
//
// Measured here (doubles: these are measures, not decisions; the combinatorics they use —
// which facet edges surround a vertex, on which side of an edge a facet's region lies — are
// decided exactly by FacetRegion):
//   segment_segment  at every vertex, between every two edges ending there;
//   segment_facet    between an edge at vertex x and a facet through x not listing the edge:
//                    the smallest angle between the edge and a ray from x into the facet (the
//                    angle to the plane when the edge's projection points into the facet);
//   facet_facet      for two facets sharing vertex x but no edge at x: the smallest angle
//                    between a ray from x into one and a ray from x into the other;
//   dihedral         for two facets listing a common edge: the angle between their half-planes
//                    (between the directions into each region, perpendicular to the edge).
// Each minimum comes with where it is realised (`at`: a vertex, or the edge for dihedral
// angles) and the two features (`a`, `b`). NaN (and ids -1) when no such pair exists, which
// does not violate a hypothesis. segment_segment_ok (every angle > 60) and dihedral_ok (every
// dihedral angle >= 90) are decided exactly (predicates/angle_threshold.hpp), so exactly
// 60-degree angles and exactly right dihedral angles of slanted inputs are classified
// right; segment_facet_ok and facet_facet_ok compare the measured minima (doubles) with
// arccos(1 / (2 sqrt 2)); harness/validate.py decides the same two exactly, independently.
#pragma once

#include <cmath>
#include <cstdint>

#include "plc/plc.hpp"

namespace incremesh {

constexpr double kTheorem52SegmentSegmentDeg = 60.0;           // theta > 60
constexpr double kTheorem52SegmentFacetDeg = 69.29518894536457;   // phi > arccos(1 / (2 sqrt 2))
constexpr double kTheorem52FacetFacetDeg = kTheorem52SegmentFacetDeg;
constexpr double kTheorem52DihedralDeg = 90.0;                  // dihedral >= 90

struct PlcAngle {
  double degrees = NAN;
  int32_t at = -1;        // the vertex where they meet (dihedral: the edge, index into rel.edges)
  int32_t a = -1, b = -1; // segment_segment: two edges; segment_facet: edge, facet; others: two facets
};

struct PlcAngles {
  PlcAngle segment_segment, segment_facet, facet_facet, dihedral;
  bool segment_segment_ok = true, segment_facet_ok = true, facet_facet_ok = true, dihedral_ok = true;
  bool meets_hypotheses = true;  // all four
};

// `plc` and `rel` as analyze_plc leaves them on success (a valid PLC); `regions` (optional,
// made for this `plc`): facet regions to use and keep (plc/facet_region.hpp).
PlcAngles classify_angles(const Plc& plc, const PlcRelations& rel, FacetRegions* regions = nullptr);

}  // namespace incremesh
