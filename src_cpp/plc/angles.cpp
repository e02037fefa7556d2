// angles.cpp: the input angles of Theorem 5.2 (angles.hpp).
#include "plc/angles.hpp"

#include <algorithm>
#include <memory>

#include "plc/facet_region.hpp"
#include "predicates/angle_threshold.hpp"
#include "predicates/predicates.hpp"

namespace incremesh {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = 180.0 / kPi;

struct V3 {
  double x = 0, y = 0, z = 0;
};
V3 sub(const double* a, const double* b, int dim) {
  return {a[0] - b[0], a[1] - b[1], dim == 3 ? a[2] - b[2] : 0.0};
}
double dot(const V3& a, const V3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
V3 cross(const V3& a, const V3& b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
V3 scale(const V3& a, double s) { return {a.x * s, a.y * s, a.z * s}; }
V3 unit(const V3& a) {
  const double n = std::sqrt(dot(a, a));
  return n > 0 ? scale(a, 1 / n) : a;
}
// atan2(y, x) in degrees for y >= 0, exactly 90 when x == 0 (right angles of axis-aligned
// inputs come out as 90, not one ulp off).
double atan2_deg(double y, double x) { return x == 0 && y > 0 ? 90.0 : std::atan2(y, x) * kDeg; }
// The angle between two unit vectors, in degrees (atan2: accurate for small angles too).
double angle_deg(const V3& a, const V3& b) {
  const V3 c = cross(a, b);
  return atan2_deg(std::sqrt(dot(c, c)), dot(a, b));
}

// Keeps the smallest angle seen (the first one on ties: deterministic witnesses).
void keep_min(PlcAngle* best, double deg, int32_t at, int32_t a, int32_t b) {
  if (!std::isnan(deg) && (std::isnan(best->degrees) || deg < best->degrees)) *best = {deg, at, a, b};
}

// An orthonormal frame of a facet's plane, oriented like the facet's projection: the sign of
// the normal is chosen so that counterclockwise in (u, w) is counterclockwise in the
// projection along `axis` (orient2d_projected of (a, a + u, a + w) is +1), and so that the
// facet's left side of an edge direction d is n x d.
struct Frame {
  V3 n, u, w;
};
Frame facet_frame(const Plc& plc, const PlcFacet& F) {
  const double* o = plc.point(F.frame[0]);
  const V3 u = sub(plc.point(F.frame[1]), o, 3), v = sub(plc.point(F.frame[2]), o, 3);
  V3 n = unit(cross(u, v));
  const double nk = F.axis == 0 ? n.x : (F.axis == 1 ? -n.y : n.z);  // orient2d_projected's sign on axis k
  if (nk < 0) n = scale(n, -1);
  Frame fr;
  fr.n = n;
  fr.u = unit(u);
  fr.w = cross(fr.n, fr.u);
  return fr;
}

// The facet near one of its vertices x: the sectors between consecutive facet edges at x
// that belong to the facet's region, as pairs of unit rays (counterclockwise from r0 to r1,
// spanning `span` radians from angle a0 in the frame), or the whole disk (`full`).
struct Sector {
  V3 r0, r1;
  double a0 = 0, span = 0;
  double c0[2] = {0, 0}, c1[2] = {0, 0};  // r0 and r1 in the frame: (r . u, r . w)
  int32_t y0 = -1, y1 = -1;  // the far ends of the facet edges along r0 and r1
  size_t k0 = 0, k1 = 0;     // at_vertices(): those edges' positions among the vertex's edges
};
struct Wedges {
  bool full = false;
  std::vector<Sector> in;
};

class AngleClassifier {
 public:
  AngleClassifier(const Plc& plc, const PlcRelations& rel, FacetRegions* regions) : plc_(plc), rel_(rel) {
    if (!regions) own_regions_ = std::make_unique<FacetRegions>(plc);
    regions_ = regions ? regions : own_regions_.get();
    frames_.reserve(plc.facets.size());
    for (const PlcFacet& F : plc.facets) frames_.push_back(facet_frame(plc, F));
  }

  PlcAngles run() {
    PlcAngles out;
    if (plc_.dim == 3 && !plc_.facets.empty()) {
      at_vertices(&out.segment_segment, &out.segment_facet, &out.facet_facet);
      dihedral(&out.dihedral);
    } else {
      segment_segment(&out.segment_segment);
    }
    auto ok = [](const PlcAngle& a, double bound) { return std::isnan(a.degrees) || a.degrees > bound; };
    out.segment_segment_ok = segment_segment_exact();
    out.segment_facet_ok = ok(out.segment_facet, kTheorem52SegmentFacetDeg);
    out.facet_facet_ok = ok(out.facet_facet, kTheorem52FacetFacetDeg);
    out.dihedral_ok = plc_.dim != 3 || plc_.facets.empty() || dihedral_exact();
    out.meets_hypotheses = out.segment_segment_ok && out.segment_facet_ok && out.facet_facet_ok && out.dihedral_ok;
    return out;
  }

 private:
  const double* P(int32_t v) const { return plc_.point(v); }
  int dim() const { return plc_.dim; }
  const FacetRegion& region(int32_t f) { return (*regions_)(f); }
  int32_t other_end(int32_t e, int32_t x) const {
    const PlcEdge& E = rel_.edges[static_cast<size_t>(e)];
    return E.a == x ? E.b : E.a;
  }
  V3 direction(int32_t x, int32_t y) const { return unit(sub(P(y), P(x), dim())); }

  // The unit directions of the edges at x (dir[k] for es[k]) and the angles between every two
  // of them (pair[k * ne + j], symmetric: angle_deg(a, b) and angle_deg(b, a) are the same
  // double, as the cross product's components only change sign and the dot product adds the
  // same products in the same order), the smallest one kept in *ss.
  void edge_pairs(int32_t x, std::vector<V3>* dir, std::vector<double>* pair, PlcAngle* ss) const {
    const auto& es = rel_.vertex_edges[static_cast<size_t>(x)];
    const size_t ne = es.size();
    dir->clear();
    for (int32_t e : es) dir->push_back(direction(x, other_end(e, x)));
    pair->assign(ne * ne, 0.0);  // the diagonal: angle_deg(d, d) is 0
    for (size_t i = 0; i < ne; ++i)
      for (size_t j = i + 1; j < ne; ++j) {
        const double a = angle_deg((*dir)[i], (*dir)[j]);
        (*pair)[i * ne + j] = (*pair)[j * ne + i] = a;
        keep_min(ss, a, x, es[i], es[j]);
      }
  }

  void segment_segment(PlcAngle* best) {
    std::vector<V3> dir;
    std::vector<double> pair;
    for (int32_t x = 0; x < plc_.n_vertices(); ++x) edge_pairs(x, &dir, &pair, best);
  }

  // The sectors of facet f around its vertex x, into *out (its storage reused).
  void wedges(int32_t f, int32_t x, Wedges* out) {
    const PlcFacet& F = plc_.facets[static_cast<size_t>(f)];
    std::vector<int32_t>& nb = nb_;  // facet edges at x: their other ends
    nb.clear();
    for (const auto& poly : F.polygons) {
      const size_t m = poly.size();
      if (m < 2) continue;
      for (size_t i = 0; i < m; ++i) {
        if (poly[i] != x) continue;
        if (m == 2) {
          nb.push_back(poly[1 - i]);
        } else {
          nb.push_back(poly[(i + 1) % m]);
          nb.push_back(poly[(i + m - 1) % m]);
        }
      }
    }
    std::sort(nb.begin(), nb.end());
    nb.erase(std::unique(nb.begin(), nb.end()), nb.end());
    Wedges& W = *out;
    W.full = false;
    W.in.clear();
    if (nb.empty()) {  // an isolated vertex of the facet: the facet surrounds it
      W.full = true;
      return;
    }
    // Counterclockwise order around x in the facet's projection, decided exactly: upper
    // half-plane first, then by orientation (edges at x never share a direction).
    const int axis = F.axis, iu = axis == 0 ? 1 : 0, iv = axis == 2 ? 1 : 2;
    const double* px = P(x);
    auto lower = [&](int32_t y) {
      const double* p = P(y);
      return !(p[iv] > px[iv] || (p[iv] == px[iv] && p[iu] > px[iu]));
    };
    std::sort(nb.begin(), nb.end(), [&](int32_t y, int32_t z) {
      const bool ly = lower(y), lz = lower(z);
      if (ly != lz) return !ly;
      return orient2d_projected(px, P(y), P(z), axis) > 0;
    });
    const Frame& fr = frames_[static_cast<size_t>(f)];
    const size_t k = nb.size();
    for (size_t i = 0; i < k; ++i) {
      bool left, right;
      region(f).edge_sides(x, nb[i], &left, &right);  // the sector counterclockwise after x -> nb[i]
      if (!left) continue;
      Sector s;
      s.y0 = nb[i];
      s.y1 = nb[(i + 1) % k];
      s.r0 = direction(x, s.y0);
      s.r1 = direction(x, s.y1);
      s.c0[0] = dot(s.r0, fr.u), s.c0[1] = dot(s.r0, fr.w);
      s.c1[0] = dot(s.r1, fr.u), s.c1[1] = dot(s.r1, fr.w);
      s.a0 = std::atan2(s.c0[1], s.c0[0]);
      const double a1 = std::atan2(s.c1[1], s.c1[0]);
      s.span = k == 1 ? 2 * kPi : std::fmod(a1 - s.a0 + 4 * kPi, 2 * kPi);
      W.in.push_back(s);
    }
  }

  // The outcome of ray_angle()'s sector test, fmod(atan2(dw, du) - a0 + 4 pi, 2 pi) <= span
  // with (du, dw) != 0, when it is clear from two cross products: 1 (in), 0 (out), or -1 (not
  // clear: ray_angle() evaluates the test). With delta the counterclockwise angle from r0 to
  // (du, dw) and sigma the one from r0 to r1, X0 = r0 x d is |r0||d| sin(delta) and X1 = d x r1
  // is |d||r1| sin(sigma - delta). A sector of span < pi holds d iff X0 > 0 and X1 > 0, one of
  // span > pi iff X0 > 0 or X1 > 0 (its complement, from r1 to r0, is the convex one). The
  // answer is given only when |sin(delta)| and |sin(sigma - delta)| exceed 1e-6 and the span
  // is 1e-6 away from 0, pi and 2 pi: the signs of X0 and X1 are then right (their rounding
  // errors are below 1e-15 |r||d|), and delta and sigma are more than 1e-6 from every
  // boundary of the atan2/fmod test, whose rounding errors are about 1e-14 (a few ulps of
  // 4 pi), so that test has the same outcome. The measure is unchanged, bit for bit.
  static int in_sector_clear(const Sector& s, double du, double dw) {
    constexpr double m2 = 1e-12;  // (1e-6)^2
    if (!(s.span > 1e-6 && s.span < 2 * kPi - 1e-6 && std::fabs(s.span - kPi) > 1e-6)) return -1;
    const double x0 = s.c0[0] * dw - s.c0[1] * du, x1 = du * s.c1[1] - dw * s.c1[0];
    const double dd = du * du + dw * dw;
    const double n0 = (s.c0[0] * s.c0[0] + s.c0[1] * s.c0[1]) * dd, n1 = (s.c1[0] * s.c1[0] + s.c1[1] * s.c1[1]) * dd;
    if (!(x0 * x0 > m2 * n0 && x1 * x1 > m2 * n1)) return -1;
    return s.span < kPi ? (x0 > 0 && x1 > 0) : (x0 > 0 || x1 > 0);
  }

  // The smallest angle (degrees) between the unit ray d from x and a ray from x into the
  // facet (NaN if the facet has no sector at x).
  double ray_angle(const Wedges& W, const Frame& fr, const V3& d) const {
    return ray_angle(W, fr, d, [&](const Sector& s) { return std::min(angle_deg(d, s.r0), angle_deg(d, s.r1)); });
  }
  // The same, with the angle between d and a sector's two rays given by to_rays(sector)
  // (at_vertices() caches those; the values are the ones angle_deg(d, r) gives).
  template <class ToRays>
  double ray_angle(const Wedges& W, const Frame& fr, const V3& d, ToRays&& to_rays) const {
    const double dn = dot(d, fr.n), du = dot(d, fr.u), dw = dot(d, fr.w);
    if (W.full) return atan2_deg(std::fabs(dn), std::hypot(du, dw));
    double best = NAN;
    double th = 0;
    bool have_th = false;
    for (const Sector& s : W.in) {
      // d's projection (du, dw) in the sector: the test of angles below, the one whose outcome
      // defines the measure, unless in_sector_clear() already knows its outcome.
      int in = in_sector_clear(s, du, dw);
      if (in < 0) {
        if (!have_th) th = std::atan2(dw, du), have_th = true;
        in = (du != 0 || dw != 0) && std::fmod(th - s.a0 + 4 * kPi, 2 * kPi) <= s.span;  // planar > 0
      }
      if (in) return atan2_deg(std::fabs(dn), std::hypot(du, dw));
      const double a = to_rays(s);
      if (std::isnan(best) || a < best) best = a;
    }
    return best;
  }

  // The segment-segment angles (as segment_segment()), segment-facet and facet-facet angles,
  // vertex by vertex.
  void at_vertices(PlcAngle* ss, PlcAngle* sf, PlcAngle* ff) {
    std::vector<Wedges> W;
    // ray_angle of facet i (of fs) and the direction of edge k (of es), computed once per
    // vertex: the facet-facet rays below are facet edges at x, the same directions.
    std::vector<double> ray;
    std::vector<uint8_t> have;
    std::vector<V3> dir;
    std::vector<double> pair;
    std::vector<uint8_t> lists;
    for (int32_t x = 0; x < plc_.n_vertices(); ++x) {
      const auto& fs = rel_.vertex_facets[static_cast<size_t>(x)];
      const auto& es = rel_.vertex_edges[static_cast<size_t>(x)];
      edge_pairs(x, &dir, &pair, ss);
      if (fs.empty()) continue;
      if (W.size() < fs.size()) W.resize(fs.size());  // W[i] for i < fs.size(): reused storage
      for (size_t i = 0; i < fs.size(); ++i) wedges(fs[i], x, &W[i]);
      const size_t ne = es.size();
      ray.assign(fs.size() * ne, 0.0);
      have.assign(fs.size() * ne, 0);
      // The edge (index into es) of a ray from x towards vertex y.
      auto edge_towards = [&](int32_t y) {
        for (size_t k = 0; k < ne; ++k)
          if (other_end(es[k], x) == y) return k;
        return ne;
      };
      for (size_t i = 0; i < fs.size(); ++i)
        for (Sector& s : W[i].in) s.k0 = edge_towards(s.y0), s.k1 = edge_towards(s.y1);
      // lists[i * ne + k]: facet fs[i] lists edge es[k] (fs is sorted; an edge's facets are
      // facets through x). The pair tests below read this table instead of searching the
      // edges' facet lists.
      lists.assign(fs.size() * ne, 0);
      for (size_t k = 0; k < ne; ++k)
        for (const int32_t f : rel_.edges[static_cast<size_t>(es[k])].facets) {
          const auto it = std::lower_bound(fs.begin(), fs.end(), f);
          if (it != fs.end() && *it == f) lists[static_cast<size_t>(it - fs.begin()) * ne + k] = 1;
        }
      // The angle between the directions of edges k and j (angle_deg(dir[k], dir[j])).
      auto edge_angle = [&](size_t k, size_t j) { return pair[k * ne + j]; };
      auto ray_at = [&](size_t i, size_t k) {
        if (!have[i * ne + k]) {
          ray[i * ne + k] = ray_angle(W[i], frames_[static_cast<size_t>(fs[i])], dir[k], [&](const Sector& s) {
            const size_t k0 = s.k0, k1 = s.k1;
            return std::min(k0 < ne ? edge_angle(k, k0) : angle_deg(dir[k], s.r0),
                            k1 < ne ? edge_angle(k, k1) : angle_deg(dir[k], s.r1));
          });
          have[i * ne + k] = 1;
        }
        return ray[i * ne + k];
      };
      for (size_t i = 0; i < fs.size(); ++i) {
        for (size_t k = 0; k < ne; ++k) {
          if (lists[i * ne + k]) continue;
          keep_min(sf, ray_at(i, k), x, es[k], fs[i]);
        }
      }

      for (size_t i = 0; i < fs.size(); ++i)
        for (size_t j = i + 1; j < fs.size(); ++j) {
          bool share_edge = false;
          for (size_t k = 0; k < ne && !share_edge; ++k) share_edge = lists[i * ne + k] && lists[j * ne + k];
          if (share_edge) continue;
          double best = NAN;
          auto take = [&](double a) {
            if (!std::isnan(a) && (std::isnan(best) || a < best)) best = a;
          };
          for (int side = 0; side < 2; ++side) {
            const size_t p = side ? j : i, q = side ? i : j;
            for (const Sector& s : W[p].in) {
              const size_t k0 = s.k0, k1 = s.k1;
              const Frame& fq = frames_[static_cast<size_t>(fs[q])];
              const double a0 = k0 < ne ? ray_at(q, k0) : ray_angle(W[q], fq, s.r0);
              const double a1 = k1 < ne ? ray_at(q, k1) : ray_angle(W[q], fq, s.r1);
              take(std::min(a0, a1));
            }
          }
          keep_min(ff, best, x, fs[i], fs[j]);
        }
    }
  }

  // theta > 60 degrees for every two edges at a vertex, decided exactly.
  bool segment_segment_exact() const {
    const AngleThreshold t(kTheorem52SegmentSegmentDeg);
    for (int32_t x = 0; x < plc_.n_vertices(); ++x) {
      const auto& es = rel_.vertex_edges[static_cast<size_t>(x)];
      for (size_t i = 0; i < es.size(); ++i)
        for (size_t j = i + 1; j < es.size(); ++j)
          if (t.compare_at(dim(), P(x), P(other_end(es[i], x)), P(other_end(es[j], x))) != 1) return false;
    }
    return true;
  }

  // Dihedral angles >= 90 degrees, decided exactly: the half-planes of the two facets' material
  // (FacetRegion::edge_sides, in the projection along the facet's axis) compared by
  // AngleThreshold::compare_dihedral, whose side s is the direction s (n x d) with n the frame
  // normal (p - o) x (q - o): the projection's left side is sigma (n x d), sigma the sign of the
  // frame's orientation in that projection.
  bool dihedral_exact() {
    const AngleThreshold t(kTheorem52DihedralDeg);
    for (const PlcEdge& E : rel_.edges) {
      if (E.facets.size() < 2) continue;
      for (size_t i = 0; i < E.facets.size(); ++i)
        for (size_t j = i + 1; j < E.facets.size(); ++j) {
          const int32_t f[2] = {E.facets[i], E.facets[j]};
          int dirs[2][2], nd[2] = {0, 0};
          for (int k = 0; k < 2; ++k) {
            const PlcFacet& F = plc_.facets[static_cast<size_t>(f[k])];
            const int sigma = orient2d_projected(P(F.frame[0]), P(F.frame[1]), P(F.frame[2]), F.axis);
            bool left, right;
            region(f[k]).edge_sides(E.a, E.b, &left, &right);
            if (left) dirs[k][nd[k]++] = sigma;
            if (right) dirs[k][nd[k]++] = -sigma;
          }
          const PlcFacet& A = plc_.facets[static_cast<size_t>(f[0])];
          const PlcFacet& B = plc_.facets[static_cast<size_t>(f[1])];
          for (int a = 0; a < nd[0]; ++a)
            for (int b = 0; b < nd[1]; ++b)
              if (t.compare_dihedral(P(A.frame[0]), P(A.frame[1]), P(A.frame[2]), dirs[0][a], P(B.frame[0]),
                                     P(B.frame[1]), P(B.frame[2]), dirs[1][b], P(E.a), P(E.b)) < 0)
                return false;
        }
    }
    return true;
  }

  void dihedral(PlcAngle* best) {
    std::vector<V3> inward[2];
    for (size_t e = 0; e < rel_.edges.size(); ++e) {
      const PlcEdge& E = rel_.edges[e];
      if (E.facets.size() < 2) continue;
      const V3 d = direction(E.a, E.b);
      auto directions = [&](int32_t f, std::vector<V3>* out) {
        out->clear();
        bool left, right;
        region(f).edge_sides(E.a, E.b, &left, &right);
        const V3 l = unit(cross(frames_[static_cast<size_t>(f)].n, d));  // the left side, as the region sees it
        if (left) out->push_back(l);
        if (right) out->push_back(scale(l, -1));
      };
      for (size_t i = 0; i < E.facets.size(); ++i) {
        directions(E.facets[i], &inward[0]);
        for (size_t j = i + 1; j < E.facets.size(); ++j) {
          directions(E.facets[j], &inward[1]);
          for (const V3& p : inward[0])
            for (const V3& q : inward[1]) keep_min(best, angle_deg(p, q), static_cast<int32_t>(e), E.facets[i], E.facets[j]);
        }
      }
    }
  }

  const Plc& plc_;
  const PlcRelations& rel_;
  std::unique_ptr<FacetRegions> own_regions_;  // when the caller keeps none
  FacetRegions* regions_;
  std::vector<Frame> frames_;
  std::vector<int32_t> nb_;  // wedges()' scratch
};

}  // namespace

PlcAngles classify_angles(const Plc& plc, const PlcRelations& rel, FacetRegions* regions) {
  AngleClassifier c(plc, rel, regions);
  return c.run();
}

}  // namespace incremesh
