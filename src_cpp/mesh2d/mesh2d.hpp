// incremesh: the 2D mesher, the incremental Ruppert algorithm of Section 3 of
// Miller-Pav-Walkington 2002 (Figures 2, 3, 4), as the dimension-2 instance of the refinement
// engine shared with the 3D mesher (src_cpp/refine/engine.hpp).
//
// Owns: the options, input and output of `mesh2d` and its front door. The algorithm (in the
// engine): every input vertex is Force'd in with add-point2d (Figure 2) in one fixed order;
// segments are split lazily (only when a cavity deletes or encroaches them, step 6 for new
// segment edges, step 7 for absent segments) at exact SegmentPoints (the mean of the end
// parameters, or Ruppert's concentric shells at acute input vertices); the domain is marked by
// flooding from the hull and the hole seeds, regions from their seeds, never across segments
// (Section 6); rm-tri (Figure 4) takes skinny or oversized triangles worst first and inserts
// their circumcentres Provisionally, Force'ing the split point of a segment they would
// encroach instead. Small input angles: a triangle whose shortest edge joins two segments
// meeting at an input angle below `small_angle_deg` is never refined for its shape (it is
// reported as excused), but is always refined for its size. Every run is bounded by
// max_steiner and time_limit and says whether it completed.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace incremesh {

struct Region2D {
  double x = 0, y = 0;     // seed point
  double attribute = 0;    // copied to every triangle of the region
  double max_area = -1;    // <= 0: none
};

struct Mesh2DOptions {
  double max_radius_edge = 1.4142135623730951;  // -q<angle>: 1 / (2 sin angle); <= 0: no quality
  double max_area = -1;                         // -a<area>; <= 0: none
  int64_t max_steiner = 10000000;               // budget on Steiner points (segment + interior)
  double time_limit = -1;                       // seconds; <= 0: none
  double small_angle_deg = 60.0;                // input angles below this are protected
  bool convex_hull = false;                     // -c: convex hull edges become segments
  bool offcenters = false;                      // Ungor off-centres instead of circumcentres
  bool self_check = false;                      // run Triangulation2D::is_valid(1) at the end
  // Benchmark only, no user option: every segment point rounded to its doubles and taken as
  // exact (PointStore::set_rounded_points); the mesh is then not exactly conforming.
  bool rounded_points = false;
};

struct Mesh2DInput {
  std::vector<double> xy;          // 2 per vertex
  std::vector<int32_t> segments;   // 2 per segment (vertex indices)
  std::vector<double> holes;       // 2 per hole seed
  std::vector<Region2D> regions;
};

enum class Mesh2DStatus {
  Ok,
  NonFinite,             // bad_a = vertex, bad_b = coordinate
  OutOfRange,            // bad_a = vertex, bad_b = coordinate
  TooFewPoints,
  AllCollinear,
  DuplicateVertex,       // bad_a < bad_b
  BadSegmentIndex,       // bad_a = segment
  DegenerateSegment,     // bad_a = segment (both ends the same vertex)
  DuplicateSegment,      // bad_a, bad_b segments
  SegmentThroughVertex,  // bad_a = segment, bad_b = vertex
  SegmentsCross,         // bad_a, bad_b segments
  BadSeed,               // bad_a = hole/region index (non-finite)
};

enum class Excuse : int8_t { None = 0, SmallAngle = 1, Precision = 2, Budget = 3 };

struct Mesh2DStats {
  int64_t input_vertices = 0, segment_vertices = 0, interior_vertices = 0;
  int64_t provisional_attempts = 0, provisional_aborts = 0;
  int64_t queue_pushes = 0, queue_stale = 0, remarks = 0;
  int64_t unsplittable_segments = 0;
  int64_t small_angle_pairs = 0;  // segment pairs meeting below small_angle_deg (refine/features.hpp)
  int64_t acute_vertices = 0;     // input vertices where they meet
  uint64_t predicate_calls = 0, predicate_exact = 0;
  // Segment points whose doubles are not their exact position (implicit ones; with
  // rounded_points, the ones rounded).
  int64_t inexact_steiner = 0;
  double seconds = 0;
  std::string self_check;  // "" not run, "ok", or is_valid's message
};

struct Mesh2DOutput {
  Mesh2DStatus status = Mesh2DStatus::Ok;
  int bad_a = -1, bad_b = -1;
  std::vector<double> xy;               // 2 per output vertex (roundings)
  std::vector<int32_t> triangles;       // 3 per triangle, ccw
  std::vector<int8_t> kind;             // 0 input, 1 segment, 2 interior
  std::vector<int32_t> vseg;            // input segment of a segment vertex, else -1
  std::vector<int32_t> vseg_ab;         // exact definition: V[a] + s (V[b] - V[a]) (2 per vertex)
  std::vector<double> vseg_s;           //   (a, b are input vertex indices, s a double)
  std::vector<double> vseg_t;           // t from the input segment's first vertex (rounded if
                                        //   not representable; the exact form is vseg_ab/s)
  std::vector<int32_t> segments;        // input segments, then hull segments added by -c
  std::vector<int32_t> subsegments;     // 2 per subsegment (output vertex indices)
  std::vector<int32_t> subsegment_ids;  // input segment of each
  std::vector<int32_t> tri_region;      // 0 default, k+1 region k
  std::vector<double> tri_attribute;
  std::vector<int32_t> unrefined;       // triangle indices left above a bound
  std::vector<int8_t> unrefined_reason; // Excuse
  bool complete = false;
  std::string stop_reason;
  Mesh2DStats stats;
};

// Mesh the PSLG. Returns the status (also in out->status); on a bad input nothing else is set.
Mesh2DStatus mesh2d(const Mesh2DInput& in, const Mesh2DOptions& opt, Mesh2DOutput* out);

}  // namespace incremesh
