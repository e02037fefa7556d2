// test_predicates_selfcheck.cpp: a C++-only self-test of the predicate layer, built with
// -DINCREMESH_CPP_TESTS=ON and run by ctest (CI runs it under ASan/UBSan). The thorough
// tests against an independent exact oracle are the Python ones (tests/test_predicates.py);
// this one checks laws that need no oracle: exact degeneracies of integer families, sign
// flips under swaps, BigFloat identities across the whole exponent range, implicit points
// exactly on their features, and static filters agreeing with the staged predicates.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "core/point_store.hpp"
#include "predicates/bigfloat.hpp"
#include "predicates/constructions.hpp"
#include "predicates/predicates.hpp"

using namespace incremesh;

static int failures = 0;
#define CHECK(cond)                                                   \
  do {                                                                \
    if (!(cond)) {                                                    \
      std::fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond); \
      ++failures;                                                     \
    }                                                                 \
  } while (0)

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
  CHECK((BigFloat(0x1p-1074) - BigFloat(0x1p-1074)).is_zero());
  CHECK((BigFloat(0x1p1023) * BigFloat(0x1p1023) - BigFloat(0x1p1000) * BigFloat(0x1p1000) * BigFloat(0x1p46)).is_zero());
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

int main() {
  std::mt19937_64 g(20261213);
  test_bigfloat(g);
  test_grid_degeneracies();
  test_swaps(g);
  test_implicit_points(g);
  test_static_filters(g);
  if (failures) {
    std::fprintf(stderr, "%d check(s) failed\n", failures);
    return 1;
  }
  std::printf("predicate self-check: all checks passed\n");
  return 0;
}
