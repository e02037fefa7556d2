// formulas.hpp: each predicate's polynomial, written once, generic in the number type.
//
// The same template is instantiated three times: with StaticF (semi-static filter on input
// points), ErrF (dynamic filter on implicit points) and BigFloat (exact stage); see
// filters.hpp and bigfloat.hpp. Keeping one expression per predicate means the filters and
// the exact stage cannot disagree about what is being computed. Inputs are coordinate
// arrays of the number type; every polynomial starts from coordinate differences (the
// StaticF analysis treats differences of inputs as its leaves).
//
// Sign conventions (the public meaning is in predicates.hpp):
//   orient2d_expr   = det[b - a; c - a]                      (> 0: a, b, c counterclockwise)
//   orient3d_expr   = det[b - a; c - a; d - a]               (rows)
//   incircle_expr   = det[a-d, |a-d|^2; b-d, ..; c-d, ..]    (> 0: d inside when a, b, c ccw)
//   incircle_metric_expr  the same in plane coordinates with the plane's metric (below)
//   insphere_expr   = det[a-e, |a-e|^2; ...; d-e, ..]        (< 0: e inside when orient3d > 0)
//   segment_ball_expr  = (p - a).(p - b)                     (< 0: p inside the diametral ball)
//   triangle_ball_expr = |p'|^2 |n|^2 - p'.(|b'|^2 (c' x n) + |c'|^2 (n x b')),
//       with b' = b - a, c' = c - a, p' = p - a, n = b' x c'; this is |n|^2 (|p - X|^2 - R^2)
//       for X, R the circumcentre and circumradius of abc (the centre formula
//       X - a = (|b'|^2 (c' x n) + |c'|^2 (n x b')) / (2 |n|^2)), so < 0: p strictly inside.
#pragma once

namespace incremesh {
namespace formulas {

template <class T>
constexpr auto orient2d_expr(const T* a, const T* b, const T* c) {
  const auto bax = b[0] - a[0], bay = b[1] - a[1];
  const auto cax = c[0] - a[0], cay = c[1] - a[1];
  return bax * cay - bay * cax;
}

template <class T>
constexpr auto orient3d_expr(const T* a, const T* b, const T* c, const T* d) {
  const auto ux = b[0] - a[0], uy = b[1] - a[1], uz = b[2] - a[2];
  const auto vx = c[0] - a[0], vy = c[1] - a[1], vz = c[2] - a[2];
  const auto wx = d[0] - a[0], wy = d[1] - a[1], wz = d[2] - a[2];
  return ux * (vy * wz - vz * wy) + (uy * (vz * wx - vx * wz) + uz * (vx * wy - vy * wx));
}

template <class T>
constexpr auto incircle_expr(const T* a, const T* b, const T* c, const T* d) {
  const auto adx = a[0] - d[0], ady = a[1] - d[1];
  const auto bdx = b[0] - d[0], bdy = b[1] - d[1];
  const auto cdx = c[0] - d[0], cdy = c[1] - d[1];
  const auto alift = adx * adx + ady * ady;
  const auto blift = bdx * bdx + bdy * bdy;
  const auto clift = cdx * cdx + cdy * cdy;
  return alift * (bdx * cdy - cdx * bdy) + (blift * (cdx * ady - adx * cdy) + clift * (adx * bdy - bdx * ady));
}

template <class T>
constexpr auto insphere_expr(const T* a, const T* b, const T* c, const T* d, const T* e) {
  const auto aex = a[0] - e[0], aey = a[1] - e[1], aez = a[2] - e[2];
  const auto bex = b[0] - e[0], bey = b[1] - e[1], bez = b[2] - e[2];
  const auto cex = c[0] - e[0], cey = c[1] - e[1], cez = c[2] - e[2];
  const auto dex = d[0] - e[0], dey = d[1] - e[1], dez = d[2] - e[2];
  // 2x2 minors of the (x, y) columns.
  const auto ab = aex * bey - bex * aey;
  const auto bc = bex * cey - cex * bey;
  const auto cd = cex * dey - dex * cey;
  const auto da = dex * aey - aex * dey;
  const auto ac = aex * cey - cex * aey;
  const auto bd = bex * dey - dex * bey;
  // 3x3 minors of the (x, y, z) columns, rows omitting one point each.
  const auto abc = aez * bc - bez * ac + cez * ab;
  const auto bcd = bez * cd - cez * bd + dez * bc;
  const auto cda = cez * da + dez * ac + aez * cd;
  const auto dab = dez * ab + aez * bd + bez * da;
  const auto alift = aex * aex + aey * aey + aez * aez;
  const auto blift = bex * bex + bey * bey + bez * bez;
  const auto clift = cex * cex + cey * cey + cez * cez;
  const auto dlift = dex * dex + dey * dey + dez * dez;
  // Laplace expansion along the lifted column: det = -alift bcd + blift cda - clift dab + dlift abc.
  return (dlift * abc - clift * dab) + (blift * cda - alift * bcd);
}

// incircle_expr of four points of a plane o + s e1 + t e2 given by their plane coordinates
// (s, t) (the first two of each), with the plane's own metric: the lift of a difference
// (ds, dt) is |ds e1 + dt e2|^2 = ds (g11 ds + g12 dt) + dt (g12 ds + g22 dt), g the Gram
// matrix of e1, e2. Its sign is the in-plane incircle test of the four points of 3D space.
template <class T, class G>
constexpr auto incircle_metric_expr(const T* a, const T* b, const T* c, const T* d, const G& g11, const G& g12,
                                    const G& g22) {
  const auto adx = a[0] - d[0], ady = a[1] - d[1];
  const auto bdx = b[0] - d[0], bdy = b[1] - d[1];
  const auto cdx = c[0] - d[0], cdy = c[1] - d[1];
  const auto alift = adx * (g11 * adx + g12 * ady) + ady * (g12 * adx + g22 * ady);
  const auto blift = bdx * (g11 * bdx + g12 * bdy) + bdy * (g12 * bdx + g22 * bdy);
  const auto clift = cdx * (g11 * cdx + g12 * cdy) + cdy * (g12 * cdx + g22 * cdy);
  return alift * (bdx * cdy - cdx * bdy) + (blift * (cdx * ady - adx * cdy) + clift * (adx * bdy - bdx * ady));
}

template <class T>
constexpr auto segment_ball2_expr(const T* a, const T* b, const T* p) {
  return (p[0] - a[0]) * (p[0] - b[0]) + (p[1] - a[1]) * (p[1] - b[1]);
}

template <class T>
constexpr auto segment_ball3_expr(const T* a, const T* b, const T* p) {
  return (p[0] - a[0]) * (p[0] - b[0]) + ((p[1] - a[1]) * (p[1] - b[1]) + (p[2] - a[2]) * (p[2] - b[2]));
}

// The normal n = (b - a) x (c - a), used to detect collinear a, b, c.
template <class T>
constexpr void triangle_normal(const T* a, const T* b, const T* c, T* n) {
  const auto bx = b[0] - a[0], by = b[1] - a[1], bz = b[2] - a[2];
  const auto cx = c[0] - a[0], cy = c[1] - a[1], cz = c[2] - a[2];
  n[0] = by * cz - bz * cy;
  n[1] = bz * cx - bx * cz;
  n[2] = bx * cy - by * cx;
}

template <class T>
constexpr auto triangle_ball_expr(const T* a, const T* b, const T* c, const T* p) {
  const auto bx = b[0] - a[0], by = b[1] - a[1], bz = b[2] - a[2];
  const auto cx = c[0] - a[0], cy = c[1] - a[1], cz = c[2] - a[2];
  const auto px = p[0] - a[0], py = p[1] - a[1], pz = p[2] - a[2];
  const auto nx = by * cz - bz * cy, ny = bz * cx - bx * cz, nz = bx * cy - by * cx;
  const auto b2 = bx * bx + by * by + bz * bz;
  const auto c2 = cx * cx + cy * cy + cz * cz;
  const auto p2 = px * px + py * py + pz * pz;
  const auto n2 = nx * nx + ny * ny + nz * nz;
  // w = |b'|^2 (c' x n) + |c'|^2 (n x b')
  const auto wx = b2 * (cy * nz - cz * ny) + c2 * (ny * bz - nz * by);
  const auto wy = b2 * (cz * nx - cx * nz) + c2 * (nz * bx - nx * bz);
  const auto wz = b2 * (cx * ny - cy * nx) + c2 * (nx * by - ny * bx);
  return p2 * n2 - (px * wx + py * wy + pz * wz);
}

// Bounds on a tetrahedron's shape and size (the mesher's quality bounds, decided exactly).
// With u, v, w = b - a, c - a, d - a, det = u . (v x w) and N = |u|^2 (v x w) + |v|^2 (w x u)
// + |w|^2 (u x v), the circumcentre is a + N / (2 det), so R^2 = |N|^2 / (4 det^2), and for an
// edge of squared length l^2:  R^2 > B^2 l^2  <=>  |N|^2 - 4 B^2 l^2 det^2 > 0. Writes the six
// edges' terms (edges ab, ac, ad, bc, bd, cd) into S and returns det^2.
template <class T>
constexpr T radius_edge_terms(const T* a, const T* b, const T* c, const T* d, const T& bound, T* S) {
  const T u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const T v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const T w[3] = {d[0] - a[0], d[1] - a[1], d[2] - a[2]};
  const T vw[3] = {v[1] * w[2] - v[2] * w[1], v[2] * w[0] - v[0] * w[2], v[0] * w[1] - v[1] * w[0]};
  const T wu[3] = {w[1] * u[2] - w[2] * u[1], w[2] * u[0] - w[0] * u[2], w[0] * u[1] - w[1] * u[0]};
  const T uv[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  const T u2 = u[0] * u[0] + (u[1] * u[1] + u[2] * u[2]);
  const T v2 = v[0] * v[0] + (v[1] * v[1] + v[2] * v[2]);
  const T w2 = w[0] * w[0] + (w[1] * w[1] + w[2] * w[2]);
  const T det = u[0] * vw[0] + (u[1] * vw[1] + u[2] * vw[2]);
  T N[3] = {};
  for (int k = 0; k < 3; ++k) N[k] = u2 * vw[k] + (v2 * wu[k] + w2 * uv[k]);
  const T NN = N[0] * N[0] + (N[1] * N[1] + N[2] * N[2]);
  const T D2 = det * det;
  const T four = bound + bound + bound + bound;  // 4 B, exact in every number type
  const T k4 = four * bound * D2;                // 4 B^2 det^2
  const T l2[6] = {u2, v2, w2,
                   (w[0] - v[0]) * (w[0] - v[0]) + ((w[1] - v[1]) * (w[1] - v[1]) + (w[2] - v[2]) * (w[2] - v[2])),
                   (w[0] - u[0]) * (w[0] - u[0]) + ((w[1] - u[1]) * (w[1] - u[1]) + (w[2] - u[2]) * (w[2] - u[2])),
                   (v[0] - u[0]) * (v[0] - u[0]) + ((v[1] - u[1]) * (v[1] - u[1]) + (v[2] - u[2]) * (v[2] - u[2]))};
  for (int e = 0; e < 6; ++e) S[e] = NN - k4 * l2[e];
  return D2;
}

// Volume against a bound V: 36 V^2 - det^2 (< 0: the tetrahedron's volume |det| / 6 is over V).
template <class T>
constexpr T volume_bound_expr(const T* a, const T* b, const T* c, const T* d, const T& bound) {
  const T u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const T v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const T w[3] = {d[0] - a[0], d[1] - a[1], d[2] - a[2]};
  const T det = u[0] * (v[1] * w[2] - v[2] * w[1]) + (u[1] * (v[2] * w[0] - v[0] * w[2]) + u[2] * (v[0] * w[1] - v[1] * w[0]));
  const T six = bound + bound + bound + bound + bound + bound;  // 6 V
  return six * six - det * det;
}

// Radius-edge ratio of a triangle against a bound B (2D, dim = 2: the first two coordinates;
// or a triangle in 3D, dim = 3). With l_e the squared length of the edge opposite vertex e and
// n2 = (2 area)^2, the circumradius is R^2 = l_0 l_1 l_2 / (4 n2), so R > B sqrt(l_e) exactly
// when S[e] = l_(e+1) l_(e+2) - 4 B^2 n2 > 0 (dividing by l_e > 0); R exceeds B times the
// shortest edge exactly when some S[e] > 0, and equals it when the largest is 0. Returns n2.
template <class T>
inline T triangle_radius_edge_terms(int dim, const T* a, const T* b, const T* c, const T& bound, T* S) {
  T u[3], v[3], w[3];
  for (int k = 0; k < dim; ++k) {
    u[k] = b[k] - a[k];
    v[k] = c[k] - a[k];
    w[k] = c[k] - b[k];
  }
  const T nz = u[0] * v[1] - u[1] * v[0];
  T n2 = nz * nz;
  T l[3] = {w[0] * w[0] + w[1] * w[1], v[0] * v[0] + v[1] * v[1], u[0] * u[0] + u[1] * u[1]};
  if (dim == 3) {
    const T nx = u[1] * v[2] - u[2] * v[1];
    const T ny = u[2] * v[0] - u[0] * v[2];
    n2 = nx * nx + (ny * ny + n2);
    l[0] = l[0] + w[2] * w[2];
    l[1] = l[1] + v[2] * v[2];
    l[2] = l[2] + u[2] * u[2];
  }
  const T four = bound + bound + bound + bound;  // 4 B, exact in every number type
  const T k = four * bound * n2;                 // 4 B^2 n2
  for (int e = 0; e < 3; ++e) S[e] = l[(e + 1) % 3] * l[(e + 2) % 3] - k;
  return n2;
}

// Area of a planar triangle (first two coordinates) against a bound A: 4 A^2 - det^2 (< 0: the
// area |det| / 2 is over A).
template <class T>
constexpr T area_bound_expr(const T* a, const T* b, const T* c, const T& bound) {
  const T det = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
  const T two = bound + bound;  // 2 A
  return two * two - det * det;
}

// Two squared lengths against each other: kc |cd|^2 - ka |ab|^2 (dim coordinates).
template <class T>
inline T weighted_length_diff(int dim, const T* a, const T* b, const T* c, const T* d, const T& ka, const T& kc) {
  T ab = (b[0] - a[0]) * (b[0] - a[0]);
  T cd = (d[0] - c[0]) * (d[0] - c[0]);
  for (int k = 1; k < dim; ++k) {
    ab = ab + (b[k] - a[k]) * (b[k] - a[k]);
    cd = cd + (d[k] - c[k]) * (d[k] - c[k]);
  }
  return kc * cd - ka * ab;
}

// A triangle's circumradius R against a length |pq| (3D): 4 n2 |pq|^2 - l_0 l_1 l_2, with n2 =
// (2 area)^2 and l_e the squared edges (R^2 = l_0 l_1 l_2 / (4 n2)); > 0 exactly when R < |pq|.
template <class T>
inline T circumradius_length_diff(const T* a, const T* b, const T* c, const T* p, const T* q) {
  T u[3], v[3], w[3], r[3];
  for (int k = 0; k < 3; ++k) {
    u[k] = b[k] - a[k];
    v[k] = c[k] - a[k];
    w[k] = c[k] - b[k];
    r[k] = q[k] - p[k];
  }
  const T nx = u[1] * v[2] - u[2] * v[1];
  const T ny = u[2] * v[0] - u[0] * v[2];
  const T nz = u[0] * v[1] - u[1] * v[0];
  const T n2 = nx * nx + (ny * ny + nz * nz);
  const T lu = u[0] * u[0] + (u[1] * u[1] + u[2] * u[2]);
  const T lv = v[0] * v[0] + (v[1] * v[1] + v[2] * v[2]);
  const T lw = w[0] * w[0] + (w[1] * w[1] + w[2] * w[2]);
  const T lr = r[0] * r[0] + (r[1] * r[1] + r[2] * r[2]);
  const T four = n2 + n2 + n2 + n2;
  return four * lr - lu * lv * lw;
}

}  // namespace formulas
}  // namespace incremesh
