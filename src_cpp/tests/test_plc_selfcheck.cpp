// test_plc_selfcheck.cpp: a C++-only self-test of the input checks (src_cpp/plc/), built with
// -DINCREMESH_CPP_TESTS=ON and run by ctest (CI runs it under ASan/UBSan). The thorough
// comparison with an independent exact oracle is in Python (tests/test_plc_intersections.py,
// against harness.validate); this one checks the intersection predicates on cases whose
// answer is known by construction — exact degeneracies on dyadic grids, the same cases one
// ulp away, every failure status of analyze_plc with its features — and the facet region's
// queries on a facet with a carved loop, the Theorem 5.2 angles of a cube, and that facet
// regions shared between the checks and the angles (FacetRegions) change no answer.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "plc/angles.hpp"
#include "plc/box_tree.hpp"
#include "plc/facet_region.hpp"
#include "plc/intersections.hpp"
#include "plc/plc.hpp"

#include "check.hpp"

using namespace incremesh;


static double up(double x) { return std::nextafter(x, 1e300); }

static void test_pair_predicates() {
  // A point of a slanted dyadic line is inside the segment exactly; one ulp off it is not.
  const double a[3] = {0, 0, 0}, b[3] = {4, 2, 1}, mid[3] = {2, 1, 0.5}, end[3] = {4, 2, 1};
  CHECK(in_open_segment(mid, a, b, 3));
  CHECK(!in_open_segment(end, a, b, 3));
  const double off[3] = {2, 1, up(0.5)};
  CHECK(!in_open_segment(off, a, b, 3));
  const double beyond[3] = {6, 3, 1.5};
  CHECK(!in_open_segment(beyond, a, b, 3));
  const double a2[2] = {0, 0}, b2[2] = {3, 3}, m2[2] = {1, 1}, o2[2] = {1, up(1.0)};
  CHECK(in_open_segment(m2, a2, b2, 2));
  CHECK(!in_open_segment(o2, a2, b2, 2));
  // Two coplanar edges of the plane x + y + z = 1 crossing, and the same with one end lifted.
  const double p[3] = {1, 0, 0}, q[3] = {0, 0.5, 0.5}, r[3] = {0, 1, 0}, s[3] = {0.5, 0, 0.5};
  CHECK(edges_contact(p, q, r, s, 3) == EdgeContact::Cross);
  const double s_up[3] = {0.5, 0, up(0.5)};
  CHECK(edges_contact(p, q, r, s_up, 3) == EdgeContact::None);  // skew now
  // Touching at an end (reported as a vertex inside an edge, not here).
  const double t0[3] = {0.5, 0.25, 0.25}, t1[3] = {0, 0, 1};  // t0 is the midpoint of p q
  CHECK(edges_contact(p, q, t0, t1, 3) == EdgeContact::None);
  CHECK(in_open_segment(t0, p, q, 3));
  // Shared end: overlap along one ray, or a straight angle (no overlap).
  const double o[3] = {0, 0, 0}, x1[3] = {2, 4, 6}, x2[3] = {1, 2, 3}, x3[3] = {-1, -2, -3};
  CHECK(edges_contact_shared(o, x1, x2, 3) == EdgeContact::Overlap);
  CHECK(edges_contact_shared(o, x1, x3, 3) == EdgeContact::None);
  const double x2b[3] = {1, 2, up(3.0)};
  CHECK(edges_contact_shared(o, x1, x2b, 3) == EdgeContact::None);
  // 2D crossing and T-touch.
  const double c0[2] = {0, 0}, c1[2] = {2, 2}, c2[2] = {0, 2}, c3[2] = {2, 0}, c4[2] = {1, 1};
  CHECK(edges_contact(c0, c1, c2, c3, 2) == EdgeContact::Cross);
  CHECK(edges_contact(c0, c1, c2, c4, 2) == EdgeContact::None);
}

// A square [0,4]^2 at height z with a square inner loop [1,3]^2; `hole` carves the inner loop.
static Plc annulus_plc(bool hole) {
  Plc plc;
  plc.dim = 3;
  const double pts[8][2] = {{0, 0}, {4, 0}, {4, 4}, {0, 4}, {1, 1}, {1, 3}, {3, 3}, {3, 1}};
  for (auto& q : pts) plc.xyz.insert(plc.xyz.end(), {q[0], q[1], 0.0});
  PlcFacet F;
  F.polygons = {{0, 1, 2, 3}, {4, 5, 6, 7}};
  if (hole) F.holes = {2, 2, 0};
  plc.facets.push_back(F);
  return plc;
}

static void test_facet_region() {
  for (bool hole : {false, true}) {
    Plc plc = annulus_plc(hole);
    PlcRelations rel;
    const PlcResult r = analyze_plc(plc, &rel);
    CHECK(r.status == PlcStatus::Ok);
    const FacetRegion R(plc, 0);
    const double centre[3] = {2, 2, 0}, ring[3] = {0.5, 2, 0}, outside[3] = {5, 2, 0}, side[3] = {2, 0, 0};
    CHECK(R.locate_point(centre) == (hole ? FacetRegion::Where::Outside : FacetRegion::Where::Inside));
    CHECK(R.locate_point(ring) == FacetRegion::Where::Inside);
    CHECK(R.locate_point(outside) == FacetRegion::Where::Outside);
    CHECK(R.locate_point(side) == FacetRegion::Where::Boundary);
    // Lines through the plane: through the middle (hole or not), through the ring, outside.
    const double a[3] = {2, 2, -1}, b[3] = {2.5, 1.5, 1};
    CHECK(R.locate_crossing(a, b) == (hole ? FacetRegion::Where::Outside : FacetRegion::Where::Inside));
    const double c[3] = {0.5, 0.5, -1}, d[3] = {0.5, 3.5, 1};
    CHECK(R.locate_crossing(c, d) == FacetRegion::Where::Inside);
    const double e[3] = {4.5, 2, -1}, f[3] = {5, 2, 1};
    CHECK(R.locate_crossing(e, f) == FacetRegion::Where::Outside);
    // The line crossing exactly through the ray's vertices (degenerate for the ray test).
    const double g[3] = {0.5, 0.5, -1}, h[3] = {1.5, 1.5, 1};  // crosses at (1, 1): an inner vertex
    CHECK(R.locate_crossing(g, h) == FacetRegion::Where::Boundary);
    // Near a vertex of the inner loop: into the inner square, into the ring.
    const double into[3] = {3, 3, 0}, away[3] = {0, 0, 0};
    CHECK(R.inside_near(4, into) == !hole);
    CHECK(R.inside_near(4, away));
    // The sides of the inner loop's edge (1,1)-(1,3): the ring on the left (x < 1).
    bool left = false, right = false;
    R.edge_sides(4, 5, &left, &right);
    CHECK(left && right == !hole);
  }
}

// A surface of triangle facets on the given coordinates (3 per vertex).
static Plc triangle_surface(std::vector<double> xyz, const std::vector<std::vector<int32_t>>& tris) {
  Plc plc;
  plc.dim = 3;
  plc.xyz = std::move(xyz);
  for (const auto& tri : tris) {
    PlcFacet F;
    F.polygons = {tri};
    plc.facets.push_back(F);
  }
  return plc;
}

static Plc cube() {
  Plc plc;
  plc.dim = 3;
  for (int k = 0; k < 8; ++k) plc.xyz.insert(plc.xyz.end(), {double(k & 1), double((k >> 1) & 1), double(k >> 2)});
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (auto& q : faces) {
    PlcFacet F;
    F.polygons = {{q[0], q[1], q[2], q[3]}};
    plc.facets.push_back(F);
  }
  return plc;
}

static PlcResult run(Plc plc) {
  PlcRelations rel;
  return analyze_plc(plc, &rel);
}

static bool names(const PlcResult& r, PlcStatus s, const std::string& text) {
  const bool ok = r.status == s && r.message.find(text) != std::string::npos;
  if (!ok) std::fprintf(stderr, "  got %s: %s (wanted %s, '%s')\n", plc_status_name(r.status), r.message.c_str(),
                        plc_status_name(s), text.c_str());
  return ok;
}

static int add_vertex(Plc* plc, double x, double y, double z) {
  plc->xyz.insert(plc->xyz.end(), {x, y, z});
  return plc->n_vertices() - 1;
}

static void test_statuses() {
  CHECK(run(cube()).status == PlcStatus::Ok);
  {  // a segment through the cube's bottom facet
    Plc p = cube();
    const int a = add_vertex(&p, 0.5, 0.25, -1), b = add_vertex(&p, 0.5, 0.25, 0.5);
    p.segments = {a, b};
    const PlcResult r = run(p);
    CHECK(names(r, PlcStatus::SegmentFacetIntersect, "segment 0 (vertices 8, 9) crosses facet 0"));
    CHECK(r.a.kind == PlcFeatureKind::Segment && r.a.id == 0 && r.b.kind == PlcFeatureKind::Facet && r.b.id == 0);
  }
  {  // the same segment moved to touch the bottom at its end: a vertex inside a facet
    Plc p = cube();
    const int a = add_vertex(&p, 0.5, 0.25, -1), b = add_vertex(&p, 0.5, 0.25, 0);
    p.segments = {a, b};
    CHECK(names(run(p), PlcStatus::VertexInFacet, "vertex 9 lies inside facet 0"));
  }
  {  // a vertex one ulp below the bottom facet is outside it: valid
    Plc p = cube();
    const int a = add_vertex(&p, 0.5, 0.25, -1), b = add_vertex(&p, 0.5, 0.25, -0x1p-1074);
    p.segments = {a, b};
    CHECK(run(p).status == PlcStatus::Ok);
  }
  {  // a vertex on an edge of the cube (T-junction)
    Plc p = cube();
    const int a = add_vertex(&p, 0.5, 0, 0), b = add_vertex(&p, 0.5, -1, -1);
    p.segments = {a, b};
    CHECK(names(run(p), PlcStatus::VertexInEdge, "vertex 8 lies inside edge (0, 1)"));
  }
  {  // two free segments crossing
    Plc p = cube();
    const int a = add_vertex(&p, 2, 0, 0), b = add_vertex(&p, 3, 1, 0), c = add_vertex(&p, 2, 1, 0),
              d = add_vertex(&p, 3, 0, 0);
    p.segments = {a, b, c, d};
    const PlcResult r = run(p);
    CHECK(names(r, PlcStatus::SegmentsIntersect, "segment 0 (vertices 8, 9) and segment 1 (vertices 10, 11) cross"));
  }
  {  // a segment crossing an edge of a facet in its plane
    Plc p = cube();
    const int a = add_vertex(&p, 0.5, -0.5, 0), b = add_vertex(&p, 0.5, 0.5, 0);
    p.segments = {a, b};
    // b lies inside facet 0 too, but edges crossing (stage B) are found before that (stage C).
    const PlcResult r = run(p);
    CHECK(names(r, PlcStatus::SegmentFacetIntersect, "segment 0 (vertices 8, 9) and edge (0, 1) of facets"));
  }
  {  // a segment through the cube between two of its vertices: a diagonal of the bottom facet
    Plc p = cube();
    p.segments = {0, 3};
    CHECK(names(run(p), PlcStatus::SegmentFacetIntersect, "segment 0 (vertices 0, 3) runs through the interior of facet 0"));
  }
  {  // a triangle piercing the cube's top facet: facets intersect
    Plc p = cube();
    const int a = add_vertex(&p, 0.25, 0.25, 0.5), b = add_vertex(&p, 0.75, 0.25, 0.5), c = add_vertex(&p, 0.5, 0.5, 2);
    PlcFacet F;
    F.polygons = {{a, b, c}};
    p.facets.push_back(F);
    CHECK(names(run(p), PlcStatus::FacetsIntersect, "facets 6 and 1 intersect: edge (8, 10) of facet 6 crosses facet 1"));
  }
  {  // coplanar overlap sharing every edge: an inner loop given again as its own facet
    Plc p = annulus_plc(false);
    PlcFacet F;
    F.polygons = {{4, 5, 6, 7}};
    p.facets.push_back(F);
    CHECK(names(run(p), PlcStatus::FacetsIntersect, "facets 0 and 1 overlap"));
    Plc q = annulus_plc(true);  // the inner loop carved: the second facet fills the hole (valid)
    q.facets.push_back(F);
    CHECK(run(q).status == PlcStatus::Ok);
  }
  {  // a facet whose own loops cross
    Plc p;
    p.dim = 3;
    const double pts[6][2] = {{0, 0}, {4, 0}, {4, 4}, {0, 4}, {2, 2}, {6, 2}};
    for (auto& q : pts) add_vertex(&p, q[0], q[1], 0);
    PlcFacet F;
    F.polygons = {{0, 1, 2, 3}, {4, 5}};
    p.facets.push_back(F);
    CHECK(names(run(p), PlcStatus::FacetsIntersect, "facet 0 intersects itself"));
  }
  {  // duplicates
    Plc p = cube();
    p.segments = {0, 7, 7, 0};
    CHECK(names(run(p), PlcStatus::DuplicateSegment, "segments 0 and 1 are the same edge (vertices 0, 7)"));
    Plc q = cube();
    PlcFacet F;
    F.polygons = {{1, 3, 2, 0}};
    q.facets.push_back(F);
    CHECK(names(run(q), PlcStatus::DuplicateFacet, "facets 0 and 6 have the same vertices (0, 1, 2, 3)"));
  }
  {  // non-planar and degenerate facets
    Plc p = cube();
    p.xyz[3 * 7 + 2] = up(1.0);
    CHECK(names(run(p), PlcStatus::NonPlanarFacet, "facet 1 is not planar: vertex"));
    Plc q = cube();
    add_vertex(&q, 2, 0, 0);
    PlcFacet F;
    F.polygons = {{0, 1, 8}};
    q.facets.push_back(F);
    CHECK(names(run(q), PlcStatus::DegenerateFacet, "facet 6: all its vertices are collinear"));
  }
  {  // 2D: a vertex on a segment and crossing segments
    Plc p;
    p.dim = 2;
    p.xyz = {0, 0, 4, 0, 2, 0, 2, -1};
    p.segments = {0, 1, 2, 3};
    CHECK(names(run(p), PlcStatus::VertexInEdge, "vertex 2 lies inside segment 0"));
    p.xyz = {0, 0, 4, 0, 1, 1, 2.5, -1};  // (1, 1)-(2.5, -1) crosses the x axis at 1.75
    p.segments = {0, 1, 2, 3};
    CHECK(names(run(p), PlcStatus::SegmentsIntersect, "segment 0 (vertices 0, 1) and segment 1 (vertices 2, 3) cross"));
  }
  {  // the time limit: a tiny budget on a valid input ends complete or honestly incomplete
    Plc p = cube();
    PlcRelations rel;
    PlcCheckOptions opt;
    opt.time_limit = 1e-9;
    const PlcResult r = analyze_plc(p, &rel, opt);
    CHECK(r.status == PlcStatus::Ok);
    CHECK(r.complete || r.message.find("time limit") != std::string::npos);
  }
}

static void test_angles() {
  Plc p = cube();
  PlcRelations rel;
  CHECK(analyze_plc(p, &rel).status == PlcStatus::Ok);
  const PlcAngles a = classify_angles(p, rel);
  CHECK(a.segment_segment.degrees == 90 && a.dihedral.degrees == 90);
  CHECK(std::fabs(a.segment_facet.degrees - 90) < 1e-12);
  CHECK(std::isnan(a.facet_facet.degrees));  // facets of a cube meeting at a corner share an edge there
  CHECK(a.meets_hypotheses);
  // A tetrahedron with a sharp apex breaks the hypotheses (small face angles).
  Plc t = triangle_surface({0, 0, 0, 1, 0, 0, 0, 1, 0, 0.0625, 0.0625, 8}, {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}});
  PlcRelations rt;
  CHECK(analyze_plc(t, &rt).status == PlcStatus::Ok);
  const PlcAngles b = classify_angles(t, rt);
  CHECK(b.segment_segment.degrees < 10 && !b.segment_segment_ok && !b.meets_hypotheses);
  CHECK(b.segment_segment.at == 3);
  CHECK(b.dihedral.degrees < 90 && !b.dihedral_ok);
}

static bool same_angle(const PlcAngle& x, const PlcAngle& y) {
  const bool deg = std::isnan(x.degrees) ? std::isnan(y.degrees) : x.degrees == y.degrees;
  return deg && x.at == y.at && x.a == y.a && x.b == y.b;
}

// One FacetRegions shared by analyze_plc and classify_angles (as mesh3d does) gives the same
// answers, bit for bit, as each building its own regions; a region is built once.
static void test_shared_regions() {
  Plc t = triangle_surface({0, 0, 0, 1, 0, 0, 0, 1, 0, 0.0625, 0.0625, 8, 0.25, 0.25, -1},
                           {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}, {0, 1, 4}, {1, 2, 4}, {2, 0, 4}});
  for (const Plc& base : {cube(), t}) {
    Plc own = base, shared = base;
    PlcRelations r_own, r_shared;
    FacetRegions regions(shared);
    const PlcResult a = analyze_plc(own, &r_own);
    const PlcResult b = analyze_plc(shared, &r_shared, PlcCheckOptions(), &regions);
    CHECK(a.status == b.status && a.message == b.message);
    if (a.status != PlcStatus::Ok) continue;
    const PlcAngles x = classify_angles(own, r_own), y = classify_angles(shared, r_shared, &regions);
    CHECK(same_angle(x.segment_segment, y.segment_segment) && same_angle(x.segment_facet, y.segment_facet));
    CHECK(same_angle(x.facet_facet, y.facet_facet) && same_angle(x.dihedral, y.dihedral));
    CHECK(x.meets_hypotheses == y.meets_hypotheses && x.dihedral_ok == y.dihedral_ok);
    CHECK(&regions(0) == &regions(0) && regions(0).facet() == 0);
  }
  // A rejected input is rejected the same way with shared regions (a vertex inside a facet).
  Plc bad = cube();
  bad.xyz.insert(bad.xyz.end(), {0.5, 0.5, 0});
  PlcRelations r1, r2;
  Plc b1 = bad, b2 = bad;
  FacetRegions regions(b2);
  const PlcResult e1 = analyze_plc(b1, &r1), e2 = analyze_plc(b2, &r2, PlcCheckOptions(), &regions);
  CHECK(e1.status == PlcStatus::VertexInFacet && e1.status == e2.status && e1.message == e2.message);
}

// FacetRegions::edge_sides's answer for a triangle facet, from its orientation, against the
// facet's region's (FacetRegion::edge_sides), for every side in both directions: the facets of
// a slanted closed surface (projected along each of the three axes), and triangles in one
// projection, one of them collinear there (orientation 0, taken as counterclockwise).
static void test_triangle_edge_sides() {
  Plc t = triangle_surface({0, 0, 0, 3, 1, 0.5, 1, 2, 0.25, 0.5, 0.75, 4}, {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}});
  PlcRelations rel;
  CHECK(analyze_plc(t, &rel).status == PlcStatus::Ok);
  Plc flat = t;  // (a facet's projection made degenerate on purpose: only edge_sides reads it)
  for (PlcFacet& F : flat.facets) F.axis = 2;
  flat.xyz = {0, 0, 0, 1, 1, 0, 2, 2, 1, 0, 1, 1};
  int checked = 0;
  for (const Plc* plc : {&t, &flat}) {
    for (int32_t f = 0; f < static_cast<int32_t>(plc->facets.size()); ++f) {
      const std::vector<int32_t>& v = plc->facets[static_cast<size_t>(f)].polygons[0];
      const FacetRegion region(*plc, f);
      for (int k = 0; k < 3; ++k)
        for (int dir = 0; dir < 2; ++dir) {
          const int32_t a = v[static_cast<size_t>(dir ? (k + 1) % 3 : k)], b = v[static_cast<size_t>(dir ? k : (k + 1) % 3)];
          bool l0 = false, r0 = false, l1 = false, r1 = false;
          region.edge_sides(a, b, &l0, &r0);
          FacetRegions fresh(*plc);
          fresh.edge_sides(f, a, b, &l1, &r1);
          CHECK(l0 == l1 && r0 == r1 && l0 != r0);
          ++checked;
        }
    }
  }
  CHECK(checked == 48);
}

// The box tree's joins against every pair tested directly: boxes on a coarse integer grid (many
// share a face, an edge or a corner exactly, and some are single points), several hundred of
// them (trees of many levels), the same pair sets from join, self_join and queries, and a
// join that stops when asked.
static void test_box_tree_joins() {
  uint64_t seed = 12345;
  auto next = [&](int m) {
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<int>((seed >> 33) % static_cast<uint64_t>(m));
  };
  auto boxes = [&](int n) {
    std::vector<Box3> v(static_cast<size_t>(n));
    for (Box3& b : v)
      for (int k = 0; k < 3; ++k) {
        b.lo[k] = next(16);
        b.hi[k] = b.lo[k] + (next(4) == 0 ? 0 : next(5));
      }
    return v;
  };
  const std::vector<Box3> A = boxes(700), B = boxes(300);
  const BoxTree ta(A), tb(B);
  std::vector<std::pair<int32_t, int32_t>> want, got, want_self, got_self, by_query;
  for (int32_t i = 0; i < 700; ++i)
    for (int32_t j = 0; j < 300; ++j)
      if (A[static_cast<size_t>(i)].overlaps(B[static_cast<size_t>(j)])) want.emplace_back(i, j);
  for (int32_t i = 0; i < 700; ++i)
    for (int32_t j = i + 1; j < 700; ++j)
      if (A[static_cast<size_t>(i)].overlaps(A[static_cast<size_t>(j)])) want_self.emplace_back(i, j);
  ta.join(tb, [&](int32_t i, int32_t j) { return got.emplace_back(i, j), false; });
  ta.self_join([&](int32_t i, int32_t j) {
    CHECK(i < j);
    return got_self.emplace_back(i, j), false;
  });
  std::vector<int32_t> cand;
  for (int32_t i = 0; i < 700; ++i) {
    cand.clear();
    tb.query(A[static_cast<size_t>(i)], &cand);
    for (const int32_t j : cand) by_query.emplace_back(i, j);
  }
  for (auto* v : {&got, &got_self, &by_query}) std::sort(v->begin(), v->end());
  CHECK(want.size() > 1000 && want_self.size() > 1000);
  CHECK(got == want);
  CHECK(got_self == want_self);
  CHECK(by_query == want);
  size_t calls = 0;
  CHECK(ta.self_join([&](int32_t, int32_t) { return ++calls == 10; }));
  CHECK(calls == 10);
  CHECK(!ta.join(BoxTree(std::vector<Box3>()), [](int32_t, int32_t) { return true; }));
}

int main() {
  test_pair_predicates();
  test_box_tree_joins();
  test_facet_region();
  test_statuses();
  test_angles();
  test_shared_regions();
  test_triangle_edge_sides();
  if (failures) {
    std::fprintf(stderr, "%d check(s) failed\n", failures);
    return EXIT_FAILURE;
  }
  std::printf("plc self-check: all checks passed\n");
  return EXIT_SUCCESS;
}
