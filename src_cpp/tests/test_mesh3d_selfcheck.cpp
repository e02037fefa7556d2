// test_mesh3d_selfcheck.cpp: a C++-only test of the refinement engine (src_cpp/refine/) through
// mesh3d and mesh2d, built with -DINCREMESH_CPP_TESTS=ON and run by ctest (CI runs it under
// ASan/UBSan). Each case meshes a small input with the engine's exact self-check on (Delaunay
// with open balls, every subsegment an edge of the 3D mesh, every facet of every face mesh a
// face of the 3D mesh) and checks the run's honesty (complete, budgets). The thorough tests,
// with the harness's independent exact oracles, are the Python ones (tests/test_mesh3d*.py).
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "mesh2d/mesh2d.hpp"
#include "mesh3d/mesh3d.hpp"

#include "check.hpp"

using namespace incremesh;


namespace {

struct Builder {
  Mesh3DInput in;
  int vertex(double x, double y, double z) {
    in.plc.xyz.insert(in.plc.xyz.end(), {x, y, z});
    return static_cast<int>(in.plc.xyz.size() / 3) - 1;
  }
  void facet(std::vector<std::vector<int32_t>> polys, int marker = 0) {
    PlcFacet f;
    f.polygons = std::move(polys);
    f.marker = marker;
    in.plc.facets.push_back(std::move(f));
  }
  // The unit cube's surface cut into k x k squares per face (6 k^2 + 2 vertices), sheared by
  // x += shear y (k and shear dyadic: the coordinates are exact, the facets exactly planar).
  void grid_cube(int k, double shear) {
    std::vector<int> id(static_cast<size_t>((k + 1) * (k + 1) * (k + 1)), -1);
    auto at = [&](int i, int j, int l) {
      int& v = id[static_cast<size_t>((i * (k + 1) + j) * (k + 1) + l)];
      if (v < 0) v = vertex(double(i) / k + shear * (double(j) / k), double(j) / k, double(l) / k);
      return v;
    };
    for (int side = 0; side < 2; ++side) {
      const int c = side * k;
      for (int a = 0; a < k; ++a)
        for (int b = 0; b < k; ++b) {
          facet({{at(c, a, b), at(c, a + 1, b), at(c, a + 1, b + 1), at(c, a, b + 1)}});
          facet({{at(a, c, b), at(a + 1, c, b), at(a + 1, c, b + 1), at(a, c, b + 1)}});
          facet({{at(a, b, c), at(a + 1, b, c), at(a + 1, b + 1, c), at(a, b + 1, c)}});
        }
    }
  }
  // The six faces of the box [x0, x1] x [y0, y1] x [z0, z1] (new vertices).
  void box(double x0, double y0, double z0, double x1, double y1, double z1) {
    int v[8];
    for (int i = 0; i < 8; ++i) v[i] = vertex(i & 1 ? x1 : x0, i & 2 ? y1 : y0, i & 4 ? z1 : z0);
    facet({{v[0], v[1], v[3], v[2]}});
    facet({{v[4], v[5], v[7], v[6]}});
    facet({{v[0], v[1], v[5], v[4]}});
    facet({{v[2], v[3], v[7], v[6]}});
    facet({{v[0], v[2], v[6], v[4]}});
    facet({{v[1], v[3], v[7], v[5]}});
  }
};

Mesh3DOutput run(const Mesh3DInput& in, Mesh3DOptions opt, const char* name) {
  opt.self_check = true;
  Mesh3DOutput out;
  const PlcStatus s = mesh3d(in, opt, &out);
  std::fprintf(stderr, "%-28s status %d complete %d (%s) vertices %zu tets %zu triangles %zu self-check: %s\n", name,
               static_cast<int>(s), out.complete, out.stop_reason.c_str(), out.xyz.size() / 3, out.tets.size() / 4,
               out.triangles.size() / 3, out.stats.self_check.c_str());
  CHECK(s == PlcStatus::Ok);
  return out;
}

double tet_volume_sum(const Mesh3DOutput& out) {
  double v = 0;
  for (size_t t = 0; t + 3 < out.tets.size(); t += 4) {
    const double* a = &out.xyz[3 * static_cast<size_t>(out.tets[t])];
    const double* b = &out.xyz[3 * static_cast<size_t>(out.tets[t + 1])];
    const double* c = &out.xyz[3 * static_cast<size_t>(out.tets[t + 2])];
    const double* d = &out.xyz[3 * static_cast<size_t>(out.tets[t + 3])];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const double w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double z[3] = {d[0] - a[0], d[1] - a[1], d[2] - a[2]};
    v += (u[0] * (w[1] * z[2] - w[2] * z[1]) - u[1] * (w[0] * z[2] - w[2] * z[0]) + u[2] * (w[0] * z[1] - w[1] * z[0])) / 6;
  }
  return v;
}

void test_cube() {
  Builder b;
  b.box(0, 0, 0, 1, 1, 1);
  Mesh3DOptions opt;
  Mesh3DOutput out = run(b.in, opt, "cube");
  CHECK(out.complete);
  CHECK(out.stats.self_check == "ok");
  CHECK(std::fabs(tet_volume_sum(out) - 1.0) < 1e-12);
  opt.max_volume = 1e-3;
  out = run(b.in, opt, "cube, max volume 1e-3");
  CHECK(out.complete);
  CHECK(out.stats.self_check == "ok");
  CHECK(std::fabs(tet_volume_sum(out) - 1.0) < 1e-12);
  CHECK(out.tets.size() / 4 > 1000);
}

void test_cube_minus_pyramid() {  // Figure 8
  Builder b;
  int v[8];
  for (int i = 0; i < 8; ++i) v[i] = b.vertex(i & 1 ? 1 : 0, i & 2 ? 1 : 0, i & 4 ? 1 : 0);
  // Top face with a square hole whose rim goes down to an apex inside the cube.
  const int h0 = b.vertex(0.25, 0.25, 1), h1 = b.vertex(0.75, 0.25, 1), h2 = b.vertex(0.75, 0.75, 1),
            h3 = b.vertex(0.25, 0.75, 1), apex = b.vertex(0.5, 0.5, 0.5);
  b.facet({{v[0], v[1], v[3], v[2]}});
  b.facet({{v[4], v[5], v[7], v[6]}, {h0, h1, h2, h3}});
  b.in.plc.facets.back().holes = {0.5, 0.5, 1.0};
  b.facet({{v[0], v[1], v[5], v[4]}});
  b.facet({{v[2], v[3], v[7], v[6]}});
  b.facet({{v[0], v[2], v[6], v[4]}});
  b.facet({{v[1], v[3], v[7], v[5]}});
  b.facet({{h0, h1, apex}});
  b.facet({{h1, h2, apex}});
  b.facet({{h2, h3, apex}});
  b.facet({{h3, h0, apex}});
  Mesh3DOptions opt;
  Mesh3DOutput out = run(b.in, opt, "cube minus pyramid");
  CHECK(out.complete);
  CHECK(out.stats.self_check == "ok");
  CHECK(std::fabs(tet_volume_sum(out) - (1.0 - 0.25 * 0.5 / 3.0)) < 1e-12);
}

void test_two_boxes() {  // an internal facet, two regions
  Builder b;
  int v[12];
  for (int i = 0; i < 12; ++i) v[i] = b.vertex(i % 3 * 0.5, i / 3 % 2, i / 6);
  // x in {0, 0.5, 1}, y in {0, 1}, z in {0, 1}: index = xi + 3 (yi + 2 zi)
  auto id = [&](int xi, int yi, int zi) { return v[xi + 3 * (yi + 2 * zi)]; };
  for (int zi = 0; zi < 2; ++zi) b.facet({{id(0, 0, zi), id(1, 0, zi), id(2, 0, zi), id(2, 1, zi), id(1, 1, zi), id(0, 1, zi)}, {id(1, 0, zi), id(1, 1, zi)}});
  for (int yi = 0; yi < 2; ++yi) b.facet({{id(0, yi, 0), id(1, yi, 0), id(2, yi, 0), id(2, yi, 1), id(1, yi, 1), id(0, yi, 1)}, {id(1, yi, 0), id(1, yi, 1)}});
  for (int xi = 0; xi < 3; ++xi) b.facet({{id(xi, 0, 0), id(xi, 1, 0), id(xi, 1, 1), id(xi, 0, 1)}});
  b.in.regions.push_back({0.25, 0.5, 0.5, 7.0, -1});
  b.in.regions.push_back({0.75, 0.5, 0.5, 9.0, 1e-3});
  Mesh3DOptions opt;
  Mesh3DOutput out = run(b.in, opt, "two boxes, two regions");
  CHECK(out.complete);
  CHECK(out.stats.self_check == "ok");
  CHECK(std::fabs(tet_volume_sum(out) - 1.0) < 1e-12);
  int in1 = 0, in2 = 0;
  for (size_t t = 0; t < out.tet_region.size(); ++t) {
    in1 += out.tet_region[t] == 1;
    in2 += out.tet_region[t] == 2;
    CHECK(out.tet_region[t] == 1 || out.tet_region[t] == 2);
  }
  CHECK(in1 > 0 && in2 > in1);
}

void test_slanted_prism() {  // facet points on slanted facets
  Builder b;
  const double s = 0.25;  // dyadic: the side faces are exactly planar parallelograms
  int lo[3], hi[3];
  const double P[3][2] = {{0, 0}, {1, 0.1875}, {0.3125, 0.875}};
  for (int i = 0; i < 3; ++i) lo[i] = b.vertex(P[i][0], P[i][1], 0);
  for (int i = 0; i < 3; ++i) hi[i] = b.vertex(P[i][0] + s, P[i][1] + 0.125, 1);
  b.facet({{lo[0], lo[1], lo[2]}});
  b.facet({{hi[0], hi[1], hi[2]}});
  for (int i = 0; i < 3; ++i) b.facet({{lo[i], lo[(i + 1) % 3], hi[(i + 1) % 3], hi[i]}});
  Mesh3DOptions opt;
  opt.max_volume = 2e-3;
  Mesh3DOutput out = run(b.in, opt, "slanted prism");
  CHECK(out.complete);
  CHECK(out.stats.self_check == "ok");
  int face_points = 0;
  for (const int8_t k : out.vkind) face_points += k == 2;
  CHECK(face_points > 0);
}

void test_budget() {
  Builder b;
  b.box(0, 0, 0, 1, 1, 1);
  Mesh3DOptions opt;
  opt.max_volume = 1e-5;
  opt.max_steiner = 500;
  Mesh3DOutput out = run(b.in, opt, "cube, budget 500");
  CHECK(!out.complete);
  CHECK(out.stop_reason == "max_steiner");
}

// threads = 2 (the intersection check and the small-angle classification on a second thread,
// beside the insertion of the input points): the same output as one thread, and the same error
// for an input with crossing facets. Run under ThreadSanitizer too.
void test_two_threads() {
  Builder b;
  b.box(0, 0, 0, 1, 1, 1);
  b.box(2, 0, 0, 3, 1, 1);
  Mesh3DOptions opt;
  opt.max_volume = 1e-3;
  Mesh3DOutput one = run(b.in, opt, "two boxes, 1 thread");
  opt.threads = 2;
  Mesh3DOutput two = run(b.in, opt, "two boxes, 2 threads");
  CHECK(one.complete && two.complete);
  CHECK(one.xyz == two.xyz);
  CHECK(one.tets.size() == two.tets.size());
  bool same = one.tets.size() == two.tets.size();
  for (size_t i = 0; same && i < one.tets.size(); ++i) same = one.tets[i] == two.tets[i];
  CHECK(same);
  CHECK(one.triangles == two.triangles && one.subsegments == two.subsegments);
  CHECK(one.stats.predicate_calls == two.stats.predicate_calls);
  // A classification with many small-angle pairs, made on the second thread.
  Builder g;
  g.grid_cube(32, 0.75);  // edges meeting at 53 degrees: small-angle pairs to find
  Mesh3DOptions gopt;
  Mesh3DOutput g1 = run(g.in, gopt, "grid cube, 1 thread");
  gopt.threads = 2;
  Mesh3DOutput g2 = run(g.in, gopt, "grid cube, 2 threads");
  CHECK(g1.complete && g2.complete && g1.xyz == g2.xyz && g1.triangles == g2.triangles);
  CHECK(g1.stats.small_angle_pairs > 1000 && g1.stats.small_angle_pairs == g2.stats.small_angle_pairs);
  CHECK(g1.stats.acute_vertices == g2.stats.acute_vertices);
  CHECK(g1.stats.predicate_calls == g2.stats.predicate_calls && g1.stats.predicate_exact == g2.stats.predicate_exact);
  std::fprintf(stderr, "%-28s %lld small-angle pairs, %lld acute vertices\n", "grid cube",
               static_cast<long long>(g1.stats.small_angle_pairs), static_cast<long long>(g1.stats.acute_vertices));
  same = g1.tets.size() == g2.tets.size();
  for (size_t i = 0; same && i < g1.tets.size(); ++i) same = g1.tets[i] == g2.tets[i];
  CHECK(same);
  // A third box through the first: facets cross (found by the intersection check).
  b.box(0.5, 0.25, 0.25, 1.5, 0.75, 0.75);
  Mesh3DOutput bad1, bad2;
  opt.threads = 1;
  const PlcStatus s1 = mesh3d(b.in, opt, &bad1);
  opt.threads = 2;
  const PlcStatus s2 = mesh3d(b.in, opt, &bad2);
  CHECK(s1 == PlcStatus::FacetsIntersect);
  CHECK(s2 == s1 && bad2.error.message == bad1.error.message);
  std::fprintf(stderr, "%-28s %s\n", "crossing boxes, 2 threads", bad2.error.message.c_str());
}

void test_mesh2d_square() {
  Mesh2DInput in;
  in.xy = {0, 0, 1, 0, 1, 1, 0, 1};
  in.segments = {0, 1, 1, 2, 2, 3, 3, 0};
  Mesh2DOptions opt;
  opt.max_area = 1e-3;
  opt.self_check = true;
  Mesh2DOutput out;
  CHECK(mesh2d(in, opt, &out) == Mesh2DStatus::Ok);
  CHECK(out.complete);
  CHECK(out.stats.self_check == "ok");
  CHECK(out.triangles.size() / 3 > 1000);
}

}  // namespace

int main() {
  test_mesh2d_square();
  test_cube();
  test_cube_minus_pyramid();
  test_two_boxes();
  test_slanted_prism();
  test_budget();
  test_two_threads();
  if (failures) {
    std::fprintf(stderr, "%d check(s) failed\n", failures);
    return 1;
  }
  std::printf("mesh3d self-check: all passed\n");
  return 0;
}
