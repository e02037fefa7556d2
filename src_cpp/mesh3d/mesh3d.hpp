// mesh3d.hpp: the 3D mesher's front door, the fully incremental Delaunay refinement of
// Section 4 of Miller-Pav-Walkington 2002 (Figures 6 and 7, Definition 4.1, Section 6).
//
// Owns: the options, input and output of `mesh3d`. The algorithm itself lives in
// src_cpp/refine/ (one engine shared with the 2D mesher): a 1D mesh per input edge, a 2D mesh
// per input facet (in the facet's plane, with in/out marks), one 3D Delaunay mesh, and the
// work queue of Definition 4.1 that keeps them consistent.
//
// What the output promises (when `complete`):
//   - every tetrahedron is positively oriented (orient3d(v0, v1, v2, v3) = +1 on the exact
//     positions) and the tetrahedra tile the domain exactly (the exterior and volume holes
//     removed, Section 6);
//   - conformity: every input facet is exactly a union of output triangles and every input
//     edge a union of output edges (`subsegments`), with every Steiner point exactly on its
//     feature (segment points: A + s (B - A); facet points: O + u (P - O) + v (Q - O) with O, P,
//     Q three input vertices of the facet; see the provenance arrays);
//   - the tetrahedralization is Delaunay with open balls (no vertex strictly inside any
//     tetrahedron's circumsphere), decided exactly;
//   - every tetrahedron is within `max_radius_edge` and its region's volume bound, except the
//     ones listed in `unrefined` with a reason (small input angle, precision, budget).
// When the run stops on a budget, the mesh so far is returned with complete = false and the
// reason in stop_reason; it is still a valid Delaunay tetrahedralization of the domain's
// vertices so far, but may not conform yet.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/shared_array.hpp"
#include "plc/angles.hpp"
#include "plc/plc.hpp"

namespace incremesh {

struct Region3D {
  double x = 0, y = 0, z = 0;  // seed point
  double attribute = 0;        // copied to every tetrahedron of the region
  double max_volume = -1;      // <= 0: none
};

struct Mesh3DOptions {
  double max_radius_edge = 2.0;         // -q<ratio>: tetrahedra; <= 0: no tet quality bound
  double max_facet_radius_edge = 1.5;   // rho_2 of the facet meshes; <= 0: conformity only
  double max_volume = -1;               // -a<volume>; <= 0: none (regions may have their own)
  int64_t max_steiner = 10000000;       // -S<n>: budget on Steiner points of every kind
  double time_limit = -1;               // seconds; <= 0: none
  double small_angle_deg = 60.0;        // input angles below this are protected
  bool self_check = false;              // run the engine's exact self-checks at the end
  int verbose = 0;                      // -V: 1 = a progress line on stderr every few seconds
  // Threads (>= 1). With 2 or more, the input's intersection check and then the engine's
  // small-angle classification (Features::classify) run on a second thread while the first
  // classifies the angles (if asked), sets the engine up and inserts the input points; the
  // output is the same, bit for bit, whatever the number (the refinement itself runs on one
  // thread).
  int threads = 1;
  // Classify the input's angles (Theorem 5.2: Mesh3DOutput::angles). They are a report on the
  // input, not used by the meshing; false leaves Mesh3DOutput::angles at its defaults (the
  // Python wrapper classifies on first reading instead, with analyze_plc).
  bool classify_angles = true;
  // Benchmark only, no user option: every Steiner point rounded to its doubles and taken as
  // exact (PointStore::set_rounded_points) by the 3D mesh and the engine's decisions, to
  // measure what exact Steiner points cost; the facets' own 2D meshes keep exact points (they
  // need exactly coplanar points: EngineOptions::rounded_points). The mesh is then not
  // exactly conforming and the output promises above do not hold.
  bool rounded_points = false;
};

struct Mesh3DInput {
  Plc plc;                        // dim 3: vertices, segments, facets (polygons, holes, marker)
  std::vector<double> holes;      // 3 per volume hole seed
  std::vector<Region3D> regions;
};

// Why an element was left over a bound (shared with the 2D mesher).
enum class Unrefined : int8_t { None = 0, SmallAngle = 1, Precision = 2, Budget = 3 };

struct Mesh3DStats {
  int64_t input_vertices = 0, segment_vertices = 0, face_vertices = 0, volume_vertices = 0;
  // Provisional insertions tried and rejected, by the dimension of the polytope (2: facet
  // circumcentres into face meshes, 3: tetrahedron circumcentres into the volume mesh).
  int64_t provisional_attempts[4] = {0, 0, 0, 0};
  int64_t provisional_rejections[4] = {0, 0, 0, 0};
  int64_t queue_pushes = 0, queue_stale = 0;
  int64_t unsplittable_segments = 0;
  int64_t small_angle_pairs = 0;  // feature pairs meeting below small_angle_deg (refine/features.hpp)
  int64_t acute_vertices = 0;     // input vertices where such edges (or an edge and a facet) meet
  int64_t final_relabels = 0;  // tetrahedra whose in/out label the final marking corrected
  int64_t terminator_rechecks = 0;  // cells left by the terminator rule, examined again at the end
  int64_t misplaced_centres = 0;    // circumcentres whose doubles fell outside their sphere or on a vertex: recomputed exactly
  // Predicate calls of the meshing (Engine::run: the input checks and the features' set-up are
  // not counted) and those that reached the exact stage.
  uint64_t predicate_calls = 0, predicate_exact = 0;
  // Segment and facet points whose doubles are not their exact position (implicit ones; with
  // rounded_points, the ones rounded).
  int64_t inexact_steiner = 0;
  double seconds_conforming = 0;  // input vertices and the conforming mesh
  double seconds_refining = 0;    // quality and size refinement
  double seconds = 0;             // everything, output included
  std::string self_check;         // "" not run, "ok", or what failed
};

struct Mesh3DOutput {
  PlcResult error;                      // status Ok, or the input's problem (nothing else set)
  std::vector<double> xyz;              // 3 per output vertex (rounded positions)
  // 4 per tetrahedron, positively oriented; stored where the 3D kernel kept its tetrahedra
  // (Triangulation3D::write_rows_in_place), so that the largest result costs no second array
  SharedArray<int64_t> tets;
  std::vector<int64_t> tet_region;      // 0 default, k+1 for regions[k]
  std::vector<double> tet_attribute;
  // Vertex provenance. Input vertices keep their input index; Steiner points follow.
  std::vector<int8_t> vkind;            // 0 input, 1 segment point, 2 facet point, 3 volume point
  std::vector<int64_t> vedge;           // input edge (index into `edges`) of a segment point, else -1
  std::vector<int64_t> vedge_ab;        // 2 per vertex: input vertex ids a, b ...
  std::vector<double> vedge_s;          //   ... and s: the position is exactly a + s (b - a)
  std::vector<int64_t> vface;           // input facet of a facet point, else -1
  std::vector<int64_t> vface_frame;     // 3 per vertex: input vertex ids o, p, q ...
  std::vector<double> vface_uv;         //   ... and 2 per vertex u, v: exactly o + u (p - o) + v (q - o)
  // Boundary: the 3D mesh's triangles lying on input facets, each facet's own face mesh (kept
  // independently: the paper's Lemma 4.7 says the two agree), the input edges and their pieces.
  std::vector<int32_t> triangles;       // 3 per triangle
  std::vector<int32_t> triangle_facet;  // input facet of each
  std::vector<int32_t> triangle_marker; // that facet's marker
  std::vector<int32_t> facet_triangles;       // 3 per "in" triangle of a facet's own 2D mesh
  std::vector<int32_t> facet_triangle_facet;  // its facet
  std::vector<int32_t> exterior_facets;       // facets outside the domain (no triangle above)
  std::vector<int32_t> edges;           // 2 per input edge (segments and facet polygon edges)
  std::vector<int32_t> edge_segment;    // input segment index of each edge, or -1
  std::vector<int32_t> subsegments;     // 2 per piece of an input edge (output vertex ids)
  std::vector<int32_t> subsegment_edge; // its input edge
  std::vector<int64_t> unrefined;       // tetrahedra left over a bound ...
  std::vector<int8_t> unrefined_reason; //   ... and why (Unrefined)
  bool complete = false;
  std::string stop_reason;              // "complete", "max_steiner" or "time_limit"
  Mesh3DStats stats;
  PlcAngles angles;                     // the input's Theorem 5.2 classification
};

// Validates the input exactly (analyze_plc), then meshes it. Returns the input's status (also
// in out->error); on a bad input nothing else is set. Never throws on user input.
PlcStatus mesh3d(const Mesh3DInput& in, const Mesh3DOptions& opt, Mesh3DOutput* out);
// The same, taking the input over (its PLC is moved from, not copied).
PlcStatus mesh3d(Mesh3DInput&& in, const Mesh3DOptions& opt, Mesh3DOutput* out);

}  // namespace incremesh
