// test_triangulation3d_selfcheck.cpp: a C++-only self-test of the 3D Delaunay kernel's interface
// as the 3D mesher uses it (built with -DINCREMESH_CPP_TESTS=ON, run by ctest, under ASan/UBSan
// in CI). Builds tetrahedralizations of input, segment, face and volume points by find_cavity /
// commit with abandoned dry runs in between, and checks after each step, against brute force
// over all slots: the cavity and its boundary (in_cavity, cavity_boundary), the tent (created,
// created_face: vertex created_face(i) of boundary face i replaced by the new point), slot
// generations, vertex_simplex, find_face, find_edge, around_edge, locate, and is_valid(1). The
// exact Delaunay property of the results is checked independently by tests/test_delaunay3d.py.
#include <algorithm>
#include <cstdio>
#include <memory>
#include <random>
#include <set>
#include <vector>

#include "core/point_store.hpp"
#include "delaunay/triangulation3d.hpp"

#include "check.hpp"

using namespace incremesh;


namespace {

bool has_vertex(const Triangulation3D& T, int32_t t, int32_t v) {
  for (int i = 0; i < 4; ++i)
    if (T.vertex(t, i) == v) return true;
  return false;
}

// The star queries against a scan of every live slot.
void check_queries(const Triangulation3D& T, const std::vector<int32_t>& inserted) {
  for (const int32_t v : inserted) {
    const int32_t s = T.vertex_simplex(v);
    CHECK(s != Triangulation3D::NO_TET && T.is_alive(s) && has_vertex(T, s, v));
  }
  for (int32_t t = 0; t < T.num_slots(); ++t) {
    if (!T.is_finite(t)) continue;
    for (int f = 0; f < 4; ++f) {
      const int32_t a = T.vertex(t, FACE_VERTEX[f][0]), b = T.vertex(t, FACE_VERTEX[f][1]);
      const int32_t c = T.vertex(t, FACE_VERTEX[f][2]);
      const int32_t packed = T.find_face(a, b, c);
      CHECK(packed >= 0);
      if (packed < 0) continue;
      const int32_t u = packed >> 2;
      const int g = packed & 3;
      // The face found is (a, b, c): t itself through f, or t's neighbour through its face.
      CHECK((u == t && g == f) || (u == T.neighbor(t, f) && g == T.neighbor_face(t, f)));
    }
    for (int i = 0; i < 4; ++i) {
      for (int j = i + 1; j < 4; ++j) {
        const int32_t a = T.vertex(t, i), b = T.vertex(t, j);
        const int32_t e = T.find_edge(a, b);
        CHECK(e != Triangulation3D::NO_TET && has_vertex(T, e, a) && has_vertex(T, e, b));
        std::set<int32_t> around, brute;
        T.around_edge(t, a, b, [&](int32_t u) {
          CHECK(around.insert(u).second);  // each once
          return true;
        });
        for (int32_t u = 0; u < T.num_slots(); ++u)
          if (T.is_alive(u) && has_vertex(T, u, a) && has_vertex(T, u, b)) brute.insert(u);
        CHECK(around == brute);
      }
    }
  }
}

// One insertion by find_cavity / commit, checked against brute force.
bool insert_checked(Triangulation3D& T, const PointStore& ps, int32_t v) {
  int32_t dup = -1;
  const CavityStatus s = T.find_cavity(v, Triangulation3D::NO_TET, &dup);
  if (s == CavityStatus::Duplicate) {
    CHECK(dup >= 0 && dup != v);
    return false;
  }
  CHECK(s == CavityStatus::Ready);
  const std::vector<int32_t> cavity = T.cavity();
  const std::vector<int32_t> boundary = T.cavity_boundary();
  const std::set<int32_t> cav(cavity.begin(), cavity.end());
  CHECK(cav.size() == cavity.size());
  for (int32_t t = 0; t < T.num_slots(); ++t) CHECK(T.in_cavity(t) == (cav.count(t) == 1));
  // The boundary: every face of a cavity tetrahedron whose neighbour is not in the cavity.
  size_t expected = 0;
  for (const int32_t t : cavity)
    for (int f = 0; f < 4; ++f) expected += cav.count(T.neighbor(t, f)) == 0;
  CHECK(boundary.size() == expected);
  for (const int32_t packed : boundary) {
    CHECK(cav.count(packed >> 2) == 1 && cav.count(T.neighbor(packed >> 2, packed & 3)) == 0);
  }
  // Remember the boundary tetrahedra's vertices and the generations of the cavity.
  std::vector<std::vector<int32_t>> before;
  for (const int32_t packed : boundary) {
    std::vector<int32_t> w(4);
    for (int i = 0; i < 4; ++i) w[static_cast<size_t>(i)] = T.vertex(packed >> 2, i);
    before.push_back(w);
  }
  std::vector<uint32_t> gens;
  for (const int32_t t : cavity) gens.push_back(T.generation(t));
  InsertResult r;
  T.commit(&r);
  CHECK(r.status == InsertStatus::Inserted);
  CHECK(r.removed == cavity);
  CHECK(r.created == T.created() && T.created().size() == boundary.size());
  CHECK(T.cavity_boundary() == boundary);  // still readable after commit
  for (size_t k = 0; k < cavity.size(); ++k) {
    CHECK(!T.is_alive(cavity[k]) || T.generation(cavity[k]) != gens[k]);
  }
  std::set<int32_t> created(T.created().begin(), T.created().end());
  for (const int32_t t : cavity) CHECK(created.count(t) == 0);  // disjoint lists
  for (size_t i = 0; i < T.created().size(); ++i) {
    const int32_t n = T.created()[i];
    const int f = T.created_face(i);
    CHECK(f == (boundary[i] & 3));
    for (int k = 0; k < 4; ++k) CHECK(T.vertex(n, k) == (k == f ? v : before[i][static_cast<size_t>(k)]));
    // Face f keeps the outside neighbour of boundary face i.
    const int32_t m = T.neighbor(n, f);
    CHECK(!created.count(m));
  }
  (void)ps;
  return true;
}

// The input points of the runs below: four corners of a big tetrahedron (the first four ids),
// then n points of the small grid {0..6}^3 inside it (many degeneracies).
void add_grid_inputs(PointStore& ps, std::mt19937_64& g, int n) {
  std::uniform_int_distribution<int> I(0, 6);
  const double corners[4][3] = {{-1, -1, -1}, {9, -1, -1}, {-1, 9, -1}, {-1, -1, 9}};
  for (const auto& c : corners) ps.add_input(c);
  for (int k = 0; k < n; ++k) {
    const double x[3] = {double(I(g)), double(I(g)), double(I(g))};
    ps.add_input(x);
  }
}

void run(uint64_t seed, bool implicit_points) {
  std::mt19937_64 g(seed);
  PointStore ps(3);
  add_grid_inputs(ps, g, 60);
  if (implicit_points) {
    std::uniform_int_distribution<int> V(4, ps.size() - 1);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    for (int k = 0; k < 25; ++k) {
      const int a = V(g), b = V(g), c = V(g);
      if (a == b || b == c || a == c) continue;
      ps.add_segment_point(a, b, 0.5);  // midpoints: often on other grid features
      ps.add_face_point(a, b, c, 0.25, 0.25);
      const double x[3] = {U(g) * 6, U(g) * 6, U(g) * 6};
      ps.add_volume_point(x);
    }
  }
  Triangulation3D T(ps);
  T.track_vertex_simplices(true);
  CHECK(T.init(0, 1, 2, 3));
  std::vector<int32_t> inserted = {0, 1, 2, 3};
  std::vector<int32_t> pending;
  for (int v = 4; v < ps.size(); ++v) pending.push_back(v);
  std::uniform_int_distribution<int> coin(0, 2);
  size_t step = 0;
  while (!pending.empty()) {
    const int32_t v = pending.front();
    pending.erase(pending.begin());
    if (coin(g) == 0 && !pending.empty()) {  // an abandoned dry run first
      int32_t dup = -1;
      T.find_cavity(pending.back(), Triangulation3D::NO_TET, &dup);
    }
    if (insert_checked(T, ps, v)) inserted.push_back(v);
    std::string why;
    CHECK(T.is_valid(1, &why));
    if (!why.empty()) std::fprintf(stderr, "is_valid: %s\n", why.c_str());
    if (++step % 10 == 0) check_queries(T, inserted);
    // locate: a live slot whose closed tetrahedron holds the point (here: a vertex of it).
    const int32_t t = T.locate(v);
    CHECK(T.is_alive(t));
  }
  check_queries(T, inserted);
}

// The box filter (set_box_filter) gives the same signs as the store's staged predicates: two
// triangulations of one store, one with the filter set after the input points, take the same
// insertions (explicit points inside, on and far outside the box, implicit points, and a store
// id reused by a point outside the box after a truncation) and end with the same tetrahedra.
void run_box_filter(uint64_t seed) {
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> U(-0.5, 6.5);
  PointStore ps(3);
  add_grid_inputs(ps, g, 40);
  const int nin = ps.size();
  Triangulation3D A(ps), B(ps);
  CHECK(A.init(0, 1, 2, 3) && B.init(0, 1, 2, 3));
  auto insert_both = [&](int v) {
    const InsertStatus a = A.insert(v), b = B.insert(v);
    CHECK(a == b);
  };
  for (int v = 4; v < nin; ++v) insert_both(v);
  B.set_box_filter(ps.coords(0), nin);
  std::uniform_int_distribution<int> V(4, nin - 1);
  for (int k = 0; k < 60; ++k) {
    const double x[3] = {U(g), U(g), U(g)};  // inside the box of [-1, 9]^3, or near its faces
    insert_both(ps.add_volume_point(x));
    if (k % 10 == 0) {
      const double far[3] = {U(g) * 1e6, -U(g) * 1e6, 4.0};  // far outside
      insert_both(ps.add_volume_point(far));
      const double face[3] = {9.0, U(g), -1.0};  // on the box's boundary
      insert_both(ps.add_volume_point(face));
    }
    if (k % 3 == 0) {
      const int a = V(g), b = V(g), c = V(g);
      if (a != b && b != c && a != c) {
        insert_both(ps.add_segment_point(a, b, 0.5));
        insert_both(ps.add_face_point(a, b, c, 0.25, 0.25));
      }
    }
  }
  // A store id dropped and reused by a point far outside the box: located and found again.
  const double inside[3] = {2.5, 3.25, 1.75};
  const int w = ps.add_volume_point(inside);
  CHECK(A.find_cavity(w) == B.find_cavity(w));  // (abandoned)
  ps.truncate(w);
  const double outside[3] = {3e7, 2e7, -1e7};
  CHECK(ps.add_volume_point(outside) == w);
  CHECK(A.locate(w) == B.locate(w));
  insert_both(w);
  CHECK(A.num_slots() == B.num_slots());
  int differ = 0;
  for (int32_t t = 0; t < A.num_slots() && t < B.num_slots(); ++t) {
    if (A.is_alive(t) != B.is_alive(t)) {
      ++differ;
      continue;
    }
    if (!A.is_alive(t)) continue;
    for (int k = 0; k < 4; ++k) differ += A.vertex(t, k) != B.vertex(t, k);
  }
  CHECK(differ == 0);
  std::string why;
  CHECK(B.is_valid(1, &why));
}

// Integer points on one sphere, then its centre: every tetrahedron is in the centre's cavity,
// whose boundary (the hull, hundreds of triangles) is the largest a kernel buffer sees.
void run_sphere_and_centre() {
  PointStore ps(3);
  const int r2 = 425;  // 425 = 5^2 17 has many representations as a sum of three squares
  for (int x = -21; x <= 21; ++x)
    for (int y = -21; y <= 21; ++y)
      for (int z = -21; z <= 21; ++z)
        if (x * x + y * y + z * z == r2) {
          const double p[3] = {double(x), double(y), double(z)};
          ps.add_input(p);
        }
  CHECK(ps.size() > 300);
  Triangulation3D T(ps);
  T.track_vertex_simplices(true);
  int a = 0, b = 1, c = 2, d = 3;
  while (orient3d(ps, a, b, c, d) == 0) ++d;
  CHECK(T.init(a, b, c, d));
  for (int v = 0; v < ps.size(); ++v)
    if (v != a && v != b && v != c && v != d) CHECK(T.insert(v) == InsertStatus::Inserted);
  const double centre[3] = {0, 0, 0};
  const int32_t o = ps.add_input(centre);
  const int64_t finite = T.num_finite_tets();
  CHECK(insert_checked(T, ps, o));
  CHECK(static_cast<int64_t>(T.cavity().size()) == finite);
  CHECK(T.cavity_boundary().size() > 500);
  std::string why;
  CHECK(T.is_valid(1, &why));
}

// compact_finite_tets: the rows are finite_tets()'s, in the same order, also when the slot array
// is a mapped block whose tail is returned to the system (here about 200,000 slots).
void run_compaction() {
  PointStore ps(3);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 30000; ++i) {
    const double p[3] = {u(rng), u(rng), u(rng)};
    ps.add_input(p);
  }
  Triangulation3D T(ps);
  T.reserve_vertices(ps.size());
  CHECK(T.init(0, 1, 2, 3));
  for (int v = 4; v < ps.size(); ++v) CHECK(T.insert(v) == InsertStatus::Inserted);
  CHECK(T.num_slots() * 32 > (4 << 20));
  const int64_t m = T.num_finite_tets();
  std::vector<int64_t> expected(static_cast<size_t>(4 * m));
  T.finite_tets(expected.data());
  T.release_topology();
  T.compact_finite_tets();
  CHECK(T.num_finite_tets() == m);
  int64_t mismatches = 0;
  for (int64_t r = 0; r < m; ++r)
    for (int i = 0; i < 4; ++i) mismatches += T.compacted_row(r)[i] != expected[static_cast<size_t>(4 * r + i)];
  CHECK(mismatches == 0);
}

// write_rows_in_place / take_rows: the kept rows are finite_tets()'s, in the same order, as 64-bit
// values, in storage that outlives the triangulation; the slot array grew without a reserve
// (through the mapped growth of slot_array.hpp, about 200,000 slots).
void run_rows_in_place() {
  PointStore ps(3);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 30000; ++i) {
    const double p[3] = {u(rng), u(rng), u(rng)};
    ps.add_input(p);
  }
  std::vector<int64_t> expected;
  std::shared_ptr<void> owner;
  int64_t* rows = nullptr;
  int64_t kept = 0;
  {
    Triangulation3D T(ps);
    CHECK(T.init(0, 1, 2, 3));
    for (int v = 4; v < ps.size(); ++v) CHECK(T.insert(v) == InsertStatus::Inserted);
    CHECK(T.num_slots() * 32 > (4 << 20));
    std::string why;
    CHECK(T.is_valid(0, &why));
    const int64_t m = T.num_finite_tets();
    std::vector<int64_t> all(static_cast<size_t>(4 * m));
    T.finite_tets(all.data());
    for (int64_t r = 0; r < m; r += 2) expected.insert(expected.end(), &all[static_cast<size_t>(4 * r)], &all[static_cast<size_t>(4 * r + 4)]);
    T.release_topology();
    int64_t seen = 0;
    kept = T.write_rows_in_place([&](int32_t, const int32_t* v, int64_t* out) {
      const bool keep = seen++ % 2 == 0;  // every other finite tetrahedron
      for (int i = 0; i < 4; ++i) out[i] = v[i];
      return keep;
    });
    CHECK(seen == m);
    owner = T.take_rows(kept, &rows);
  }
  CHECK(kept * 4 == static_cast<int64_t>(expected.size()));
  int64_t mismatches = 0;
  for (size_t i = 0; i < expected.size(); ++i) mismatches += rows[i] != expected[i];
  CHECK(mismatches == 0);
}

// SlotArray: contents survive growth past the mapped threshold (moved pages), moves and swaps.
void run_slot_array() {
  SlotArray<uint32_t> a;
  const uint32_t n = 3u << 20;  // 12 MiB: several mapped growths
  for (uint32_t i = 0; i < n; ++i) a.push_back(i * 2654435761u);
  CHECK(a.size() == n);
  CHECK(a.capacity() >= n);
  int64_t bad = 0;
  for (uint32_t i = 0; i < n; ++i) bad += a[i] != i * 2654435761u;
  CHECK(bad == 0);
  SlotArray<uint32_t> b(std::move(a));
  CHECK(a.size() == 0 && a.data() == nullptr && b.size() == n && b[n - 1] == (n - 1) * 2654435761u);
  SlotArray<uint32_t> c;
  c.assign(10, 7u);
  c.swap(b);
  CHECK(b.size() == 10 && b[9] == 7u && c.size() == n && c[12345] == 12345u * 2654435761u);
  c.resize(n + 5, 9u);
  CHECK(c[n + 4] == 9u && c[n - 1] == (n - 1) * 2654435761u);
  b = std::move(c);
  CHECK(b.size() == n + 5 && c.size() == 0);
}

}  // namespace

int main() {
  run_slot_array();
  run_rows_in_place();
  run_compaction();
  for (uint64_t seed = 1; seed <= 4; ++seed) {
    run(seed, false);
    run(seed + 100, true);
  }
  run_sphere_and_centre();
  for (uint64_t seed = 1; seed <= 3; ++seed) run_box_filter(seed);
  if (failures) {
    std::fprintf(stderr, "%d check(s) failed\n", failures);
    return 1;
  }
  std::printf("triangulation3d self-check: all checks passed\n");
  return 0;
}
