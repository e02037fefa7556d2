// intersections.cpp: stage 4 of the input checks, improper intersections (intersections.hpp).
#include "plc/intersections.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

#include "plc/box_tree.hpp"
#include "plc/facet_region.hpp"
#include "plc/plc_text.hpp"
#include "predicates/predicates.hpp"

namespace incremesh {

namespace {

using plc_text::edge_feature;
using plc_text::edge_name;
using plc_text::str;

// Exactly collinear: every coordinate projection degenerate. The projection dropping the
// smallest component of b - a goes first: it is the one most likely to show a nonzero
// orientation, so most calls end after one filtered predicate.
bool collinear(const double* a, const double* b, const double* c, int dim) {
  if (dim == 2) return orient2d(a, b, c) == 0;
  int first = 0;
  for (int k = 1; k < 3; ++k)
    if (std::fabs(b[k] - a[k]) < std::fabs(b[first] - a[first])) first = k;
  if (orient2d_projected(a, b, c, first) != 0) return false;
  for (int k = 0; k < 3; ++k)
    if (k != first && orient2d_projected(a, b, c, k) != 0) return false;
  return true;
}

// Whether the projections of segments ab and cd dropping coordinate k are certainly apart
// (one lies strictly on one side of the other's line): then the segments cannot meet.
bool apart_in_projection(const double* a, const double* b, const double* c, const double* d, int k) {
  const int c1 = orient2d_projected(a, b, c, k), c2 = orient2d_projected(a, b, d, k);
  if (c1 * c2 > 0) return true;
  const int c3 = orient2d_projected(c, d, a, k), c4 = orient2d_projected(c, d, b, k);
  return c3 * c4 > 0;
}

// A coordinate in which two distinct points differ.
int axis_apart(const double* a, const double* b, int dim) {
  for (int k = 0; k + 1 < dim; ++k)
    if (a[k] != b[k]) return k;
  return dim - 1;
}

bool contains(const std::vector<int32_t>& sorted, int32_t x) { return std::binary_search(sorted.begin(), sorted.end(), x); }

}  // namespace

bool in_open_segment(const double* x, const double* a, const double* b, int dim) {
  if (!collinear(a, b, x, dim)) return false;
  const int k = axis_apart(a, b, dim);  // along the line, order is decided by one coordinate
  return std::min(a[k], b[k]) < x[k] && x[k] < std::max(a[k], b[k]);
}

EdgeContact edges_contact_shared(const double* s, const double* p, const double* q, int dim) {
  if (!collinear(s, p, q, dim)) return EdgeContact::None;
  const int k = axis_apart(s, p, dim);  // q != s on the line through s and p: q[k] != s[k]
  return (p[k] > s[k]) == (q[k] > s[k]) ? EdgeContact::Overlap : EdgeContact::None;
}

EdgeContact edges_contact(const double* a, const double* b, const double* c, const double* d, int dim) {
  int axis = -1;
  if (dim == 3) {
    // Disjoint shadows on the coordinate plane of the two largest extents prove the edges
    // apart without orient3d (whose exact stage runs on every coplanar pair: flat regions).
    int drop = 0;
    double ext[3];
    for (int k = 0; k < 3; ++k)
      ext[k] = std::max(std::max(a[k], b[k]), std::max(c[k], d[k])) - std::min(std::min(a[k], b[k]), std::min(c[k], d[k]));
    for (int k = 1; k < 3; ++k)
      if (ext[k] < ext[drop]) drop = k;
    if (apart_in_projection(a, b, c, d, drop)) return EdgeContact::None;
    if (orient3d(a, b, c, d) != 0) return EdgeContact::None;  // skew lines never meet
    // A projection one-to-one on their common plane: the plane of a non-collinear triple.
    for (int k = 0; k < 3 && axis < 0; ++k)
      if (orient2d_projected(a, b, c, k) != 0) axis = k;
    for (int k = 0; k < 3 && axis < 0; ++k)
      if (orient2d_projected(a, b, d, k) != 0) axis = k;
    // All four collinear: any contact puts an end inside the other edge (stage A).
    if (axis < 0) return EdgeContact::None;
  }
  auto o = [&](const double* x, const double* y, const double* z) {
    return dim == 2 ? orient2d(x, y, z) : orient2d_projected(x, y, z, axis);
  };
  if (o(a, b, c) * o(a, b, d) >= 0) return EdgeContact::None;
  if (o(c, d, a) * o(c, d, b) >= 0) return EdgeContact::None;
  return EdgeContact::Cross;
}

namespace {

class IntersectionCheck {
 public:
  IntersectionCheck(const Plc& plc, const PlcRelations& rel, double time_limit, FacetRegions* regions,
                    const std::function<void()>* pause)
      : plc_(plc), rel_(rel), dim_(plc.dim), n_(plc.n_vertices()), pause_(pause) {
    if (!regions) own_regions_ = std::make_unique<FacetRegions>(plc);
    regions_ = regions ? regions : own_regions_.get();
    if (time_limit > 0) {
      has_deadline_ = true;
      deadline_ = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                          std::chrono::duration<double>(time_limit));
      time_limit_ = time_limit;
    }
  }

  PlcResult run() {
    std::vector<Box3> eboxes;
    eboxes.reserve(rel_.edges.size());
    for (const PlcEdge& e : rel_.edges) {
      const double* p[2] = {P(e.a), P(e.b)};
      eboxes.push_back(Box3::of_points(p, 2, dim_));
    }
    etree_ = std::make_unique<BoxTree>(std::move(eboxes));
    if (pause_) (*pause_)();
    PlcResult r = stage_vertex_in_edge();
    if (r.status != PlcStatus::Ok || !r.complete) return r;
    r = stage_edge_edge_joined();
    if (r.status != PlcStatus::Ok || !r.complete || plc_.facets.empty()) return r;
    std::vector<Box3> fboxes;
    fboxes.reserve(plc_.facets.size());
    std::vector<const double*> pts;
    for (const PlcFacet& F : plc_.facets) {
      pts.clear();
      for (const auto& poly : F.polygons)
        for (int32_t v : poly) pts.push_back(P(v));
      fboxes.push_back(Box3::of_points(pts.data(), static_cast<int>(pts.size()), 3));
    }
    ftree_ = std::make_unique<BoxTree>(std::move(fboxes));
    if (pause_) (*pause_)();
    r = stage_vertex_in_facet();
    if (r.status != PlcStatus::Ok || !r.complete) return r;
    r = stage_edge_facet_joined();
    if (r.status != PlcStatus::Ok || !r.complete) return r;
    return stage_coplanar_overlap();
  }

 private:
  const double* P(int32_t v) const { return plc_.point(v); }
  Box3 point_box(int32_t v) const {
    const double* p[1] = {P(v)};
    return Box3::of_points(p, 1, dim_);
  }
  const FacetRegion& region(int32_t f) { return (*regions_)(f); }
  int side_of_plane(int32_t f, int32_t v) const {
    const int32_t* fr = plc_.facets[static_cast<size_t>(f)].frame;
    return orient3d(P(fr[0]), P(fr[1]), P(fr[2]), P(v));
  }
  // Is vertex v in the plane of facet f? A vertex f lists is, without a predicate: stage 3
  // found every facet exactly planar (the orient3d of such a point is an exact zero, which
  // only the exact stage can certify).
  bool in_plane_of(int32_t f, int32_t v) const {
    return contains(rel_.vertex_facets[static_cast<size_t>(v)], f) || side_of_plane(f, v) == 0;
  }
  // For a triangle facet: both ends of the edge strictly outside one side of the triangle in
  // the facet's projection, so the edge's shadow misses the triangle's and the edge cannot
  // meet it. Decided by filtered orient2d_projected, it spares the exact orient3d that edges
  // in the triangle's own plane (flat regions of a surface) would need.
  bool outside_triangle_shadow(int32_t f, int32_t a, int32_t b) const {
    const PlcFacet& F = plc_.facets[static_cast<size_t>(f)];
    if (F.polygons.size() != 1 || F.polygons[0].size() != 3) return false;
    const auto& t = F.polygons[0];
    const int k = F.axis;
    const int s = orient2d_projected(P(t[0]), P(t[1]), P(t[2]), k);
    for (int i = 0; i < 3; ++i) {
      const double* p = P(t[static_cast<size_t>(i)]);
      const double* q = P(t[static_cast<size_t>((i + 1) % 3)]);
      if (orient2d_projected(p, q, P(a), k) == -s && orient2d_projected(p, q, P(b), k) == -s) return true;
    }
    return false;
  }
  // Called before each feature's candidates are tested, with the number of pair tests done
  // since the last call: every few thousand tests (some hundreds with a pause hook, so that
  // the caller's other work waits less), has the time limit passed?
  bool out_of_time(const char* stage, size_t done, size_t total, size_t work, PlcResult* r) {
    if (!has_deadline_ && !pause_) return false;
    work_ += work + 1;
    if (work_ < (pause_ ? 512u : 4096u)) return false;
    work_ = 0;
    if (pause_) (*pause_)();
    if (!has_deadline_ || std::chrono::steady_clock::now() < deadline_) return false;
    r->complete = false;
    r->message = std::string("the intersection check stopped at its time limit (") + plc_text::fmt(time_limit_) +
                 " s) in the " + stage + " stage, after " + str(done) + " of " + str(total) + " features";
    return true;
  }
  PlcResult fail_features(PlcStatus s, const std::string& msg, PlcFeature a, PlcFeature b, int32_t ea = -1,
                          int32_t eb = -1) {
    PlcResult r = plc_text::fail(s, msg, a.id, b.id);
    r.a = a, r.b = b, r.edge_a = ea, r.edge_b = eb;
    return r;
  }

  // A: a vertex in the relative interior of an edge.
  PlcResult stage_vertex_in_edge() {
    PlcResult r;
    std::vector<int32_t> cand;
    for (int32_t x = 0; x < n_; ++x) {
      if (out_of_time("vertex-in-edge", static_cast<size_t>(x), static_cast<size_t>(n_), cand.size(), &r)) return r;
      cand.clear();
      etree_->query(point_box(x), &cand);
      for (int32_t e : cand) {
        const PlcEdge& E = rel_.edges[static_cast<size_t>(e)];
        if (x == E.a || x == E.b || !in_open_segment(P(x), P(E.a), P(E.b), dim_)) continue;
        return fail_features(PlcStatus::VertexInEdge,
                             "vertex " + str(x) + " lies inside " + edge_name(E) + ", strictly between its ends",
                             {PlcFeatureKind::Vertex, x}, edge_feature(E), -1, e);
      }
    }
    return r;
  }

  // The status and message for two edges that cross or overlap (by the features they are).
  PlcResult edge_pair_failure(int32_t i, int32_t j, EdgeContact c, int32_t shared) {
    const PlcEdge& A = rel_.edges[static_cast<size_t>(i)];
    const PlcEdge& B = rel_.edges[static_cast<size_t>(j)];
    const std::string how = c == EdgeContact::Cross
                                ? "cross at a point inside both"
                                : "overlap along a line" + (shared >= 0 ? " from vertex " + str(shared) : std::string());
    PlcFeature fa = edge_feature(A), fb = edge_feature(B);
    if (fa.kind == PlcFeatureKind::Segment && fb.kind == PlcFeatureKind::Segment)
      return fail_features(PlcStatus::SegmentsIntersect, edge_name(A) + " and " + edge_name(B) + " " + how, fa, fb, i, j);
    if (fa.kind == PlcFeatureKind::Segment || fb.kind == PlcFeatureKind::Segment) {
      const bool a_is_seg = fa.kind == PlcFeatureKind::Segment;
      const PlcEdge& S = a_is_seg ? A : B;
      const PlcEdge& T = a_is_seg ? B : A;
      return fail_features(PlcStatus::SegmentFacetIntersect, edge_name(S) + " and " + edge_name(T) + " " + how,
                           a_is_seg ? fa : fb, a_is_seg ? fb : fa, a_is_seg ? i : j, a_is_seg ? j : i);
    }
    // Two facet edges: one facet's own polygons, or two facets.
    for (int32_t f : A.facets)
      if (contains(B.facets, f))
        return fail_features(PlcStatus::FacetsIntersect,
                             "facet " + str(f) + " intersects itself: its edges (" + str(A.a) + ", " + str(A.b) +
                                 ") and (" + str(B.a) + ", " + str(B.b) + ") " + how,
                             {PlcFeatureKind::Facet, f}, {PlcFeatureKind::Facet, f}, i, j);
    return fail_features(PlcStatus::FacetsIntersect,
                         "facets " + str(fa.id) + " and " + str(fb.id) + " intersect: " + edge_name(A) + " and " +
                             edge_name(B) + " " + how,
                         fa, fb, i, j);
  }

  // B: two edges crossing or overlapping.
  PlcResult stage_edge_edge() {
    PlcResult r;
    std::vector<int32_t> cand;
    const int32_t m = static_cast<int32_t>(rel_.edges.size());
    for (int32_t i = 0; i < m; ++i) {
      if (out_of_time("edge-edge", static_cast<size_t>(i), static_cast<size_t>(m), cand.size(), &r)) return r;
      cand.clear();
      etree_->query(etree_->box(i), &cand);
      for (int32_t j : cand) {
        if (j <= i) continue;
        int32_t s = -1;
        const EdgeContact c = edge_edge(i, j, &s);
        if (c != EdgeContact::None) return edge_pair_failure(i, j, c, s);
      }
    }
    return r;
  }

  // The contact of edges i < j, and their shared vertex (or -1) in *shared.
  EdgeContact edge_edge(int32_t i, int32_t j, int32_t* shared) const {
    const PlcEdge& A = rel_.edges[static_cast<size_t>(i)];
    const PlcEdge& B = rel_.edges[static_cast<size_t>(j)];
    int32_t s = -1, p = -1, q = -1;
    if (A.a == B.a || A.a == B.b) s = A.a, p = A.b, q = A.a == B.a ? B.b : B.a;
    else if (A.b == B.a || A.b == B.b) s = A.b, p = A.a, q = A.b == B.a ? B.b : B.a;
    *shared = s;
    return s >= 0 ? edges_contact_shared(P(s), P(p), P(q), dim_) : edges_contact(P(A.a), P(A.b), P(B.a), P(B.b), dim_);
  }

  // Stages B and D test the candidate pairs of a join of two box trees (box_tree.hpp), in the
  // join's order, which shares the trees' descent among the features. Only when a pair fails
  // does the stage run again feature by feature (stage_edge_edge, stage_edge_facet), so that
  // the failure reported is the first in the features' order, as without the join.
  // (every 4096 pairs; 512 with a pause hook)
  bool join_out_of_time(const char* stage, size_t pairs, PlcResult* r) {
    if ((pairs & (pause_ ? 511 : 4095)) != 0) return false;
    if (pause_) (*pause_)();
    if (!has_deadline_ || std::chrono::steady_clock::now() < deadline_) return false;
    r->complete = false;
    r->message = std::string("the intersection check stopped at its time limit (") + plc_text::fmt(time_limit_) +
                 " s) in the " + stage + " stage, after " + str(static_cast<int64_t>(pairs)) + " candidate pairs";
    return true;
  }
  PlcResult stage_edge_edge_joined() {
    PlcResult r;
    size_t pairs = 0;
    bool stopped = false;
    const bool failed = etree_->self_join([&](int32_t i, int32_t j) {
      if (join_out_of_time("edge-edge", ++pairs, &r)) return stopped = true;
      int32_t s;
      return edge_edge(i, j, &s) != EdgeContact::None;
    });
    return failed && !stopped ? stage_edge_edge() : r;
  }
  PlcResult stage_edge_facet_joined() {
    PlcResult r;
    size_t pairs = 0;
    bool stopped = false;
    const bool failed = etree_->join(*ftree_, [&](int32_t e, int32_t f) {
      if (join_out_of_time("edge-facet", ++pairs, &r)) return stopped = true;
      return edge_facet(e, f) != nullptr;
    });
    return failed && !stopped ? stage_edge_facet() : r;
  }

  // C: a vertex inside a facet that does not list it.
  PlcResult stage_vertex_in_facet() {
    PlcResult r;
    std::vector<int32_t> cand;
    for (int32_t x = 0; x < n_; ++x) {
      if (out_of_time("vertex-in-facet", static_cast<size_t>(x), static_cast<size_t>(n_), cand.size(), &r)) return r;
      cand.clear();
      ftree_->query(point_box(x), &cand);
      for (int32_t f : cand) {
        if (contains(rel_.vertex_facets[static_cast<size_t>(x)], f) || side_of_plane(f, x) != 0) continue;
        if (region(f).locate_point(P(x)) != FacetRegion::Where::Inside) continue;
        return fail_features(PlcStatus::VertexInFacet,
                             "vertex " + str(x) + " lies inside facet " + str(f) + ", which does not list it",
                             {PlcFeatureKind::Vertex, x}, {PlcFeatureKind::Facet, f});
      }
    }
    return r;
  }

  PlcResult edge_facet_failure(int32_t e, int32_t f, const std::string& how) {
    const PlcEdge& E = rel_.edges[static_cast<size_t>(e)];
    const PlcFeature fe = edge_feature(E);
    const PlcFeature ff{PlcFeatureKind::Facet, f};
    if (fe.kind == PlcFeatureKind::Segment)
      return fail_features(PlcStatus::SegmentFacetIntersect, edge_name(E) + " " + how + " facet " + str(f), fe, ff, e);
    return fail_features(PlcStatus::FacetsIntersect,
                         "facets " + str(fe.id) + " and " + str(f) + " intersect: " + edge_name(E) + " " + how +
                             " facet " + str(f),
                         fe, ff, e);
  }

  // D: an edge crossing a facet, or running through its interior between two of its vertices.
  PlcResult stage_edge_facet() {
    PlcResult r;
    std::vector<int32_t> cand;
    const int32_t m = static_cast<int32_t>(rel_.edges.size());
    for (int32_t e = 0; e < m; ++e) {
      if (out_of_time("edge-facet", static_cast<size_t>(e), static_cast<size_t>(m), cand.size(), &r)) return r;
      cand.clear();
      ftree_->query(etree_->box(e), &cand);
      for (int32_t f : cand)
        if (const char* how = edge_facet(e, f)) return edge_facet_failure(e, f, how);
    }
    return r;
  }

  // How edge e meets facet f improperly ("crosses", "runs through the interior of"), or null.
  const char* edge_facet(int32_t e, int32_t f) {
    const PlcEdge& E = rel_.edges[static_cast<size_t>(e)];
    if (contains(E.facets, f)) return nullptr;
    const bool ina = contains(rel_.vertex_facets[static_cast<size_t>(E.a)], f);
    const bool inb = contains(rel_.vertex_facets[static_cast<size_t>(E.b)], f);
    // One end a vertex of f: off the plane the edge meets f only there; in the plane, its
    // other end is inside f (stage C) or it leaves f across a side (stages A, B).
    if (ina != inb) return nullptr;
    if (ina)  // both ends vertices of f: a chord, inside f or outside it as a whole
      return region(f).inside_near(E.a, P(E.b)) ? "runs through the interior of" : nullptr;
    if (outside_triangle_shadow(f, E.a, E.b)) return nullptr;
    const int sa = side_of_plane(f, E.a);
    if (sa == 0) return nullptr;  // an end in the plane: stages A and C decide its contacts
    const int sb = side_of_plane(f, E.b);
    if (sa * sb >= 0) return nullptr;
    return region(f).locate_crossing(P(E.a), P(E.b)) == FacetRegion::Where::Inside ? "crosses" : nullptr;
  }

  // E: two coplanar facets on the same side of a common edge both list.
  PlcResult stage_coplanar_overlap() {
    PlcResult r;
    const size_t m = rel_.edges.size();
    for (size_t e = 0; e < m; ++e) {
      if (out_of_time("coplanar-facet", e, m, rel_.edges[e].facets.size(), &r)) return r;
      const PlcEdge& E = rel_.edges[e];
      for (size_t i = 0; i < E.facets.size(); ++i)
        for (size_t j = i + 1; j < E.facets.size(); ++j) {
          const int32_t f = E.facets[i], g = E.facets[j];
          const PlcFacet& G = plc_.facets[static_cast<size_t>(g)];
          if (!in_plane_of(f, G.frame[0]) || !in_plane_of(f, G.frame[1]) || !in_plane_of(f, G.frame[2])) continue;
          bool lf, rf, lg, rg;
          region(f).edge_sides(E.a, E.b, &lf, &rf);
          region(g).edge_sides(E.a, E.b, &lg, &rg);
          const int af = region(f).axis(), ag = region(g).axis();
          if (af != ag) {
            // Left and right in the two projections agree iff a point c of the plane off the
            // edge's line has the same orientation with (a, b) in both.
            const int32_t* fr = plc_.facets[static_cast<size_t>(f)].frame;
            for (int k = 0; k < 3; ++k) {
              const int sf = orient2d_projected(P(E.a), P(E.b), P(fr[k]), af);
              if (sf == 0) continue;
              if (orient2d_projected(P(E.a), P(E.b), P(fr[k]), ag) != sf) std::swap(lg, rg);
              break;
            }
          }
          if ((lf && lg) || (rf && rg))
            return fail_features(PlcStatus::FacetsIntersect,
                                 "facets " + str(f) + " and " + str(g) + " overlap: they are coplanar and lie on the " +
                                     "same side of their common edge (" + str(E.a) + ", " + str(E.b) + ")",
                                 {PlcFeatureKind::Facet, f}, {PlcFeatureKind::Facet, g}, static_cast<int32_t>(e),
                                 static_cast<int32_t>(e));
        }
    }
    return r;
  }

  const Plc& plc_;
  const PlcRelations& rel_;
  const int dim_;
  const int32_t n_;
  std::unique_ptr<BoxTree> etree_, ftree_;
  std::unique_ptr<FacetRegions> own_regions_;  // when the caller keeps none
  FacetRegions* regions_;
  bool has_deadline_ = false;
  std::chrono::steady_clock::time_point deadline_;
  double time_limit_ = 0;
  size_t work_ = 0;
  const std::function<void()>* pause_;
};

}  // namespace

PlcResult check_intersections(const Plc& plc, const PlcRelations& rel, double time_limit, FacetRegions* regions,
                              const std::function<void()>* pause) {
  IntersectionCheck check(plc, rel, time_limit, regions, pause);
  return check.run();
}

}  // namespace incremesh
