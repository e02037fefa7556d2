// plc.cpp: exact checks and containment relations of the input model (plc.hpp).
#include "plc/plc.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include "core/point_store.hpp"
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
  }
  return "?";
}

namespace {

PlcResult fail(PlcStatus s, const std::string& msg, int32_t e = -1, int32_t o = -1, int32_t x = -1) {
  PlcResult r;
  r.status = s;
  r.message = msg;
  r.element = e;
  r.other = o;
  r.extra = x;
  return r;
}

std::string fmt(double x) {
  std::ostringstream os;
  os.precision(17);
  os << x;
  return os.str();
}

double dist2(const double* p, const double* q, int dim) {
  double s = 0;
  for (int i = 0; i < dim; ++i) s += (p[i] - q[i]) * (p[i] - q[i]);
  return s;
}

}  // namespace

PlcResult analyze_plc(Plc& plc, PlcRelations* rel) {
  const int dim = plc.dim;
  const int n = plc.n_vertices();
  if (dim != 2 && dim != 3) return fail(PlcStatus::BadIndex, "the dimension must be 2 or 3, not " + std::to_string(dim));
  if (dim == 2 && !plc.facets.empty())
    return fail(PlcStatus::DegenerateFacet, "a 2D input has no facets (facet 0 given)", 0);
  // 1. coordinates
  for (int v = 0; v < n; ++v)
    for (int i = 0; i < dim; ++i) {
      const double x = plc.xyz[static_cast<size_t>(v) * dim + i];
      const StoreStatus s = PointStore::check_value(x);
      if (s == StoreStatus::NonFinite)
        return fail(PlcStatus::NonFinite, "vertex " + std::to_string(v) + " coordinate " + std::to_string(i) +
                                              " is " + fmt(x) + "; coordinates must be finite", v);
      if (s == StoreStatus::OutOfRange)
        return fail(PlcStatus::OutOfRange, "vertex " + std::to_string(v) + " coordinate " + std::to_string(i) +
                                               " is " + fmt(x) + ", outside the accepted range |x| <= 2**100", v);
    }
  // 2. duplicates: sort ids by coordinates (exact comparisons of doubles)
  std::vector<int32_t> ids(static_cast<size_t>(n));
  std::iota(ids.begin(), ids.end(), 0);
  auto coord = [&](int v) { return &plc.xyz[static_cast<size_t>(v) * dim]; };
  std::sort(ids.begin(), ids.end(), [&](int a, int b) {
    const double* p = coord(a);
    const double* q = coord(b);
    for (int i = 0; i < dim; ++i)
      if (p[i] != q[i]) return p[i] < q[i];
    return a < b;
  });
  for (size_t k = 1; k < ids.size(); ++k)
    if (std::equal(coord(ids[k - 1]), coord(ids[k - 1]) + dim, coord(ids[k])))
      return fail(PlcStatus::DuplicateVertex,
                  "vertices " + std::to_string(ids[k - 1]) + " and " + std::to_string(ids[k]) + " coincide",
                  ids[k - 1], ids[k]);
  auto check_index = [&](int32_t v, const std::string& where) -> PlcResult {
    if (v < 0 || v >= n)
      return fail(PlcStatus::BadIndex, where + " refers to vertex " + std::to_string(v) + ", which does not exist (" +
                                           std::to_string(n) + " vertices)", v);
    return PlcResult{};
  };
  // 3. edges: input segments and facet polygon edges
  std::vector<PlcEdge> edges;
  const int n_seg = static_cast<int>(plc.segments.size() / 2);
  for (int s = 0; s < n_seg; ++s) {
    const int32_t a = plc.segments[2 * s], b = plc.segments[2 * s + 1];
    for (int32_t v : {a, b}) {
      PlcResult r = check_index(v, "segment " + std::to_string(s));
      if (r.status != PlcStatus::Ok) return r;
    }
    if (a == b)
      return fail(PlcStatus::ZeroLengthEdge, "segment " + std::to_string(s) + " joins vertex " + std::to_string(a) +
                                                 " to itself", s, a);
    edges.push_back({std::min(a, b), std::max(a, b), s, {}});
  }
  for (size_t f = 0; f < plc.facets.size(); ++f) {
    PlcFacet& F = plc.facets[f];
    const std::string where = "facet " + std::to_string(f);
    std::vector<int32_t> verts;
    for (const auto& poly : F.polygons) {
      for (int32_t v : poly) {
        PlcResult r = check_index(v, where);
        if (r.status != PlcStatus::Ok) return r;
        verts.push_back(v);
      }
      const size_t m = poly.size();
      if (m == 2 && poly[0] == poly[1])
        return fail(PlcStatus::ZeroLengthEdge, where + " has an edge from vertex " + std::to_string(poly[0]) +
                                                   " to itself", static_cast<int32_t>(f), poly[0]);
      if (m >= 2) {
        const size_t n_edges = m == 2 ? 1 : m;
        for (size_t i = 0; i < n_edges; ++i) {
          const int32_t a = poly[i], b = poly[(i + 1) % m];
          if (a == b)
            return fail(PlcStatus::ZeroLengthEdge, where + " has consecutive repeated vertex " + std::to_string(a),
                        static_cast<int32_t>(f), a);
          edges.push_back({std::min(a, b), std::max(a, b), -1, {static_cast<int32_t>(f)}});
        }
      }
    }
    std::sort(verts.begin(), verts.end());
    verts.erase(std::unique(verts.begin(), verts.end()), verts.end());
    if (verts.size() < 3)
      return fail(PlcStatus::DegenerateFacet, where + " has fewer than 3 distinct vertices", static_cast<int32_t>(f));
    // Frame: first vertex, the farthest from it, the farthest from their line (doubles only
    // choose; exactness decides).
    const int32_t o = F.polygons.front().front();
    int32_t p = -1, q = -1;
    double best = -1;
    for (int32_t v : verts)
      if (v != o && dist2(coord(o), coord(v), dim) > best) best = dist2(coord(o), coord(v), dim), p = v;
    best = -1;
    for (int32_t v : verts) {
      if (v == o || v == p) continue;
      // squared area of (o, p, v) as a conditioning measure
      double u[3] = {0, 0, 0}, w[3] = {0, 0, 0};
      for (int i = 0; i < dim; ++i) u[i] = coord(p)[i] - coord(o)[i], w[i] = coord(v)[i] - coord(o)[i];
      const double c0 = u[1] * w[2] - u[2] * w[1], c1 = u[2] * w[0] - u[0] * w[2], c2 = u[0] * w[1] - u[1] * w[0];
      const double a2 = c0 * c0 + c1 * c1 + c2 * c2;
      if (a2 > best) best = a2, q = v;
    }
    // Exactly non-collinear? In 3D: some projection of (o, p, q) has nonzero orientation.
    auto collinear = [&](int32_t x, int32_t y, int32_t z) {
      for (int axis = 0; axis < 3; ++axis)
        if (orient2d_projected(coord(x), coord(y), coord(z), axis) != 0) return false;
      return true;
    };
    if (q < 0 || collinear(o, p, q)) {
      // The double measure may have missed a non-collinear triple: search exactly.
      q = -1;
      for (int32_t v : verts)
        if (v != o && v != p && !collinear(o, p, v)) {
          q = v;
          break;
        }
      if (q < 0)
        return fail(PlcStatus::DegenerateFacet, where + ": all its vertices are collinear", static_cast<int32_t>(f));
    }
    F.frame[0] = o;
    F.frame[1] = p;
    F.frame[2] = q;
    for (int32_t v : verts) {
      if (v == o || v == p || v == q) continue;
      const int s = orient3d(coord(o), coord(p), coord(q), coord(v));
      if (s != 0)
        return fail(PlcStatus::NonPlanarFacet,
                    where + " is not planar: vertex " + std::to_string(v) + " is off the plane of vertices " +
                        std::to_string(o) + ", " + std::to_string(p) + ", " + std::to_string(q) + " (orient3d = " +
                        std::to_string(s) + ")",
                    static_cast<int32_t>(f), v, s);
    }
  }
  // 4. merge edges, then the relations
  std::sort(edges.begin(), edges.end(), [](const PlcEdge& x, const PlcEdge& y) {
    return x.a != y.a ? x.a < y.a : (x.b != y.b ? x.b < y.b : x.segment > y.segment);
  });
  std::vector<PlcEdge> merged;
  for (auto& e : edges) {
    if (!merged.empty() && merged.back().a == e.a && merged.back().b == e.b) {
      PlcEdge& m = merged.back();
      if (m.segment < 0) m.segment = e.segment;
      m.facets.insert(m.facets.end(), e.facets.begin(), e.facets.end());
    } else {
      merged.push_back(std::move(e));
    }
  }
  if (rel) {
    rel->vertex_edges.assign(static_cast<size_t>(n), {});
    rel->vertex_facets.assign(static_cast<size_t>(n), {});
    rel->containing_dim.assign(static_cast<size_t>(n), 0);  // input vertices are 0-dimensional polytopes
    for (size_t e = 0; e < merged.size(); ++e) {
      auto& fs = merged[e].facets;
      std::sort(fs.begin(), fs.end());
      fs.erase(std::unique(fs.begin(), fs.end()), fs.end());
      rel->vertex_edges[static_cast<size_t>(merged[e].a)].push_back(static_cast<int32_t>(e));
      rel->vertex_edges[static_cast<size_t>(merged[e].b)].push_back(static_cast<int32_t>(e));
    }
    for (size_t f = 0; f < plc.facets.size(); ++f)
      for (const auto& poly : plc.facets[f].polygons)
        for (int32_t v : poly) {
          auto& vf = rel->vertex_facets[static_cast<size_t>(v)];
          if (vf.empty() || vf.back() != static_cast<int32_t>(f)) vf.push_back(static_cast<int32_t>(f));
        }
    rel->edges = std::move(merged);
  }
  return PlcResult{};
}

}  // namespace incremesh
