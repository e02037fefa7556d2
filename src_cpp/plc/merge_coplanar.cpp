// merge_coplanar.cpp: see merge_coplanar.hpp.
#include "plc/merge_coplanar.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>

#include "predicates/bigfloat.hpp"
#include "predicates/predicates.hpp"

namespace incremesh {
namespace {

struct Dsu {
  std::vector<int32_t> p;
  explicit Dsu(int n) : p(static_cast<size_t>(n)) {
    for (int i = 0; i < n; ++i) p[static_cast<size_t>(i)] = i;
  }
  int32_t find(int32_t x) {
    while (p[static_cast<size_t>(x)] != x) {
      p[static_cast<size_t>(x)] = p[static_cast<size_t>(p[static_cast<size_t>(x)])];
      x = p[static_cast<size_t>(x)];
    }
    return x;
  }
  void unite(int32_t a, int32_t b) {
    a = find(a);
    b = find(b);
    if (a != b) p[static_cast<size_t>(std::max(a, b))] = std::min(a, b);
  }
};

// The input as the merge reads it: the coordinates (3 per vertex), and per facet its three
// vertices if it is a triangle facet (one polygon of three distinct vertices, no hole points),
// else -1s, and its marker.
struct View {
  const double* xyz = nullptr;
  int nv = 0;
  std::vector<int32_t> tri;
  std::vector<int32_t> marker;
  const double* point(int32_t v) const { return xyz + 3 * static_cast<size_t>(v); }
  const int32_t* t(int32_t f) const { return &tri[3 * static_cast<size_t>(f)]; }
  int nf() const { return static_cast<int>(marker.size()); }
  void add(const int32_t* v, int32_t mk, bool triangle) {
    triangle = triangle && v[0] != v[1] && v[1] != v[2] && v[0] != v[2];
    for (int k = 0; k < 3; ++k) tri.push_back(triangle ? v[k] : -1);
    marker.push_back(mk);
  }
};

// An axis along which triangle t projects non-degenerately, or -1: the axes by decreasing
// |normal component| in doubles (ties by axis), the first whose exact projected orientation
// is not 0. (Any such axis gives the same merge; this order is the Python merge's.)
int triangle_axis(const View& plc, const int32_t* t) {
  const double *a = plc.point(t[0]), *b = plc.point(t[1]), *c = plc.point(t[2]);
  const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const double n[3] = {std::fabs(u[1] * w[2] - u[2] * w[1]), std::fabs(u[2] * w[0] - u[0] * w[2]),
                       std::fabs(u[0] * w[1] - u[1] * w[0])};
  int order[3] = {0, 1, 2};  // (a stable insertion sort of three)
  for (int i = 1; i < 3; ++i)
    for (int j = i; j > 0 && n[order[j]] > n[order[j - 1]]; --j) std::swap(order[j], order[j - 1]);
  for (int ax : order)
    if (orient2d_projected(a, b, c, ax) != 0) return ax;
  return -1;
}

// Twice the signed area of a loop projected along ax, exactly (the shoelace sum in BigFloat).
BigFloat loop_area2(const View& plc, const std::vector<int32_t>& loop, int ax) {
  const int i0 = ax == 0 ? 1 : 0, i1 = ax == 2 ? 1 : 2;
  BigFloat s;
  const size_t m = loop.size();
  for (size_t k = 0; k < m; ++k) {
    const double* p = plc.point(loop[k]);
    const double* q = plc.point(loop[(k + 1) % m]);
    s = s + (BigFloat(p[i0]) * BigFloat(q[i1]) - BigFloat(q[i0]) * BigFloat(p[i1]));
  }
  return s;
}

BigFloat abs_big(const BigFloat& x) { return x.sign() < 0 ? -x : x; }

// |(b - a) x (c - a)| of the projections, exactly.
BigFloat corner_area2(const double* a, const double* b, const double* c, int ax) {
  const int i0 = ax == 0 ? 1 : 0, i1 = ax == 2 ? 1 : 2;
  const BigFloat ux = BigFloat(b[i0]) - BigFloat(a[i0]), uy = BigFloat(b[i1]) - BigFloat(a[i1]);
  const BigFloat vx = BigFloat(c[i0]) - BigFloat(a[i0]), vy = BigFloat(c[i1]) - BigFloat(a[i1]);
  return abs_big(ux * vy - uy * vx);
}

// A point strictly inside the loop (merge_coplanar.hpp: its ear of largest area), or none.
std::optional<std::vector<double>> point_inside(const View& plc, const std::vector<int32_t>& loop, int ax) {
  const int orient = loop_area2(plc, loop, ax).sign() > 0 ? 1 : -1;
  const int m = static_cast<int>(loop.size());
  auto P = [&](int k) { return plc.point(loop[static_cast<size_t>(k)]); };
  int best = -1;
  BigFloat best_area;
  for (int k = 0; k < m; ++k) {
    const int kp = k ? k - 1 : m - 1, kn = (k + 1) % m;
    const double *a = P(kp), *b = P(k), *c = P(kn);
    if (orient2d_projected(a, b, c, ax) != orient) continue;
    bool ok = true;
    for (int j = 0; j < m && ok; ++j) {
      if (j == kp || j == k || j == kn) continue;
      const double* p = P(j);
      if (orient2d_projected(a, b, p, ax) * orient >= 0 && orient2d_projected(b, c, p, ax) * orient >= 0 &&
          orient2d_projected(c, a, p, ax) * orient >= 0)
        ok = false;
    }
    if (!ok) continue;
    BigFloat ar = corner_area2(a, b, c, ax);
    if (best < 0 || (ar - best_area).sign() > 0) {
      best = k;
      best_area = std::move(ar);
    }
  }
  if (best < 0) return std::nullopt;
  const double *a = P(best ? best - 1 : m - 1), *b = P(best), *c = P((best + 1) % m);
  std::vector<double> h{(a[0] + b[0] + c[0]) / 3.0, (a[1] + b[1] + c[1]) / 3.0, (a[2] + b[2] + c[2]) / 3.0};
  // The centroid is rounded: kept only if still strictly inside the ear (exact, projected).
  if (orient2d_projected(a, b, h.data(), ax) != orient || orient2d_projected(b, c, h.data(), ax) != orient ||
      orient2d_projected(c, a, h.data(), ax) != orient)
    return std::nullopt;
  return h;
}

// The merged facet of a group of at least two triangles, or none (merge_coplanar.hpp).
std::optional<PlcFacet> group_facet(const View& plc, const std::vector<int32_t>& members, int ax) {
  std::vector<std::pair<int32_t, int32_t>> edges;
  std::vector<int32_t> used;
  for (int32_t f : members) {
    const int32_t* t = plc.t(f);
    for (int k = 0; k < 3; ++k) {
      const int32_t a = t[k], b = t[(k + 1) % 3];
      edges.emplace_back(std::min(a, b), std::max(a, b));
      used.push_back(a);
    }
  }
  std::sort(edges.begin(), edges.end());
  // The boundary edges (used once), as both ends' half-edges sorted by vertex: every boundary
  // vertex must have exactly two (else the loops are not unique: pinched).
  std::vector<std::pair<int32_t, int32_t>> half;
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    if (j - i == 1) {
      half.emplace_back(edges[i].first, edges[i].second);
      half.emplace_back(edges[i].second, edges[i].first);
    }
    i = j;
  }
  std::sort(half.begin(), half.end());
  const size_t nb = half.size() / 2;  // boundary vertices: key k has neighbours half[2k], half[2k + 1]
  for (size_t k = 0; k < nb; ++k)
    if (half[2 * k].first != half[2 * k + 1].first || (k + 1 < nb && half[2 * k + 2].first == half[2 * k].first))
      return std::nullopt;
  auto key_of = [&](int32_t v) {
    size_t lo = 0, hi = nb;
    while (lo < hi) {
      const size_t mid = (lo + hi) / 2;
      if (half[2 * mid].first < v) lo = mid + 1;
      else hi = mid;
    }
    return lo;
  };
  std::vector<std::vector<int32_t>> loops;
  std::vector<uint8_t> seen(nb, 0);
  for (size_t k0 = 0; k0 < nb; ++k0) {
    if (seen[k0]) continue;
    const int32_t start = half[2 * k0].first;
    std::vector<int32_t> loop{start};
    seen[k0] = 1;
    int32_t prev = start, cur = std::min(half[2 * k0].second, half[2 * k0 + 1].second);
    while (cur != start) {
      loop.push_back(cur);
      const size_t k = key_of(cur);
      seen[k] = 1;
      const int32_t next = half[2 * k].second == prev ? half[2 * k + 1].second : half[2 * k].second;
      prev = cur;
      cur = next;
    }
    loops.push_back(std::move(loop));
  }
  if (loops.empty()) return std::nullopt;  // no boundary: not a planar region (kept as triangles)
  size_t outer = 0;
  BigFloat outer_area;
  for (size_t k = 0; k < loops.size(); ++k) {
    BigFloat a = abs_big(loop_area2(plc, loops[k], ax));
    if (k == 0 || (a - outer_area).sign() > 0) {
      outer = k;
      outer_area = std::move(a);
    }
  }
  PlcFacet out;
  out.polygons.push_back(loops[outer]);
  for (size_t k = 0; k < loops.size(); ++k) {
    if (k == outer) continue;
    const std::optional<std::vector<double>> h = point_inside(plc, loops[k], ax);
    if (!h) return std::nullopt;
    out.polygons.push_back(loops[k]);
    out.holes.insert(out.holes.end(), h->begin(), h->end());
  }
  std::sort(used.begin(), used.end());
  used.erase(std::unique(used.begin(), used.end()), used.end());
  for (int32_t v : used) {
    const size_t k = key_of(v);
    if (k == nb || half[2 * k].first != v) out.polygons.push_back({v});
  }
  out.marker = plc.marker[static_cast<size_t>(members[0])];
  return out;
}

// The merge of the view (merge_coplanar.hpp): on_merged(facet, members) for each merged group
// and on_kept(f) for each input facet kept as it is, in the order of their first input facet.
template <class Merged, class Kept>
void merge_view(const View& plc, const Merged& on_merged, const Kept& on_kept) {
  const int nf = plc.nf();
  bool finite = true;
  for (size_t i = 0; i < 3 * static_cast<size_t>(plc.nv); ++i)
    finite = finite && std::isfinite(plc.xyz[i]) && std::fabs(plc.xyz[i]) <= 0x1p100;
  std::vector<int> axis(static_cast<size_t>(nf), -1);
  if (finite)
    for (int f = 0; f < nf; ++f)
      if (plc.t(f)[0] >= 0) axis[static_cast<size_t>(f)] = triangle_axis(plc, plc.t(f));
  // Every edge of a triangle with an axis, with its triangle and that triangle's third vertex.
  struct Use {
    int32_t lo, hi, facet, third;
  };
  std::vector<Use> uses;
  for (int f = 0; f < nf; ++f) {
    if (axis[static_cast<size_t>(f)] < 0) continue;
    const int32_t* t = plc.t(f);
    for (int k = 0; k < 3; ++k) {
      const int32_t a = t[k], b = t[(k + 1) % 3];
      uses.push_back({std::min(a, b), std::max(a, b), f, t[(k + 2) % 3]});
    }
  }
  // Sorted by (lo, hi), stably (uses of one edge in facet order): counting passes by hi, then
  // by lo, over the vertex ids.
  {
    const size_t nv = static_cast<size_t>(plc.nv);
    std::vector<Use> tmp(uses.size());
    std::vector<int32_t> start(nv + 1);
    auto pass = [&](const std::vector<Use>& in, std::vector<Use>* to, bool by_lo) {
      std::fill(start.begin(), start.end(), 0);
      for (const Use& u : in) ++start[static_cast<size_t>(by_lo ? u.lo : u.hi) + 1];
      for (size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
      for (const Use& u : in) (*to)[static_cast<size_t>(start[static_cast<size_t>(by_lo ? u.lo : u.hi)]++)] = u;
    };
    pass(uses, &tmp, false);
    pass(tmp, &uses, true);
  }
  Dsu dsu(nf);
  for (size_t i = 0; i < uses.size();) {
    size_t j = i;
    while (j < uses.size() && uses[j].lo == uses[i].lo && uses[j].hi == uses[i].hi) ++j;
    if (j - i == 2) {
      const Use &u0 = uses[i], &u1 = uses[i + 1];
      const double *a = plc.point(u0.lo), *b = plc.point(u0.hi);
      const double *c = plc.point(u0.third), *d = plc.point(u1.third);
      if (plc.marker[static_cast<size_t>(u0.facet)] == plc.marker[static_cast<size_t>(u1.facet)] &&
          orient3d(a, b, c, d) == 0) {
        const int ax = axis[static_cast<size_t>(u0.facet)];
        if (orient2d_projected(a, b, c, ax) * orient2d_projected(a, b, d, ax) < 0) dsu.unite(u0.facet, u1.facet);
      }
    }
    i = j;
  }
  // Each root's members, increasing (a counting pass over the roots).
  std::vector<int32_t> root(static_cast<size_t>(nf)), first(static_cast<size_t>(nf) + 1, 0), members(static_cast<size_t>(nf));
  for (int f = 0; f < nf; ++f) ++first[static_cast<size_t>(root[static_cast<size_t>(f)] = dsu.find(f)) + 1];
  for (int f = 0; f < nf; ++f) first[static_cast<size_t>(f) + 1] += first[static_cast<size_t>(f)];
  {
    std::vector<int32_t> at(first.begin(), first.end() - 1);
    for (int f = 0; f < nf; ++f) members[static_cast<size_t>(at[static_cast<size_t>(root[static_cast<size_t>(f)])]++)] = f;
  }
  std::vector<int32_t> m;
  for (int r = 0; r < nf; ++r) {
    const int32_t* const b = members.data() + first[static_cast<size_t>(r)];
    const int32_t* const e = members.data() + first[static_cast<size_t>(r) + 1];
    if (b == e) continue;
    std::optional<PlcFacet> merged;
    if (e - b > 1) {
      m.assign(b, e);
      merged = group_facet(plc, m, axis[static_cast<size_t>(*b)]);
    }
    if (merged) {
      on_merged(std::move(*merged), b, e);
      continue;
    }
    for (const int32_t* f = b; f != e; ++f) on_kept(*f);  // kept as they are
  }
}

}  // namespace

CoplanarMerge merge_coplanar(const Plc& plc) {
  Plc copy = plc;
  return merge_coplanar(std::move(copy));
}

CoplanarMerge merge_coplanar(Plc&& plc) {
  View view;
  view.xyz = plc.xyz.data();
  view.nv = plc.dim == 3 ? plc.n_vertices() : 0;  // (2D: nothing merges)
  const size_t nf = plc.facets.size();
  view.tri.reserve(3 * nf);
  view.marker.reserve(nf);
  const int32_t none[3] = {-1, -1, -1};
  for (const PlcFacet& F : plc.facets) {
    const bool triangle = plc.dim == 3 && F.polygons.size() == 1 && F.holes.empty() && F.polygons[0].size() == 3;
    view.add(triangle ? F.polygons[0].data() : none, F.marker, triangle);
  }
  CoplanarMerge out;
  out.facets.reserve(nf);
  out.group_facets.reserve(nf);
  merge_view(
      view,
      [&](PlcFacet&& merged, const int32_t* b, const int32_t* e) {
        out.facets.push_back(std::move(merged));
        out.group_facets.insert(out.group_facets.end(), b, e);
        out.group_ptr.push_back(static_cast<int32_t>(out.group_facets.size()));
      },
      [&](int32_t f) {  // (its group is done: moved)
        PlcFacet& F = plc.facets[static_cast<size_t>(f)];
        PlcFacet kept;
        kept.polygons = std::move(F.polygons);
        kept.holes = std::move(F.holes);
        kept.marker = F.marker;
        out.facets.push_back(std::move(kept));
        out.group_facets.push_back(f);
        out.group_ptr.push_back(static_cast<int32_t>(out.group_facets.size()));
      });
  return out;
}

CoplanarRows merge_coplanar_triangles(const double* xyz, int nv, const int32_t* tri, const int32_t* markers, int nf) {
  View view;
  view.xyz = xyz;
  view.nv = nv;
  view.tri.reserve(3 * static_cast<size_t>(nf));
  view.marker.reserve(static_cast<size_t>(nf));
  for (int f = 0; f < nf; ++f) view.add(tri + 3 * static_cast<size_t>(f), markers[f], true);
  CoplanarRows out;
  out.facet_ptr.reserve(static_cast<size_t>(nf) + 1);
  out.poly_ptr.reserve(static_cast<size_t>(nf) + 1);
  out.poly_verts.reserve(3 * static_cast<size_t>(nf));
  out.hole_ptr.reserve(static_cast<size_t>(nf) + 1);
  out.markers.reserve(static_cast<size_t>(nf));
  out.group_ptr.reserve(static_cast<size_t>(nf) + 1);
  out.group_facets.reserve(static_cast<size_t>(nf));
  merge_view(
      view,
      [&](PlcFacet&& merged, const int32_t* b, const int32_t* e) {
        out.add(merged.polygons, merged.holes, merged.marker, b, e);
      },
      [&](int32_t f) { out.add(tri + 3 * static_cast<size_t>(f), 3, markers[f], f); });
  return out;
}

void CoplanarRows::add(const std::vector<std::vector<int32_t>>& polygons, const std::vector<double>& hole_xyz,
                       int32_t marker, const int32_t* members, const int32_t* members_end) {
  for (const std::vector<int32_t>& poly : polygons) {
    poly_verts.insert(poly_verts.end(), poly.begin(), poly.end());
    poly_ptr.push_back(static_cast<int64_t>(poly_verts.size()));
  }
  facet_ptr.push_back(static_cast<int64_t>(poly_ptr.size()) - 1);
  holes.insert(holes.end(), hole_xyz.begin(), hole_xyz.end());
  hole_ptr.push_back(static_cast<int64_t>(holes.size() / 3));
  markers.push_back(marker);
  group_facets.insert(group_facets.end(), members, members_end);
  group_ptr.push_back(static_cast<int64_t>(group_facets.size()));
}

void CoplanarRows::add(const int32_t* polygon, size_t n, int32_t marker, int32_t member) {
  poly_verts.insert(poly_verts.end(), polygon, polygon + n);
  poly_ptr.push_back(static_cast<int64_t>(poly_verts.size()));
  facet_ptr.push_back(static_cast<int64_t>(poly_ptr.size()) - 1);
  hole_ptr.push_back(static_cast<int64_t>(holes.size() / 3));
  markers.push_back(marker);
  group_facets.push_back(member);
  group_ptr.push_back(static_cast<int64_t>(group_facets.size()));
}

CoplanarRows coplanar_rows(const CoplanarMerge& m) {
  CoplanarRows out;
  for (size_t f = 0; f < m.facets.size(); ++f) {
    const PlcFacet& F = m.facets[f];
    out.add(F.polygons, F.holes, F.marker, m.group_facets.data() + m.group_ptr[f],
            m.group_facets.data() + m.group_ptr[f + 1]);
  }
  return out;
}

}  // namespace incremesh
