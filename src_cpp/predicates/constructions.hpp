// constructions.hpp: the points the mesher creates, with rigorous rounding-error bounds.
//
// Steiner points are either exact by construction or rounded with a reported bound:
//   segment_midpoint_param  the mean of two segment parameters (exact whenever the sum
//                           t0 + t1 is a double, always so for midpoint-split parameters);
//   facet_circumcenter      the circumcentre of a triangle lying on a face, returned as face
//                           parameters (u, v) of the face frame (o, p, q), so the point is
//                           EXACTLY on the face's plane; (u, v) are rounded;
//   circumcenter_2d / _3d   circumcentres of a triangle (2D) and a tetrahedron (3D) in doubles.
// Each bound is computed with the dynamic ErrF filter of filters.hpp (the same analysis as the
// predicates), so it is an upper bound on the Euclidean distance between the returned point
// and the ideal one. A function returns false (and an infinite bound) when the input is
// degenerate beyond what doubles can resolve (collinear triangle, flat tetrahedron).
#pragma once

#include "predicates/predicates.hpp"

namespace incremesh {

// t = (t0 + t1) / 2 rounded; *err = |t - (t0 + t1) / 2| (0 when exact).
double segment_midpoint_param(double t0, double t1, double* err);

bool circumcenter_2d(const PointDef& a, const PointDef& b, const PointDef& c, double* out, double* err);
bool circumcenter_3d(const PointDef& a, const PointDef& b, const PointDef& c, const PointDef& d, double* out,
                     double* err);
// The circumcentre of the tetrahedron abcd from its exact points: the numerators and the
// determinant are exact (BigFloat), then each coordinate is their quotient in doubles, so out
// is within a few units in the last place of the exact circumcentre however flat the
// tetrahedron. For the rare sliver whose circumcentre in doubles (tet_measure, circumcenter_3d)
// lands outside its circumsphere. False for an exactly flat tetrahedron or a centre beyond
// doubles.
bool circumcenter_3d_exact(const PointDef& a, const PointDef& b, const PointDef& c, const PointDef& d,
                           double* out);
// Circumcentre of the triangle abc (3D points on the plane of o, p, q) as o + u (p-o) + v (q-o).
// *err bounds the distance between that face point and the exact circumcentre.
bool facet_circumcenter(const PointDef& a, const PointDef& b, const PointDef& c, const double* o, const double* p,
                        const double* q, double* u, double* v, double* err);

}  // namespace incremesh
