// constructions.cpp: Steiner point constructions with ErrF error bounds (constructions.hpp).
#include "predicates/constructions.hpp"

#include <algorithm>
#include <cmath>

#include "predicates/point_eval.hpp"

namespace incremesh {

namespace {
using detail::load_def;

inline ErrF E(double x) { return ef_input(x); }
inline double inflate(double e) { return e * (1.0 + 0x1p-40); }

// Circumcentres are equivariant under scaling, and scaling by a power of two is exact, so
// each construction runs on its points scaled by 2^k chosen to bring their spread near 1.
// This keeps the ErrF bounds meaningful for tiny and huge simplices alike (unscaled, products
// of differences near 2^-300 underflow and the absolute terms of the bound dominate).
// k is also capped so that no scaled coordinate exceeds 2^900 (no overflow).
int scale_exponent(const ErrF* const* pts, int n, int dim) {
  double spread = 0.0, mag = 0.0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < dim; ++i) {
      spread = std::fmax(spread, std::fabs(pts[j][i].v - pts[0][i].v));
      mag = std::fmax(mag, std::fabs(pts[j][i].v));
    }
  if (!(spread > 0.0) || !std::isfinite(spread) || !std::isfinite(mag)) return 0;
  int k = -std::ilogb(spread);
  k = std::min(k, 900 - std::ilogb(mag));
  return k;
}

inline ErrF scaled(const ErrF& x, int k) {
  // Exact for the value (no overflow by the cap above); the bound is rounded up by one
  // subnormal unit in case the scaling of e underflows.
  return {std::ldexp(x.v, k), std::ldexp(x.e, k) + (k < 0 ? 0x1p-1074 : 0.0)};
}
inline void scale_points(ErrF* const* pts, int n, int dim, int k) {
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < dim; ++i) pts[j][i] = scaled(pts[j][i], k);
}

// Circumcentre offset from a of triangle (a, b, c) in 3D, in ErrF.
void tri_circumcenter_offset(const ErrF* A, const ErrF* B, const ErrF* C, ErrF* X) {
  const ErrF bx = B[0] - A[0], by = B[1] - A[1], bz = B[2] - A[2];
  const ErrF cx = C[0] - A[0], cy = C[1] - A[1], cz = C[2] - A[2];
  const ErrF nx = by * cz - bz * cy, ny = bz * cx - bx * cz, nz = bx * cy - by * cx;
  const ErrF b2 = bx * bx + by * by + bz * bz;
  const ErrF c2 = cx * cx + cy * cy + cz * cz;
  const ErrF n2 = nx * nx + ny * ny + nz * nz;
  const ErrF den = E(2.0) * n2;
  X[0] = (b2 * (cy * nz - cz * ny) + c2 * (ny * bz - nz * by)) / den;
  X[1] = (b2 * (cz * nx - cx * nz) + c2 * (nz * bx - nx * bz)) / den;
  X[2] = (b2 * (cx * ny - cy * nx) + c2 * (nx * by - ny * bx)) / den;
}
}  // namespace

double segment_midpoint_param(double t0, double t1, double* err) {
  // two-sum: s + r == t0 + t1 exactly (Knuth), then halve (exact unless subnormal).
  const double s = t0 + t1;
  const double bv = s - t0;
  const double av = s - bv;
  const double r = (t0 - av) + (t1 - bv);
  const double t = s * 0.5;
  // |t - (t0+t1)/2| = |s/2 - t + r/2| <= |s/2 - t| + |r|/2; the halving is exact for normal s.
  // Doubling is exact, so t * 2 == s says the halving was exact.
  const double halving = (t * 2.0 == s) ? 0.0 : 0x1p-1074;
  if (err) *err = std::fabs(r) * 0.5 + halving;
  return t;
}

bool circumcenter_2d(const PointDef& a, const PointDef& b, const PointDef& c, double* out, double* err) {
  ErrF A[2], B[2], C[2];
  load_def(a, 2, A);
  load_def(b, 2, B);
  load_def(c, 2, C);
  ErrF* const pts[3] = {A, B, C};
  const int k = scale_exponent(pts, 3, 2);
  scale_points(pts, 3, 2, k);
  const ErrF bx = B[0] - A[0], by = B[1] - A[1];
  const ErrF cx = C[0] - A[0], cy = C[1] - A[1];
  const ErrF b2 = bx * bx + by * by, c2 = cx * cx + cy * cy;
  const ErrF den = E(2.0) * (bx * cy - by * cx);
  const ErrF X[2] = {scaled(A[0] + (cy * b2 - by * c2) / den, -k), scaled(A[1] + (bx * c2 - cx * b2) / den, -k)};
  out[0] = X[0].v;
  out[1] = X[1].v;
  const double e = inflate(X[0].e + X[1].e);
  if (err) *err = e;
  return std::isfinite(e) && std::isfinite(out[0]) && std::isfinite(out[1]);
}

bool circumcenter_3d(const PointDef& a, const PointDef& b, const PointDef& c, const PointDef& d, double* out,
                     double* err) {
  ErrF A[3], B[3], C[3], D[3];
  load_def(a, 3, A);
  load_def(b, 3, B);
  load_def(c, 3, C);
  load_def(d, 3, D);
  ErrF* const pts[4] = {A, B, C, D};
  const int k = scale_exponent(pts, 4, 3);
  scale_points(pts, 4, 3, k);
  ErrF bv[3], cv[3], dv[3];
  for (int i = 0; i < 3; ++i) {
    bv[i] = B[i] - A[i];
    cv[i] = C[i] - A[i];
    dv[i] = D[i] - A[i];
  }
  auto cross = [](const ErrF* u, const ErrF* w, ErrF* r) {
    r[0] = u[1] * w[2] - u[2] * w[1];
    r[1] = u[2] * w[0] - u[0] * w[2];
    r[2] = u[0] * w[1] - u[1] * w[0];
  };
  ErrF cd[3], db[3], bc[3];
  cross(cv, dv, cd);
  cross(dv, bv, db);
  cross(bv, cv, bc);
  const ErrF b2 = bv[0] * bv[0] + bv[1] * bv[1] + bv[2] * bv[2];
  const ErrF c2 = cv[0] * cv[0] + cv[1] * cv[1] + cv[2] * cv[2];
  const ErrF d2 = dv[0] * dv[0] + dv[1] * dv[1] + dv[2] * dv[2];
  const ErrF den = E(2.0) * (bv[0] * cd[0] + bv[1] * cd[1] + bv[2] * cd[2]);
  double e = 0.0;
  bool ok = true;
  for (int i = 0; i < 3; ++i) {
    const ErrF X = scaled(A[i] + (b2 * cd[i] + c2 * db[i] + d2 * bc[i]) / den, -k);
    out[i] = X.v;
    e += X.e;
    ok = ok && std::isfinite(X.v);
  }
  e = inflate(e);
  if (err) *err = e;
  return ok && std::isfinite(e);
}

bool circumcenter_3d_exact(const PointDef& a, const PointDef& b, const PointDef& c, const PointDef& d,
                           double* out) {
  BigFloat P[4][3];
  load_def(a, 3, P[0]);
  load_def(b, 3, P[1]);
  load_def(c, 3, P[2]);
  load_def(d, 3, P[3]);
  // Scaled by 2^k (exact) so that the differences are near 1: their products of degree 4
  // neither underflow nor overflow when converted to doubles.
  double spread = 0.0;
  for (int j = 1; j < 4; ++j)
    for (int i = 0; i < 3; ++i) spread = std::fmax(spread, std::fabs((P[j][i] - P[0][i]).to_double()));
  if (!(spread > 0.0) || !std::isfinite(spread)) return false;
  const int k = std::clamp(-std::ilogb(spread), -900, 900);
  const BigFloat scale(std::ldexp(1.0, k));
  BigFloat v[3][3];
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) v[j][i] = (P[j + 1][i] - P[0][i]) * scale;
  auto cross = [](const BigFloat* u, const BigFloat* w, BigFloat* r) {
    r[0] = u[1] * w[2] - u[2] * w[1];
    r[1] = u[2] * w[0] - u[0] * w[2];
    r[2] = u[0] * w[1] - u[1] * w[0];
  };
  BigFloat cd[3], db[3], bc[3];
  cross(v[1], v[2], cd);
  cross(v[2], v[0], db);
  cross(v[0], v[1], bc);
  BigFloat sq[3];
  for (int j = 0; j < 3; ++j) sq[j] = v[j][0] * v[j][0] + v[j][1] * v[j][1] + v[j][2] * v[j][2];
  const BigFloat det = v[0][0] * cd[0] + v[0][1] * cd[1] + v[0][2] * cd[2];
  if (det.is_zero()) return false;
  const double den = 2.0 * det.to_double();
  for (int i = 0; i < 3; ++i) {
    const BigFloat num = sq[0] * cd[i] + sq[1] * db[i] + sq[2] * bc[i];
    // the offset from a, scaled back by 2^-k; a's own coordinate added in doubles
    out[i] = P[0][i].to_double() + std::ldexp(num.to_double() / den, -k);
    if (!std::isfinite(out[i])) return false;
  }
  return true;
}

bool facet_circumcenter(const PointDef& a, const PointDef& b, const PointDef& c, const double* o, const double* p,
                        const double* q, double* u, double* v, double* err) {
  ErrF A[3], B[3], C[3], X[3];
  load_def(a, 3, A);
  load_def(b, 3, B);
  load_def(c, 3, C);
  ErrF O[3] = {E(o[0]), E(o[1]), E(o[2])}, Pp[3] = {E(p[0]), E(p[1]), E(p[2])}, Q[3] = {E(q[0]), E(q[1]), E(q[2])};
  // (u, v) are invariant under a common scaling of the triangle and the frame.
  ErrF* const pts[6] = {A, B, C, O, Pp, Q};
  const int k = scale_exponent(pts, 6, 3);
  scale_points(pts, 6, 3, k);
  tri_circumcenter_offset(A, B, C, X);
  // Position relative to the frame origin o: (a - o) + X.
  ErrF R[3], e1[3], e2[3];
  for (int i = 0; i < 3; ++i) {
    R[i] = (A[i] - O[i]) + X[i];
    e1[i] = Pp[i] - O[i];
    e2[i] = Q[i] - O[i];
  }
  // Solve R = u e1 + v e2 in the coordinate plane most parallel to the face (drop the axis
  // of the largest normal component). The choice of axis only affects accuracy, never
  // correctness: the bound below is computed for whichever axis is chosen.
  const double n[3] = {e1[1].v * e2[2].v - e1[2].v * e2[1].v, e1[2].v * e2[0].v - e1[0].v * e2[2].v,
                       e1[0].v * e2[1].v - e1[1].v * e2[0].v};
  int axis = 0;
  if (std::fabs(n[1]) > std::fabs(n[axis])) axis = 1;
  if (std::fabs(n[2]) > std::fabs(n[axis])) axis = 2;
  const int i = axis == 0 ? 1 : 0, j = axis == 2 ? 1 : 2;
  const ErrF det = e1[i] * e2[j] - e1[j] * e2[i];
  const ErrF U = (R[i] * e2[j] - R[j] * e2[i]) / det;
  const ErrF V = (e1[i] * R[j] - e1[j] * R[i]) / det;
  *u = U.v;
  *v = V.v;
  // |face point - circumcentre| <= |u - u*| |e1| + |v - v*| |e2|, with |e_k| bounded by the
  // sum of absolute components (plus their own error bounds).
  double n1 = 0.0, n2 = 0.0;
  for (int k = 0; k < 3; ++k) {
    n1 += std::fabs(e1[k].v) + e1[k].e;
    n2 += std::fabs(e2[k].v) + e2[k].e;
  }
  // n1, n2 are in scaled units: scale the distance bound back (rounded up for underflow).
  const double e = std::ldexp(inflate(U.e * n1 + V.e * n2), -k) + (k > 0 ? 0x1p-1074 : 0.0);
  if (err) *err = e;
  return std::isfinite(e) && std::isfinite(*u) && std::isfinite(*v);
}

}  // namespace incremesh
