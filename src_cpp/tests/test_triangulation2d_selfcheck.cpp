// test_triangulation2d_selfcheck.cpp: a C++-only self-test of the 2D kernel's point location
// (built with -DINCREMESH_CPP_TESTS=ON, run by ctest, under ASan/UBSan in CI). The walk
// (Triangulation2D::locate) and its fallback, the scan of every triangle (locate_by_scan), must
// both return a triangle whose closure holds the query point (exactly, by orient), for points
// inside the hull, on edges and at vertices of a grid-degenerate triangulation, and a ghost for
// points outside the hull. Exact points never make the walk fall back, so the scan is tested
// here on its own.
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "core/point_store.hpp"
#include "delaunay/triangulation2d.hpp"

#include "check.hpp"

using namespace incremesh;

namespace {

// Does the closure of real triangle t hold p?
bool holds(const Triangulation2D& T, int t, int p) {
  if (t < 0 || !T.is_alive(t) || T.is_ghost(t)) return false;
  for (int e = 0; e < 3; ++e)
    if (T.geometry().orient(T.vertex(t, (e + 1) % 3), T.vertex(t, (e + 2) % 3), p) < 0) return false;
  return true;
}

}  // namespace

int main() {
  std::mt19937_64 g(20261216);
  PointStore ps(2);
  // A 9 x 9 grid on [0, 8]^2 (cocircular quadruples everywhere) plus random points inside.
  std::vector<int> inserted;
  for (int i = 0; i <= 8; ++i)
    for (int j = 0; j <= 8; ++j) {
      const double x[2] = {static_cast<double>(i), static_cast<double>(j)};
      inserted.push_back(ps.add_input(x));
    }
  std::uniform_real_distribution<double> u(0.0, 8.0);
  for (int k = 0; k < 200; ++k) {
    const double x[2] = {u(g), u(g)};
    inserted.push_back(ps.add_input(x));
  }
  Triangulation2D T(PlaneGeometry::planar(ps));
  CHECK(T.init(inserted[0], inserted[8], inserted[80]));  // (0,0), (0,8), (8,8)
  for (size_t k = 1; k < inserted.size(); ++k) {
    if (k == 8 || k == 80) continue;
    CHECK(T.insert(inserted[k]) == InsertStatus::Inserted);
  }
  std::string why;
  CHECK(T.is_valid(1, &why));
  // Queries: random interior points, half-integer points (on grid edges and diagonals), grid
  // vertices, and points outside the hull.
  std::vector<int> inside, outside;
  for (int k = 0; k < 300; ++k) {
    const double x[2] = {u(g), u(g)};
    inside.push_back(ps.add_input(x));
  }
  for (int i = 0; i <= 16; ++i)
    for (int j = 0; j <= 16; j += 3) {
      const double x[2] = {0.5 * i, 0.5 * j};
      inside.push_back(ps.add_input(x));
    }
  for (int k = 0; k < 20; ++k) {
    const double x[2] = {u(g) - 10.0, u(g)};
    outside.push_back(ps.add_input(x));
    const double y[2] = {u(g), u(g) + 8.5};
    outside.push_back(ps.add_input(y));
  }
  for (const int p : inside) {
    const int w = T.locate(p);
    const int s = T.locate_by_scan(p);
    CHECK(holds(T, w, p));
    CHECK(holds(T, s, p));
  }
  for (const int p : outside) {
    const int w = T.locate(p);
    const int s = T.locate_by_scan(p);
    CHECK(w >= 0 && T.is_alive(w) && T.is_ghost(w));
    CHECK(s >= 0 && T.is_alive(s) && T.is_ghost(s));
  }
  // A copy (and a copy assigned over another triangulation) holds the same triangles in the same
  // slots, and owns them: inserting into it leaves the original as it was.
  Triangulation2D C(T), D(PlaneGeometry::planar(ps));
  D = T;
  auto same = [&](const Triangulation2D& X) {
    bool eq = X.num_slots() == T.num_slots();
    for (int t = 0; eq && t < T.num_slots(); ++t) {
      eq = X.is_alive(t) == T.is_alive(t) && X.generation(t) == T.generation(t);
      for (int i = 0; eq && i < 3 && T.is_alive(t); ++i)
        eq = X.vertex(t, i) == T.vertex(t, i) && X.neighbor_slot(t, i) == T.neighbor_slot(t, i) &&
             X.is_constraint(t, i) == T.is_constraint(t, i);
    }
    return eq;
  };
  CHECK(same(C) && same(D));
  CHECK(C.is_valid(1, &why) && D.is_valid(1, &why));
  const int before = T.num_slots();
  CHECK(C.insert(inside[0]) == InsertStatus::Inserted);
  CHECK(C.is_valid(1, &why) && C.num_slots() > before);
  CHECK(T.num_slots() == before && same(D) && T.is_valid(1, &why));
  if (failures == 0) std::printf("triangulation2d self-check: all checks passed (%zu queries)\n", inside.size() + outside.size());
  return failures != 0;
}
