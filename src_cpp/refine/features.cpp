// features.cpp: input features and the small-angle classification (features.hpp).
#include "refine/features.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "predicates/angle_threshold.hpp"

namespace incremesh {

namespace {

void sub3(const double* a, const double* b, double* out) {
  for (int i = 0; i < 3; ++i) out[i] = a[i] - b[i];
}
void cross3(const double* a, const double* b, double* out) {
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}
double dot3(const double* a, const double* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// Runs body(z, emit) for every z in [0, n); emit is called as emit(a, b, z).
template <class Body, class Emit>
void each_vertex(size_t n, const Body& body, const Emit& emit) {
  for (size_t z = 0; z < n; ++z) body(z, emit);
}

}  // namespace

void Features::build(const PointStore& ps, int dim, int nverts, std::vector<InputEdge> edges,
                     std::vector<InputFacet> facets, double small_angle_deg) {
  build_structure(ps, dim, nverts, std::move(edges), std::move(facets), small_angle_deg);
  classify(ps.coords(0));
}

void Features::build_structure(const PointStore& ps, int dim, int nverts, std::vector<InputEdge> edges,
                               std::vector<InputFacet> facets, double small_angle_deg) {
  classified_ = false;
  dim_ = dim;
  nverts_ = nverts;
  small_deg_ = small_angle_deg;
  edges_ = std::move(edges);
  facets_ = std::move(facets);
  const size_t nv = static_cast<size_t>(nverts);
  vedges_.assign(nv, {});
  vfacets_.assign(nv, {});
  acute_.assign(nv, 0);
  has_small_.assign(edges_.size() + facets_.size(), 0);
  partner_ptr_.assign(edges_.size() + facets_.size() + 1, 0);
  partners_.clear();
  pending_pairs_.clear();
  {
    // Room for each vertex's edges and facets first (a count of its edge ends and polygon
    // corners): one allocation per list instead of its growth.
    std::vector<int32_t> ne(nv, 0), nf(nv, 0);
    for (const InputEdge& E : edges_) ++ne[static_cast<size_t>(E.v0)], ++ne[static_cast<size_t>(E.v1)];
    for (const InputFacet& F : facets_)
      for (const auto& poly : F.polygons)
        for (const int32_t v : poly) ++nf[static_cast<size_t>(v)];
    for (size_t v = 0; v < nv; ++v) {
      vedges_[v].reserve(static_cast<size_t>(ne[v]));
      vfacets_[v].reserve(static_cast<size_t>(nf[v]));
    }
  }
  for (size_t e = 0; e < edges_.size(); ++e) {
    vedges_[static_cast<size_t>(edges_[e].v0)].push_back(static_cast<int32_t>(e));
    vedges_[static_cast<size_t>(edges_[e].v1)].push_back(static_cast<int32_t>(e));
  }
  for (size_t f = 0; f < facets_.size(); ++f) {
    for (const auto& poly : facets_[f].polygons)
      for (const int32_t v : poly) {
        auto& l = vfacets_[static_cast<size_t>(v)];
        if (std::find(l.begin(), l.end(), static_cast<int32_t>(f)) == l.end()) l.push_back(static_cast<int32_t>(f));
      }
  }
  const double* X = ps.coords(0);
  auto P = [&](int v) { return X + 3 * static_cast<size_t>(v); };

  // Facet frames for the facet points: three vertices of the facet, exactly not collinear,
  // chosen so that o + u (p - o) + v (q - o) is as often as possible exact in doubles (a corner
  // of a loop whose two edges have the most zero components: on an axis-aligned face, x and y
  // are then u and v themselves, so the point store can treat the point as explicit). Any
  // frame of the facet defines the same plane exactly; this one only makes predicates cheaper.
  for (InputFacet& F : facets_) {
    int best = -1;
    double best_area = -1;
    for (const auto& L : F.polygons) {
      const size_t m = L.size();
      if (m < 3) continue;
      for (size_t i = 0; i < m; ++i) {
        const int o = L[i], p = L[(i + 1) % m], q = L[(i + m - 1) % m];
        double u[3], w[3], n[3];
        sub3(P(p), P(o), u);
        sub3(P(q), P(o), w);
        int zeros = 0;
        for (int k = 0; k < 3; ++k) zeros += (u[k] == 0) + (w[k] == 0);
        cross3(u, w, n);
        const double area = dot3(n, n);
        if (zeros < best || (zeros == best && area <= best_area)) continue;
        bool independent = false;
        for (int axis = 0; axis < 3 && !independent; ++axis) independent = orient2d_projected(ps, o, p, q, axis) != 0;
        if (!independent) continue;
        best = zeros;
        best_area = area;
        F.frame[0] = o;
        F.frame[1] = p;
        F.frame[2] = q;
      }
    }
  }
  // Facet planes: projection axis and sign (exact).
  for (size_t f = 0; f < facets_.size(); ++f) {
    InputFacet& F = facets_[f];
    double u[3], w[3], n[3];
    sub3(P(F.frame[1]), P(F.frame[0]), u);
    sub3(P(F.frame[2]), P(F.frame[0]), w);
    cross3(u, w, n);
    int order[3] = {0, 1, 2};
    std::sort(order, order + 3, [&](int a, int b) { return std::fabs(n[a]) > std::fabs(n[b]); });
    for (const int axis : order) {
      const int s = orient2d_projected(ps, F.frame[0], F.frame[1], F.frame[2], axis);
      if (s != 0) {
        F.axis = axis;
        F.sign = s;
        break;
      }
    }
  }
}

// The input vertices' coordinates are read from xyz (3 per vertex, the values the point store
// holds for them), never from the store: a second thread may classify while the engine adds
// points to the store (Engine::classify_features).
void Features::classify(const double* xyz, std::vector<std::vector<uint8_t>>* sides) {
  if (sides != nullptr)
    for (size_t e = 0; e < edges_.size() && e < sides->size(); ++e) edges_[e].sides = std::move((*sides)[e]);
  const size_t nv = static_cast<size_t>(nverts_);
  const int dim = dim_;
  auto P = [&](int v) { return xyz + 3 * static_cast<size_t>(v); };
  const AngleThreshold thr(small_deg_);
  // What the loops below find: a pair of features meeting at vertex z below the threshold.
  auto found = [&](int32_t a, int32_t b, size_t z) {
    add_pair(a, b);
    acute_[z] = 1;
  };
  // Edge-edge pairs at a shared input vertex.
  each_vertex(nv, [&](size_t z, const auto& emit) {
    const auto& l = vedges_[z];
    auto far_end = [&](size_t i) {
      const InputEdge& a = edges_[static_cast<size_t>(l[i])];
      return a.v0 == static_cast<int32_t>(z) ? a.v1 : a.v0;
    };
    // Each edge's ray from z once for its pairs (most vertices have a few edges; a vertex with
    // more than 32 compares its pairs directly, with the same outcome).
    constexpr size_t kRays = 32;
    AngleThreshold::Ray rays[kRays];
    const bool cached = l.size() <= kRays;
    if (cached)
      for (size_t i = 0; i < l.size(); ++i) rays[i] = AngleThreshold::ray(dim, P(static_cast<int>(z)), P(far_end(i)));
    for (size_t i = 0; i < l.size(); ++i)
      for (size_t j = i + 1; j < l.size(); ++j) {
        const int c = cached ? thr.compare_at(rays[i], rays[j])
                             : thr.compare_at(dim, P(static_cast<int>(z)), P(far_end(i)), P(far_end(j)));
        if (c < 0) emit(l[i], l[j], z);
      }
  }, found);
  if (dim_ < 3) {
    finish_pairs();
    classified_ = true;
    return;
  }

  // Coplanar clusters: facets joined across a common edge when each frame vertex of one lies
  // in the other's plane (then their planes are the same plane, exactly). A vertex of any
  // facet of f's cluster is in f's plane without a predicate; on the flat parts of a
  // triangulated surface this replaces most exact zeros of the edge-facet test below by one
  // per edge.
  std::vector<int32_t> cluster(facets_.size());
  for (size_t f = 0; f < facets_.size(); ++f) cluster[f] = static_cast<int32_t>(f);
  auto root = [&](int32_t f) {
    while (cluster[static_cast<size_t>(f)] != f) {
      int32_t& up = cluster[static_cast<size_t>(f)];
      up = cluster[static_cast<size_t>(up)];  // path halving
      f = up;
    }
    return f;
  };
  auto lists = [&](int32_t v, int32_t f) {
    const auto& l = vfacets_[static_cast<size_t>(v)];
    return std::find(l.begin(), l.end(), f) != l.end();
  };
  for (const InputEdge& E : edges_) {
    if (E.facets.size() < 2) continue;
    const int32_t f = E.facets[0];
    const InputFacet& F = facets_[static_cast<size_t>(f)];
    for (size_t i = 1; i < E.facets.size(); ++i) {
      const int32_t g = E.facets[i];
      if (root(f) == root(g)) continue;
      bool same = true;
      for (int k = 0; k < 3 && same; ++k) {
        const int32_t v = facets_[static_cast<size_t>(g)].frame[k];
        same = lists(v, f) || orient3d(P(F.frame[0]), P(F.frame[1]), P(F.frame[2]), P(v)) == 0;
      }
      if (same) cluster[static_cast<size_t>(root(g))] = root(f);
    }
  }
  // Every facet pointed at its cluster's root directly: the test below reads one entry per
  // facet instead of walking to the root (it runs for every edge and facet at every vertex).
  for (size_t f = 0; f < facets_.size(); ++f) cluster[f] = root(static_cast<int32_t>(f));
  auto in_plane_combinatorially = [&](int32_t x, int32_t f) {
    const int32_t r = cluster[static_cast<size_t>(f)];
    for (const int32_t g : vfacets_[static_cast<size_t>(x)])
      if (cluster[static_cast<size_t>(g)] == r) return true;
    return false;
  };

  // Edge-facet pairs at a shared input vertex (the edge not in the facet's plane). Each facet's
  // plane is tested against every edge at each of its vertices: its part of the filter once.
  std::vector<AngleThreshold::Plane> planes;
  planes.reserve(facets_.size());
  for (const InputFacet& F : facets_) planes.push_back(AngleThreshold::plane(P(F.frame[0]), P(F.frame[1]), P(F.frame[2])));
  each_vertex(nv, [&](size_t z, const auto& emit) {
    for (const int32_t e : vedges_[z]) {
      const InputEdge& E = edges_[static_cast<size_t>(e)];
      const int x = E.v0 == static_cast<int32_t>(z) ? E.v1 : E.v0;
      for (const int32_t f : vfacets_[z]) {
        if (std::find(E.facets.begin(), E.facets.end(), f) != E.facets.end()) continue;
        const InputFacet& F = facets_[static_cast<size_t>(f)];
        // In the plane: x a vertex of f's coplanar cluster (facets are exactly planar), or
        // decided exactly.
        if (in_plane_combinatorially(x, f)) continue;
        if (orient3d(P(F.frame[0]), P(F.frame[1]), P(F.frame[2]), P(x)) == 0) continue;
        if (thr.compare_to_plane(planes[static_cast<size_t>(f)], P(static_cast<int>(z)), P(x)) < 0)
          emit(e, facet_feature(f), z);
      }
    }
  }, found);

  // Facet-facet pairs along a shared input edge: the dihedral angle between the half-planes
  // holding the facets' material next to the edge (InputEdge::sides, decided exactly from the
  // facets' regions; a facet with material on both sides of the edge, e.g. an edge inside it,
  // offers both half-planes). Side s (+1 left, -1 right of v0 -> v1 in the region's
  // projection) is the direction s * sigma * (n x d) in space, n the frame normal, d = v1 - v0
  // and sigma the sign of the frame's orientation in that projection.
  for (size_t e = 0; e < edges_.size(); ++e) {
    const InputEdge& E = edges_[e];
    if (E.facets.size() < 2 || E.sides.size() != E.facets.size()) continue;
    for (size_t i = 0; i < E.facets.size(); ++i)
      for (size_t j = i + 1; j < E.facets.size(); ++j) {
        const InputFacet& A = facets_[static_cast<size_t>(E.facets[i])];
        const InputFacet& B = facets_[static_cast<size_t>(E.facets[j])];
        const int sa = orient2d_projected(P(A.frame[0]), P(A.frame[1]), P(A.frame[2]), A.region_axis);
        const int sb = orient2d_projected(P(B.frame[0]), P(B.frame[1]), P(B.frame[2]), B.region_axis);
        bool small = false;
        for (int ka = 0; ka < 2 && !small; ++ka) {
          if (!(E.sides[i] & (1 << ka))) continue;
          const int da = (ka == 0 ? 1 : -1) * sa;
          for (int kb = 0; kb < 2 && !small; ++kb) {
            if (!(E.sides[j] & (1 << kb))) continue;
            const int db = (kb == 0 ? 1 : -1) * sb;
            small = thr.compare_dihedral(P(A.frame[0]), P(A.frame[1]), P(A.frame[2]), da, P(B.frame[0]), P(B.frame[1]),
                                         P(B.frame[2]), db, P(E.v0), P(E.v1)) < 0;
          }
        }
        if (small) add_pair(facet_feature(E.facets[i]), facet_feature(E.facets[j]));
      }
  }
  finish_pairs();
  classified_ = true;
}

void Features::finish_pairs() {
  // Bucketed by the first feature (a counting pass), then each short list sorted and made
  // unique in place: the same sorted lists as sorting all pairs, without the global sort (a
  // triangulated surface has a small-angle pair at nearly every triangle corner).
  const size_t nfeat = edges_.size() + facets_.size();
  partner_ptr_.assign(nfeat + 1, 0);
  for (const auto& pr : pending_pairs_) ++partner_ptr_[static_cast<size_t>(pr.first) + 1];
  for (size_t a = 0; a < nfeat; ++a) partner_ptr_[a + 1] += partner_ptr_[a];
  partners_.assign(pending_pairs_.size(), 0);
  {
    std::vector<int32_t> next(partner_ptr_.begin(), partner_ptr_.end() - 1);
    for (const auto& pr : pending_pairs_) partners_[static_cast<size_t>(next[static_cast<size_t>(pr.first)]++)] = pr.second;
  }
  int32_t w = 0, begin = 0;
  for (size_t a = 0; a < nfeat; ++a) {
    const int32_t end = partner_ptr_[a + 1];
    int32_t* const lo = partners_.data() + begin;
    std::sort(lo, partners_.data() + end);
    int32_t* const last = std::unique(lo, partners_.data() + end);
    partner_ptr_[a] = w;
    w = static_cast<int32_t>(std::copy(lo, last, partners_.data() + w) - partners_.data());
    begin = end;
  }
  partner_ptr_[nfeat] = w;
  partners_.resize(static_cast<size_t>(w));
  partners_.shrink_to_fit();
  pending_pairs_.clear();
  pending_pairs_.shrink_to_fit();
}

int Features::add_edge(int v0, int v1) {
  const int e = static_cast<int>(edges_.size());
  edges_.push_back({v0, v1, {}, {}});
  vedges_[static_cast<size_t>(v0)].push_back(e);
  vedges_[static_cast<size_t>(v1)].push_back(e);
  has_small_.insert(has_small_.begin() + e, 0);
  // Feature ids from e on move up by one: an empty partner list at e (2D: nothing after it).
  for (int32_t& b : partners_)
    if (b >= e) ++b;
  partner_ptr_.insert(partner_ptr_.begin() + e + 1, partner_ptr_[static_cast<size_t>(e)]);
  excused_memo_.clear();  // (the new edge has no small pair: the answers stand; ids moved)
  excused_max_vertex_ = -1;
  return e;
}

int Features::features_of(const VertexTable& vt, int v, int32_t* out, int cap) const {
  int k = 0;
  auto put = [&](int32_t x) {
    if (k < cap) out[k++] = x;
  };
  switch (vt.role(v)) {
    case VertexRole::Input:
      if (v >= nverts_) return 0;
      for (const int32_t e : vedges_[static_cast<size_t>(v)]) put(e);
      for (const int32_t f : vfacets_[static_cast<size_t>(v)]) put(facet_feature(f));
      return k;
    case VertexRole::Segment: {
      const int32_t e = vt.edge(v);
      put(e);
      for (const int32_t f : edges_[static_cast<size_t>(e)].facets) put(facet_feature(f));
      return k;
    }
    case VertexRole::Face: put(facet_feature(vt.face(v))); return k;
    default: return 0;
  }
}

bool Features::small_pair(int32_t a, int32_t b) const {
  return a != b && std::binary_search(partners_begin(a), partners_end(a), b);
}

bool Features::excused_edge(const VertexTable& vt, int u, int w) const {
  if (partners_.empty()) return false;
  const int32_t known = excused_memo_.find(u, w);
  if (known != PairTable::NONE) return known != 0;
  const bool r = excused_edge_uncached(vt, u, w);
  excused_memo_.put(u, w, r ? 1 : 0);
  excused_max_vertex_ = std::max(excused_max_vertex_, std::max(u, w));
  return r;
}

bool Features::excused_edge_uncached(const VertexTable& vt, int u, int w) const {
  int32_t fu[64], fw[64];
  const int nu = features_of(vt, u, fu, 64), nw = features_of(vt, w, fw, 64);
  auto has = [](const int32_t* l, int n, int32_t x) { return std::find(l, l + n, x) != l + n; };
  // Some A of u's features not on w and some B of w's not on u meet at a small angle: each
  // A's sorted partner list merged with w's features, sorted.
  int32_t sw[64];
  int ns = 0;
  for (int j = 0; j < nw; ++j)
    if (has_small_[static_cast<size_t>(fw[j])] && !has(fu, nu, fw[j])) sw[ns++] = fw[j];
  if (ns == 0) return false;
  std::sort(sw, sw + ns);
  for (int i = 0; i < nu; ++i) {
    const int32_t A = fu[i];
    if (!has_small_[static_cast<size_t>(A)] || has(fw, nw, A)) continue;
    const int32_t* p = partners_begin(A);
    const int32_t* const pe = partners_end(A);
    for (int j = 0; j < ns && p != pe;) {
      if (*p < sw[j]) ++p;
      else if (sw[j] < *p) ++j;
      else return true;
    }
  }
  return false;
}

bool Features::excused_encroachment(const VertexTable& vt, int face, int v) const {
  return excused_by_feature(vt, facet_feature(face), v);
}

bool Features::excused_segment_encroachment(const VertexTable& vt, int edge, int v) const {
  return excused_by_feature(vt, edge, v);
}

// v lies on a feature B, not on feature F, and B meets F at a small angle.
bool Features::excused_by_feature(const VertexTable& vt, int32_t F, int v) const {
  if (partners_.empty()) return false;
  if (!has_small_[static_cast<size_t>(F)]) return false;
  int32_t fv[64];
  const int n = features_of(vt, v, fv, 64);
  if (std::find(fv, fv + n, F) != fv + n) return false;
  for (int i = 0; i < n; ++i)
    if (small_pair(fv[i], F)) return true;
  return false;
}

}  // namespace incremesh
