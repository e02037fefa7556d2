// plc.cpp: stages 1-3 of the exact input checks and the containment relations (plc.hpp);
// stage 4 (improper intersections) is intersections.cpp.
#include "plc/plc.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/point_store.hpp"
#include "plc/plc_text.hpp"
#include "predicates/predicates.hpp"

namespace incremesh {

const char* plc_status_name(PlcStatus s) {
  switch (s) {
    case PlcStatus::Ok: return "ok";
    case PlcStatus::NonFinite: return "non_finite";
    case PlcStatus::OutOfRange: return "out_of_range";
    case PlcStatus::BadIndex: return "bad_index";
    case PlcStatus::DuplicateVertex: return "duplicate_vertex";
    case PlcStatus::ZeroLengthEdge: return "zero_length_edge";
    case PlcStatus::DegenerateFacet: return "degenerate_facet";
    case PlcStatus::NonPlanarFacet: return "non_planar_facet";
    case PlcStatus::DuplicateSegment: return "duplicate_segment";
    case PlcStatus::DuplicateFacet: return "duplicate_facet";
    case PlcStatus::VertexInEdge: return "vertex_in_edge";
    case PlcStatus::VertexInFacet: return "vertex_in_facet";
    case PlcStatus::SegmentsIntersect: return "segments_intersect";
    case PlcStatus::SegmentFacetIntersect: return "segment_facet_intersect";
    case PlcStatus::FacetsIntersect: return "facets_intersect";
  }
  return "?";
}

const char* plc_feature_kind_name(PlcFeatureKind k) {
  switch (k) {
    case PlcFeatureKind::None: return "";
    case PlcFeatureKind::Vertex: return "vertex";
    case PlcFeatureKind::Segment: return "segment";
    case PlcFeatureKind::Facet: return "facet";
  }
  return "?";
}

namespace {

using plc_text::fail;
using plc_text::fmt;
using plc_text::str;

double dist2(const double* p, const double* q, int dim) {
  double s = 0;
  for (int i = 0; i < dim; ++i) s += (p[i] - q[i]) * (p[i] - q[i]);
  return s;
}

// Stage 1: coordinates, indices, empty facets and polygons.
PlcResult check_coordinates_and_indices(const Plc& plc) {
  const int dim = plc.dim, n = plc.n_vertices();
  for (int v = 0; v < n; ++v)
    for (int i = 0; i < dim; ++i) {
      const double x = plc.point(v)[i];
      const StoreStatus s = PointStore::check_value(x);
      if (s == StoreStatus::NonFinite)
        return fail(PlcStatus::NonFinite,
                    "vertex " + str(v) + " coordinate " + str(i) + " is " + fmt(x) + "; coordinates must be finite", v);
      if (s == StoreStatus::OutOfRange)
        return fail(PlcStatus::OutOfRange, "vertex " + str(v) + " coordinate " + str(i) + " is " + fmt(x) +
                                               ", outside the accepted range |x| <= 2**100", v);
    }
  auto bad = [&](int32_t v, const std::string& where) {
    return fail(PlcStatus::BadIndex,
                where + " refers to vertex " + str(v) + ", which does not exist (" + str(n) + " vertices)", v);
  };
  const int n_seg = static_cast<int>(plc.segments.size() / 2);
  for (int s = 0; s < n_seg; ++s)
    for (int k = 0; k < 2; ++k) {
      const int32_t v = plc.segments[2 * s + k];
      if (v < 0 || v >= n) return bad(v, "segment " + str(s));
    }
  for (size_t f = 0; f < plc.facets.size(); ++f) {
    const PlcFacet& F = plc.facets[f];
    const int32_t fi = static_cast<int32_t>(f);
    if (F.polygons.empty()) return fail(PlcStatus::DegenerateFacet, "facet " + str(fi) + " has no polygons", fi);
    for (size_t p = 0; p < F.polygons.size(); ++p) {
      if (F.polygons[p].empty())
        return fail(PlcStatus::DegenerateFacet, "facet " + str(fi) + " polygon " + str(p) + " is empty", fi);
      for (int32_t v : F.polygons[p])
        if (v < 0 || v >= n) return bad(v, "facet " + str(fi) + " polygon " + str(p));
    }
  }
  return PlcResult{};
}

// The distinct vertices of a facet, sorted.
std::vector<int32_t> facet_vertex_set(const PlcFacet& F) {
  std::vector<int32_t> verts;
  for (const auto& poly : F.polygons) verts.insert(verts.end(), poly.begin(), poly.end());
  std::sort(verts.begin(), verts.end());
  verts.erase(std::unique(verts.begin(), verts.end()), verts.end());
  return verts;
}

// Stage 2: duplicate vertices, zero-length edges, duplicate segments and facets.
PlcResult check_duplicates(const Plc& plc, const std::vector<std::vector<int32_t>>& vsets) {
  const int dim = plc.dim, n = plc.n_vertices();
  std::vector<int32_t> ids(static_cast<size_t>(n));
  std::iota(ids.begin(), ids.end(), 0);
  // Sort ids by coordinates (exact comparisons of doubles; -0 == +0 as the predicates see it).
  std::sort(ids.begin(), ids.end(), [&](int a, int b) {
    const double* p = plc.point(a);
    const double* q = plc.point(b);
    for (int i = 0; i < dim; ++i)
      if (p[i] != q[i]) return p[i] < q[i];
    return a < b;
  });
  for (size_t k = 1; k < ids.size(); ++k)
    if (std::equal(plc.point(ids[k - 1]), plc.point(ids[k - 1]) + dim, plc.point(ids[k])))
      return fail(PlcStatus::DuplicateVertex, "vertices " + str(ids[k - 1]) + " and " + str(ids[k]) + " coincide",
                  ids[k - 1], ids[k]);
  const int n_seg = static_cast<int>(plc.segments.size() / 2);
  for (int s = 0; s < n_seg; ++s)
    if (plc.segments[2 * s] == plc.segments[2 * s + 1])
      return fail(PlcStatus::ZeroLengthEdge,
                  "segment " + str(s) + " joins vertex " + str(plc.segments[2 * s]) + " to itself", s,
                  plc.segments[2 * s]);
  {
    std::vector<int32_t> order(static_cast<size_t>(n_seg));
    std::iota(order.begin(), order.end(), 0);
    auto key = [&](int s) {
      const int32_t a = plc.segments[2 * s], b = plc.segments[2 * s + 1];
      return std::make_pair(std::min(a, b), std::max(a, b));
    };
    std::sort(order.begin(), order.end(), [&](int x, int y) { return key(x) != key(y) ? key(x) < key(y) : x < y; });
    for (size_t k = 1; k < order.size(); ++k)
      if (key(order[k - 1]) == key(order[k]))
        return fail(PlcStatus::DuplicateSegment,
                    "segments " + str(order[k - 1]) + " and " + str(order[k]) + " are the same edge (vertices " +
                        str(key(order[k]).first) + ", " + str(key(order[k]).second) + ")",
                    order[k - 1], order[k]);
  }
  for (size_t f = 0; f < plc.facets.size(); ++f) {
    const auto& polys = plc.facets[f].polygons;
    for (size_t p = 0; p < polys.size(); ++p) {
      const auto& poly = polys[p];
      const size_t m = poly.size();
      const size_t sides = m >= 3 ? m : (m == 2 ? 1 : 0);
      for (size_t i = 0; i < sides; ++i)
        if (poly[i] == poly[(i + 1) % m])
          return fail(PlcStatus::ZeroLengthEdge,
                      "facet " + str(f) + " polygon " + str(p) + " has a zero-length side at position " + str(i) +
                          " (vertex " + str(poly[i]) + " repeated)",
                      static_cast<int32_t>(f), poly[i]);
    }
  }
  {
    // Facets in the order of their vertex sets (lexicographic, then by index). The sort key
    // holds each set's first three vertices, padded with -1 (below every vertex id, so a
    // shorter set that is a prefix of a longer one comes first, as in the lexicographic
    // order); only sets whose first three agree are compared in full. The same order as
    // sorting the sets themselves, without reading them for most comparisons.
    struct Key {
      int32_t v[3];
      int32_t facet;
    };
    std::vector<Key> keys(plc.facets.size());
    for (size_t f = 0; f < keys.size(); ++f) {
      for (size_t i = 0; i < 3; ++i) keys[f].v[i] = i < vsets[f].size() ? vsets[f][i] : -1;
      keys[f].facet = static_cast<int32_t>(f);
    }
    std::sort(keys.begin(), keys.end(), [&](const Key& x, const Key& y) {
      for (int i = 0; i < 3; ++i)
        if (x.v[i] != y.v[i]) return x.v[i] < y.v[i];
      const auto& a = vsets[static_cast<size_t>(x.facet)];
      const auto& b = vsets[static_cast<size_t>(y.facet)];
      if ((a.size() > 3 || b.size() > 3) && a != b) return a < b;
      return x.facet < y.facet;
    });
    std::vector<int32_t> order(keys.size());
    for (size_t k = 0; k < keys.size(); ++k) order[k] = keys[k].facet;
    for (size_t k = 1; k < order.size(); ++k)
      if (vsets[order[k - 1]] == vsets[order[k]]) {
        std::string list;
        const auto& vs = vsets[order[k]];
        for (size_t i = 0; i < vs.size() && i < 8; ++i) list += (i ? ", " : "") + str(vs[i]);
        if (vs.size() > 8) list += ", ...";
        return fail(PlcStatus::DuplicateFacet,
                    "facets " + str(order[k - 1]) + " and " + str(order[k]) + " have the same vertices (" + list + ")",
                    order[k - 1], order[k]);
      }
  }
  return PlcResult{};
}

bool exactly_collinear(const Plc& plc, int32_t x, int32_t y, int32_t z) {
  for (int axis = 0; axis < 3; ++axis)
    if (orient2d_projected(plc.point(x), plc.point(y), plc.point(z), axis) != 0) return false;
  return true;
}

// Stage 3 for one facet: frame, projection axis, planarity.
PlcResult check_facet(Plc& plc, int32_t f, const std::vector<int32_t>& verts) {
  PlcFacet& F = plc.facets[static_cast<size_t>(f)];
  const std::string where = "facet " + str(f);
  if (verts.size() < 3)
    return fail(PlcStatus::DegenerateFacet, where + " has " + str(verts.size()) + " distinct vertices (needs at least 3)",
                f);
  auto coord = [&](int32_t v) { return plc.point(v); };
  // Frame: first vertex, the farthest from it, the farthest from their line (doubles only
  // choose; exactness decides).
  const int32_t o = F.polygons.front().front();
  int32_t p = -1, q = -1;
  double best = -1;
  for (int32_t v : verts)
    if (v != o && dist2(coord(o), coord(v), 3) > best) best = dist2(coord(o), coord(v), 3), p = v;
  best = -1;
  for (int32_t v : verts) {
    if (v == o || v == p) continue;
    double u[3], w[3];
    for (int i = 0; i < 3; ++i) u[i] = coord(p)[i] - coord(o)[i], w[i] = coord(v)[i] - coord(o)[i];
    const double c0 = u[1] * w[2] - u[2] * w[1], c1 = u[2] * w[0] - u[0] * w[2], c2 = u[0] * w[1] - u[1] * w[0];
    const double a2 = c0 * c0 + c1 * c1 + c2 * c2;
    if (a2 > best) best = a2, q = v;
  }
  if (q < 0 || exactly_collinear(plc, o, p, q)) {
    // The double measure may have missed a non-collinear triple: search exactly.
    q = -1;
    for (int32_t v : verts)
      if (v != o && v != p && !exactly_collinear(plc, o, p, v)) {
        q = v;
        break;
      }
    if (q < 0) return fail(PlcStatus::DegenerateFacet, where + ": all its vertices are collinear (exact)", f);
  }
  F.frame[0] = o;
  F.frame[1] = p;
  F.frame[2] = q;
  // Projection axis: the largest component of the (double) normal, if the frame's projection
  // along it is exactly non-degenerate; otherwise the first axis that is.
  double nrm[3];
  {
    double u[3], w[3];
    for (int i = 0; i < 3; ++i) u[i] = coord(p)[i] - coord(o)[i], w[i] = coord(q)[i] - coord(o)[i];
    nrm[0] = u[1] * w[2] - u[2] * w[1], nrm[1] = u[2] * w[0] - u[0] * w[2], nrm[2] = u[0] * w[1] - u[1] * w[0];
  }
  int axis = 0;
  for (int k = 1; k < 3; ++k)
    if (std::fabs(nrm[k]) > std::fabs(nrm[axis])) axis = k;
  if (orient2d_projected(coord(o), coord(p), coord(q), axis) == 0)
    for (int k = 0; k < 3; ++k)
      if (orient2d_projected(coord(o), coord(p), coord(q), k) != 0) {
        axis = k;
        break;
      }
  F.axis = static_cast<int8_t>(axis);
  for (int32_t v : verts) {
    if (v == o || v == p || v == q) continue;
    const int s = orient3d(coord(o), coord(p), coord(q), coord(v));
    if (s != 0)
      return fail(PlcStatus::NonPlanarFacet,
                  where + " is not planar: vertex " + str(v) + " is off the plane of its frame vertices (" + str(o) +
                      ", " + str(p) + ", " + str(q) + ") (orient3d = " + (s > 0 ? "+1" : "-1") +
                      "); split it into planar facets, e.g. harness.validate.validate(plc, split_nonplanar=True)",
                  f, v, s);
  }
  return PlcResult{};
}

// Edges (segments and facet polygon sides, merged) and the relations.
void build_relations(const Plc& plc, PlcRelations* rel) {
  const int n = plc.n_vertices();
  struct Side {
    int32_t a, b, segment, facet;  // one occurrence: a segment (facet -1) or a facet side (segment -1)
  };
  std::vector<Side> listed;
  const int n_seg = static_cast<int>(plc.segments.size() / 2);
  // The segments from the last (so that, of the same edge twice, the later one comes first),
  // then the facets' sides in facet order.
  for (int s = n_seg - 1; s >= 0; --s) {
    const int32_t a = plc.segments[2 * s], b = plc.segments[2 * s + 1];
    listed.push_back({std::min(a, b), std::max(a, b), s, -1});
  }
  for (size_t f = 0; f < plc.facets.size(); ++f)
    for (const auto& poly : plc.facets[f].polygons) {
      const size_t m = poly.size();
      const size_t n_edges = m >= 3 ? m : (m == 2 ? 1 : 0);
      for (size_t i = 0; i < n_edges; ++i) {
        const int32_t a = poly[i], b = poly[(i + 1) % m];
        listed.push_back({std::min(a, b), std::max(a, b), -1, static_cast<int32_t>(f)});
      }
    }
  // By (a, b), segments first (the later first), then facets in order: two stable counting
  // passes over the vertex ids (by b, then by a) keep the listing's order among equal edges.
  // (The indices were checked to be vertex ids before the relations are built.)
  std::vector<Side> sides(listed.size());
  {
    std::vector<int32_t> start(static_cast<size_t>(n) + 1);
    auto pass = [&](const std::vector<Side>& from, std::vector<Side>& to, bool by_a) {
      std::fill(start.begin(), start.end(), 0);
      for (const Side& e : from) ++start[static_cast<size_t>(by_a ? e.a : e.b) + 1];
      for (size_t v = 0; v < static_cast<size_t>(n); ++v) start[v + 1] += start[v];
      for (const Side& e : from) to[static_cast<size_t>(start[static_cast<size_t>(by_a ? e.a : e.b)]++)] = e;
    };
    pass(listed, sides, false);
    pass(sides, listed, true);
    sides.swap(listed);
  }
  std::vector<PlcEdge> merged;
  for (const Side& e : sides) {
    if (merged.empty() || merged.back().a != e.a || merged.back().b != e.b) merged.push_back({e.a, e.b, -1, {}});
    PlcEdge& m = merged.back();
    if (e.segment >= 0 && m.segment < 0) m.segment = e.segment;
    if (e.facet >= 0 && (m.facets.empty() || m.facets.back() != e.facet)) m.facets.push_back(e.facet);
  }
  rel->vertex_edges.assign(static_cast<size_t>(n), {});
  rel->vertex_facets.assign(static_cast<size_t>(n), {});
  rel->containing_dim.assign(static_cast<size_t>(n), 0);  // input vertices are 0-dimensional polytopes
  {
    // Room for each vertex's lists first (its edge ends, its polygon corners): one allocation
    // per list instead of its growth.
    std::vector<int32_t> ne(static_cast<size_t>(n), 0), nf(static_cast<size_t>(n), 0);
    for (const PlcEdge& e : merged) ++ne[static_cast<size_t>(e.a)], ++ne[static_cast<size_t>(e.b)];
    for (const PlcFacet& F : plc.facets)
      for (const auto& poly : F.polygons)
        for (const int32_t v : poly) ++nf[static_cast<size_t>(v)];
    for (size_t v = 0; v < static_cast<size_t>(n); ++v) {
      rel->vertex_edges[v].reserve(static_cast<size_t>(ne[v]));
      rel->vertex_facets[v].reserve(static_cast<size_t>(nf[v]));
    }
  }
  for (size_t e = 0; e < merged.size(); ++e) {
    rel->vertex_edges[static_cast<size_t>(merged[e].a)].push_back(static_cast<int32_t>(e));
    rel->vertex_edges[static_cast<size_t>(merged[e].b)].push_back(static_cast<int32_t>(e));
  }
  for (size_t f = 0; f < plc.facets.size(); ++f)
    for (const auto& poly : plc.facets[f].polygons)
      for (int32_t v : poly) {
        auto& vf = rel->vertex_facets[static_cast<size_t>(v)];
        if (vf.empty() || vf.back() != static_cast<int32_t>(f)) vf.push_back(static_cast<int32_t>(f));
      }
  for (auto& vf : rel->vertex_facets) {
    std::sort(vf.begin(), vf.end());
    vf.erase(std::unique(vf.begin(), vf.end()), vf.end());
  }
  rel->edges = std::move(merged);
}

}  // namespace

PlcResult analyze_plc(Plc& plc, PlcRelations* rel, const PlcCheckOptions& opt, FacetRegions* regions) {
  const int dim = plc.dim;
  if (dim != 2 && dim != 3) return fail(PlcStatus::BadIndex, "the dimension must be 2 or 3, not " + str(dim));
  if (dim == 2 && !plc.facets.empty())
    return fail(PlcStatus::DegenerateFacet, "a 2D input has no facets (facet 0 given)", 0);
  if (plc.xyz.size() % static_cast<size_t>(dim) != 0)
    return fail(PlcStatus::BadIndex, "the coordinate array does not hold whole vertices");
  if (plc.segments.size() % 2 != 0) return fail(PlcStatus::BadIndex, "the segment array does not hold whole segments");
  PlcResult r = check_coordinates_and_indices(plc);
  if (r.status != PlcStatus::Ok) return r;
  std::vector<std::vector<int32_t>> vsets;
  vsets.reserve(plc.facets.size());
  for (const PlcFacet& F : plc.facets) vsets.push_back(facet_vertex_set(F));
  r = check_duplicates(plc, vsets);
  if (r.status != PlcStatus::Ok) return r;
  for (size_t f = 0; f < plc.facets.size(); ++f) {
    r = check_facet(plc, static_cast<int32_t>(f), vsets[f]);
    if (r.status != PlcStatus::Ok) return r;
  }
  PlcRelations local;
  PlcRelations* out = rel ? rel : &local;
  build_relations(plc, out);
  if (opt.intersections) return check_intersections(plc, *out, opt.time_limit, regions);
  return PlcResult{};
}

}  // namespace incremesh
