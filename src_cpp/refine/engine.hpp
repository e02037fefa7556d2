// engine.hpp: the fully incremental Delaunay refinement of Miller-Pav-Walkington 2002, one
// engine for 2D (Section 3) and 3D (Section 4).
//
// Owns: the per-polytope meshes (Section 4.2) — the 1D meshes of the input edges
// (edge_meshes.hpp), the 2D mesh of every input face (face_mesh.hpp; in 2D the one face is
// the domain), the 3D mesh (volume_mesh.hpp) — and the scheduler that keeps them consistent:
//   - points: every input vertex first, in one fixed order (BRIO, for locality), then each
//     Steiner point when it is made; a point is inserted into the mesh of its containing
//     dimension and at once Force'd into every polytope containing it, in increasing dimension
//     (Section 6), so all meshes see the common points in the same order (Definition 4.1's
//     <_p) and cocircular points get the same triangulation in a face's 2D mesh and in the 3D
//     mesh (the problem of Figure 5 cannot occur);
//   - simplices: the work queue of Definition 4.1 (work_queue.hpp), lower dimension first:
//     subsegments are split (their midpoint, or a concentric shell), facets annihilated by
//     rm-tri (Figure 4: the circumcentre, a FacePoint exactly on the face, is inserted
//     Provisionally into the face's mesh; if it would delete or encroach a subsegment the
//     subsegment is queued and the facet postponed; else it is Force'd into the 3D mesh),
//     tetrahedra by rm-tet (Figure 7: the circumcentre is inserted Provisionally into the 3D
//     mesh; if it would delete or encroach a facet or subsegment, those are queued instead);
//   - Force and Provisional are one routine for every mesh (add_point below): the mesh's
//     dry run reports the lower simplices the insertion meets (hits.hpp); Force queues them
//     and commits, Provisional abandons the insertion and hands them back;
//   - the in/out marking of Section 6: face meshes are marked once the subsegments are drained,
//     the volume once the facets are too; requests for cells outside the domain are dropped;
//   - budgets: max_steiner and time_limit stop the run with an honest result.
// Small input angles are protected by the policy of features.hpp.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/point_store.hpp"
#include "refine/edge_meshes.hpp"
#include "refine/face_mesh.hpp"
#include "refine/features.hpp"
#include "refine/hits.hpp"
#include "refine/vertex_table.hpp"
#include "refine/volume_mesh.hpp"
#include "refine/work_queue.hpp"

namespace incremesh {

struct EngineRegion {
  double x[3] = {0, 0, 0};
  double attribute = 0;
  double max_size = -1;  // area (2D) / volume (3D); <= 0: none
};

struct EngineOptions {
  int dim = 2;
  double top_radius_edge = 1.4142135623730951;  // 2D: triangles; 3D: tetrahedra; <= 0: none
  double face_radius_edge = -1;                 // 3D: facets (rho_2); <= 0: conformity only
  double max_size = -1;                         // area (2D) / volume (3D); <= 0: none
  int64_t max_steiner = 10000000;
  double time_limit = -1;
  double small_angle_deg = 60.0;
  bool convex_hull = false;  // 2D: the convex hull's edges become segments (Triangle's -c)
  bool offcenters = false;   // 2D: Ungor's off-centres instead of circumcentres
  bool self_check = false;
  int verbose = 0;
  // Benchmark only: Steiner points rounded to doubles (PointStore::set_rounded_points) in
  // every predicate of the top mesh (2D: the planar mesh; 3D: the 3D mesh, its encroachment
  // tests and the quality decisions). A 3D facet's own 2D mesh keeps them exact (face_ps_
  // below): its in-circle test (PlaneGeometry::in_face, a 3D ball) and its orientation (a
  // projection) agree only on exactly coplanar points, and rounded points off a slanted facet's
  // plane corrupt it. The mesh is then not exactly conforming.
  bool rounded_points = false;
};

struct EngineInput {
  int dim = 2;
  std::vector<double> xyz;              // dim per input vertex
  std::vector<InputEdge> edges;         // input edges (2D: the segments, in input order)
  std::vector<InputFacet> facets;       // 3D: with frames
  std::vector<double> holes;            // dim per hole seed
  std::vector<EngineRegion> regions;
};

struct EngineStats {
  int64_t vertices[4] = {0, 0, 0, 0};  // input, segment, face, volume (2D: interior)
  int64_t provisional_attempts[4] = {0, 0, 0, 0};
  int64_t provisional_rejections[4] = {0, 0, 0, 0};
  int64_t excused_cells = 0, excused_encroachments = 0;
  int64_t queue_stale = 0, remarks = 0, duplicates = 0;
  int64_t misplaced_centres = 0;  // circumcentres in doubles outside their sphere or on a vertex (rm-tet)
  int64_t missing_pieces = 0;  // subsegments and facets not in the top mesh at the end
  int64_t final_relabels = 0;  // tetrahedra whose in/out label the final marking corrected
  int64_t terminator_rechecks = 0;  // cells left by the terminator, examined again at the end
  double seconds_conforming = 0, seconds_refining = 0;
};

class Engine {
 public:
  Engine(EngineInput in, EngineOptions opt);
  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;
  // The set-up that needs only the input: the features and their protection (Section 5's
  // small angles, refine/features.hpp). run() does it first unless prepare() was called; the
  // 3D front door calls it while a second thread still checks the input (mesh3d/mesh3d.cpp).
  // prepare(false) leaves the small-angle classification out, for classify_features() (on
  // another thread, while run() inserts the input points) or else run() itself.
  void prepare(bool classify = true);
  // Features::classify on the input vertices' coordinates xyz (3 per vertex, the values given
  // to the engine), on the calling thread. Once prepare(false) has returned, it may run on
  // another thread until the input gate below returns. sides: Features::classify's.
  void classify_features(const double* xyz, std::vector<std::vector<uint8_t>>* sides = nullptr);
  // Called by run() once the input points are in, before anything reads the small-angle
  // classification: it waits for whatever runs beside the engine before that (classify_features)
  // and returns false when the input is refused; run() then stops.
  void set_input_gate(std::function<bool()> gate) { input_gate_ = std::move(gate); }
  // A check of the input still under way beside the engine after the input gate (the
  // intersection check, mesh3d.cpp): *refused becomes true if it fails, and the refinement then
  // stops ("input refused") at its next budget check.
  void set_input_check(const std::atomic<bool>* refused) { input_refused_ = refused; }
  // A second thread for shares of the engine's work (the input points' insertion into the face
  // meshes and their checks, the shares of both() and in_parallel()): beside(task) has task run
  // there and returns a function that waits until it has run (or, having run it at once on
  // the calling thread, an empty one). Unset, run() does everything on its own thread; the
  // meshes, the hits and the counts are the same.
  using Beside = std::function<std::function<void()>(std::function<void()>)>;
  void set_beside(Beside beside) { beside_ = std::move(beside); }
  // Runs here() on this thread and there() on the second (set_beside) at the same time, or
  // both here in turn without one; returns when both have run. there()'s predicate calls are
  // counted aside and added (as both's), and an exception of either is rethrown. The two must
  // not write what the other reads (the output's writer: mesh3d.cpp).
  void in_parallel(const std::function<void()>& here, const std::function<void()>& there) const;
  void run();

  // --- results ------------------------------------------------------------------------------
  int dim() const { return dim_; }
  int num_inputs() const { return nin_; }
  const PointStore& store() const { return ps_; }
  const VertexTable& vertices() const { return vt_; }
  const Features& features() const { return feat_; }
  const EdgeMeshes& edge_meshes() const { return em_; }
  const FaceMesh& face(int f) const { return *faces_[static_cast<size_t>(f)]; }
  int num_faces() const { return static_cast<int>(faces_.size()); }
  const VolumeMesh& volume() const { return *vol_; }
  VolumeMesh& volume() { return *vol_; }
  bool complete() const { return !stopped_; }
  const std::string& stop_reason() const { return stop_reason_; }
  const EngineStats& stats() const { return st_; }
  int64_t queue_pushes() const { return queue_.pushes(); }
  const std::string& self_check() const { return self_check_; }
  const std::vector<EngineRegion>& regions() const { return regions_; }
  // The cell's bound: is triangle t of the top face / tetrahedron t over it, and why left?
  // Returns 0 when within the bounds, else the reason (Unrefined codes: 1 small angle, 2
  // precision, 3 budget).
  int unrefined_reason_top(int t) const;
  // 3D: the facets' triangles and the subsegments in the mesh as it is (VolumeMesh::PieceIndex),
  // kept from the final count of missing pieces while no point has been inserted since.
  const VolumeMesh::PieceIndex& piece_index() const;
  // For a caller that has read the rest of the results and now writes the vertices and the
  // tetrahedra out (mesh3d.cpp), so that the output's peak memory is lower:
  // release_for_output frees everything but the store, the vertex table and the 3D mesh's
  // tetrahedra and labels; then release_vertices frees the store and the vertex table too.
  // Afterwards only store() and vertices() (until release_vertices), volume().tri()'s
  // write_rows_in_place and take_rows, volume().label(), complete(), stop_reason(), stats(),
  // queue_pushes(), self_check() and regions() remain valid.
  void release_for_output();
  void release_vertices();

 private:
  enum class Mode { Force, Provisional };
  // Misplaced: a Provisional point whose cavity does not hold the cell it was made for
  // (provisional_cell_): its circumcentre, rounded, fell outside its circumsphere.
  enum class Added { Inserted, Rejected, Duplicate, Waiting, Misplaced };

  // Where an insertion of the input points keeps what it met when it runs beside another
  // (insert_inputs): its own scratch, list (in the order met) and duplicate count, instead of
  // the engine's hits_, deferred_hits_ and stats.
  struct InsertCtx {
    Hits scratch;
    Hits met;
    int64_t duplicates = 0;
  };
  // add-point (Figures 2 and 6) for any mesh M (FaceMesh or VolumeMesh); ctx: see InsertCtx
  // (Force, while the hits are deferred, only).
  template <class M>
  Added add_point(M& mesh, int p, Mode mode, int hint, InsertCtx* ctx = nullptr);
  // The cell whose refinement point add_point is inserting (rm-tet), or -1: a point whose
  // cavity misses it is Misplaced, not inserted.
  int32_t provisional_cell_ = -1;
  template <class M>
  void after_commit(M& mesh);
  void insert_everywhere(int p, int hint_vertex);
  void insert_into_faces(int p, int hint_vertex);  // insert_everywhere's face meshes
  int queue_hits(const Hits& hits);
  int queue_rejection(const int32_t* cell, int n);  // cell: n store ids (0: never excused)

  // The levels of Definition 4.1.
  void drain();
  int64_t requeue_terminated();
  void split_job(int sub);
  Attempt rm_tri(const CellJob& job);
  Attempt rm_tet(const CellJob& job);
  bool prepare_level(int level);  // Section 6 marking before a level's jobs; true if it queued work

  // Quality (quality.hpp measures) and the queue.
  // 0 good, 1 skinny, 2 large (3 both: the screen only). exact: decided on the exact positions;
  // otherwise a screen in doubles that may only queue too much (engine.cpp, before bad_triangle).
  int bad_triangle(const FaceMesh& fm, int t, double* key, bool exact) const;
  int bad_tet(int32_t t, double* key, bool exact) const;
  // Once set, every decision is exact, queueing included (the final certification rounds).
  bool certify_ = false;
  // The cells of the top dimension (2D: the planar mesh's triangles; 3D: tetrahedra) that the
  // certification rounds took off the queue and that stayed (run(): sorted, and complete once
  // left_complete_ is set).
  std::vector<int32_t> left_top_;
  bool left_complete_ = false;
  void push_triangle(int face, int t);
  void push_triangle_job(int face, int t, double key);  // t is bad_triangle with this key
  void push_tet(int32_t t);
  void push_tet_job(int32_t t, double key);  // t is bad_tet with this key: queue it
  void push_tet_job(int32_t t, double key, uint64_t where);  // ... at tet_where(t)
  void push_domain_tets();
  uint64_t tet_where(int32_t t) const;  // (after set_where_grid)
  void set_where_grid();              // tet_where's grid, once
  double region_max_size(int label) const;
  bool shortest_edge_excused(const int32_t* v, int n) const;
  bool shortest_edge_excused_tri(const FaceMesh& fm, int t) const;
  bool shortest_edge_excused_tet(int32_t t) const;

  int face_circumcentre(int face, int t);  // a new store point (-1: not representable)
  void offcenter(const FaceMesh& fm, int t, double* cc) const;
  void add_hull_segments();
  void insert_inputs();
  void insert_inputs_beside(const std::vector<int32_t>& order);  // (with a second thread)
  void check_inputs();  // after insert_inputs in 3D: the pieces the input points need
  void index_pieces(VolumeMesh::PieceIndex* ix, bool always) const;  // VolumeMesh::index_pieces
  // Runs on_chunk(c, thread) for every chunk c in [0, chunks), the chunks claimed in turn by
  // this thread (thread 0) and, if there is a second one (set_beside) and more than one chunk,
  // by that one (thread 1) at the same time. on_chunk keeps each chunk's result apart (and any
  // scratch per thread), so the result does not depend on who did what. The second thread's
  // predicate calls are counted aside and added: the counts are one thread's.
  void both(size_t chunks, const std::function<void(size_t chunk, int thread)>& on_chunk) const;

  bool over_budget();
  void progress();
  void run_self_check();
  int64_t count_missing() const;
  void truncate_store(int n);
  // The store the 3D facets' own meshes see: ps_, or with rounded_points its exact twin.
  const PointStore& face_store() const { return face_ps_ ? *face_ps_ : ps_; }
  void sync_face_store();  // append to face_ps_ the points of ps_ it has not got yet

  const int dim_;
  EngineOptions opt_;
  PointStore ps_;
  std::unique_ptr<PointStore> face_ps_;  // rounded_points in 3D only: the same points, exact
  VertexTable vt_;
  Features feat_;
  EdgeMeshes em_;
  std::vector<std::unique_ptr<FaceMesh>> faces_;
  FacetTriangles facet_tris_;  // 3D: the face meshes' live triangles (facet_triangles.hpp)
  FaceMesh* top_face_ = nullptr;  // 2D: the domain
  std::unique_ptr<VolumeMesh> vol_;
  WorkQueue queue_;
  std::vector<EngineRegion> regions_;
  std::vector<InputEdge> pending_edges_;
  std::vector<InputFacet> pending_facets_;
  std::vector<double> hole_xyz_;
  int nin_ = 0;
  // tet_where's grid: the input's lower corner and cells per unit (negative: not yet set)
  double where_lo_[3] = {0, 0, 0};
  double where_scale_ = -1;
  double B2_top_ = 2.0, B2_face_ = 0;
  bool quality_top_ = true, quality_face_ = false, refining_ = false;

  Hits hits_, one_hit_;
  Hits deferred_hits_;       // what the input points met (run(), queue_hits)
  // the input points in their insertion order, and deferred_hits_.size() after each
  std::vector<int32_t> inserted_;
  std::vector<size_t> inserted_hits_;
  bool defer_hits_ = false;  // while the input points go in
  std::function<bool()> input_gate_;
  const std::atomic<bool>* input_refused_ = nullptr;
  Beside beside_;
  std::vector<int32_t> dirty_faces_, scratch_;
  std::vector<std::vector<uint32_t>> face_stuck_;  // per face mesh: slot -> generation + 1
  std::vector<std::vector<int8_t>> face_stuck_reason_;  // ... and why (Unrefined codes)
  std::vector<uint32_t> tet_stuck_;
  std::vector<int8_t> tet_stuck_reason_;
  // generation + 1 of a tetrahedron rm_tet found skinny and excused by the small-angle rule
  // (features.hpp) with no size bound on its region: while it lives with that generation the
  // verdict stands (the same exact tests on the same vertices), and the listing
  // (unrefined_reason_top) reads it instead of deciding it again.
  std::vector<uint32_t> tet_excused_;

  int64_t steiner_ = 0, ops_ = 0;
  // piece_index(): built when steiner_ was piece_index_at_ (every change of a triangulation
  // after the input points is the insertion of a Steiner point, which counts in steiner_).
  mutable VolumeMesh::PieceIndex piece_index_;
  mutable int64_t piece_index_at_ = -1;
  bool prepared_ = false;
  bool stopped_ = false;
  std::string stop_reason_, self_check_;
  std::chrono::steady_clock::time_point t0_, last_progress_;
  EngineStats st_;
};

}  // namespace incremesh
