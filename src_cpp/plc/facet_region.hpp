// facet_region.hpp: the region of a TetGen facet and exact point-in-facet queries.
//
// A facet is a list of polygons in one plane: loops (>= 3 vertices), edges inside it (2
// vertices) and isolated vertices (1), plus hole points. Its region, as TetGen and
// harness/validate.py read it: a point is in the facet when the innermost loop enclosing it
// exists and is not carved, a loop being carved when it is the innermost loop enclosing some
// hole point. So a loop inside the outer loop subdivides the facet (both parts belong to it)
// unless a hole point marks it; non-convex loops and loops with holes are ordinary.
//
// Every decision is exact and made in the facet's projection (PlcFacet::axis, one-to-one on
// the facet's plane): orient2d_projected and comparisons of coordinates, and for a line
// crossing the plane orient3d against that line (see locate_crossing). The queries assume the
// arrangement of the PLC is proper near the point asked about — no vertex in the relative
// interior of an edge, no two edges crossing or overlapping — which intersections.cpp checks
// first (stages A and B) before it asks a region anything; loop nesting is derived from it.
//
// The mesher can use the same queries to mark a face mesh's triangles in or out (Section 6).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "plc/plc.hpp"

namespace incremesh {

class FacetRegion {
 public:
  enum class Where : int8_t { Outside = 0, Boundary = 1, Inside = 2 };

  // `plc` must have passed analyze_plc's stages 1-3 (the facet's frame and axis set); the
  // region keeps a reference to it.
  FacetRegion(const Plc& plc, int32_t facet);

  int32_t facet() const { return facet_; }
  int axis() const { return axis_; }
  bool lists_vertex(int32_t v) const;  // v is a vertex of one of the facet's polygons
  int n_loops() const { return static_cast<int>(loops_.size()); }

  // Where the point x (exactly in the facet's plane; any double point) lies.
  Where locate_point(const double* x) const;
  // Where the line through a and b meets the plane; a and b must lie strictly on opposite
  // sides of it (orient3d against the frame of opposite signs). Boundary is reported when the
  // crossing point is a frame vertex or exactly on a loop side met by the ray test.
  Where locate_crossing(const double* a, const double* b) const;
  // Whether the points a + eps (b - a), for every small eps > 0, are in the facet: vertex a,
  // b exactly in the plane, the direction from a to b not along an edge of the facet at a.
  bool inside_near(int32_t a, const double* b) const;
  // For an edge (a, b) listed by the facet: whether the facet's region lies on its left and
  // on its right, as seen in the facet's projection (left: orient2d_projected(a, b, x, axis)
  // > 0 for points x beside the edge).
  void edge_sides(int32_t a, int32_t b, bool* left, bool* right) const;

 private:
  struct Loop {
    std::vector<int32_t> v;       // the loop's vertices in order
    std::vector<int32_t> sorted;  // the same, sorted (membership)
    int orient = 0;               // +1 counterclockwise in the projection, -1 clockwise
    int depth = 0;                // number of other loops enclosing it
    bool carved = false;
    double lo[2], hi[2];          // bounding box in the projection
  };
  const double* P(int32_t v) const { return plc_->point(v); }
  double pu(const double* x) const { return x[iu_]; }
  double pv(const double* x) const { return x[iv_]; }
  int orient(const double* a, const double* b, const double* c) const;  // orient2d_projected on axis_
  static bool has(const Loop& L, int32_t v);
  // +1: x strictly inside L, 0: outside, -1: on its boundary (crossing number, exact).
  int loop_contains_point(const Loop& L, const double* x) const;
  // The points a + eps (b - a) inside L (a a vertex of L): parity over a's occurrences.
  bool loop_contains_near(const Loop& L, int32_t a, const double* b) const;
  bool loop_inside_loop(int i, int j) const;  // loop i enclosed by loop j (i != j)
  // Inside iff the deepest loop for which encloses(i) holds exists and is not carved
  // (encloses is called once for every loop, in order).
  template <class F>
  bool innermost_in(F&& encloses) const;

  const Plc* plc_;
  int32_t facet_;
  int axis_, iu_, iv_;
  std::vector<int32_t> verts_;                   // every vertex of the facet, sorted
  std::vector<Loop> loops_;
  std::vector<std::pair<int32_t, int32_t>> chords_;  // 2-vertex polygons
  std::vector<int32_t> points_;                  // 1-vertex polygons
};

// The regions of a PLC's facets, each built on its first use and then kept. The intersection
// check (intersections.cpp), the angle classification (angles.cpp) and the 3D mesher's front
// door (mesh3d/mesh3d.cpp) ask about the same facets of one PLC; sharing one FacetRegions
// builds each region once. `plc` must have passed analyze_plc's stages 1-3 before the first
// region is asked for, and must outlive this object.
class FacetRegions {
 public:
  explicit FacetRegions(const Plc& plc) : plc_(&plc), regions_(plc.facets.size()) {}
  const FacetRegion& operator()(int32_t f) {
    auto& r = regions_[static_cast<size_t>(f)];
    if (!r) r = std::make_unique<FacetRegion>(*plc_, f);
    return *r;
  }
  const Plc& plc() const { return *plc_; }
  // FacetRegion::edge_sides of facet f; a facet that is one triangle (no holes) with ab a side
  // is answered from the triangle's orientation, without building its region: the same answer
  // (its region is one loop, at depth 0, not carved), from the same predicate.
  void edge_sides(int32_t f, int32_t a, int32_t b, bool* left, bool* right);

 private:
  const Plc* plc_;
  std::vector<std::unique_ptr<FacetRegion>> regions_;
};

}  // namespace incremesh
