// facet_region.cpp: exact point-in-facet queries (facet_region.hpp).
#include "plc/facet_region.hpp"

#include <algorithm>

#include "predicates/predicates.hpp"

namespace incremesh {

FacetRegion::FacetRegion(const Plc& plc, int32_t facet) : plc_(&plc), facet_(facet) {
  const PlcFacet& F = plc.facets[static_cast<size_t>(facet)];
  axis_ = F.axis;
  iu_ = axis_ == 0 ? 1 : 0;
  iv_ = axis_ == 2 ? 1 : 2;
  for (const auto& poly : F.polygons) {
    verts_.insert(verts_.end(), poly.begin(), poly.end());
    if (poly.size() >= 3) {
      Loop L;
      L.v = poly;
      L.sorted = poly;
      std::sort(L.sorted.begin(), L.sorted.end());
      // Orientation at the lexicographically smallest vertex (u, then v), which is convex.
      size_t k = 0;
      L.lo[0] = L.hi[0] = pu(P(poly[0]));
      L.lo[1] = L.hi[1] = pv(P(poly[0]));
      for (size_t i = 1; i < poly.size(); ++i) {
        const double* x = P(poly[i]);
        const double* y = P(poly[k]);
        if (pu(x) < pu(y) || (pu(x) == pu(y) && pv(x) < pv(y))) k = i;
        L.lo[0] = std::min(L.lo[0], pu(x)), L.hi[0] = std::max(L.hi[0], pu(x));
        L.lo[1] = std::min(L.lo[1], pv(x)), L.hi[1] = std::max(L.hi[1], pv(x));
      }
      const size_t m = poly.size();
      L.orient = orient(P(poly[(k + m - 1) % m]), P(poly[k]), P(poly[(k + 1) % m]));
      if (L.orient == 0) L.orient = 1;  // only for an improper loop (its sides overlap), which stage B reports
      loops_.push_back(std::move(L));
    } else if (poly.size() == 2) {
      chords_.emplace_back(poly[0], poly[1]);
    } else if (poly.size() == 1) {
      points_.push_back(poly[0]);
    }
  }
  std::sort(verts_.begin(), verts_.end());
  verts_.erase(std::unique(verts_.begin(), verts_.end()), verts_.end());
  if (loops_.size() > 1)
    for (size_t i = 0; i < loops_.size(); ++i) {
      int d = 0;
      for (size_t j = 0; j < loops_.size(); ++j)
        if (i != j && loop_inside_loop(static_cast<int>(i), static_cast<int>(j))) ++d;
      loops_[i].depth = d;
    }
  for (size_t h = 0; h + 3 <= F.holes.size(); h += 3) {
    const double* x = &F.holes[h];
    int best = -1;
    for (size_t i = 0; i < loops_.size(); ++i)
      if (loop_contains_point(loops_[i], x) == 1 && (best < 0 || loops_[i].depth > loops_[static_cast<size_t>(best)].depth))
        best = static_cast<int>(i);
    if (best >= 0) loops_[static_cast<size_t>(best)].carved = true;
  }
}

bool FacetRegion::lists_vertex(int32_t v) const { return std::binary_search(verts_.begin(), verts_.end(), v); }

int FacetRegion::orient(const double* a, const double* b, const double* c) const {
  return orient2d_projected(a, b, c, axis_);
}

bool FacetRegion::has(const Loop& L, int32_t v) { return std::binary_search(L.sorted.begin(), L.sorted.end(), v); }

int FacetRegion::loop_contains_point(const Loop& L, const double* x) const {
  const double xu = pu(x), xv = pv(x);
  if (xu < L.lo[0] || xu > L.hi[0] || xv < L.lo[1] || xv > L.hi[1]) return 0;
  // Crossing number of the ray from x towards +u. Sides straddle the line v = xv half-open
  // (an end exactly on it counts as above), so a vertex on the ray is counted once.
  bool in = false;
  const size_t m = L.v.size();
  for (size_t i = 0; i < m; ++i) {
    const double* p = P(L.v[i]);
    const double* q = P(L.v[(i + 1) % m]);
    const double p_v = pv(p), q_v = pv(q);
    if (p_v == xv && pu(p) == xu) return -1;  // x is this vertex (the projection is one-to-one)
    if ((p_v > xv) != (q_v > xv)) {
      const int o = orient(p, q, x);
      if (o == 0) return -1;                   // x on this side
      if ((o > 0) == (q_v > p_v)) in = !in;  // the side crosses the ray right of x
    } else if (p_v == xv && q_v == xv && std::min(pu(p), pu(q)) <= xu && xu <= std::max(pu(p), pu(q))) {
      return -1;  // x on a side along the ray's line
    }
  }
  return in ? 1 : 0;
}

bool FacetRegion::loop_contains_near(const Loop& L, int32_t a, const double* b) const {
  // The interior wedge at each occurrence of a: counterclockwise from the side to `next` to
  // the side to `prev` for a counterclockwise loop (swap them for a clockwise one).
  bool in = false;
  const size_t m = L.v.size();
  for (size_t i = 0; i < m; ++i) {
    if (L.v[i] != a) continue;
    int32_t prev = L.v[(i + m - 1) % m], next = L.v[(i + 1) % m];
    if (L.orient < 0) std::swap(prev, next);
    const int turn = orient(P(prev), P(a), P(next));
    const bool left_of_next = orient(P(a), P(next), b) > 0;
    const bool right_of_prev = orient(P(a), P(prev), b) < 0;
    const bool w = turn > 0 ? (left_of_next && right_of_prev) : (turn < 0 ? (left_of_next || right_of_prev) : left_of_next);
    if (w) in = !in;
  }
  return in;
}

bool FacetRegion::loop_inside_loop(int i, int j) const {
  const Loop& A = loops_[static_cast<size_t>(i)];
  const Loop& B = loops_[static_cast<size_t>(j)];
  if (A.lo[0] < B.lo[0] || A.hi[0] > B.hi[0] || A.lo[1] < B.lo[1] || A.hi[1] > B.hi[1]) return false;
  // Loops do not cross (stage B), so one vertex of A off B, or one side of A that is not a
  // side of B, tells on which side of B all of A lies.
  for (int32_t v : A.v)
    if (!has(B, v)) return loop_contains_point(B, P(v)) == 1;
  const size_t m = A.v.size(), mb = B.v.size();
  for (size_t k = 0; k < m; ++k) {
    const int32_t a = A.v[k], b = A.v[(k + 1) % m];
    bool side_of_b = false;
    for (size_t t = 0; t < mb && !side_of_b; ++t) {
      const int32_t x = B.v[t], y = B.v[(t + 1) % mb];
      side_of_b = (x == a && y == b) || (x == b && y == a);
    }
    if (!side_of_b) return loop_contains_near(B, a, P(b));
  }
  return i > j;  // the same loop twice: the later one counts as the inner one
}

template <class F>
bool FacetRegion::innermost_in(F&& encloses) const {
  int best = -1;
  for (size_t i = 0; i < loops_.size(); ++i)
    if (encloses(i) && (best < 0 || loops_[i].depth > loops_[static_cast<size_t>(best)].depth)) best = static_cast<int>(i);
  return best >= 0 && !loops_[static_cast<size_t>(best)].carved;
}

FacetRegion::Where FacetRegion::locate_point(const double* x) const {
  for (int32_t p : points_)
    if (pu(P(p)) == pu(x) && pv(P(p)) == pv(x)) return Where::Boundary;
  for (const auto& c : chords_) {
    const double* p = P(c.first);
    const double* q = P(c.second);
    if (orient(p, q, x) != 0) continue;
    const int k = pu(p) != pu(q) ? iu_ : iv_;
    if (std::min(p[k], q[k]) <= x[k] && x[k] <= std::max(p[k], q[k])) return Where::Boundary;
  }
  bool boundary = false;
  const bool in = innermost_in([&](size_t i) {
    const int r = loop_contains_point(loops_[i], x);
    if (r < 0) boundary = true;
    return r == 1;
  });
  if (boundary) return Where::Boundary;
  return in ? Where::Inside : Where::Outside;
}

FacetRegion::Where FacetRegion::locate_crossing(const double* a, const double* b) const {
  // Let x be the crossing point of line ab with the plane. For points r, s of the plane,
  // orient3d(a, b, r, s) = sigma * (orientation of triangle x, r, s in the plane), with one
  // sign sigma for all r, s (the side of the plane b lies on). So the crossing-number test of
  // x, with the ray from x through the frame vertex o, needs only orient3d(a, b, ., .):
  //   - a side (p, q) straddles the ray's line when orient3d(a, b, o, .) puts p and q on
  //     different sides (half-open: 0 counts as positive);
  //   - it meets the ray ahead of x iff sign orient3d(a, b, p, q) equals the sign of
  //     g(q) - g(p), g = orient3d(a, b, o, .) (from c - x = lambda (o - x) at the crossing c).
  const PlcFacet& F = plc_->facets[static_cast<size_t>(facet_)];
  const double* o = P(F.frame[0]);
  if (orient3d(a, b, o, P(F.frame[1])) == 0 && orient3d(a, b, o, P(F.frame[2])) == 0) return Where::Boundary;  // x = o
  bool boundary = false;
  std::vector<int8_t> g;
  const bool in = innermost_in([&](size_t i) {
    const Loop& L = loops_[i];
    const size_t m = L.v.size();
    g.resize(m);
    for (size_t k = 0; k < m; ++k) g[k] = static_cast<int8_t>(orient3d(a, b, o, P(L.v[k])));
    bool inside = false;
    for (size_t k = 0; k < m; ++k) {
      const int gp = g[k], gq = g[(k + 1) % m];
      if ((gp >= 0) == (gq >= 0)) continue;
      const int s = orient3d(a, b, P(L.v[k]), P(L.v[(k + 1) % m]));
      if (s == 0) {
        boundary = true;  // x on the line of this side, which straddles the ray: on the side
        return false;
      }
      if (s == (gq != 0 ? gq : -gp)) inside = !inside;
    }
    return inside;
  });
  if (boundary) return Where::Boundary;
  return in ? Where::Inside : Where::Outside;
}

bool FacetRegion::inside_near(int32_t a, const double* b) const {
  return innermost_in([&](size_t i) {
    const Loop& L = loops_[i];
    return has(L, a) ? loop_contains_near(L, a, b) : loop_contains_point(L, P(a)) == 1;
  });
}

void FacetRegion::edge_sides(int32_t a, int32_t b, bool* left, bool* right) const {
  // innermost_in for both sides in one pass over the loops (no per-call storage): the deepest
  // loop holding the side, the first one on ties.
  int best_l = -1, best_r = -1;
  for (size_t i = 0; i < loops_.size(); ++i) {
    const Loop& L = loops_[i];
    const size_t m = L.v.size();
    bool side = false, l = false, r = false;
    for (size_t k = 0; k < m; ++k) {
      const int32_t x = L.v[k], y = L.v[(k + 1) % m];
      if (x == a && y == b) {  // traversed a -> b: interior on the left iff counterclockwise
        side = true;
        (L.orient > 0 ? l : r) ^= true;
      } else if (x == b && y == a) {
        side = true;
        (L.orient > 0 ? r : l) ^= true;
      }
    }
    if (!side) {  // the edge lies inside L or outside it as a whole (nothing crosses it)
      const bool e = !has(L, a)   ? loop_contains_point(L, P(a)) == 1
                     : !has(L, b) ? loop_contains_point(L, P(b)) == 1
                                  : loop_contains_near(L, a, P(b));
      l = r = e;
    }
    const int d = L.depth;
    if (l && (best_l < 0 || d > loops_[static_cast<size_t>(best_l)].depth)) best_l = static_cast<int>(i);
    if (r && (best_r < 0 || d > loops_[static_cast<size_t>(best_r)].depth)) best_r = static_cast<int>(i);
  }
  *left = best_l >= 0 && !loops_[static_cast<size_t>(best_l)].carved;
  *right = best_r >= 0 && !loops_[static_cast<size_t>(best_r)].carved;
}

void FacetRegions::edge_sides(int32_t f, int32_t a, int32_t b, bool* left, bool* right) {
  const PlcFacet& F = plc_->facets[static_cast<size_t>(f)];
  if (!regions_[static_cast<size_t>(f)] && F.polygons.size() == 1 && F.holes.empty() && F.polygons[0].size() == 3) {
    const std::vector<int32_t>& t = F.polygons[0];
    if (t[0] != t[1] && t[1] != t[2] && t[0] != t[2])
      for (int k = 0; k < 3; ++k) {
        const int32_t x = t[static_cast<size_t>(k)], y = t[static_cast<size_t>((k + 1) % 3)];
        if (!((x == a && y == b) || (x == b && y == a))) continue;
        // The loop's orientation as FacetRegion's (its sign at any corner of a triangle; 0,
        // an improper loop, counts as counterclockwise), and the side its interior is on.
        int o = orient2d_projected(plc_->point(t[0]), plc_->point(t[1]), plc_->point(t[2]), F.axis);
        if (o == 0) o = 1;
        *left = (x == a) == (o > 0);
        *right = !*left;
        return;
      }
  }
  (*this)(f).edge_sides(a, b, left, right);
}

}  // namespace incremesh
