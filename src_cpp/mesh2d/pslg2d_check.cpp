// incremesh: PSLG validation for the 2D mesher (see pslg2d_check.hpp).
#include "mesh2d/pslg2d_check.hpp"

#include <algorithm>
#include <numeric>
#include <unordered_set>

#include "core/point_store.hpp"

namespace incremesh {

namespace {
Mesh2DStatus fail(Mesh2DOutput* out, Mesh2DStatus s, int a, int b) {
  out->status = s;
  out->bad_a = a;
  out->bad_b = b;
  return s;
}
}  // namespace

Mesh2DStatus check_pslg2d(const Mesh2DInput& in, Mesh2DOutput* out) {
  const int n = static_cast<int>(in.xy.size() / 2);
  const int ns = static_cast<int>(in.segments.size() / 2);
  const double* P = in.xy.data();
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 2; ++k) {
      const StoreStatus s = PointStore::check_value(P[2 * i + k]);
      if (s == StoreStatus::NonFinite) return fail(out, Mesh2DStatus::NonFinite, i, k);
      if (s == StoreStatus::OutOfRange) return fail(out, Mesh2DStatus::OutOfRange, i, k);
    }
  if (n < 3) return fail(out, Mesh2DStatus::TooFewPoints, n, -1);
  // duplicates: sort by (x, y), compare neighbours exactly
  std::vector<int> ord(static_cast<size_t>(n));
  std::iota(ord.begin(), ord.end(), 0);
  std::sort(ord.begin(), ord.end(), [&](int a, int b) {
    if (P[2 * a] != P[2 * b]) return P[2 * a] < P[2 * b];
    if (P[2 * a + 1] != P[2 * b + 1]) return P[2 * a + 1] < P[2 * b + 1];
    return a < b;
  });
  for (int k = 1; k < n; ++k) {
    const int a = ord[k - 1], b = ord[k];
    if (P[2 * a] == P[2 * b] && P[2 * a + 1] == P[2 * b + 1])
      return fail(out, Mesh2DStatus::DuplicateVertex, std::min(a, b), std::max(a, b));
  }
  {
    const double* A = P + 2 * ord[0];
    const double* B = P + 2 * ord[n - 1];
    bool flat = true;
    for (int i = 0; i < n && flat; ++i) flat = orient2d(A, B, P + 2 * i) == 0;
    if (flat) return fail(out, Mesh2DStatus::AllCollinear, -1, -1);
  }
  std::unordered_set<uint64_t> seen;
  for (int s = 0; s < ns; ++s) {
    const int a = in.segments[2 * s], b = in.segments[2 * s + 1];
    if (a < 0 || a >= n || b < 0 || b >= n) return fail(out, Mesh2DStatus::BadSegmentIndex, s, -1);
    if (a == b) return fail(out, Mesh2DStatus::DegenerateSegment, s, -1);
    const uint64_t key = (static_cast<uint64_t>(std::min(a, b)) << 32) | static_cast<uint32_t>(std::max(a, b));
    if (!seen.insert(key).second) {
      for (int r = 0; r < s; ++r) {
        const int c = in.segments[2 * r], d = in.segments[2 * r + 1];
        if ((c == a && d == b) || (c == b && d == a)) return fail(out, Mesh2DStatus::DuplicateSegment, r, s);
      }
    }
  }
  // segment through a vertex: vertices sorted by x, scan the x-range of each segment
  std::vector<int> byx(ord);  // already sorted by x then y
  for (int s = 0; s < ns; ++s) {
    const int a = in.segments[2 * s], b = in.segments[2 * s + 1];
    const double x0 = std::min(P[2 * a], P[2 * b]), x1 = std::max(P[2 * a], P[2 * b]);
    const double y0 = std::min(P[2 * a + 1], P[2 * b + 1]), y1 = std::max(P[2 * a + 1], P[2 * b + 1]);
    auto it = std::lower_bound(byx.begin(), byx.end(), x0, [&](int v, double x) { return P[2 * v] < x; });
    for (; it != byx.end() && P[2 * *it] <= x1; ++it) {
      const int v = *it;
      if (v == a || v == b || P[2 * v + 1] < y0 || P[2 * v + 1] > y1) continue;
      if (orient2d(P + 2 * a, P + 2 * b, P + 2 * v) == 0 && encroaches_segment(2, P + 2 * a, P + 2 * b, P + 2 * v) > 0)
        return fail(out, Mesh2DStatus::SegmentThroughVertex, s, v);
    }
  }
  // crossings: sweep segments by xmin
  std::vector<int> so(static_cast<size_t>(ns));
  std::iota(so.begin(), so.end(), 0);
  auto xmin = [&](int s) { return std::min(P[2 * in.segments[2 * s]], P[2 * in.segments[2 * s + 1]]); };
  auto xmax = [&](int s) { return std::max(P[2 * in.segments[2 * s]], P[2 * in.segments[2 * s + 1]]); };
  std::sort(so.begin(), so.end(), [&](int a, int b) { return xmin(a) < xmin(b) || (xmin(a) == xmin(b) && a < b); });
  for (int i = 0; i < ns; ++i) {
    const int s = so[i];
    const int a = in.segments[2 * s], b = in.segments[2 * s + 1];
    const double xe = xmax(s);
    const double y0 = std::min(P[2 * a + 1], P[2 * b + 1]), y1 = std::max(P[2 * a + 1], P[2 * b + 1]);
    for (int j = i + 1; j < ns && xmin(so[j]) <= xe; ++j) {
      const int r = so[j];
      const int c = in.segments[2 * r], d = in.segments[2 * r + 1];
      if (c == a || c == b || d == a || d == b) continue;  // sharing an end: overlaps are caught above
      if (std::max(P[2 * c + 1], P[2 * d + 1]) < y0 || std::min(P[2 * c + 1], P[2 * d + 1]) > y1) continue;
      const int o1 = orient2d(P + 2 * a, P + 2 * b, P + 2 * c), o2 = orient2d(P + 2 * a, P + 2 * b, P + 2 * d);
      const int o3 = orient2d(P + 2 * c, P + 2 * d, P + 2 * a), o4 = orient2d(P + 2 * c, P + 2 * d, P + 2 * b);
      if (o1 * o2 < 0 && o3 * o4 < 0) return fail(out, Mesh2DStatus::SegmentsCross, std::min(s, r), std::max(s, r));
    }
  }
  for (size_t h = 0; h < in.holes.size(); ++h)
    if (PointStore::check_value(in.holes[h]) != StoreStatus::Ok) return fail(out, Mesh2DStatus::BadSeed, static_cast<int>(h / 2), -1);
  for (size_t r = 0; r < in.regions.size(); ++r)
    if (PointStore::check_value(in.regions[r].x) != StoreStatus::Ok ||
        PointStore::check_value(in.regions[r].y) != StoreStatus::Ok)
      return fail(out, Mesh2DStatus::BadSeed, static_cast<int>(in.holes.size() / 2 + r), -1);
  return Mesh2DStatus::Ok;
}

}  // namespace incremesh
