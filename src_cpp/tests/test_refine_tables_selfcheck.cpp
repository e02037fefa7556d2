// test_refine_tables_selfcheck.cpp: a C++-only self-test of the refinement's lookup tables,
// built with -DINCREMESH_CPP_TESTS=ON and run by ctest: the flat pair table
// (refine/pair_table.hpp) against std::map under a long deterministic sequence of inserts,
// overwrites and erases (backward-shift deletion must keep every probe chain intact, also
// through the table's growth), and the face signatures of the vertex table
// (refine/vertex_table.hpp): vertices sharing a face always share a signature bit; and the
// order of the work queue (refine/work_queue.hpp): levels, worst bucket first, FIFO at level
// 2, and at level 3 a bucket sorted by the cells' Z-order index, then LIFO for later jobs;
// and the face meshes' triangle table (refine/facet_triangles.hpp) against std::set, with
// triangles that several faces hold, under inserts and erases through its growth.
#include <algorithm>
#include <array>
#include <cstdint>
#include <map>
#include <set>
#include <utility>
#include <vector>

#include "refine/facet_triangles.hpp"
#include "refine/pair_table.hpp"
#include "refine/work_queue.hpp"
#include "refine/vertex_table.hpp"

#include "check.hpp"

using namespace incremesh;

namespace {

uint64_t lcg(uint64_t* s) {
  *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
  return *s >> 33;
}

void test_pair_table_against_map() {
  PairTable t;
  std::map<std::pair<int32_t, int32_t>, int32_t> ref;
  uint64_t s = 12345;
  for (int step = 0; step < 200000; ++step) {
    // Few distinct ids: many repeated keys, overwrites and erases of present keys.
    const int32_t a = static_cast<int32_t>(lcg(&s) % 300), b = static_cast<int32_t>(lcg(&s) % 300);
    const std::pair<int32_t, int32_t> k = a < b ? std::make_pair(a, b) : std::make_pair(b, a);
    const uint64_t op = lcg(&s) % 10;
    if (op < 5) {
      const int32_t v = static_cast<int32_t>(lcg(&s) % 1000);
      t.put(a, b, v);
      ref[k] = v;
    } else if (op < 8) {
      t.erase(b, a);  // either order names the same pair
      ref.erase(k);
    } else {
      const auto it = ref.find(k);
      CHECK(t.find(a, b) == (it == ref.end() ? PairTable::NONE : it->second));
    }
    CHECK(t.size() == ref.size());
  }
  for (const auto& kv : ref) CHECK(t.find(kv.first.first, kv.first.second) == kv.second);
  for (int32_t a = 0; a < 300; ++a)
    for (int32_t b = a; b < 300; ++b) CHECK(t.contains(a, b) == (ref.count({a, b}) != 0));
  // Erasing everything leaves an empty table that still answers.
  for (const auto& kv : ref) t.erase(kv.first.first, kv.first.second);
  CHECK(t.empty());
  CHECK(t.find(1, 2) == PairTable::NONE);
}

void test_face_signatures() {
  VertexTable vt;
  uint64_t s = 99;
  std::vector<std::vector<int32_t>> faces(500);
  for (int32_t v = 0; v < 500; ++v) {
    const int n = static_cast<int>(lcg(&s) % 8);
    for (int i = 0; i < n; ++i) faces[static_cast<size_t>(v)].push_back(static_cast<int32_t>(lcg(&s) % 2000));
    vt.add(v, VertexRole::Input, faces[static_cast<size_t>(v)].data(), n);
    CHECK((vt.face_mask(v) == 0) == (n == 0));
  }
  // No false negatives: three vertices on a common face have a common bit.
  for (int32_t a = 0; a < 500; a += 7)
    for (int32_t b = 1; b < 500; b += 11)
      for (int32_t c = 2; c < 500; c += 13) {
        bool common = false;
        for (const int32_t f : faces[static_cast<size_t>(a)])
          for (const int32_t g : faces[static_cast<size_t>(b)])
            for (const int32_t h : faces[static_cast<size_t>(c)]) common = common || (f == g && g == h);
        if (common) CHECK((vt.face_mask(a) & vt.face_mask(b) & vt.face_mask(c)) != 0);
      }
  vt.truncate(250);
  CHECK(vt.size() == 250);
}

void test_work_queue_order() {
  WorkQueue q;
  q.set_bounds(4.0, 4.0);
  // Level 3, one bucket: 300 jobs with scattered Z-order indices come out by increasing index.
  uint64_t x = 88172645463325252ull;
  std::vector<uint64_t> where;
  for (int i = 0; i < 300; ++i) {
    x ^= x << 13;
    x ^= x >> 7;
    x ^= x << 17;
    CellJob j;
    j.key = 5.0;  // over the bound 4, within a factor 2: one bucket
    j.slot = i;
    j.where = x >> 8;
    where.push_back(j.where);
    q.push_cell(3, j);
  }
  // a worse job (another bucket) and a level-2 pair pushed later come first
  CellJob worse;
  worse.key = 1000.0;
  worse.slot = 1000;
  q.push_cell(3, worse);
  for (int i = 0; i < 2; ++i) {
    CellJob t;
    t.key = 5.0;
    t.mesh = 7;
    t.slot = 2000 + i;
    q.push_cell(2, t);
  }
  CHECK(q.lowest() == 2);
  CHECK(q.pop_cell(2).slot == 2000);  // FIFO at level 2
  CHECK(q.pop_cell(2).slot == 2001);
  CHECK(q.lowest() == 3);
  CHECK(q.pop_cell(3).slot == 1000);  // the worse bucket first
  std::vector<uint64_t> sorted = where;
  std::sort(sorted.begin(), sorted.end());
  for (int i = 0; i < 150; ++i) {
    const CellJob j = q.pop_cell(3);
    CHECK(j.where == sorted[static_cast<size_t>(i)]);
    CHECK(j.key == 0);  // level 3 keeps no key once the bucket is chosen
  }
  // A few jobs pushed now (fewer than the sort threshold) come out last-in first-out, before
  // the rest of the sorted bucket.
  for (int i = 0; i < 3; ++i) {
    CellJob j;
    j.key = 5.0;
    j.slot = 3000 + i;
    j.where = 0;
    q.push_cell(3, j);
  }
  CHECK(q.pop_cell(3).slot == 3002);
  CHECK(q.pop_cell(3).slot == 3001);
  CHECK(q.pop_cell(3).slot == 3000);
  for (int i = 150; i < 300; ++i) CHECK(q.pop_cell(3).where == sorted[static_cast<size_t>(i)]);
  CHECK(q.lowest() == 0);
}

void test_facet_triangles_against_set() {
  FacetTriangles t;
  // (sorted a, b, c, face, slot): the reference holds what the table must answer.
  std::set<std::array<int32_t, 5>> ref;
  uint64_t s = 777;
  auto query = [&](int32_t a, int32_t b, int32_t c) {
    std::vector<std::pair<int32_t, int32_t>> got, want;
    t.for_each(a, b, c, [&](int32_t f, int32_t sl) { got.emplace_back(f, sl); });
    std::array<int32_t, 3> k = {a, b, c};
    std::sort(k.begin(), k.end());
    for (const auto& e : ref)
      if (e[0] == k[0] && e[1] == k[1] && e[2] == k[2]) want.emplace_back(e[3], e[4]);
    std::sort(got.begin(), got.end());
    CHECK(got == want);
  };
  for (int step = 0; step < 60000; ++step) {
    // Few vertices and faces: many equal triples (the same triangle in several faces).
    int32_t v[3];
    for (int32_t& x : v) x = static_cast<int32_t>(lcg(&s) % 40);
    if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) continue;
    const int32_t face = static_cast<int32_t>(lcg(&s) % 4), slot = static_cast<int32_t>(lcg(&s) % 50);
    std::array<int32_t, 3> k = {v[0], v[1], v[2]};
    std::sort(k.begin(), k.end());
    const std::array<int32_t, 5> e = {k[0], k[1], k[2], face, slot};
    const uint64_t op = lcg(&s) % 10;
    if (op < 5 && ref.count(e) == 0) {
      t.insert(v[2], v[0], v[1], face, slot);  // any vertex order
      ref.insert(e);
    } else if (op < 8) {
      t.erase(v[1], v[2], v[0], face, slot);  // present or not
      ref.erase(e);
    } else {
      query(v[0], v[1], v[2]);
    }
    CHECK(t.size() == ref.size());
  }
  for (int32_t a = 0; a < 40; ++a)
    for (int32_t b = a + 1; b < 40; b += 3)
      for (int32_t c = b + 1; c < 40; c += 5) query(c, a, b);
  const std::set<std::array<int32_t, 5>> all = ref;
  for (const auto& e : all) {
    t.erase(e[0], e[1], e[2], e[3], e[4]);
    ref.erase(e);
  }
  CHECK(t.size() == 0);
  query(1, 2, 3);
}

}  // namespace

int main() {
  test_facet_triangles_against_set();
  test_pair_table_against_map();
  test_face_signatures();
  test_work_queue_order();
  if (failures == 0) std::printf("test_refine_tables_selfcheck: ok\n");
  return failures != 0;
}
