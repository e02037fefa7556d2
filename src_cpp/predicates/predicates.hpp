// predicates.hpp: the sealed predicate layer. Every geometric decision of the library is one
// of these functions; each returns a sign in {-1, 0, +1} that is exact for the exact
// positions of its arguments (DESIGN.md section 2).
//
// Arguments are points of three kinds (PointDef): input points (their doubles), segment
// points A + t (B - A) and face points O + u (P - O) + v (Q - O), with A, B, O, P, Q input
// points and t, u, v doubles. These positions are exact dyadic rationals; no predicate ever
// looks at a rounded position of an implicit point.
//
// Evaluation is staged (Geogram/Shewchuk style, our own code):
//   1. a floating-point filter with a proven error bound (filters.hpp): the semi-static
//      StaticF filter when all arguments are input points, the dynamic ErrF filter otherwise
//      (and, for callers that know their points' extent, the static *_static variants; the
//      point store's insphere_pos and encroaches_triangle on implicit points, and the bound
//      decisions on explicit points, first try a cheaper semi-static bound: predicates.cpp);
//   2. the exact stage when the filter cannot certify the sign: for orient2d, orient3d,
//      incircle and insphere on input points whose coordinates lie on one lattice 2^L Z
//      within 62 bits, the exact integer value (lattice_int.hpp: every sign, zero included);
//      otherwise first ExactCheckF (plain
//      doubles, proven by error-free transformations to have rounded nothing: decides grid
//      and other low-bit degeneracies cheaply); then the ErrF filter again in double-double
//      precision (DdF: decides the nearly but not exactly degenerate configurations, of
//      slanted facets' implicit points and of rounded explicit points alike; counted as dd,
//      not as exact); then BigFloat (bigfloat.hpp), exact always: in practice the exact
//      zeros of rounded coordinates. The
//      point store decides an insphere test with four points on one frame's plane as an
//      orientation times an in-plane incircle instead (insphere_pos_on_frame).
// Each public predicate counts its calls and its exact-stage evaluations (stats()).
//
// Accepted range: every coordinate and every parameter t, u, v must be finite with
// magnitude at most kMaxAbs = 2^100 (filters.hpp states why). The exact stage itself is
// exact for every finite double; the bound exists for the filter's underflow analysis.
// Range checks happen at the doors (bindings, PointStore), not here.
//
// Meanings (balls and circles are open: a point on the sphere is not inside):
//   orient2d(a, b, c)            +1: a, b, c counterclockwise (det[b-a; c-a] > 0)
//   orient3d(a, b, c, d)         +1: det[b-a; c-a; d-a] > 0
//   incircle(a, b, c, d)         +1: d strictly inside the circle through a, b, c, for either
//                                orientation of a, b, c; 0 if a, b, c are collinear
//   insphere(a, b, c, d, e)      +1: e strictly inside the sphere through a, b, c, d; 0 if
//                                they are coplanar
//   encroaches_segment(a, b, p)  +1: p strictly inside the diametral ball of ab
//                                ((p-a).(p-b) < 0), 0 on its sphere, -1 outside
//   encroaches_triangle(a,b,c,p) +1: p strictly inside the smallest ball whose sphere passes
//                                through a, b, c (centred at their circumcentre); 0 on that
//                                sphere or when a, b, c are collinear; 3D only. For p in the
//                                plane of abc this is the in-circle test inside the plane.
//   orient2d_projected(a,b,c,k)  orient2d of the 3D points with coordinate k dropped, the
//                                other two kept in order (k = 0: (y,z); 1: (x,z); 2: (x,y)).
//   incircle_projected(a,b,c,d,k) incircle of the projections likewise. For points lying
//                                exactly on a plane perpendicular to axis k, dropping that
//                                coordinate preserves distances, so this is exactly
//                                encroaches_triangle(a, b, c, d) (a lower-degree polynomial).
//   incircle_ccw / insphere_pos  fast variants for callers that know the orientation of the
//                                first arguments is +1 (triangulations); their result for other
//                                orientations is the raw determinant sign, not the ball test.
#pragma once

#include <atomic>
#include <cmath>
#include <cstdint>

#include "predicates/filters.hpp"
#include "predicates/formulas.hpp"
#include "predicates/formulas_sse2.hpp"

namespace incremesh {

// The kinds of vertices. Input and Volume points are their doubles exactly (a volume point is a
// tetrahedron circumcentre, rounded: a free point needs no exact definition); a PointDef is
// only ever Input, Segment or Face (the point store hands predicates a Volume point as Input).
enum class PointKind : uint8_t { Input = 0, Segment = 1, Face = 2, Volume = 3 };

// The exact definition of a point, by value. Only the fields of its kind are meaningful.
struct PointDef {
  PointKind kind = PointKind::Input;
  double x[3] = {0, 0, 0};  // Input: the point (exact). Implicit kinds: not read by predicates.
  double a[3] = {0, 0, 0}, b[3] = {0, 0, 0};
  double t = 0;  // Segment: a + t (b - a)
  double o[3] = {0, 0, 0}, p[3] = {0, 0, 0}, q[3] = {0, 0, 0};
  double u = 0, v = 0;  // Face: o + u (p - o) + v (q - o)

  static PointDef input(const double* xyz, int dim);
  static PointDef segment(const double* a, const double* b, double t, int dim);
  static PointDef face(const double* o, const double* p, const double* q, double u, double v, int dim);
  // The position evaluated in doubles (rounded; for output and diagnostics only).
  void approx(int dim, double* out) const;
};

enum class Pred : int {
  Orient2d = 0,
  Orient3d,
  Incircle,
  Insphere,
  EncroachesSegment,
  EncroachesTriangle,
  Orient2dProjected,
  RadiusEdgeOver,          // the mesher's bounds (radius_edge_over etc. below)
  VolumeOver,
  TriangleRadiusEdgeOver,
  AreaOver,
  Count
};
const char* pred_name(Pred p);

// How many threads have paused their counting (pause_pred_stats below), and how many pauses
// the calling thread has in force. A call is counted unless both are nonzero (the thread-local
// one is read only while some thread has paused). The thread-local is in the initial-exec TLS
// model: one load relative to the thread pointer instead of a __tls_get_addr call on every
// counted predicate of a thread running beside a paused one (a 4-byte variable fits the static
// TLS space glibc keeps for libraries loaded later).
extern std::atomic<int> g_pred_stats_paused;
extern __thread int t_pred_stats_paused __attribute__((tls_model("initial-exec")));

// A paused thread's call: counted in the thread's own counters if it counts aside
// (count_pred_stats_aside below), else not at all.
void count_paused(const void* counter);

// A statistics counter that may be bumped from several threads without a data race: relaxed
// atomic load and store, no read-modify-write (as cheap as a plain increment). Under truly
// concurrent use some increments may be lost, so counts are then lower bounds; a single
// thread (every mesher run) counts exactly, and so does work split over threads whose helpers
// count aside.
class Counter {
 public:
  Counter& operator++() {
    if (g_pred_stats_paused.load(std::memory_order_relaxed) != 0 && t_pred_stats_paused != 0) {
      count_paused(this);
      return *this;
    }
    v_.store(v_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    return *this;
  }
  operator uint64_t() const { return v_.load(std::memory_order_relaxed); }
  void reset() { v_.store(0, std::memory_order_relaxed); }
  void add(uint64_t n) { v_.store(v_.load(std::memory_order_relaxed) + n, std::memory_order_relaxed); }

 private:
  std::atomic<uint64_t> v_{0};
};

struct PredStats {
  Counter calls;
  Counter exact;  // calls that reached the exact stage
  Counter dd;     // calls decided by the double-double filter (DdF), not counted as exact
};
// Global counters, shared by every triangulation and mesher in the process.
extern PredStats g_pred_stats[static_cast<int>(Pred::Count)];
inline PredStats& pred_stats(Pred p) { return g_pred_stats[static_cast<int>(p)]; }
void reset_pred_stats();
// Pauses (true) or resumes (false) the counting of the calling thread's calls, around work a
// second thread does beside a counting one: two threads bumping the same counters would pass
// their cache lines back and forth on every predicate call, and the count of the first would
// not be its own. Pauses nest (a counter per thread); other threads count on.
void pause_pred_stats(bool paused);
// A helper thread doing part of a counted computation (Engine::both: the input points'
// checks, the certification's re-decisions): with aside non-null, the calling thread's
// counting pauses and its calls are counted in aside[0 .. Pred::Count) instead; with nullptr,
// it resumes. The thread that waits for the helper then adds them (add_pred_stats): the counts
// are those of the computation on one thread.
void count_pred_stats_aside(PredStats* aside);
void add_pred_stats(const PredStats* aside);

// ---- exact-stage entry points for raw input points (out of line; each counts its call as
// exact, or as decided by DdF) ----
namespace detail {
constexpr auto kOrient2dF = [](const auto& P) { return formulas::orient2d_expr(P[0], P[1], P[2]); };
constexpr auto kOrient3dF = [](const auto& P) { return formulas::orient3d_expr(P[0], P[1], P[2], P[3]); };
constexpr auto kIncircleF = [](const auto& P) { return formulas::incircle_expr(P[0], P[1], P[2], P[3]); };
constexpr auto kInsphereF = [](const auto& P) { return formulas::insphere_expr(P[0], P[1], P[2], P[3], P[4]); };
constexpr int kOrient2dDepth = depth_of<3>(kOrient2dF);
constexpr int kOrient3dDepth = depth_of<4>(kOrient3dF);
constexpr int kIncircleDepth = depth_of<4>(kIncircleF);
constexpr int kInsphereDepth = depth_of<5>(kInsphereF);

int orient2d_exact(const double* a, const double* b, const double* c);
int orient3d_exact(const double* a, const double* b, const double* c, const double* d);
int incircle_raw_exact(const double* a, const double* b, const double* c, const double* d);
int insphere_raw_exact(const double* a, const double* b, const double* c, const double* d, const double* e);

inline int orient2d_input(const double* a, const double* b, const double* c) {
  const SFIn A[2] = {sf_input(a[0]), sf_input(a[1])};
  const SFIn B[2] = {sf_input(b[0]), sf_input(b[1])};
  const SFIn C[2] = {sf_input(c[0]), sf_input(c[1])};
  const int s = certified_sign(formulas::orient2d_expr(A, B, C), kOrient2dDepth);
  if (s != 0) return s;
  return orient2d_exact(a, b, c);
}
inline int orient3d_input(const double* a, const double* b, const double* c, const double* d) {
  const SFIn A[3] = {sf_input(a[0]), sf_input(a[1]), sf_input(a[2])};
  const SFIn B[3] = {sf_input(b[0]), sf_input(b[1]), sf_input(b[2])};
  const SFIn C[3] = {sf_input(c[0]), sf_input(c[1]), sf_input(c[2])};
  const SFIn D[3] = {sf_input(d[0]), sf_input(d[1]), sf_input(d[2])};
  const int s = certified_sign(formulas::orient3d_expr(A, B, C, D), kOrient3dDepth);
  if (s != 0) return s;
  return orient3d_exact(a, b, c, d);
}
// Sign of incircle_expr (d inside iff > 0 for ccw a, b, c).
inline int incircle_raw(const double* a, const double* b, const double* c, const double* d) {
  const SFIn A[2] = {sf_input(a[0]), sf_input(a[1])};
  const SFIn B[2] = {sf_input(b[0]), sf_input(b[1])};
  const SFIn C[2] = {sf_input(c[0]), sf_input(c[1])};
  const SFIn D[2] = {sf_input(d[0]), sf_input(d[1])};
  const int s = certified_sign(formulas::incircle_expr(A, B, C, D), kIncircleDepth);
  if (s != 0) return s;
  return incircle_raw_exact(a, b, c, d);
}
// Sign of insphere_expr (e inside iff < 0 for positively oriented a, b, c, d).
inline int insphere_raw(const double* a, const double* b, const double* c, const double* d, const double* e) {
  const SFIn A[3] = {sf_input(a[0]), sf_input(a[1]), sf_input(a[2])};
  const SFIn B[3] = {sf_input(b[0]), sf_input(b[1]), sf_input(b[2])};
  const SFIn C[3] = {sf_input(c[0]), sf_input(c[1]), sf_input(c[2])};
  const SFIn D[3] = {sf_input(d[0]), sf_input(d[1]), sf_input(d[2])};
  const SFIn E[3] = {sf_input(e[0]), sf_input(e[1]), sf_input(e[2])};
  const int s = certified_sign(formulas::insphere_expr(A, B, C, D, E), kInsphereDepth);
  if (s != 0) return s;
  return insphere_raw_exact(a, b, c, d, e);
}
}  // namespace detail

// ---- raw-coordinate predicates on input points (hot paths, inlined filters) ----
inline int orient2d(const double* a, const double* b, const double* c) {
  ++pred_stats(Pred::Orient2d).calls;
  return detail::orient2d_input(a, b, c);
}
inline int orient3d(const double* a, const double* b, const double* c, const double* d) {
  ++pred_stats(Pred::Orient3d).calls;
  return detail::orient3d_input(a, b, c, d);
}
int incircle(const double* a, const double* b, const double* c, const double* d);
int insphere(const double* a, const double* b, const double* c, const double* d, const double* e);
// Requires orient2d(a, b, c) == +1: then +1 iff d strictly inside the circle.
inline int incircle_ccw(const double* a, const double* b, const double* c, const double* d) {
  ++pred_stats(Pred::Incircle).calls;
  return detail::incircle_raw(a, b, c, d);
}
// Requires orient3d(a, b, c, d) == +1: then +1 iff e strictly inside the sphere.
inline int insphere_pos(const double* a, const double* b, const double* c, const double* d, const double* e) {
  ++pred_stats(Pred::Insphere).calls;
  return -detail::insphere_raw(a, b, c, d, e);
}
int encroaches_segment(int dim, const double* a, const double* b, const double* p);
int encroaches_triangle(const double* a, const double* b, const double* c, const double* p);
int orient2d_projected(const double* a, const double* b, const double* c, int axis);
int incircle_projected(const double* a, const double* b, const double* c, const double* d, int axis);

// ---- static filters (CGAL-style) for point sets known in advance --------------------------
// When every coordinate difference between the points a caller will ever pass is at most M in
// magnitude (e.g. all points lie in a box of side M; M = the largest side, rounded up), the
// exact permanent of each formula is bounded by a constant: orient2d 2 M^2, incircle
// 2 * 2 M^2 * 3 ... (see static_bounds_for_extent), and the plain double evaluation errs by at
// most gamma_k times it. The *_static variants evaluate the plain determinant, accept its sign
// when it clears that constant and otherwise fall back to the full staged predicate, so their
// results are identical to the plain staged functions; they are only faster.
//
// Lattices (exact_lattice): when moreover every coordinate is an integer multiple of a power of
// two q (the quantum) and M <= kLatticeMaxSteps q, the plain double evaluation of each of the
// four formulas rounds nothing, so its sign is the exact sign, zero included, and the *_static
// variants return it without any further stage. Proof: a node of degree k of a formula's tree
// (coordinate differences have degree 1) is an integer multiple of q^k, and its magnitude is at
// most its exact permanent, at most C M^k with C the constant of the formula's root above
// (every inner constant is smaller: the root's constant and degree are the largest of the tree,
// and M / q >= 1). With m = M / q, 72 m^5 <= 2^53 gives C M^k <= 2^53 q^k at every node of
// insphere, and a fortiori (2 m^2, 6 m^3, 12 m^4 <= 72 m^5) of the other three. An integer of
// magnitude <= 2^53 times q^k is a double when q^k >= 2^-1074 (q >= 2^-214 since k <= 5) and
// it cannot overflow (|M| <= 2^101), so each operation's exact result is representable and
// IEEE rounding returns it unchanged. Integer and dyadic grids (the degenerate benchmark
// families) are decided entirely by this rule.
struct StaticBounds {
  double orient2d = 0, orient3d = 0, incircle = 0, insphere = 0;
  bool valid = false;          // false when M is too large for the bound (then *_static == staged)
  bool exact_lattice = false;  // the plain evaluation is exact (see above)
};
// The largest m with 72 m^5 <= 2^53.
constexpr int64_t kLatticeMaxSteps = [] {
  int64_t m = 1;
  while (72 * (m + 1) * (m + 1) * (m + 1) * (m + 1) * (m + 1) <= (int64_t{1} << 53)) ++m;
  return m;
}();
// quantum: 0 when unknown; otherwise a power of two that divides every coordinate the caller
// will ever pass (the points lie on the lattice quantum * Z^d).
StaticBounds static_bounds_for_extent(double max_coordinate_difference, double quantum = 0.0);

// The largest power of two dividing every one of the n doubles in x (each finite), or 0 when
// all are zero. For static_bounds_for_extent's quantum.
double common_power_of_two(const double* x, int64_t n);
// A bound on every coordinate difference of the n points xyz[3 i .. 3 i + 2] (n >= 1): the
// largest side of their bounding box, taken one double up (the computed side may have been
// rounded down). For static_bounds_for_extent's max_coordinate_difference.
double coordinate_extent(const double* xyz, int64_t n);

inline int orient3d_static(const StaticBounds& sb, const double* a, const double* b, const double* c, const double* d) {
  ++pred_stats(Pred::Orient3d).calls;
  const double det = formulas::orient3d_expr(a, b, c, d);
  if (std::fabs(det) > sb.orient3d || sb.exact_lattice) return (det > 0) - (det < 0);
  return detail::orient3d_input(a, b, c, d);
}
inline int insphere_pos_static(const StaticBounds& sb, const double* a, const double* b, const double* c,
                               const double* d, const double* e) {
  ++pred_stats(Pred::Insphere).calls;
  const double det = formulas::insphere_expr(a, b, c, d, e);
  if (std::fabs(det) > sb.insphere || sb.exact_lattice) return (det < 0) - (det > 0);
  return -detail::insphere_raw(a, b, c, d, e);
}
// insphere_pos_static with the determinant evaluated two lanes at a time
// (formulas_sse2.hpp): the value is bit for bit formulas::insphere_expr's, so the sign is
// insphere_pos_static's, with fewer instructions. The rare later stages stay out of line, so
// that a caller's loop around the filter keeps its values in registers.
#if defined(__GNUC__) || defined(__clang__)
__attribute__((noinline, cold))
#endif
inline int insphere_pos_later_stages(const double* a, const double* b, const double* c, const double* d,
                                     const double* e) {
  return -detail::insphere_raw(a, b, c, d, e);
}
inline int insphere_pos_static_simd(const StaticBounds& sb, const double* a, const double* b, const double* c,
                                    const double* d, const double* e) {
  ++pred_stats(Pred::Insphere).calls;
  const double det = formulas::insphere_expr_sse2(a, b, c, d, e);
  if (std::fabs(det) > sb.insphere || sb.exact_lattice) return (det < 0) - (det > 0);
  return insphere_pos_later_stages(a, b, c, d, e);
}

// orient3d_static with its later stages out of line (the same sign; for hot loops such as the
// point-location walk, which then keep their values in registers).
#if defined(__GNUC__) || defined(__clang__)
__attribute__((noinline, cold))
#endif
inline int orient3d_later_stages(const double* a, const double* b, const double* c, const double* d) {
  return detail::orient3d_input(a, b, c, d);
}
inline int orient3d_static_hot(const StaticBounds& sb, const double* a, const double* b, const double* c,
                               const double* d) {
  ++pred_stats(Pred::Orient3d).calls;
  const double det = formulas::orient3d_expr(a, b, c, d);
  if (std::fabs(det) > sb.orient3d || sb.exact_lattice) return (det > 0) - (det < 0);
  return orient3d_later_stages(a, b, c, d);
}
inline int orient2d_static(const StaticBounds& sb, const double* a, const double* b, const double* c) {
  ++pred_stats(Pred::Orient2d).calls;
  const double det = formulas::orient2d_expr(a, b, c);
  if (std::fabs(det) > sb.orient2d || sb.exact_lattice) return (det > 0) - (det < 0);
  return detail::orient2d_input(a, b, c);
}
inline int incircle_ccw_static(const StaticBounds& sb, const double* a, const double* b, const double* c,
                               const double* d) {
  ++pred_stats(Pred::Incircle).calls;
  const double det = formulas::incircle_expr(a, b, c, d);
  if (std::fabs(det) > sb.incircle || sb.exact_lattice) return (det > 0) - (det < 0);
  return detail::incircle_raw(a, b, c, d);
}

// ---- predicates on point definitions (any kinds) ----
int orient2d(const PointDef& a, const PointDef& b, const PointDef& c);
int orient3d(const PointDef& a, const PointDef& b, const PointDef& c, const PointDef& d);
int incircle(const PointDef& a, const PointDef& b, const PointDef& c, const PointDef& d);
int insphere(const PointDef& a, const PointDef& b, const PointDef& c, const PointDef& d, const PointDef& e);
int encroaches_segment(int dim, const PointDef& a, const PointDef& b, const PointDef& p);
int encroaches_triangle(const PointDef& a, const PointDef& b, const PointDef& c, const PointDef& p);
int orient2d_projected(const PointDef& a, const PointDef& b, const PointDef& c, int axis);
int incircle_projected(const PointDef& a, const PointDef& b, const PointDef& c, const PointDef& d, int axis);
int incircle_ccw(const PointDef& a, const PointDef& b, const PointDef& c, const PointDef& d);
int insphere_pos(const PointDef& a, const PointDef& b, const PointDef& c, const PointDef& d, const PointDef& e);
// ---- the same predicates from precomputed filter coordinates ----
// For point stores (core/point_store.hpp), which keep every implicit point's coordinates in the
// dynamic ErrF filter (filters.hpp: value and error bound per coordinate, evaluated from the
// definition exactly as the PointDef predicates evaluate it on every call; a point whose doubles
// are exact has its doubles and error 0). The filter stage reads them; the later stages ask
// `defs` for the point definitions (def(j) for argument j) only when the filter cannot decide.
// Same signs as the PointDef predicates (every stage is exact or certified), in the same counters
// (the stage that decides may differ: a first-argument orientation on explicit points runs
// ErrF here, StaticF there).
struct FilterCoords {
  double v[3] = {0, 0, 0};
  double e[3] = {0, 0, 0};
};
FilterCoords filter_coords(const PointDef& p, int dim);
class DefSource {
 public:
  virtual PointDef def(int j) const = 0;
  // true when no definition of a kind other than Input that def() returns evaluates exactly in
  // doubles (the point store's implicit points, in the store's dimension: an exactly
  // representable one is given as Input). The exact stages then skip the check that nothing
  // rounded, which could not succeed; skipping a stage never changes a sign (each is exact or
  // certified), only which stage decides.
  virtual bool implicit_points_inexact() const { return false; }
  // The double-double filter coordinates (DdF, filters.hpp) of point j when the source keeps
  // them (the point store does for its implicit points): exactly what evaluating def(j) in DdF
  // gives, first the source's dimension of coordinates. false: the stage evaluates def(j).
  virtual bool dd_coords(int j, DdF (&out)[3]) const {
    (void)j;
    (void)out;
    return false;
  }

 protected:
  ~DefSource() = default;
};
int orient2d(const FilterCoords (&f)[3], const DefSource& defs);
int orient3d(const FilterCoords (&f)[4], const DefSource& defs);
int incircle(const FilterCoords (&f)[4], const DefSource& defs);
int incircle_ccw(const FilterCoords (&f)[4], const DefSource& defs);
int insphere(const FilterCoords (&f)[5], const DefSource& defs);
int insphere_pos(const FilterCoords (&f)[5], const DefSource& defs);
int encroaches_segment(int dim, const FilterCoords (&f)[3], const DefSource& defs);
int encroaches_triangle(const FilterCoords (&f)[4], const DefSource& defs);
int orient2d_projected(const FilterCoords (&f)[3], const DefSource& defs, int axis);
int incircle_projected(const FilterCoords (&f)[4], const DefSource& defs, int axis);
// insphere_pos when four of the five points lie on the plane of three input points o, p, q (a
// face frame) by their definitions, the fifth, x, being argument tau (0..4) of a..e. fx: the
// filter coordinates of o, p, q, x, with xdefs their definitions (same order); st: the other
// four in order, as points (s, t, 0) of the frame's coordinates o + s (p - o) + t (q - o)
// (Input, or Segment between two of (0, 0, 0), (1, 0, 0), (0, 1, 0)). Decided as
//   insphere_expr(a..e) = (-1)^tau orient3d_expr(o, p, q, x) incircle_metric_expr(st; Gram(p - o, q - o))
// (derivation at the definition): a 3D orientation and a 2D incircle whose leaves are exact
// doubles for face points, instead of the degree-5 determinant on face point definitions. The
// same sign as insphere_pos on the five points, counted as one insphere call.
int insphere_pos_on_frame(const FilterCoords (&fx)[4], const DefSource& xdefs, const PointDef (&st)[4], int tau);
// insphere_pos(f, defs) in two steps, for callers with a cheaper path between them (the point
// store's insphere_pos_on_frame): the ErrF filter alone, the certified sign or 0 when it cannot
// decide (not counted), then the later stages (after a 0 from the filter; counted as one call).
int insphere_pos_filter(const FilterCoords (&f)[5]);
// A cheaper first stage for the same (not counted): the plain double determinant of the filter
// coordinates' values with a bound from their largest difference and largest error (derivation
// at the definition); the certified sign, or 0.
int insphere_pos_semi_static(const FilterCoords (&f)[5]);
// The same kind of first stage inside encroaches_triangle (exposed for its tests).
int encroaches_triangle_semi_static(const FilterCoords (&f)[4]);
int insphere_pos_after_filter(const DefSource& defs);
// The mesher's bounds on a tetrahedron, decided exactly on the points' exact positions (3D):
// radius_edge_over: +1 when circumradius R > bound * (shortest edge), 0 when equal, -1 when
// below; a flat tetrahedron (R infinite) is +1. volume_over: +1 when |volume| > bound, 0 when
// equal, -1 when below. Bounds are finite doubles > 0.
int radius_edge_over(const PointDef& a, const PointDef& b, const PointDef& c, const PointDef& d, double bound);
int volume_over(const PointDef& a, const PointDef& b, const PointDef& c, const PointDef& d, double bound);
// The same for four explicit points (their doubles are their exact positions; 3 coordinates).
int radius_edge_over(const double* a, const double* b, const double* c, const double* d, double bound);
int volume_over(const double* a, const double* b, const double* c, const double* d, double bound);
// The same bounds on a triangle: triangle_radius_edge_over in the plane (dim = 2, the first two
// coordinates) or in space (dim = 3; a facet's triangle), a degenerate triangle is +1;
// area_over: +1 when the planar triangle's area is over the bound, 0 when equal, -1 when below.
int triangle_radius_edge_over(int dim, const PointDef& a, const PointDef& b, const PointDef& c, double bound);
int area_over(const PointDef& a, const PointDef& b, const PointDef& c, double bound);
// The same for explicit points (dim coordinates each; area_over: 2).
int triangle_radius_edge_over(int dim, const double* a, const double* b, const double* c, double bound);
int area_over(const double* a, const double* b, const double* c, double bound);
// Lengths for the terminator rule (refine/features.hpp): longer_than: sign(kc |cd|^2 - ka
// |ab|^2) (kc, ka finite doubles >= 0, dim coordinates); circumradius_below: +1 when the
// circumradius of triangle abc (3D) is below |pq|, 0 when equal, -1 above (a degenerate
// triangle's circumradius is infinite: -1).
int longer_than(int dim, const PointDef& c, const PointDef& d, double kc, const PointDef& a, const PointDef& b, double ka);
int circumradius_below(const PointDef& a, const PointDef& b, const PointDef& c, const PointDef& p, const PointDef& q);
// The strictly shortest edge of the simplex of n points (3 or 4; dim coordinates), decided by
// the ErrF filter alone on the points' filter coordinates (PointStore::filter_coords): the
// index k of the edge (i, j) in the order (0, 1), (0, 2), ..., (n - 2, n - 1) when it is
// certified shorter than every other edge, -1 when the filter cannot tell (some other edge
// as short or nearly so: ask longer_than). Never wrong when it answers.
int shortest_edge_filtered(int dim, const FilterCoords* fc, int n);

}  // namespace incremesh
