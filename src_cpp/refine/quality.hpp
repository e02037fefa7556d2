// quality.hpp: the measures the refinement ranks simplices by (Definition 2.3: radius-edge
// ratio), computed in doubles from the rounded positions.
//
// These are measures, not predicates: they order the queue and screen which simplices are
// queued at all (a simplex the doubles put within a relative 2^-20 of its bound is queued).
// Whether a simplex is over its bound is decided exactly, by the predicates radius_edge_over,
// volume_over, triangle_radius_edge_over and area_over (refine/engine.cpp, before
// Engine::bad_triangle). They never decide a combinatorial question of the triangulations.
#pragma once

#include <algorithm>
#include <cmath>

namespace incremesh {

struct CellMeasure {
  double r2 = 0;     // (circumradius / shortest edge)^2; +inf for a degenerate simplex
  double size2 = 0;  // area^2 (triangle) or volume^2 (tetrahedron): compare with a bound^2
};

// A planar triangle (the first two coordinates).
inline CellMeasure triangle_measure_2d(const double* A, const double* B, const double* C) {
  const double ab = (B[0] - A[0]) * (B[0] - A[0]) + (B[1] - A[1]) * (B[1] - A[1]);
  const double bc = (C[0] - B[0]) * (C[0] - B[0]) + (C[1] - B[1]) * (C[1] - B[1]);
  const double ca = (A[0] - C[0]) * (A[0] - C[0]) + (A[1] - C[1]) * (A[1] - C[1]);
  const double cross = (B[0] - A[0]) * (C[1] - A[1]) - (B[1] - A[1]) * (C[0] - A[0]);
  CellMeasure r;
  const double lmin = std::min(ab, std::min(bc, ca));
  const double n2 = cross * cross;
  r.r2 = n2 > 0 ? (ab * bc * ca / lmin) / (4.0 * n2) : HUGE_VAL;
  r.size2 = 0.25 * n2;
  return r;
}

// A triangle in 3D (z = 0 for planar meshes).
inline CellMeasure triangle_measure(const double* A, const double* B, const double* C) {
  const double* P[3] = {A, B, C};
  double l2[3];  // l2[i]: squared length of the edge opposite vertex i
  for (int i = 0; i < 3; ++i) {
    const double* X = P[(i + 1) % 3];
    const double* Y = P[(i + 2) % 3];
    l2[i] = (X[0] - Y[0]) * (X[0] - Y[0]) + (X[1] - Y[1]) * (X[1] - Y[1]) + (X[2] - Y[2]) * (X[2] - Y[2]);
  }
  const double ux = B[0] - A[0], uy = B[1] - A[1], uz = B[2] - A[2];
  const double vx = C[0] - A[0], vy = C[1] - A[1], vz = C[2] - A[2];
  const double nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
  const double n2 = nx * nx + ny * ny + nz * nz;  // (2 area)^2
  int m = 0;
  for (int i = 1; i < 3; ++i)
    if (l2[i] < l2[m]) m = i;
  CellMeasure r;
  // R = abc / (4 area): R^2 / lmin^2 = (product of the two longer squared edges) / (4 (2A)^2 / 4)
  r.r2 = n2 > 0 ? (l2[0] * l2[1] * l2[2] / l2[m]) / (4.0 * n2) : HUGE_VAL;
  r.size2 = 0.25 * n2;
  return r;
}

// A tetrahedron; also returns its circumcentre in cc when asked (doubles).
inline CellMeasure tet_measure(const double* A, const double* B, const double* C, const double* D,
                               double* cc = nullptr) {
  const double b[3] = {B[0] - A[0], B[1] - A[1], B[2] - A[2]};
  const double c[3] = {C[0] - A[0], C[1] - A[1], C[2] - A[2]};
  const double d[3] = {D[0] - A[0], D[1] - A[1], D[2] - A[2]};
  const double b2 = b[0] * b[0] + b[1] * b[1] + b[2] * b[2];
  const double c2 = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
  const double d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  // cross products
  const double cd[3] = {c[1] * d[2] - c[2] * d[1], c[2] * d[0] - c[0] * d[2], c[0] * d[1] - c[1] * d[0]};
  const double db[3] = {d[1] * b[2] - d[2] * b[1], d[2] * b[0] - d[0] * b[2], d[0] * b[1] - d[1] * b[0]};
  const double bc[3] = {b[1] * c[2] - b[2] * c[1], b[2] * c[0] - b[0] * c[2], b[0] * c[1] - b[1] * c[0]};
  const double det = b[0] * cd[0] + b[1] * cd[1] + b[2] * cd[2];  // 6 volume (signed)
  double o[3];
  for (int k = 0; k < 3; ++k) o[k] = (b2 * cd[k] + c2 * db[k] + d2 * bc[k]) / (2.0 * det);
  const double R2 = o[0] * o[0] + o[1] * o[1] + o[2] * o[2];
  const double* P[4] = {A, B, C, D};
  double lmin = HUGE_VAL;
  CellMeasure r;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) {
      const double* X = P[i];
      const double* Y = P[j];
      const double l = (X[0] - Y[0]) * (X[0] - Y[0]) + (X[1] - Y[1]) * (X[1] - Y[1]) + (X[2] - Y[2]) * (X[2] - Y[2]);
      lmin = std::min(lmin, l);
    }
  r.r2 = det != 0 && std::isfinite(R2) ? R2 / lmin : HUGE_VAL;
  r.size2 = det * det / 36.0;
  if (cc != nullptr)
    for (int k = 0; k < 3; ++k) cc[k] = A[k] + o[k];
  return r;
}

}  // namespace incremesh
