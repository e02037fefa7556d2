// test_predicates_selfcheck.cpp: a C++-only self-test of the predicate layer, built with
// -DINCREMESH_CPP_TESTS=ON and run by ctest (CI runs it under ASan/UBSan). The thorough
// tests against an independent exact oracle are the Python ones (tests/test_predicates.py);
// this one checks laws that need no oracle: exact degeneracies of integer families, sign
// flips under swaps, BigFloat identities across the whole exponent range, implicit points
// exactly on their features, and static filters agreeing with the staged predicates.
#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <utility>
#include <vector>

#include "core/point_store.hpp"
#include "predicates/angle_threshold.hpp"
#include "predicates/bigfloat.hpp"
#include "predicates/constructions.hpp"
#include "predicates/lattice_int.hpp"
#include "predicates/point_eval.hpp"
#include "predicates/predicates.hpp"

#include "check.hpp"

using namespace incremesh;


static void test_bigfloat(std::mt19937_64& g) {
  std::uniform_int_distribution<int> ex(-1070, 1000);
  std::uniform_real_distribution<double> m(-1, 1);
  for (int i = 0; i < 2000; ++i) {
    const double a = std::ldexp(m(g), ex(g)), b = std::ldexp(m(g), ex(g));
    const BigFloat A(a), B(b);
    // (a + b)(a - b) == a^2 - b^2 exactly
    CHECK(((A + B) * (A - B) - (A * A - B * B)).sign() == 0);
    // sign of a - b is the sign of the real difference
    CHECK((A - B).sign() == (a > b) - (a < b));
    CHECK((A * B).sign() == ((a > 0) - (a < 0)) * ((b > 0) - (b < 0)));
  }
  // A double converts and comes back exactly (its 53 bits lie in at most three 32-bit
  // pieces), subnormals and both ends of the range included; a product's to_double is
  // within a few ulps of the exact product (truncated pieces, then one rounding each).
  int back = 0;
  for (int i = 0; i < 4000; ++i) {
    double a = std::ldexp(m(g), ex(g));
    if (i % 4 == 1) {
      const uint64_t bits = g() % (uint64_t(1) << 52);
      std::memcpy(&a, &bits, sizeof a);  // a subnormal
    }
    if (i % 4 == 2) a = std::ldexp(m(g), 1023 - static_cast<int>(g() % 8));
    back += BigFloat(a).to_double() == a && (-BigFloat(a)).to_double() == -a;
    const double b = std::ldexp(m(g), static_cast<int>(g() % 200) - 100), c = std::ldexp(m(g), static_cast<int>(g() % 200) - 100);
    const double pc = (BigFloat(b) * BigFloat(c)).to_double();
    CHECK(std::fabs(pc - b * c) <= 4 * DBL_EPSILON * std::fabs(b * c));
    // A sum of far-apart magnitudes (the shift crosses many limbs) keeps both ends exactly.
    const BigFloat far = BigFloat(std::ldexp(1.0, 700)) + BigFloat(b);
    CHECK((far - BigFloat(std::ldexp(1.0, 700)) - BigFloat(b)).is_zero());
    CHECK((far - BigFloat(b)).to_double() == std::ldexp(1.0, 700));
  }
  CHECK(back == 4000);
  CHECK((BigFloat(0x1p-1074) - BigFloat(0x1p-1074)).is_zero());
  CHECK((BigFloat(0x1p1023) * BigFloat(0x1p1023) - BigFloat(0x1p1000) * BigFloat(0x1p1000) * BigFloat(0x1p46)).is_zero());
}

// The point store keeps each implicit point's DdF coordinates (PointStore::dd_coords, read by
// the exact stages through StoreDefs): they must be exactly the point's definition evaluated in
// DdF, and explicit points have none.
static void test_dd_coords(std::mt19937_64& g) {
  std::uniform_real_distribution<double> U(-3, 3), T(0, 1);
  PointStore s(3);
  int in[6];
  for (int& v : in) {
    const double x[3] = {U(g), U(g), U(g)};
    v = s.add_input(x);
  }
  int checked = 0;
  for (int k = 0; k < 500; ++k) {
    const int a = in[k % 6], b = in[(k + 1) % 6], c = in[(k + 3) % 6];
    const int id = k % 2 == 0 ? s.add_segment_point(a, b, T(g)) : s.add_face_point(a, b, c, 0.5 * T(g), 0.5 * T(g));
    DdF kept[3], fresh[3];
    if (!s.dd_coords(id, kept)) {
      CHECK(s.is_explicit(id));
      continue;
    }
    detail::load_def(s.def(id), 3, fresh);
    for (int i = 0; i < 3; ++i)
      CHECK(kept[i].hi == fresh[i].hi && kept[i].lo == fresh[i].lo && kept[i].e == fresh[i].e);
    ++checked;
  }
  CHECK(checked > 400);
  DdF none[3];
  CHECK(!s.dd_coords(in[0], none));
}

static void test_grid_degeneracies() {
  // Any four points of an axis plane of an integer grid are coplanar; any three on a grid line collinear.
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) {
      const double a[3] = {0, 0, 3}, b[3] = {double(i), 1, 3}, c[3] = {2, double(j), 3}, d[3] = {double(i + j), 4, 3};
      CHECK(orient3d(a, b, c, d) == 0);
      const double p[2] = {double(i), 0}, q[2] = {double(j + 7), 0}, r[2] = {-3.0, 0};
      CHECK(orient2d(p, q, r) == 0);
    }
  // Cospherical: integer points with x^2 + y^2 + z^2 = 81 (Pythagorean quadruples).
  const double s[6][3] = {{9, 0, 0}, {0, 9, 0}, {0, 0, 9}, {1, 4, 8}, {-4, 8, -1}, {7, -4, 4}};
  CHECK(insphere(s[0], s[1], s[2], s[3], s[4]) == 0);
  CHECK(insphere(s[0], s[1], s[3], s[4], s[5]) == 0);
  const double centre[3] = {0, 0, 0}, far[3] = {9, 9, 9};
  CHECK(insphere(s[0], s[1], s[2], s[3], centre) == 1);
  CHECK(insphere(s[1], s[0], s[2], s[3], centre) == 1);  // orientation-independent
  CHECK(insphere(s[0], s[1], s[2], s[3], far) == -1);
  // Cocircular: 5^2 = 3^2 + 4^2.
  const double c0[2] = {5, 0}, c1[2] = {3, 4}, c2[2] = {-4, 3}, c3[2] = {0, -5}, o[2] = {0, 0};
  CHECK(incircle(c0, c1, c2, c3) == 0);
  CHECK(incircle(c0, c1, c2, o) == 1);
  CHECK(incircle(c1, c0, c2, o) == 1);
  const double l0[2] = {0, 0}, l1[2] = {1, 1}, l2[2] = {2, 2};
  CHECK(incircle(l0, l1, l2, o) == 0);  // collinear first arguments: no circle
}

static void test_swaps(std::mt19937_64& g) {
  std::uniform_real_distribution<double> U(-1, 1);
  for (int i = 0; i < 1000; ++i) {
    double p[5][3];
    for (auto& q : p)
      for (double& x : q) x = U(g);
    CHECK(orient3d(p[0], p[1], p[2], p[3]) == -orient3d(p[1], p[0], p[2], p[3]));
    CHECK(orient2d(p[0], p[1], p[2]) == -orient2d(p[0], p[2], p[1]));
    CHECK(insphere(p[0], p[1], p[2], p[3], p[4]) == insphere(p[2], p[1], p[0], p[3], p[4]));
    CHECK(encroaches_segment(3, p[0], p[1], p[2]) == encroaches_segment(3, p[1], p[0], p[2]));
    CHECK(encroaches_triangle(p[0], p[1], p[2], p[3]) == encroaches_triangle(p[1], p[2], p[0], p[3]));
  }
}

static void test_implicit_points(std::mt19937_64& g) {
  std::uniform_real_distribution<double> U(-1, 1);
  PointStore s(3);
  const double O[3] = {0.1, 0.2, 0.3}, P[3] = {1.7, -0.4, 0.9}, Q[3] = {-0.3, 1.1, 2.5};
  const int o = s.add_input(O), p = s.add_input(P), q = s.add_input(Q);
  int fp[4];
  for (int& f : fp) f = s.add_face_point(o, p, q, U(g), U(g));
  CHECK(orient3d(s, fp[0], fp[1], fp[2], fp[3]) == 0);  // four face points of one frame: coplanar
  CHECK(orient3d(s, o, p, q, fp[0]) == 0);
  const int sp = s.add_segment_point(o, p, 1.0 / 3.0);
  CHECK(orient3d(s, o, p, q, sp) == 0);  // a segment point of an edge of the face lies on it
  CHECK(orient2d_projected(s, o, p, sp, 2) == 0);
  // A facet circumcentre lies exactly on the face.
  double u = 0, v = 0, err = 0;
  CHECK(facet_circumcenter(s.def(fp[0]), s.def(fp[1]), s.def(fp[2]), O, P, Q, &u, &v, &err));
  const int cc = s.add_face_point(o, p, q, u, v);
  CHECK(orient3d(s, o, p, q, cc) == 0);
  CHECK(err < 1e-10);
}

static void test_static_filters(std::mt19937_64& g) {
  std::uniform_int_distribution<int> I(0, 9);
  const StaticBounds sb = static_bounds_for_extent(9.0);
  CHECK(sb.valid);
  for (int i = 0; i < 20000; ++i) {
    double p[5][3];
    for (auto& q : p)
      for (double& x : q) x = I(g);
    const int o = orient3d(p[0], p[1], p[2], p[3]);
    CHECK(orient3d_static(sb, p[0], p[1], p[2], p[3]) == o);
    if (o > 0) CHECK(insphere_pos_static(sb, p[0], p[1], p[2], p[3], p[4]) == insphere(p[0], p[1], p[2], p[3], p[4]));
    CHECK(orient2d_static(sb, p[0], p[1], p[2]) == orient2d(p[0], p[1], p[2]));
  }
}

// formulas_sse2.hpp claims the two-lane insphere value is the scalar formula's bit for bit
// (so it inherits its certificates): compared on small integers (many exact zeros), random
// doubles over a wide exponent range, and near-cospherical points (tiny values, where any
// reassociation would show), and the predicate built on it against insphere_pos_static.
static void test_insphere_sse2(std::mt19937_64& g) {
  std::uniform_int_distribution<int> I(-4, 4);
  std::uniform_int_distribution<int> ex(-60, 60);
  std::uniform_real_distribution<double> U(-1, 1);
  auto same = [](double x, double y) { return x == y || (std::isnan(x) && std::isnan(y)); };
  for (int i = 0; i < 60000; ++i) {
    double p[5][3];
    const int kind = i % 3;
    const int scale = ex(g);
    for (auto& q : p) {
      for (double& x : q) x = kind == 0 ? I(g) : std::ldexp(U(g), scale);
    }
    if (kind == 2) {  // e on (nearly) the sphere through a, b, c, d: the unit sphere
      for (auto& q : p) {
        const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
        for (double& x : q) x /= n;
      }
    }
    const double s = formulas::insphere_expr_sse2(p[0], p[1], p[2], p[3], p[4]);
    const double r = formulas::insphere_expr(p[0], p[1], p[2], p[3], p[4]);
    CHECK(same(s, r));
  }
  const StaticBounds sb = static_bounds_for_extent(8.0);
  for (int i = 0; i < 20000; ++i) {
    double p[5][3];
    for (auto& q : p)
      for (double& x : q) x = I(g);
    if (orient3d(p[0], p[1], p[2], p[3]) <= 0) continue;
    CHECK(insphere_pos_static_simd(sb, p[0], p[1], p[2], p[3], p[4]) ==
          insphere_pos_static(sb, p[0], p[1], p[2], p[3], p[4]));
  }
}

// The lattice rule: on a lattice q Z^3 with extent <= kLatticeMaxSteps q the static variants
// return the plain double sign, which must be the exact sign (zero included).
static void test_lattice_rule(std::mt19937_64& g) {
  CHECK(common_power_of_two(nullptr, 0) == 0.0);
  const double xs[4] = {3.0, -0.75, 0.0, 1024.0};
  CHECK(common_power_of_two(xs, 4) == 0.25);
  const double tiny[2] = {0x1p-1074, 1.0};
  CHECK(common_power_of_two(tiny, 2) == 0x1p-1074);
  const double odd[1] = {0.1};
  CHECK(common_power_of_two(odd, 1) == 0x1p-55);  // 0x1.999999999999ap-4
  const double m = static_cast<double>(kLatticeMaxSteps);
  CHECK(72.0 * m * m * m * m * m <= 0x1p53 && 72.0 * (m + 1) * (m + 1) * (m + 1) * (m + 1) * (m + 1) > 0x1p53);
  CHECK(static_bounds_for_extent(m, 1.0).exact_lattice);
  CHECK(static_bounds_for_extent(std::nextafter(m, 1e9), 1.0).exact_lattice);  // rounded-up extent
  CHECK(!static_bounds_for_extent(m + 1, 1.0).exact_lattice);
  CHECK(!static_bounds_for_extent(m, 0.0).exact_lattice);
  CHECK(!static_bounds_for_extent(m, 3.0).exact_lattice);       // not a power of two
  CHECK(!static_bounds_for_extent(m * 0x1p-215, 0x1p-215).exact_lattice);  // q^5 would underflow
  CHECK(static_bounds_for_extent(m * 0x1p-214, 0x1p-214).exact_lattice);
  for (const double q : {1.0, 0x1p-3, 0x1p-214, 0x1p40}) {
    const StaticBounds sb = static_bounds_for_extent(m * q, q);
    CHECK(sb.exact_lattice);
    // Small boxes give many cospherical and coplanar tuples, full boxes large values.
    for (const int64_t side : {int64_t{3}, int64_t{12}, kLatticeMaxSteps}) {
      std::uniform_int_distribution<int64_t> I(0, side);
      const double base = 5 * q;  // an offset on the lattice
      for (int i = 0; i < 20000; ++i) {
        double p[5][3];
        for (auto& r : p)
          for (double& x : r) x = base + static_cast<double>(I(g)) * q;
        const int o = orient3d(p[0], p[1], p[2], p[3]);
        CHECK(orient3d_static(sb, p[0], p[1], p[2], p[3]) == o);
        if (o > 0) CHECK(insphere_pos_static(sb, p[0], p[1], p[2], p[3], p[4]) == insphere(p[0], p[1], p[2], p[3], p[4]));
        CHECK(orient2d_static(sb, p[0], p[1], p[2]) == orient2d(p[0], p[1], p[2]));
        if (orient2d(p[0], p[1], p[2]) > 0)
          CHECK(incircle_ccw_static(sb, p[0], p[1], p[2], p[3]) == incircle(p[0], p[1], p[2], p[3]));
      }
    }
    // Exactly cospherical tuples spanning the whole lattice (sign flips and permutations of one
    // integer vector around a centre), and the same with one point moved by one quantum: the
    // values are large here, so a rule that let anything round would get these signs wrong.
    const int64_t half = kLatticeMaxSteps / 2;
    std::uniform_int_distribution<int64_t> H(0, half);
    std::uniform_int_distribution<int> flip(0, 1), perm(0, 5), axis(0, 2);
    static const int P[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    int cospherical_zero = 0;
    for (int i = 0; i < 20000; ++i) {
      const int64_t w[3] = {H(g), H(g), H(g)};
      double p[5][3];
      for (auto& r : p) {
        const int* pi = P[perm(g)];
        for (int k = 0; k < 3; ++k) {
          const double c = static_cast<double>(w[pi[k]]) * (flip(g) ? 1 : -1);
          r[k] = (static_cast<double>(half) + c) * q;
        }
      }
      if (i % 2) p[4][axis(g)] += q;
      const int o = orient3d(p[0], p[1], p[2], p[3]);
      CHECK(orient3d_static(sb, p[0], p[1], p[2], p[3]) == o);
      if (o > 0) {
        const int s = insphere(p[0], p[1], p[2], p[3], p[4]);
        CHECK(insphere_pos_static(sb, p[0], p[1], p[2], p[3], p[4]) == s);
        cospherical_zero += (i % 2 == 0 && s == 0);
      }
    }
    CHECK(cospherical_zero > 1000);
  }
}

// The mesher's exact bounds on a tetrahedron (radius_edge_over, volume_over), at, above and
// below ties: the tetrahedron below lies on the sphere of radius^2 2 about the origin and its
// shortest edges have squared length 2 (radius-edge exactly 1); the second has volume exactly 1.
static void test_bounds() {
  const double t1[4][3] = {{-1, -1, 0}, {-1, 0, -1}, {-1, 0, 1}, {0, -1, -1}};
  PointDef P[4];
  for (int i = 0; i < 4; ++i) P[i] = PointDef::input(t1[i], 3);
  for (int swap = 0; swap < 2; ++swap) {  // either orientation
    CHECK(radius_edge_over(P[0], P[1], P[2], P[3], 1.0) == 0);
    CHECK(radius_edge_over(P[0], P[1], P[2], P[3], 1.0 - 0x1p-52) == 1);
    CHECK(radius_edge_over(P[0], P[1], P[2], P[3], 1.0 + 0x1p-52) == -1);
    std::swap(P[0], P[1]);
  }
  // the same on the doubles of explicit points
  CHECK(radius_edge_over(t1[0], t1[1], t1[2], t1[3], 1.0) == 0);
  CHECK(radius_edge_over(t1[1], t1[0], t1[2], t1[3], 1.0 - 0x1p-52) == 1);
  CHECK(radius_edge_over(t1[0], t1[1], t1[2], t1[3], 1.0 + 0x1p-52) == -1);
  // (-1, -1, 0) as a segment point: the midpoint of (-2, -2, 0) and (0, 0, 0)
  const double a[3] = {-2, -2, 0}, b[3] = {0, 0, 0};
  const PointDef S = PointDef::segment(a, b, 0.5, 3);
  CHECK(radius_edge_over(S, P[1], P[2], P[3], 1.0) == 0);
  CHECK(radius_edge_over(S, P[1], P[2], P[3], 0.5) == 1);
  // a flat tetrahedron: infinite circumradius
  const double f[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  PointDef F[4];
  for (int i = 0; i < 4; ++i) F[i] = PointDef::input(f[i], 3);
  CHECK(radius_edge_over(F[0], F[1], F[2], F[3], 1e300) == 1);
  const double t2[4][3] = {{0, 0, 0}, {3, 0, 0}, {0, 2, 0}, {0, 0, 1}};
  PointDef Q[4];
  for (int i = 0; i < 4; ++i) Q[i] = PointDef::input(t2[i], 3);
  CHECK(volume_over(Q[0], Q[1], Q[2], Q[3], 1.0) == 0);
  CHECK(volume_over(Q[0], Q[1], Q[2], Q[3], 1.0 - 0x1p-53) == 1);
  CHECK(volume_over(Q[0], Q[1], Q[2], Q[3], 1.0 + 0x1p-52) == -1);
  CHECK(volume_over(Q[1], Q[0], Q[2], Q[3], 1.0 - 0x1p-53) == 1);
  CHECK(volume_over(F[0], F[1], F[2], F[3], 0x1p-1000) == -1);
  CHECK(volume_over(t2[0], t2[1], t2[2], t2[3], 1.0) == 0);
  CHECK(volume_over(t2[1], t2[0], t2[2], t2[3], 1.0 - 0x1p-53) == 1);
  CHECK(volume_over(t2[0], t2[1], t2[2], t2[3], 1.0 + 0x1p-52) == -1);
  CHECK(radius_edge_over(f[0], f[1], f[2], f[3], 1e300) == 1);
}

// The same bounds on a triangle (triangle_radius_edge_over, area_over): (0,0), (2,0), (1,2) has
// edges 2, sqrt 5, sqrt 5, circumradius 5/4 (radius-edge exactly 5/8) and area exactly 2; the
// same triangle scaled by 5 and turned into the slanted plane through (5, 6, 8) (an isometry
// with rational entries) has the same radius-edge ratio in 3D.
static void test_triangle_bounds() {
  const double t[3][2] = {{0, 0}, {2, 0}, {1, 2}};
  PointDef P[3];
  for (int i = 0; i < 3; ++i) P[i] = PointDef::input(t[i], 2);
  for (int swap = 0; swap < 2; ++swap) {  // either orientation
    CHECK(triangle_radius_edge_over(2, P[0], P[1], P[2], 0.625) == 0);
    CHECK(triangle_radius_edge_over(2, P[0], P[1], P[2], 0.625 - 0x1p-53) == 1);
    CHECK(triangle_radius_edge_over(2, P[0], P[1], P[2], 0.625 + 0x1p-53) == -1);
    CHECK(area_over(P[0], P[1], P[2], 2.0) == 0);
    CHECK(area_over(P[0], P[1], P[2], 2.0 - 0x1p-51) == 1);
    CHECK(area_over(P[0], P[1], P[2], 2.0 + 0x1p-51) == -1);
    std::swap(P[0], P[1]);
  }
  // (1, 2) as a segment point: the midpoint of (0, 0) and (2, 4)
  const double a[2] = {0, 0}, b[2] = {2, 4};
  const PointDef S = PointDef::segment(a, b, 0.5, 2);
  CHECK(triangle_radius_edge_over(2, P[0], P[1], S, 0.625) == 0);
  CHECK(area_over(P[0], P[1], S, 2.0) == 0);
  const double u[3][3] = {{0, 0, 0}, {10, 0, 0}, {5, 6, 8}};
  PointDef U[3];
  for (int i = 0; i < 3; ++i) U[i] = PointDef::input(u[i], 3);
  CHECK(triangle_radius_edge_over(3, U[0], U[1], U[2], 0.625) == 0);
  CHECK(triangle_radius_edge_over(3, U[0], U[1], U[2], 0.625 - 0x1p-53) == 1);
  CHECK(triangle_radius_edge_over(3, U[0], U[1], U[2], 0.625 + 0x1p-53) == -1);
  // the same on the doubles of explicit points
  CHECK(triangle_radius_edge_over(2, t[0], t[1], t[2], 0.625) == 0);
  CHECK(triangle_radius_edge_over(2, t[1], t[0], t[2], 0.625 - 0x1p-53) == 1);
  CHECK(triangle_radius_edge_over(2, t[0], t[1], t[2], 0.625 + 0x1p-53) == -1);
  CHECK(area_over(t[1], t[0], t[2], 2.0) == 0);
  CHECK(area_over(t[0], t[1], t[2], 2.0 - 0x1p-51) == 1);
  CHECK(area_over(t[0], t[1], t[2], 2.0 + 0x1p-51) == -1);
  CHECK(triangle_radius_edge_over(3, u[0], u[1], u[2], 0.625) == 0);
  CHECK(triangle_radius_edge_over(3, u[2], u[1], u[0], 0.625 + 0x1p-53) == -1);
  // degenerate: infinite circumradius
  const double d[3][3] = {{0, 0, 0}, {1, 1, 1}, {3, 3, 3}};
  PointDef Dg[3];
  for (int i = 0; i < 3; ++i) Dg[i] = PointDef::input(d[i], 3);
  CHECK(triangle_radius_edge_over(3, Dg[0], Dg[1], Dg[2], 1e300) == 1);
  CHECK(triangle_radius_edge_over(2, Dg[0], Dg[1], Dg[2], 1e300) == 1);
  CHECK(triangle_radius_edge_over(3, d[0], d[1], d[2], 1e300) == 1);
}

// The terminator's lengths (longer_than, circumradius_below) at, above and below ties: 16 * 3^2
// = 9 * 4^2; the triangle (0,0,0), (10,0,0), (5,6,8) has circumradius exactly 25/4.
static void test_terminator_lengths() {
  const double a[3] = {0, 0, 0}, b[3] = {4, 0, 0}, c[3] = {1, 1, 1}, d3[3] = {1, 4, 1};
  const PointDef A = PointDef::input(a, 3), B = PointDef::input(b, 3), C = PointDef::input(c, 3);
  const PointDef D = PointDef::input(d3, 3);
  CHECK(longer_than(3, C, D, 16.0, A, B, 9.0) == 0);
  CHECK(longer_than(3, C, D, 16.0 + 0x1p-48, A, B, 9.0) == 1);
  CHECK(longer_than(3, C, D, 16.0, A, B, 9.0 + 0x1p-49) == -1);
  CHECK(longer_than(2, A, B, 1.0, C, D, 1.0) == 1);  // 16 against 9
  // a segment point at the same place as B: the midpoint of (0,0,0) and (8,0,0)
  const double e[3] = {8, 0, 0};
  const PointDef Bs = PointDef::segment(a, e, 0.5, 3);
  CHECK(longer_than(3, C, D, 16.0, A, Bs, 9.0) == 0);
  const double u[3][3] = {{0, 0, 0}, {10, 0, 0}, {5, 6, 8}};
  PointDef U[3];
  for (int i = 0; i < 3; ++i) U[i] = PointDef::input(u[i], 3);
  const double p[3] = {0, 0, 0}, q[3] = {6.25, 0, 0};
  const double qu[3] = {6.25 + 0x1p-50, 0, 0}, qd[3] = {6.25 - 0x1p-50, 0, 0};
  const PointDef P = PointDef::input(p, 3);
  CHECK(circumradius_below(U[0], U[1], U[2], P, PointDef::input(q, 3)) == 0);
  CHECK(circumradius_below(U[2], U[1], U[0], P, PointDef::input(qu, 3)) == 1);
  CHECK(circumradius_below(U[0], U[1], U[2], P, PointDef::input(qd, 3)) == -1);
  const double f[3][3] = {{0, 0, 0}, {1, 1, 1}, {3, 3, 3}};  // degenerate: infinite circumradius
  CHECK(circumradius_below(PointDef::input(f[0], 3), PointDef::input(f[1], 3), PointDef::input(f[2], 3), P,
                           PointDef::input(q, 3)) == -1);
}

// shortest_edge_filtered: when it names an edge, longer_than says that edge is strictly the
// shortest; exact ties (and near ones) are left to longer_than; implicit points (segment
// points, with error bounds in their filter coordinates) are covered.
static void test_shortest_edge_filter(std::mt19937_64& g) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const double tie[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {3, 3, 3}};  // |01| = |02|
  FilterCoords tf[4];
  for (int i = 0; i < 4; ++i) tf[i] = filter_coords(PointDef::input(tie[i], 3), 3);
  CHECK(shortest_edge_filtered(3, tf, 4) == -1);
  CHECK(shortest_edge_filtered(2, tf, 3) == -1);
  tf[2].v[1] = std::nextafter(1.0, 2.0);  // now |01| is strictly shortest, by one ulp: exact only
  CHECK(shortest_edge_filtered(3, tf, 4) == -1);
  tf[2].v[1] = 1.5;
  CHECK(shortest_edge_filtered(3, tf, 4) == 0);
  CHECK(shortest_edge_filtered(2, tf, 3) == 0);
  int named = 0, checked = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const int n = 3 + trial % 2, dim = trial % 3 == 0 ? 2 : 3;
    PointDef P[4];
    for (int i = 0; i < n; ++i) {
      double x[3] = {U(g), U(g), dim == 3 ? U(g) : 0.0};
      if (trial % 5 == 1 && i == 2) {  // |02| = |01| up to rounding (and a tiny shift or not)
        const double* o = P[0].x;
        const double* q = P[1].x;
        x[0] = o[0] + (q[1] - o[1]);
        x[1] = o[1] + (q[0] - o[0]) + (trial % 2 ? 1e-13 * U(g) : 0.0);
        x[2] = q[2];
      }
      if (trial % 7 == 2 && i == n - 1) {  // an implicit segment point
        const double a[3] = {U(g), U(g), dim == 3 ? U(g) : 0.0}, b[3] = {U(g), U(g), dim == 3 ? U(g) : 0.0};
        P[i] = PointDef::segment(a, b, 0.3 + 0.1 * U(g), dim);
      } else {
        P[i] = PointDef::input(x, dim);
      }
    }
    FilterCoords fc[4];
    for (int i = 0; i < n; ++i) fc[i] = filter_coords(P[i], dim);
    const int k = shortest_edge_filtered(dim, fc, n);
    if (k < 0) continue;
    ++named;
    int pi[6], pj[6], ne = 0;
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) pi[ne] = i, pj[ne] = j, ++ne;
    for (int e = 0; e < ne; ++e) {
      if (e == k) continue;
      ++checked;
      CHECK(longer_than(dim, P[pi[e]], P[pj[e]], 1.0, P[pi[k]], P[pj[k]], 1.0) > 0);
    }
  }
  CHECK(named > 15000 && named < 20000);
  std::printf("shortest-edge filter: %d of 20000 simplices decided, %d comparisons confirmed\n", named, checked);
}

// Angles against thresholds (angle_threshold.hpp): exact at ties of rational cos^2, and the
// enclosure of an irrational threshold's cos^2 consistent with the doubles away from ties.
static void test_angle_thresholds(std::mt19937_64& g) {
  const double z[3] = {0, 0, 0}, x[3] = {-3, 3, 0}, y[3] = {-3, 0, 3};  // exactly 60 degrees
  CHECK(AngleThreshold(60).compare_at(3, z, x, y) == 0);
  CHECK(AngleThreshold(std::nextafter(60.0, 90.0)).compare_at(3, z, x, y) == -1);
  CHECK(AngleThreshold(std::nextafter(60.0, 0.0)).compare_at(3, z, x, y) == 1);
  CHECK(AngleThreshold(90).compare_at(2, z, x, y) == -1);  // (-3, 3) and (-3, 0): 45 degrees
  CHECK(AngleThreshold(45).compare_at(2, z, x, y) == 0);
  CHECK(AngleThreshold(30).compare_at(2, z, x, y) == 1);
  // the segment z -> (1, 0, 1) makes 45 degrees with the plane z = 0
  const double o[3] = {0, 0, 0}, p[3] = {1, 0, 0}, q[3] = {0, 1, 0}, w[3] = {1, 0, 1};
  CHECK(AngleThreshold(45).compare_to_plane(o, p, q, z, w) == 0);
  CHECK(AngleThreshold(44.9).compare_to_plane(o, p, q, z, w) == 1);
  CHECK(AngleThreshold(45.1).compare_to_plane(o, p, q, z, w) == -1);
  CHECK(AngleThreshold(std::nextafter(45.0, 90.0)).compare_to_plane(o, p, q, z, w) == -1);
  // half-planes of the planes z = 0 and x = 0 along the y axis (a = origin, b = (0, 1, 0)):
  // n1 = (0, 0, 1), n1 x d = (-1, 0, 0); plane x = 0 through o, (0, 0, 1), (0, 1, 0):
  // n2 = (-1, 0, 0), n2 x d = (0, 0, -1): 90 degrees apart, 180 - 90 with the sides flipped
  const double b[3] = {0, 1, 0}, o2[3] = {0, 0, 0}, p2[3] = {0, 0, 1}, q2[3] = {0, 1, 0};
  CHECK(AngleThreshold(90).compare_dihedral(o, p, q, 1, o2, p2, q2, 1, z, b) == 0);
  CHECK(AngleThreshold(90).compare_dihedral(o, p, q, -1, o2, p2, q2, 1, z, b) == 0);
  CHECK(AngleThreshold(89).compare_dihedral(o, p, q, 1, o2, p2, q2, 1, z, b) == 1);
  // a 45-degree wedge: the half-plane of z = 0 towards (1, 0, 0) (side -1: -(n1 x d)) and the
  // plane through the y axis and (1, 0, 1), n = (1, 0, -1), n x d = (1, 0, 1) (side +1)
  const double p3[3] = {1, 0, 1};
  CHECK(AngleThreshold(45).compare_dihedral(o, p, q, -1, o, b, p3, 1, z, b) == 0);
  CHECK(AngleThreshold(45).compare_dihedral(o, p, q, -1, o, b, p3, -1, z, b) == 1);   // 135
  CHECK(AngleThreshold(135).compare_dihedral(o, p, q, -1, o, b, p3, -1, z, b) == 0);
  CHECK(AngleThreshold(44.99).compare_dihedral(o, p, q, -1, o, b, p3, 1, z, b) == 1);
  // random directions at irrational thresholds: agrees with the doubles away from ties
  std::uniform_real_distribution<double> U(-1, 1);
  const double thresholds[] = {10.0, 20.7, 37.5, 59.9, 69.29518894536457, 100.0, 170.0};
  for (const double t : thresholds) {
    const AngleThreshold T(t);
    CHECK(!T.rational());
    for (int k = 0; k < 2000; ++k) {
      const double u[3] = {U(g), U(g), U(g)}, v[3] = {U(g), U(g), U(g)};
      const double uv = u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
      const double nu = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
      const double nv = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
      const double phi = std::acos(std::max(-1.0, std::min(1.0, uv / (nu * nv)))) * 180.0 / M_PI;
      if (std::fabs(phi - t) < 1e-6) continue;
      CHECK(T.compare_at(3, z, u, v) == (phi > t ? 1 : -1));
    }
  }
  // The forms with a ray's or a plane's part computed once (Features::build) give the direct
  // forms' answers: at the exact ties above (where the filter is uncertain and they fall back)
  // and on random rays, segments and planes at rational and irrational thresholds, with small
  // integer coordinates (many ties) and random doubles.
  CHECK(AngleThreshold(60).compare_at(AngleThreshold::ray(3, z, x), AngleThreshold::ray(3, z, y)) == 0);
  CHECK(AngleThreshold(45).compare_at(AngleThreshold::ray(2, z, x), AngleThreshold::ray(2, z, y)) == 0);
  CHECK(AngleThreshold(45).compare_to_plane(AngleThreshold::plane(o, p, q), z, w) == 0);
  std::uniform_int_distribution<int> I(-3, 3);
  int same = 0;
  for (const double t : {30.0, 45.0, 60.0, 20.7, 69.29518894536457}) {
    const AngleThreshold T(t);
    for (int k = 0; k < 3000; ++k) {
      const bool ints = k % 2 == 0;
      double c[6][3];
      for (auto& row : c)
        for (double& v : row) v = ints ? I(g) : U(g);
      const double *zz = c[0], *xx = c[1], *yy = c[2];
      if ((xx[0] == zz[0] && xx[1] == zz[1] && xx[2] == zz[2]) || (yy[0] == zz[0] && yy[1] == zz[1] && yy[2] == zz[2]))
        continue;
      for (int dim = 2; dim <= 3; ++dim) {
        if (dim == 2 && ((xx[0] == zz[0] && xx[1] == zz[1]) || (yy[0] == zz[0] && yy[1] == zz[1]))) continue;
        const int a = T.compare_at(dim, zz, xx, yy);
        CHECK(T.compare_at(AngleThreshold::ray(dim, zz, xx), AngleThreshold::ray(dim, zz, yy)) == a);
        same += 1;
      }
      const double *oo = c[3], *pp = c[4], *qq = c[5];
      double u[3], v[3];
      for (int i = 0; i < 3; ++i) u[i] = pp[i] - oo[i], v[i] = qq[i] - oo[i];
      const double n2 = std::pow(u[1] * v[2] - u[2] * v[1], 2) + std::pow(u[2] * v[0] - u[0] * v[2], 2) +
                        std::pow(u[0] * v[1] - u[1] * v[0], 2);
      if (ints ? !(n2 > 0) : !(n2 > 1e-6)) continue;  // o, p, q not collinear (exact for integers)
      CHECK(T.compare_to_plane(AngleThreshold::plane(oo, pp, qq), zz, xx) == T.compare_to_plane(oo, pp, qq, zz, xx));
      same += 1;
    }
  }
  CHECK(same > 30000);
}

// The double-double filter (DdF, filters.hpp) against BigFloat on nearly degenerate implicit
// points: face points of a rounded rotated frame whose (u, v) lie on a circle (cocircular on an
// exactly orthonormal frame; off by about an ulp on the rounded one), with an apex off the plane.
// A certified DdF sign must equal the exact sign; and DdF must decide most of the cases that
// ErrF leaves open (otherwise the stage is useless and this test says so). The point store's
// FilterCoords path must give the PointDef path's signs.
static void test_double_double(std::mt19937_64& g) {
  std::uniform_real_distribution<double> U(-1, 1), A(0, 6.283185307179586);
  const int circle[12][2] = {{5, 0}, {4, 3}, {3, 4}, {0, 5}, {-3, 4}, {-4, 3}, {-5, 0}, {-4, -3}, {-3, -4}, {0, -5}, {3, -4}, {4, -3}};
  int errf_open = 0, dd_decided = 0, dd_wrong = 0, tri_semi = 0;
  for (int it = 0; it < 400; ++it) {
    const double a = A(g), b = A(g);
    const double e1[3] = {std::cos(a), std::sin(a), 0.0};
    const double e2[3] = {-std::sin(a) * std::cos(b), std::cos(a) * std::cos(b), std::sin(b)};
    double O[3], P[3], Q[3], apex[3];
    for (int i = 0; i < 3; ++i) {
      O[i] = U(g);
      P[i] = O[i] + e1[i];
      Q[i] = O[i] + e2[i];
      apex[i] = O[i] + 0.3 * U(g);
    }
    apex[2] += 0.5;
    PointStore s(3);
    const int o = s.add_input(O), p = s.add_input(P), q = s.add_input(Q), x = s.add_input(apex);
    const double cu = 0.25 * U(g), cv = 0.25 * U(g);
    int f[4];
    for (int k = 0; k < 4; ++k) {
      const int* c = circle[(3 * k + it) % 12];
      f[k] = s.add_face_point(o, p, q, cu + c[0] / 16.0, cv + c[1] / 16.0);
    }
    const PointDef D[5] = {s.def(f[0]), s.def(f[1]), s.def(f[2]), s.def(x), s.def(f[3])};
    ErrF Ef[5][3];
    DdF Dd[5][3];
    BigFloat Bf[5][3];
    for (int j = 0; j < 5; ++j) {
      detail::load_def(D[j], 3, Ef[j]);
      detail::load_def(D[j], 3, Dd[j]);
      detail::load_def(D[j], 3, Bf[j]);
    }
    const int fs = certified_sign(formulas::insphere_expr(Ef[0], Ef[1], Ef[2], Ef[3], Ef[4]));
    const int ds = certified_sign(formulas::insphere_expr(Dd[0], Dd[1], Dd[2], Dd[3], Dd[4]));
    const int xs = formulas::insphere_expr(Bf[0], Bf[1], Bf[2], Bf[3], Bf[4]).sign();
    if (fs == 0) ++errf_open;
    if (fs == 0 && ds != 0) ++dd_decided;
    if (ds != 0 && ds != xs) ++dd_wrong;
    CHECK(fs == 0 || fs == xs);
    // The store's path and the definitions' path agree.
    CHECK(insphere(s, f[0], f[1], f[2], x, f[3]) == insphere(D[0], D[1], D[2], D[3], D[4]));
    const int enc = encroaches_triangle(D[0], D[1], D[2], D[4]);
    CHECK(encroaches_triangle(s, f[0], f[1], f[2], f[3]) == enc);
    FilterCoords tf[4];
    load_filter_coords(s, {f[0], f[1], f[2], f[3]}, tf);
    const int tsemi = encroaches_triangle_semi_static(tf);
    CHECK(tsemi == 0 || tsemi == enc);
    tri_semi += tsemi != 0;
    CHECK(orient3d(s, f[0], f[1], f[2], x) == orient3d(D[0], D[1], D[2], D[3]));
    CHECK(orient3d(s, f[0], f[1], f[2], f[3]) == 0);
  }
  // Mixed store: two frames sharing an edge, segment points on their edges and elsewhere; the
  // store's combinatorial certificates (on_one_frame_plane, on_one_segment_line) and its
  // FilterCoords path against the PointDef predicates on random tuples.
  {
    PointStore s(3);
    double X[5][3];
    for (auto& x : X)
      for (double& c : x) c = U(g);
    int in[5];
    for (int k = 0; k < 5; ++k) in[k] = s.add_input(X[k]);
    std::vector<int> ids(in, in + 5);
    for (int k = 0; k < 6; ++k) {
      ids.push_back(s.add_face_point(in[0], in[1], in[2], U(g), U(g)));
      ids.push_back(s.add_face_point(in[0], in[1], in[3], U(g), U(g)));
      ids.push_back(s.add_segment_point(in[k % 3], in[(k + 1) % 3], 0.5 * U(g) + 0.5));
      ids.push_back(s.add_segment_point(in[3], in[4], 0.5 * U(g) + 0.5));
    }
    std::uniform_int_distribution<size_t> pick(0, ids.size() - 1);
    int zeros = 0;
    for (int it = 0; it < 4000; ++it) {
      const int a = ids[pick(g)], b = ids[pick(g)], c = ids[pick(g)], d = ids[pick(g)];
      const int o3 = orient3d(s, a, b, c, d);
      CHECK(o3 == orient3d(s.def(a), s.def(b), s.def(c), s.def(d)));
      zeros += o3 == 0;
      const int axis = it % 3;
      CHECK(orient2d_projected(s, a, b, c, axis) == orient2d_projected(s.def(a), s.def(b), s.def(c), axis));
      const int e = ids[pick(g)];
      CHECK(insphere(s, a, b, c, d, e) == insphere(s.def(a), s.def(b), s.def(c), s.def(d), s.def(e)));
      const int pos = insphere_pos(s.def(a), s.def(b), s.def(c), s.def(d), s.def(e));
      CHECK(insphere_pos(s, a, b, c, d, e) == pos);
      FilterCoords fc[5];
      load_filter_coords(s, {a, b, c, d, e}, fc);
      const int semi = insphere_pos_semi_static(fc);
      CHECK(semi == 0 || semi == pos);
      const int enc = encroaches_triangle(s.def(a), s.def(b), s.def(c), s.def(d));
      CHECK(encroaches_triangle(s, a, b, c, d) == enc);
      FilterCoords tf[4];
      load_filter_coords(s, {a, b, c, d}, tf);
      const int tsemi = encroaches_triangle_semi_static(tf);
      CHECK(tsemi == 0 || tsemi == enc);
      tri_semi += tsemi != 0;
    }
    CHECK(zeros > 100 && zeros < 3900);  // both kinds of answers occur
    CHECK(tri_semi > 1000);              // the semi-static stage of encroaches_triangle decides
  }
  CHECK(dd_wrong == 0);
  CHECK(errf_open >= 100);              // the family is what it claims: beyond ErrF
  CHECK(dd_decided * 10 >= errf_open * 9);  // and DdF decides at least 90% of those
  // Overflow and underflow never certify a wrong sign: huge and tiny magnitudes.
  std::uniform_int_distribution<int> ex(-1074, 1023);
  for (int it = 0; it < 3000; ++it) {
    double v[4];
    for (double& y : v) y = std::ldexp(U(g), ex(g));
    const DdF a = dd_input(v[0]), b = dd_input(v[1]), c = dd_input(v[2]), d = dd_input(v[3]);
    const BigFloat A0(v[0]), B0(v[1]), C0(v[2]), D0(v[3]);
    const int ds = certified_sign((a * b - c * d) * (a + c) - b * b * d);
    const int xs = ((A0 * B0 - C0 * D0) * (A0 + C0) - B0 * B0 * D0).sign();
    CHECK(ds == 0 || ds == xs);
  }
  std::printf("double-double filter: ErrF open %d of 400, DdF decided %d of them\n", errf_open, dd_decided);
}

// insphere_raw_exact's factorisation when four of the five points share a coordinate, against
// the BigFloat determinant: random and cocircular (exactly zero) quadruples on axis planes, the
// fifth point anywhere (also on the plane), every position of the odd point, every axis.
static void test_insphere_axis_factorisation(std::mt19937_64& g) {
  std::uniform_real_distribution<double> U(-1, 1);
  std::uniform_int_distribution<int> I(-3, 3);
  const int ring[8][2] = {{5, 0}, {3, 4}, {0, 5}, {-4, 3}, {-5, 0}, {-3, -4}, {0, -5}, {4, -3}};
  int zeros = 0, nonzero = 0;
  for (int it = 0; it < 6000; ++it) {
    const int k = it % 3, t = (it / 3) % 5;
    const int i = k == 0 ? 1 : 0, j = k == 2 ? 1 : 2;
    const double z0 = (it % 7 == 0) ? 0.1 : U(g);
    double P[5][3];
    for (int m = 0, n = 0; m < 5; ++m) {
      if (m == t) {
        for (double& x : P[m]) x = U(g);
        if (it % 11 == 0) P[m][k] = z0;  // all five on the plane
        continue;
      }
      P[m][k] = z0;
      if (it % 2 == 0) {  // cocircular: a lattice circle, shifted and scaled by powers of two
        P[m][i] = 0.25 + ring[(n * 3 + it) % 8][0] / 8.0;
        P[m][j] = -0.5 + ring[(n * 3 + it) % 8][1] / 8.0;
      } else if (it % 4 == 1) {
        P[m][i] = I(g);
        P[m][j] = I(g);
      } else {
        P[m][i] = U(g);
        P[m][j] = U(g);
      }
      ++n;
    }
    BigFloat B[5][3];
    for (int m = 0; m < 5; ++m)
      for (int c = 0; c < 3; ++c) B[m][c] = BigFloat(P[m][c]);
    const int want = formulas::insphere_expr(B[0], B[1], B[2], B[3], B[4]).sign();
    const int got = detail::insphere_raw_exact(P[0], P[1], P[2], P[3], P[4]);
    CHECK(got == want);
    (want == 0 ? zeros : nonzero) += 1;
  }
  CHECK(zeros > 1000 && nonzero > 1000);
}

// The point store's insphere_pos when four of the five points lie on one face frame's plane by
// their definitions (insphere_pos_on_frame: an orientation times an in-plane incircle) against
// the PointDef predicate (its own stages down to BigFloat). Frames: random slanted ones, and a
// slanted orthogonal one with equal sides, (2, 3, 6) / 16 and (3, -6, 2) / 16, on which the
// corners of any axis-parallel rectangle of frame coordinates are exactly cocircular (exact
// zeros from implicit face points), and that frame moved by 2^-40 (nearly cocircular: beyond
// the ErrF filter of the five points). The four: face points (rectangle corners or random), frame
// vertices, segment points between frame vertices; the fifth: an input off the plane, a face
// point of another frame, a volume point or a point of the plane too; in every position.
static void test_insphere_frame_factorisation(std::mt19937_64& g) {
  std::uniform_real_distribution<double> U(-1, 1), H(0.05, 0.45);
  int zeros = 0, nonzero = 0, split = 0, near = 0, semi_decided = 0;
  for (int round = 0; round < 60; ++round) {
    PointStore s(3);
    double O[3] = {0.5, -0.25, 0.125}, P[3], Q[3];
    const double e1[3] = {2 / 16.0, 3 / 16.0, 6 / 16.0}, e2[3] = {3 / 16.0, -6 / 16.0, 2 / 16.0};
    const int kind = round % 3;  // 0 the orthogonal frame, 1 the same nearly (q moved by 2^-40), 2 random
    for (int k = 0; k < 3; ++k) {
      if (kind == 2) O[k] = U(g);
      P[k] = kind < 2 ? O[k] + e1[k] : U(g);
      Q[k] = kind < 2 ? O[k] + e2[k] : U(g);
    }
    if (kind == 1) Q[round % 3] += 0x1p-40;
    const int o = s.add_input(O), p = s.add_input(P), q = s.add_input(Q);
    double X[3], Y[3], Z[3];
    for (int k = 0; k < 3; ++k) {
      X[k] = U(g);
      Y[k] = U(g);
      Z[k] = U(g);
    }
    const int x = s.add_input(X), y = s.add_input(Y), z = s.add_input(Z);
    const double ua = H(g), ub = H(g), va = H(g), vb = H(g);
    const int rect[4] = {s.add_face_point(o, p, q, ua, va), s.add_face_point(o, p, q, ub, va),
                         s.add_face_point(o, p, q, ub, vb), s.add_face_point(o, p, q, ua, vb)};
    std::vector<int> plane = {o, p, q, rect[0], rect[1], rect[2], rect[3]};
    for (int k = 0; k < 4; ++k) {
      plane.push_back(s.add_face_point(o, p, q, H(g), H(g)));
      plane.push_back(s.add_segment_point(k % 2 ? o : p, q, 0.5 * H(g) + 0.25));
      plane.push_back(s.add_segment_point(o, p, 0.5 * H(g) + 0.25));
    }
    const double W[3] = {U(g), U(g), U(g)};
    const std::vector<int> off = {x, s.add_face_point(x, y, z, H(g), H(g)), s.add_volume_point(W),
                                  s.add_segment_point(x, y, 0.5)};
    std::uniform_int_distribution<size_t> pick_plane(0, plane.size() - 1), pick_off(0, off.size() - 1);
    for (int it = 0; it < 100; ++it) {
      const int tau = it % 5;
      int four[4];
      for (int m = 0; m < 4; ++m) four[m] = it % 3 == 0 ? rect[(m + it / 5) % 4] : plane[pick_plane(g)];
      const int fifth = it % 17 == 0 ? plane[pick_plane(g)] : off[pick_off(g)];
      int ids[5];
      for (int m = 0, n = 0; m < 5; ++m) ids[m] = m == tau ? fifth : four[n++];
      int t = 0, opq[3];
      PointDef st[4];
      if (s.on_one_frame_plane_but_one(ids, &t, opq, st)) ++split;
      const int got = insphere_pos(s, ids[0], ids[1], ids[2], ids[3], ids[4]);
      const int want = insphere_pos(s.def(ids[0]), s.def(ids[1]), s.def(ids[2]), s.def(ids[3]), s.def(ids[4]));
      CHECK(got == want);
      (want == 0 ? zeros : nonzero) += 1;
      FilterCoords fc[5];
      load_filter_coords(s, ids, fc);
      if (want != 0 && insphere_pos_filter(fc) == 0) ++near;
      // the semi-static stage: a sign only when it is the exact one
      const int semi = insphere_pos_semi_static(fc);
      CHECK(semi == 0 || semi == want);
      semi_decided += semi != 0;
    }
  }
  CHECK(split >= 5000);  // every tuple has four points of the frame's plane
  CHECK(zeros > 500 && nonzero > 2000 && near > 300);
  CHECK(semi_decided > 2000);
  std::printf("insphere on a frame's plane: %d split, %d zero, %d nonzero (%d beyond the five-point filter, %d decided "
              "by the semi-static stage)\n", split, zeros, nonzero, near, semi_decided);
}

// The static first stage of radius_edge_over / volume_over on explicit points (doubles) against
// the staged path on the same points as definitions (ErrF, then BigFloat): random tetrahedra at
// unit, tiny (2^-300) and large (2^80) scales, bounds at their exact tie and a few ulps off.
static void test_static_bounds(std::mt19937_64& g) {
  std::uniform_real_distribution<double> U(-1, 1);
  const double scales[3] = {1.0, 0x1p-300, 0x1p80};
  int ties = 0, calls = 0;
  for (int it = 0; it < 3000; ++it) {
    double X[4][3];
    for (auto& x : X)
      for (double& c : x) c = U(g) * scales[it % 3];
    // exact ties: radius-edge ratio 1 (the first), volume 1 (the second), scaled
    const double tie_re[4][3] = {{-1, -1, 0}, {-1, 0, -1}, {-1, 0, 1}, {0, -1, -1}};
    const double tie_v[4][3] = {{0, 0, 0}, {3, 0, 0}, {0, 2, 0}, {0, 0, 1}};
    if (it % 7 == 0 || it % 7 == 1)
      for (int j = 0; j < 4; ++j)
        for (int k = 0; k < 3; ++k) X[j][k] = scales[it % 3] * (it % 7 == 0 ? tie_re : tie_v)[j][k];
    PointDef P[4];
    for (int j = 0; j < 4; ++j) P[j] = PointDef::input(X[j], 3);
    double S[6];
    const double D2 = formulas::radius_edge_terms(X[0], X[1], X[2], X[3], 0.0, S);
    double l2 = HUGE_VAL;
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b) {
        double q = 0;
        for (int k = 0; k < 3; ++k) q += (X[a][k] - X[b][k]) * (X[a][k] - X[b][k]);
        l2 = std::min(l2, q);
      }
    const double ratio = std::sqrt(S[0] / (4 * D2 * l2));
    const double vol = std::fabs(formulas::orient3d_expr(X[0], X[1], X[2], X[3])) / 6;
    for (int j = -5; j <= 5; ++j) {
      // a few ulps from the tie, or 0.5x, 0.9x, 1.1x, 2x of it
      const double f = j == -5 ? 0.5 : j == -4 ? 0.9 : j == 4 ? 1.1 : j == 5 ? 2.0 : 1 + j * 0x1p-52;
      const double B = it % 7 == 0 ? f : ratio * f;
      if (std::isfinite(B) && B > 0) {
        const int want = radius_edge_over(P[0], P[1], P[2], P[3], B);
        CHECK(radius_edge_over(X[0], X[1], X[2], X[3], B) == want);
        ties += want == 0;
        ++calls;
      }
      const double s3 = scales[it % 3] * scales[it % 3] * scales[it % 3];
      const double V = (it % 7 == 1 ? s3 : vol) * f;
      if (std::isfinite(V) && V > 0) {
        const int want = volume_over(P[0], P[1], P[2], P[3], V);
        CHECK(volume_over(X[0], X[1], X[2], X[3], V) == want);
        ties += want == 0;
      }
    }
  }
  CHECK(ties > 800);
  std::printf("static bounds: %d radius-edge pairs, %d ties in all\n", calls, ties);
}

// The stages after the static filter on explicit points (doubles): ExactCheckF, DdF, BigFloat,
// for orient2d, orient3d, incircle, insphere and the triangle's ball, against the BigFloat sign
// of the same formula. Tuples nearly degenerate by rounding (a point on a line, a plane, a
// circle or a sphere through the others, rounded to doubles, some moved by an ulp): most are
// nonzero beyond the static filter and must be decided by DdF (counted in the predicate's
// statistics); exactly degenerate ones (small integers, dyadic circle points) must come out 0.
static void test_raw_stages(std::mt19937_64& g) {
  std::uniform_real_distribution<double> U(-1, 1);
  std::uniform_int_distribution<int> ulps(-1, 1);
  auto bump = [&](double x) {
    const int k = ulps(g);
    return k == 0 ? x : std::nextafter(x, k > 0 ? 2.0 : -2.0);
  };
  auto bf_sign = [](auto f, const double* const (&x)[5], int n, int dim) {
    BigFloat P[5][3];
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < dim; ++i) P[j][i] = BigFloat(x[j][i]);
    return f(P).sign();
  };
  const auto o2 = [](const auto& P) { return formulas::orient2d_expr(P[0], P[1], P[2]); };
  const auto o3 = [](const auto& P) { return formulas::orient3d_expr(P[0], P[1], P[2], P[3]); };
  const auto ic = [](const auto& P) { return formulas::incircle_expr(P[0], P[1], P[2], P[3]); };
  const auto is = [](const auto& P) { return formulas::insphere_expr(P[0], P[1], P[2], P[3], P[4]); };
  const auto tb = [](const auto& P) { return formulas::triangle_ball_expr(P[0], P[1], P[2], P[3]); };
  const Pred ids[5] = {Pred::Orient2d, Pred::Orient3d, Pred::Incircle, Pred::Insphere, Pred::EncroachesTriangle};
  reset_pred_stats();
  int nonzero[5] = {}, zero[5] = {};
  const int n = 300;
  for (int it = 0; it < n; ++it) {
    double a[3], b[3], c[3], d[3];
    for (int i = 0; i < 3; ++i) {
      a[i] = U(g);
      b[i] = U(g);
      c[i] = U(g);
    }
    // orient2d: c on the line ab, rounded
    {
      const double t = U(g);
      const double p[2] = {bump(a[0] + t * (b[0] - a[0])), bump(a[1] + t * (b[1] - a[1]))};
      const double* const x[5] = {a, b, p, p, p};
      const int want = bf_sign(o2, x, 3, 2);
      CHECK(orient2d(a, b, p) == want);
      ++(want ? nonzero : zero)[0];
    }
    // orient3d: d in the plane abc, rounded
    {
      const double s = U(g), t = U(g);
      for (int i = 0; i < 3; ++i) d[i] = bump(a[i] + s * (b[i] - a[i]) + t * (c[i] - a[i]));
      const double* const x[5] = {a, b, c, d, d};
      const int want = bf_sign(o3, x, 4, 3);
      CHECK(orient3d(a, b, c, d) == want);
      ++(want ? nonzero : zero)[1];
    }
    // incircle and insphere: points on the unit circle / sphere about a random centre, rounded
    {
      double q[4][2];
      for (auto& r : q) {
        const double ang = 3.0 * U(g);
        r[0] = bump(a[0] + std::cos(ang));
        r[1] = bump(a[1] + std::sin(ang));
      }
      const double* const x[5] = {q[0], q[1], q[2], q[3], q[3]};
      const int want = bf_sign(ic, x, 4, 2);
      CHECK(detail::incircle_raw(q[0], q[1], q[2], q[3]) == want);
      ++(want ? nonzero : zero)[2];
      double sp[5][3];
      for (auto& r : sp) {
        double v[3], len = 0;
        for (double& w : v) {
          w = U(g);
          len += w * w;
        }
        len = std::sqrt(len);
        for (int i = 0; i < 3; ++i) r[i] = bump(b[i] + v[i] / len);
      }
      const double* const y[5] = {sp[0], sp[1], sp[2], sp[3], sp[4]};
      const int want5 = bf_sign(is, y, 5, 3);
      CHECK(detail::insphere_raw(sp[0], sp[1], sp[2], sp[3], sp[4]) == want5);
      ++(want5 ? nonzero : zero)[3];
    }
    // the triangle's ball: p on the sphere about abc's circumcentre through a, rounded
    {
      const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
      const double nrm[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
      const double uu = u[0] * u[0] + u[1] * u[1] + u[2] * u[2], vv = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
      const double nn = nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2];
      double X[3], R2 = 0;
      for (int i = 0; i < 3; ++i) {
        const int j = (i + 1) % 3, k = (i + 2) % 3;
        const double w = uu * (v[j] * nrm[k] - v[k] * nrm[j]) + vv * (nrm[j] * u[k] - nrm[k] * u[j]);
        X[i] = w / (2 * nn);
        R2 += X[i] * X[i];
      }
      double dir[3], len = 0;
      for (double& w : dir) {
        w = U(g);
        len += w * w;
      }
      const double scale = std::sqrt(R2 / len);
      double p[3];
      for (int i = 0; i < 3; ++i) p[i] = bump(a[i] + X[i] + dir[i] * scale);
      const double* const x[5] = {a, b, c, p, p};
      const int want = -bf_sign(tb, x, 4, 3);
      CHECK(encroaches_triangle(a, b, c, p) == want);
      ++(want ? nonzero : zero)[4];
    }
  }
  // Exact zeros the ExactCheckF stage decides: integer points on a line, a plane, the circle
  // of radius 5, the sphere of radius 3 (2^2 + 2^2 + 1^2 = 9), a point on a triangle's ball.
  {
    const double a[3] = {0, 0, 0}, b[3] = {3, 1, 7}, c[3] = {6, 2, 14}, d[3] = {9, 4, 21};
    CHECK(orient2d(a, b, c) == 0);
    CHECK(orient3d(a, b, c, d) == 0);
    const double q[4][2] = {{5, 0}, {3, 4}, {-4, 3}, {0, -5}};
    CHECK(detail::incircle_raw(q[0], q[1], q[2], q[3]) == 0);
    const double s[5][3] = {{2, 2, 1}, {-2, 2, 1}, {2, -2, 1}, {1, 2, -2}, {-2, -1, 2}};
    CHECK(detail::insphere_raw(s[0], s[1], s[2], s[3], s[4]) == 0);
    const double t0[3] = {-3, 0, 0}, t1[3] = {3, 0, 0}, t2[3] = {0, 3, 0}, tp[3] = {1, 2, 2};
    CHECK(encroaches_triangle(t0, t1, t2, tp) == 0);
    const double tq[3] = {1, 2, 1.75};
    CHECK(encroaches_triangle(t0, t1, t2, tq) == 1);
  }
  for (int k = 0; k < 5; ++k) {
    const PredStats& st = pred_stats(ids[k]);
    std::printf("raw stages %d: %d nonzero, %d zero; %llu exact, %llu by DdF\n", k, nonzero[k], zero[k],
                static_cast<unsigned long long>(st.exact), static_cast<unsigned long long>(st.dd));
    // These coordinates lie on one small lattice (lattice_int.hpp), so orient2d, orient3d,
    // incircle and insphere are decided exactly in integers; the triangle's ball (degree 6)
    // is not, and the DdF stage decides most of those.
    if (k < 4) CHECK(st.exact >= static_cast<uint64_t>(n / 2));
    else CHECK(st.dd >= static_cast<uint64_t>(n / 4));
  }
}

// The lattice stage of the raw predicates (lattice_int.hpp). Its arithmetic against BigFloat on
// random 62-bit integers; its range rule (a spread of 61 bits accepted, 62 declined); exact
// zeros on scaled and shifted lattices; and nearly degenerate points with one tiny coordinate,
// which the rule declines, so the DdF stage and BigFloat decide them: every sign against the
// BigFloat determinant.
static void test_lattice_stage(std::mt19937_64& g) {
  std::uniform_int_distribution<int64_t> I(-(int64_t(1) << 62) + 1, (int64_t(1) << 62) - 1);
  for (int it = 0; it < 3000; ++it) {
    const int64_t a = I(g), b = I(g), c = it % 3 == 0 ? a : I(g), d = I(g);
    const LatticeInt A = lattice_int(a), B = lattice_int(b), C = lattice_int(c), D = lattice_int(d);
    // (a b - c d)(a + b) - (c - d)(a d) compared through BigFloat of the same integers (each
    // split into two exact doubles).
    auto bf = [](int64_t v) { return BigFloat(static_cast<double>(v >> 20)) * BigFloat(1048576.0) + BigFloat(static_cast<double>(v & 0xFFFFF)); };
    const LatticeInt L = (A * B - C * D) * (A + B) - (C - D) * (A * D);
    const BigFloat F = (bf(a) * bf(b) - bf(c) * bf(d)) * (bf(a) + bf(b)) - (bf(c) - bf(d)) * (bf(a) * bf(d));
    CHECK(lattice_sign(L) == F.sign());
    CHECK(lattice_sign(A - A) == 0 && lattice_sign(-A) == -lattice_sign(A));
  }
  // Overflow is flagged, never wrapped.
  {
    LatticeInt x = lattice_int(int64_t(1) << 61);
    for (int k = 0; k < 4; ++k) x = x * x;  // 2^976: more than eight limbs
    CHECK(lattice_sign(x) == 2 && lattice_sign(x + lattice_int(1)) == 2);
  }
  {
    int L = 0;
    const double ok[2] = {std::ldexp(1.0, 61) + 1.0, 3.0};  // bits 0..61
    CHECK(lattice_exponent(ok, 2, &L) && L == 0);
    const double wide[2] = {std::ldexp(1.0, 62), 1.0};  // bits 0..62
    CHECK(!lattice_exponent(wide, 2, &L));
    const double zeros[2] = {0.0, -0.0};
    CHECK(lattice_exponent(zeros, 2, &L));
  }
  auto bf_sign = [](auto f, const double (&x)[5][3], int n) {
    BigFloat P[5][3];
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < 3; ++i) P[j][i] = BigFloat(x[j][i]);
    return f(P).sign();
  };
  const auto o3 = [](const auto& P) { return formulas::orient3d_expr(P[0], P[1], P[2], P[3]); };
  const auto is = [](const auto& P) { return formulas::insphere_expr(P[0], P[1], P[2], P[3], P[4]); };
  // Exact zeros: the sphere of radius 3 about the origin and a plane, scaled by 2^k and
  // shifted by a lattice vector.
  const double s[5][3] = {{2, 2, 1}, {-2, 2, 1}, {2, -2, 1}, {1, 2, -2}, {-2, -1, 2}};
  for (int k = -40; k <= 40; k += 8) {
    double x[5][3];
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 3; ++i) x[j][i] = std::ldexp(s[j][i], k) + std::ldexp(double(7 * i + 3), k + 3);
    CHECK(detail::insphere_raw(x[0], x[1], x[2], x[3], x[4]) == 0);
    const double pl[4][3] = {{0, 0, std::ldexp(5.0, k)}, {std::ldexp(3.0, k), 1, std::ldexp(5.0, k)},
                             {1, std::ldexp(9.0, k), std::ldexp(5.0, k)}, {7, -3, std::ldexp(5.0, k)}};
    CHECK(orient3d(pl[0], pl[1], pl[2], pl[3]) == 0);
  }
  // Nearly degenerate, one coordinate tiny (its lowest bit far below the others'): declined.
  std::uniform_real_distribution<double> U(-1, 1);
  reset_pred_stats();
  int n = 0;
  for (int it = 0; it < 300; ++it) {
    double x[5][3];
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) x[j][i] = U(g);
    x[0][0] = std::ldexp(1.0 + U(g), -90);
    const double sa = U(g), ta = U(g);
    for (int i = 0; i < 3; ++i) x[3][i] = x[0][i] + sa * (x[1][i] - x[0][i]) + ta * (x[2][i] - x[0][i]);
    CHECK(orient3d(x[0], x[1], x[2], x[3]) == bf_sign(o3, x, 4));
    // Four points on the sphere about c through x[0], and x[0].
    double c[3] = {U(g), U(g), U(g)}, r = 0;
    for (int i = 0; i < 3; ++i) r += (x[0][i] - c[i]) * (x[0][i] - c[i]);
    r = std::sqrt(r);
    double y[5][3];
    for (int j = 0; j < 4; ++j) {
      double v[3] = {U(g), U(g), U(g)}, len = 0;
      for (const double w : v) len += w * w;
      len = std::sqrt(len);
      for (int i = 0; i < 3; ++i) y[j][i] = c[i] + r * v[i] / len;
    }
    for (int i = 0; i < 3; ++i) y[4][i] = x[0][i];
    double yy[5][3];
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 3; ++i) yy[j][i] = y[j][i];
    CHECK(detail::insphere_raw(y[0], y[1], y[2], y[3], y[4]) == bf_sign(is, yy, 5));
    ++n;
  }
  const PredStats& o = pred_stats(Pred::Orient3d);
  std::printf("lattice stage, declined: orient3d %llu exact, %llu by DdF of %d\n", static_cast<unsigned long long>(o.exact),
              static_cast<unsigned long long>(o.dd), n);
  CHECK(o.dd >= static_cast<uint64_t>(n / 4));  // the later stages do run when the rule declines
}

// circumcenter_3d_exact: within a few ulps of the exact circumcentre, so strictly inside the
// circumsphere, however flat the tetrahedron. The sliver is from cgal__u_arch.off (corpus/real):
// two input vertices of an edge and two points of a vertical segment passing near it (here
// rounded to doubles); in the mesher, its circumcentre (about 2.4e13 away) came out of
// tet_measure's doubles 5% off and outside the sphere, so the cell was not in the point's
// cavity. Random tetrahedra: the exact centre is within circumcenter_3d's error bound of the
// double one.
static void test_exact_circumcentre(std::mt19937_64& g) {
  const double S[4][3] = {{4.7230192444645205, 46.296783307818401, 1},
                          {5.4477491192943104, 47.22543881992749, 1},
                          {5.1920401985552438, 46.897778119041426, 1.3528334205887707},
                          {5.1920401985552447, 46.897778119041426, 0.35283342058877076}};
  PointDef P[4];
  for (int j = 0; j < 4; ++j) P[j] = PointDef::input(S[j], 3);
  double cc[3];
  CHECK(circumcenter_3d_exact(P[0], P[1], P[2], P[3], cc));
  const int o = orient3d(S[0], S[1], S[2], S[3]);
  CHECK(o != 0);
  CHECK(insphere(S[0], S[1], S[2], S[3], cc) == 1);
  CHECK(std::fabs(cc[0]) > 1e13 && std::fabs(cc[0]) < 1e14);
  // the four distances agree to double precision (relative)
  auto dist2 = [&](const double* X) {
    long double s = 0;
    for (int i = 0; i < 3; ++i) s += (static_cast<long double>(X[i]) - cc[i]) * (static_cast<long double>(X[i]) - cc[i]);
    return s;
  };
  for (int j = 1; j < 4; ++j) CHECK(std::fabs(dist2(S[j]) / dist2(S[0]) - 1) < 1e-12);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int n = 0; n < 200; ++n) {
    double X[4][3];
    const double scale = std::ldexp(1.0, static_cast<int>(g() % 200) - 100);
    for (auto& x : X)
      for (double& c : x) c = U(g) * scale;
    PointDef Q[4];
    for (int j = 0; j < 4; ++j) Q[j] = PointDef::input(X[j], 3);
    double a[3], b[3], err = 0;
    if (!circumcenter_3d(Q[0], Q[1], Q[2], Q[3], a, &err)) continue;
    CHECK(circumcenter_3d_exact(Q[0], Q[1], Q[2], Q[3], b));
    const double d = std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
    CHECK(d <= err + 4 * DBL_EPSILON * std::hypot(b[0], b[1], b[2]));
  }
  // an exactly flat tetrahedron has no centre
  const double F[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  PointDef Z[4];
  for (int j = 0; j < 4; ++j) Z[j] = PointDef::input(F[j], 3);
  CHECK(!circumcenter_3d_exact(Z[0], Z[1], Z[2], Z[3], cc));
}

int main() {
  std::mt19937_64 g(20261213);
  test_bigfloat(g);
  test_dd_coords(g);
  test_grid_degeneracies();
  test_swaps(g);
  test_implicit_points(g);
  test_double_double(g);
  test_insphere_axis_factorisation(g);
  test_insphere_frame_factorisation(g);
  test_static_filters(g);
  test_insphere_sse2(g);
  test_lattice_rule(g);
  test_bounds();
  test_static_bounds(g);
  test_raw_stages(g);
  test_lattice_stage(g);
  test_triangle_bounds();
  test_terminator_lengths();
  test_shortest_edge_filter(g);
  test_angle_thresholds(g);
  test_exact_circumcentre(g);
  if (failures) {
    std::fprintf(stderr, "%d check(s) failed\n", failures);
    return 1;
  }
  std::printf("predicate self-check: all checks passed\n");
  return 0;
}
