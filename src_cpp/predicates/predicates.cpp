// predicates.cpp: staged evaluation of every predicate (filter, then exact) and the counters.
//
// The staging is generic: a predicate is a polynomial from formulas.hpp, evaluated first in
// a filter type (StaticF for input points, ErrF when any argument is an implicit point, then
// its double-double twin DdF) and, only when the filters cannot certify its sign, exactly in
// BigFloat. Implicit points enter
// the exact stage through their definitions (A + t (B - A), O + u (P - O) + v (Q - O)),
// which BigFloat evaluates without rounding.
#include "predicates/predicates.hpp"

#include "predicates/bigfloat.hpp"
#include "predicates/double_bits.hpp"
#include "predicates/lattice_int.hpp"
#include "predicates/point_eval.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace incremesh {

PredStats g_pred_stats[static_cast<int>(Pred::Count)];
std::atomic<int> g_pred_stats_paused{0};
__thread int t_pred_stats_paused __attribute__((tls_model("initial-exec"))) = 0;

void pause_pred_stats(bool paused) {
  if (paused) {
    if (t_pred_stats_paused++ == 0) g_pred_stats_paused.fetch_add(1, std::memory_order_relaxed);
  } else if (t_pred_stats_paused > 0 && --t_pred_stats_paused == 0) {
    g_pred_stats_paused.fetch_sub(1, std::memory_order_relaxed);
  }
}

namespace {
// (read by every call of a paused thread: initial-exec, as t_pred_stats_paused)
__thread PredStats* t_pred_aside __attribute__((tls_model("initial-exec"))) = nullptr;
}  // namespace

void count_paused(const void* counter) {
  PredStats* const aside = t_pred_aside;
  if (!aside) return;
  static_assert(sizeof(PredStats) == 3 * sizeof(Counter), "PredStats: three counters, no padding");
  const auto at = reinterpret_cast<std::uintptr_t>(counter), first = reinterpret_cast<std::uintptr_t>(&g_pred_stats[0]);
  if (at < first || at >= first + sizeof(g_pred_stats)) return;  // not a predicate's counter
  const size_t i = (at - first) / sizeof(Counter);
  PredStats& s = aside[i / 3];
  (i % 3 == 0 ? s.calls : i % 3 == 1 ? s.exact : s.dd).add(1);
}

void count_pred_stats_aside(PredStats* aside) {
  t_pred_aside = aside;
  pause_pred_stats(aside != nullptr);
}

void add_pred_stats(const PredStats* aside) {
  for (int p = 0; p < static_cast<int>(Pred::Count); ++p) {
    g_pred_stats[p].calls.add(aside[p].calls);
    g_pred_stats[p].exact.add(aside[p].exact);
    g_pred_stats[p].dd.add(aside[p].dd);
  }
}

void reset_pred_stats() {
  for (auto& s : g_pred_stats) {
    s.calls.reset();
    s.exact.reset();
    s.dd.reset();
  }
}

const char* pred_name(Pred p) {
  switch (p) {
    case Pred::Orient2d: return "orient2d";
    case Pred::Orient3d: return "orient3d";
    case Pred::Incircle: return "incircle";
    case Pred::Insphere: return "insphere";
    case Pred::EncroachesSegment: return "encroaches_segment";
    case Pred::EncroachesTriangle: return "encroaches_triangle";
    case Pred::Orient2dProjected: return "orient2d_projected";
    case Pred::RadiusEdgeOver: return "radius_edge_over";
    case Pred::VolumeOver: return "volume_over";
    case Pred::TriangleRadiusEdgeOver: return "triangle_radius_edge_over";
    case Pred::AreaOver: return "area_over";
    default: return "?";
  }
}

PointDef PointDef::input(const double* xyz, int dim) {
  PointDef d;
  d.kind = PointKind::Input;
  for (int i = 0; i < dim; ++i) d.x[i] = xyz[i];
  return d;
}

PointDef PointDef::segment(const double* a, const double* b, double t, int dim) {
  PointDef d;
  d.kind = PointKind::Segment;
  for (int i = 0; i < dim; ++i) {
    d.a[i] = a[i];
    d.b[i] = b[i];
  }
  d.t = t;
  d.approx(dim, d.x);
  return d;
}

PointDef PointDef::face(const double* o, const double* p, const double* q, double u, double v, int dim) {
  PointDef d;
  d.kind = PointKind::Face;
  for (int i = 0; i < dim; ++i) {
    d.o[i] = o[i];
    d.p[i] = p[i];
    d.q[i] = q[i];
  }
  d.u = u;
  d.v = v;
  d.approx(dim, d.x);
  return d;
}

void PointDef::approx(int dim, double* out) const {
  for (int i = 0; i < dim; ++i) {
    switch (kind) {
      case PointKind::Input:
      case PointKind::Volume: out[i] = x[i]; break;
      case PointKind::Segment: out[i] = a[i] + t * (b[i] - a[i]); break;
      case PointKind::Face: out[i] = o[i] + u * (p[i] - o[i]) + v * (q[i] - o[i]); break;
    }
  }
}

namespace {
using detail::filter_sign;
using detail::load_def;
using detail::num;

struct Staged {
  int sign;
  bool exact;       // whether the exact stage ran
  bool dd = false;  // whether the double-double filter decided
};

template <class F>
constexpr bool kLatticeFormula =
    std::is_same_v<F, std::decay_t<decltype(detail::kOrient2dF)>> || std::is_same_v<F, std::decay_t<decltype(detail::kOrient3dF)>> ||
    std::is_same_v<F, std::decay_t<decltype(detail::kIncircleF)>> || std::is_same_v<F, std::decay_t<decltype(detail::kInsphereF)>>;

// The stages for input points after a failed static filter. For orient2d, orient3d, incircle
// and insphere on coordinates of one small lattice (lattice_int.hpp): the exact integer value
// (any sign, zero included). Otherwise ExactCheckF (exact when nothing rounds: decides the
// zeros of grid and dyadic inputs), DdF (a filter: decides the nonzero signs the static bound
// was too coarse for; *dd is set when it did), then BigFloat (the zeros of rounded coordinates).
template <int N, class F>
int exact_raw(const double* const (&pts)[N], int dim, F f, bool* dd = nullptr) {
  if constexpr (kLatticeFormula<F>) {
    double v[N * 3];
    int k = 0;
    for (int j = 0; j < N; ++j)
      for (int i = 0; i < dim; ++i) v[k++] = pts[j][i];
    int L = 0;
    if (lattice_exponent(v, k, &L)) {
      LatticeInt P[N][3];
      for (int j = 0; j < N; ++j)
        for (int i = 0; i < dim; ++i) P[j][i] = lattice_int_of(pts[j][i], L);
      const int s = lattice_sign(f(P));
      if (s != 2) return s;
    }
  }
  {
    ExactCheckF P[N][3] = {};
    for (int j = 0; j < N; ++j)
      for (int i = 0; i < dim; ++i) P[j][i] = xf_input(pts[j][i]);
    const int s = certified_sign(f(P));
    if (s != kUndecided) return s;
  }
  {
    DdF P[N][3] = {};
    for (int j = 0; j < N; ++j)
      for (int i = 0; i < dim; ++i) P[j][i] = dd_input(pts[j][i]);
    if (const int s = certified_sign(f(P))) {
      if (dd) *dd = true;
      return s;
    }
  }
  BigFloat P[N][3];
  for (int j = 0; j < N; ++j)
    for (int i = 0; i < dim; ++i) P[j][i] = BigFloat(pts[j][i]);
  return f(P).sign();
}

// Input points only: StaticF filter (K = the formula's depth, see filters.hpp), then the exact stages.
template <int N, int K, class F>
Staged staged_raw(const double* const (&pts)[N], int dim, F f) {
  {
    SFIn P[N][3] = {};
    for (int j = 0; j < N; ++j)
      for (int i = 0; i < dim; ++i) P[j][i] = sf_input(pts[j][i]);
    const int s = certified_sign(f(P), K);
    if (s != 0) return {s, false};
  }
  bool dd = false;
  const int s = exact_raw<N>(pts, dim, f, &dd);
  return {s, !dd, dd};
}

// The double-double filter (DdF, filters.hpp) on point definitions: the certified sign, or 0.
// With a source that keeps DdF coordinates, its points' are taken from it (the same values).
template <int N, class F>
int dd_sign(const PointDef* const (&pts)[N], int dim, F f, const DefSource* src = nullptr) {
  DdF P[N][3];
  for (int j = 0; j < N; ++j)
    if (src == nullptr || !src->dd_coords(j, P[j])) load_def(*pts[j], dim, P[j]);
  return certified_sign(f(P));
}

// The exact stages on point definitions, once a filter has failed: ExactCheckF (exact when
// nothing rounds), DdF (a filter, so a sign it certifies does not count as exact), BigFloat.
template <int N, class F>
Staged exact_def(const PointDef* const (&pts)[N], int dim, F f, bool implicit_inexact = false,
                 const DefSource* src = nullptr) {
  bool check = true;  // a known-inexact implicit point makes the exactness check fail anyway
  if (implicit_inexact)
    for (int j = 0; j < N; ++j) check = check && pts[j]->kind == PointKind::Input;
  if (check) {
    ExactCheckF P[N][3] = {};
    for (int j = 0; j < N; ++j) load_def(*pts[j], dim, P[j]);
    const int s = certified_sign(f(P));
    if (s != kUndecided) return {s, true};
  }
  if (const int s = dd_sign<N>(pts, dim, f, src)) return {s, false, true};
  BigFloat P[N][3];
  for (int j = 0; j < N; ++j) load_def(*pts[j], dim, P[j]);
  return {f(P).sign(), true};
}

// Any point kinds: StaticF when all are input points; otherwise ErrF, then exact_def.
template <int N, int K, class F>
Staged staged_def(const PointDef* const (&pts)[N], int dim, F f) {
  bool all_input = true;
  for (int j = 0; j < N; ++j) all_input = all_input && pts[j]->kind == PointKind::Input;
  if (all_input) {
    const double* raw[N];
    for (int j = 0; j < N; ++j) raw[j] = pts[j]->x;
    return staged_raw<N, K>(raw, dim, f);
  }
  {
    ErrF P[N][3];
    for (int j = 0; j < N; ++j) load_def(*pts[j], dim, P[j]);
    const int s = filter_sign(f(P));
    if (s != 0) return {s, false};
  }
  return exact_def<N>(pts, dim, f);
}

// The same from precomputed ErrF coordinates (FilterCoords, predicates.hpp): the definitions
// are fetched only when the filter fails.
template <int N, class F>
int filter_fc(const FilterCoords (&fc)[N], int dim, F f) {
  ErrF P[N][3];
  for (int j = 0; j < N; ++j)
    for (int i = 0; i < dim; ++i) P[j][i] = ErrF{fc[j].v[i], fc[j].e[i]};
  return filter_sign(f(P));
}
template <int N, class F>
Staged exact_from_source(const DefSource& src, int dim, F f) {
  PointDef d[N];
  const PointDef* pts[N];
  for (int j = 0; j < N; ++j) {
    d[j] = src.def(j);
    pts[j] = &d[j];
  }
  return exact_def<N>(pts, dim, f, src.implicit_points_inexact(), &src);
}
template <int N, class F>
Staged staged_fc(const FilterCoords (&fc)[N], int dim, const DefSource& src, F f) {
  if (const int s = filter_fc<N>(fc, dim, f)) return {s, false};
  return exact_from_source<N>(src, dim, f);
}

constexpr auto kOrient2d = detail::kOrient2dF;
constexpr auto kOrient3d = detail::kOrient3dF;
constexpr auto kIncircle = detail::kIncircleF;
constexpr auto kInsphere = detail::kInsphereF;
constexpr auto kTriangleBall = [](const auto& P) { return formulas::triangle_ball_expr(P[0], P[1], P[2], P[3]); };
constexpr auto kSegmentBall2 = [](const auto& P) { return formulas::segment_ball2_expr(P[0], P[1], P[2]); };
constexpr auto kSegmentBall3 = [](const auto& P) { return formulas::segment_ball3_expr(P[0], P[1], P[2]); };
constexpr int kO2 = detail::kOrient2dDepth;
constexpr int kO3 = detail::kOrient3dDepth;
constexpr int kIC = detail::kIncircleDepth;
constexpr int kIS = detail::kInsphereDepth;
constexpr int kTB = depth_of<4>(kTriangleBall);
constexpr int kSB2 = depth_of<3>(kSegmentBall2);
constexpr int kSB3 = depth_of<3>(kSegmentBall3);

inline void count(Pred id, bool exact, bool dd = false) {
  PredStats& s = pred_stats(id);
  ++s.calls;
  if (exact) ++s.exact;
  if (dd) ++s.dd;
}

// The drop-one-coordinate projection of a point definition (projection is linear, so the
// projected definition is exactly the projection of the point).
PointDef project(const PointDef& P, int axis) {
  PointDef d;
  d.kind = P.kind;
  d.t = P.t;
  d.u = P.u;
  d.v = P.v;
  for (int i = 0, j = 0; i < 3; ++i) {
    if (i == axis) continue;
    d.x[j] = P.x[i];
    d.a[j] = P.a[i];
    d.b[j] = P.b[i];
    d.o[j] = P.o[i];
    d.p[j] = P.p[i];
    d.q[j] = P.q[i];
    ++j;
  }
  return d;
}

// encroaches_triangle's polynomial vanishes when a, b, c are collinear, so a certified
// nonzero filter sign already implies a proper triangle; the exact stage tests the normal.
template <class T>
int triangle_ball_exact_sign(const T (&P)[4][3]) {
  T n[3];
  formulas::triangle_normal(P[0], P[1], P[2], n);
  if (n[0].is_zero() && n[1].is_zero() && n[2].is_zero()) return 0;
  return -kTriangleBall(P).sign();
}

// The stages after a failed ErrF filter on implicit points: DdF, then BigFloat.
Staged encroaches_triangle_after_filter(const PointDef* const (&pts)[4]) {
  if (const int d = dd_sign<4>(pts, 3, kTriangleBall)) return {-d, false, true};
  BigFloat P[4][3];
  for (int j = 0; j < 4; ++j) load_def(*pts[j], 3, P[j]);
  return {triangle_ball_exact_sign(P), true};
}

// Input points: the static filter, the axis-plane reduction, ExactCheckF, DdF, BigFloat.
Staged encroaches_triangle_raw(const double* const (&x)[4]) {
  {
    SFIn P[4][3];
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 3; ++i) P[j][i] = sf_input(x[j][i]);
    const int s = certified_sign(kTriangleBall(P), kTB);
    if (s != 0) return {-s, false};
  }
  // Four points in a plane perpendicular to an axis: dropping that coordinate preserves
  // distances, so the ball test is exactly the projected incircle (a lower degree).
  for (int k = 0; k < 3; ++k) {
    if (x[1][k] != x[0][k] || x[2][k] != x[0][k] || x[3][k] != x[0][k]) continue;
    const int i = k == 0 ? 1 : 0, j = k == 2 ? 1 : 2;
    const double A[2] = {x[0][i], x[0][j]}, B[2] = {x[1][i], x[1][j]};
    const double C[2] = {x[2][i], x[2][j]}, D[2] = {x[3][i], x[3][j]};
    const Staged o = staged_raw<3, kO2>({A, B, C}, 2, kOrient2d);
    if (o.sign == 0) return {0, o.exact};
    const Staged r = staged_raw<4, kIC>({A, B, C, D}, 2, kIncircle);
    return {r.sign * o.sign, true};
  }
  // An exact value of the polynomial is the answer even for collinear a, b, c (it vanishes
  // there, as triangle_ball_exact_sign returns), so the exactness check needs no normal.
  {
    ExactCheckF P[4][3];
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 3; ++i) P[j][i] = xf_input(x[j][i]);
    const int s = certified_sign(kTriangleBall(P));
    if (s != kUndecided) return {-s, true};
  }
  {
    DdF P[4][3];
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 3; ++i) P[j][i] = dd_input(x[j][i]);
    if (const int d = certified_sign(kTriangleBall(P))) return {-d, false, true};
  }
  BigFloat P[4][3];
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 3; ++i) P[j][i] = BigFloat(x[j][i]);
  return {triangle_ball_exact_sign(P), true};
}

Staged encroaches_triangle_staged(const PointDef* const (&pts)[4]) {
  bool all_input = true;
  for (const PointDef* p : pts) all_input = all_input && p->kind == PointKind::Input;
  if (all_input) return encroaches_triangle_raw({pts[0]->x, pts[1]->x, pts[2]->x, pts[3]->x});
  ErrF P[4][3];
  for (int j = 0; j < 4; ++j) load_def(*pts[j], 3, P[j]);
  const int s = filter_sign(kTriangleBall(P));
  if (s != 0) return {-s, false};
  return encroaches_triangle_after_filter(pts);
}

}  // namespace

// ---- exact stages for the inlined raw fast paths ---------------------------------------
namespace detail {
// Each entry point counts its call as exact, or as decided by DdF (predicates.hpp, PredStats).
int counted(Pred id, int sign, bool dd) {
  PredStats& s = pred_stats(id);
  if (dd) ++s.dd;
  else ++s.exact;
  return sign;
}
int orient2d_exact(const double* a, const double* b, const double* c) {
  bool dd = false;
  const int s = exact_raw<3>({a, b, c}, 2, kOrient2d, &dd);
  return counted(Pred::Orient2d, s, dd);
}
// Points with one coordinate equal in all of them lie in a plane perpendicular to that axis:
// the determinants of orient3d and insphere then have a zero column, so they vanish exactly.
// (Common on axis-aligned inputs, whose Steiner points are exact; cheaper than BigFloat.)
template <int N>
bool share_a_coordinate(const double* const (&pts)[N]) {
  for (int i = 0; i < 3; ++i) {
    bool same = true;
    for (int j = 1; j < N && same; ++j) same = pts[j][i] == pts[0][i];
    if (same) return true;
  }
  return false;
}

int orient3d_exact(const double* a, const double* b, const double* c, const double* d) {
  if (share_a_coordinate<4>({a, b, c, d})) return counted(Pred::Orient3d, 0, false);
  bool dd = false;
  const int s = exact_raw<4>({a, b, c, d}, 3, kOrient3d, &dd);
  return counted(Pred::Orient3d, s, dd);
}
int incircle_raw_exact(const double* a, const double* b, const double* c, const double* d) {
  bool dd = false;
  const int s = exact_raw<4>({a, b, c, d}, 2, kIncircle, &dd);
  return counted(Pred::Incircle, s, dd);
}
// Four of the five points in a plane perpendicular to axis k (coordinate z0), the fifth, t, at
// height h = t_k - z0: insphere_expr is the lifted 5x5 determinant det[p, |p|^2, 1] (rows a..e;
// subtract row e and expand along the last column), invariant under translating coordinate k
// by -z0. Column k then has the single entry h, in row t, so expanding along it gives
//   insphere_expr = (-1)^(t + k) h incircle_expr(the four, in order, coordinate k dropped)
// (t, k counted from 0; the minor is the 2D lifted determinant of the four, which is their
// incircle_expr). A cheaper exact sign for the cospherical tests of facet points on
// axis-aligned facets (degree 4 in 2D instead of degree 5 in 3D).
int insphere_raw_exact(const double* a, const double* b, const double* c, const double* d, const double* e) {
  const double* const p[5] = {a, b, c, d, e};
  if (share_a_coordinate<5>(p)) return counted(Pred::Insphere, 0, false);
  for (int k = 0; k < 3; ++k)
    for (int t = 0; t < 5; ++t) {
      const double* four[4];
      for (int j = 0, n = 0; j < 5; ++j)
        if (j != t) four[n++] = p[j];
      const double z0 = four[0][k];
      if (four[1][k] != z0 || four[2][k] != z0 || four[3][k] != z0) continue;
      const int h = (p[t][k] > z0) - (p[t][k] < z0);  // nonzero: not all five share coordinate k
      const int i = k == 0 ? 1 : 0, j = k == 2 ? 1 : 2;
      double q[4][2];
      for (int m = 0; m < 4; ++m) {
        q[m][0] = four[m][i];
        q[m][1] = four[m][j];
      }
      const Staged ic = staged_raw<4, kIC>({q[0], q[1], q[2], q[3]}, 2, kIncircle);
      return counted(Pred::Insphere, ((t + k) % 2 == 0 ? 1 : -1) * h * ic.sign, ic.dd);
    }
  bool dd = false;
  const int s = exact_raw<5>(p, 3, kInsphere, &dd);
  return counted(Pred::Insphere, s, dd);
}
}  // namespace detail

// ---- static bounds -----------------------------------------------------------------------
// Exact permanents when every coordinate difference is at most M (the formulas' trees):
//   orient2d  |bax cay| + |bay cax|                              <= 2 M^2
//   orient3d  sum of 3 terms |u_i| (|minor products|, 2 each)    <= 6 M^3
//   incircle  3 terms lift (<= 2 M^2) x minor (<= 2 M^2)         <= 12 M^4
//   insphere  4 terms lift (<= 3 M^2) x 3x3 minor (<= 6 M^3)     <= 72 M^5
// and |fl(E) - E| <= gamma_k P <= (k + 1) u P (filters.hpp); the product is inflated by
// (1 + 2^-40) for the rounding of its own computation, plus the underflow term.
StaticBounds static_bounds_for_extent(double M, double quantum) {
  StaticBounds sb;
  if (!(M >= 0) || !(M <= kMaxAbs * 2)) return sb;  // also rejects NaN
  const double infl = 1.0 + 0x1p-40;
  auto bound = [&](double perm, int k) { return perm * ((k + 1) * kUnitRoundoff) * infl + kUnderflowBound; };
  const double M2 = M * M, M3 = M2 * M, M4 = M3 * M, M5 = M4 * M;
  sb.orient2d = bound(2 * M2 * infl, kO2);
  sb.orient3d = bound(6 * M3 * infl, kO3);
  sb.incircle = bound(12 * M4 * infl, kIC);
  sb.insphere = bound(72 * M5 * infl, kIS);
  sb.valid = std::isfinite(sb.insphere);
  if (!sb.valid) return StaticBounds{};  // zero bounds: every call falls back to the staged filter
  // The lattice rule (predicates.hpp): quantum a power of two >= 2^-214 and M <= m quantum with
  // 72 m^5 <= 2^53. Every coordinate difference is a multiple of the quantum, so it is at most
  // floor(M / quantum) quanta; M / quantum is exact (a division by a power of two in range).
  int e = 0;
  const bool power_of_two = quantum > 0 && std::frexp(quantum, &e) == 0.5;
  if (power_of_two && quantum >= 0x1p-214 && std::floor(M / quantum) <= static_cast<double>(kLatticeMaxSteps)) {
    sb.exact_lattice = true;
  }
  return sb;
}

double coordinate_extent(const double* xyz, int64_t n) {
  double side = 0;
  for (int k = 0; k < 3; ++k) {
    double lo = xyz[k], hi = xyz[k];
    for (int64_t i = 1; i < n; ++i) {
      lo = std::min(lo, xyz[3 * i + k]);
      hi = std::max(hi, xyz[3 * i + k]);
    }
    side = std::max(side, hi - lo);
  }
  return std::nextafter(side, HUGE_VAL);
}

double common_power_of_two(const double* x, int64_t n) {
  // The lowest set bit of a double: bit ctz of its significand, scaled by its exponent.
  int lowest = INT_MAX;
  for (int64_t i = 0; i < n; ++i) {
    uint64_t sig;
    int scale;
    bool neg;
    if (!double_parts(x[i], &sig, &scale, &neg)) continue;
    lowest = std::min(lowest, scale + __builtin_ctzll(sig));
  }
  return lowest == INT_MAX ? 0.0 : std::ldexp(1.0, lowest);
}

// ---- raw-coordinate predicates ----------------------------------------------------------
int incircle(const double* a, const double* b, const double* c, const double* d) {
  const Staged o = staged_raw<3, kO2>({a, b, c}, 2, kOrient2d);
  if (o.sign == 0) {
    count(Pred::Incircle, o.exact, o.dd);
    return 0;
  }
  const Staged r = staged_raw<4, kIC>({a, b, c, d}, 2, kIncircle);
  count(Pred::Incircle, o.exact || r.exact, o.dd || r.dd);
  return r.sign * o.sign;
}

int insphere(const double* a, const double* b, const double* c, const double* d, const double* e) {
  const Staged o = staged_raw<4, kO3>({a, b, c, d}, 3, kOrient3d);
  if (o.sign == 0) {
    count(Pred::Insphere, o.exact, o.dd);
    return 0;
  }
  const Staged r = staged_raw<5, kIS>({a, b, c, d, e}, 3, kInsphere);
  count(Pred::Insphere, o.exact || r.exact, o.dd || r.dd);
  return -r.sign * o.sign;
}

int encroaches_segment(int dim, const double* a, const double* b, const double* p) {
  const Staged r = dim == 2 ? staged_raw<3, kSB2>({a, b, p}, 2, kSegmentBall2)
                            : staged_raw<3, kSB3>({a, b, p}, 3, kSegmentBall3);
  count(Pred::EncroachesSegment, r.exact, r.dd);
  return -r.sign;
}

int encroaches_triangle(const double* a, const double* b, const double* c, const double* p) {
  const Staged r = encroaches_triangle_raw({a, b, c, p});
  count(Pred::EncroachesTriangle, r.exact, r.dd);
  return r.sign;
}

int orient2d_projected(const double* a, const double* b, const double* c, int axis) {
  const int i = axis == 0 ? 1 : 0, j = axis == 2 ? 1 : 2;
  const double A[2] = {a[i], a[j]}, B[2] = {b[i], b[j]}, C[2] = {c[i], c[j]};
  const Staged r = staged_raw<3, kO2>({A, B, C}, 2, kOrient2d);
  count(Pred::Orient2dProjected, r.exact, r.dd);
  return r.sign;
}

int incircle_projected(const double* a, const double* b, const double* c, const double* d, int axis) {
  const int i = axis == 0 ? 1 : 0, j = axis == 2 ? 1 : 2;
  const double A[2] = {a[i], a[j]}, B[2] = {b[i], b[j]}, C[2] = {c[i], c[j]}, D[2] = {d[i], d[j]};
  return incircle(A, B, C, D);
}

// ---- predicates on point definitions ------------------------------------------------------
int orient2d(const PointDef& a, const PointDef& b, const PointDef& c) {
  const Staged r = staged_def<3, kO2>({&a, &b, &c}, 2, kOrient2d);
  count(Pred::Orient2d, r.exact, r.dd);
  return r.sign;
}

int orient3d(const PointDef& a, const PointDef& b, const PointDef& c, const PointDef& d) {
  const Staged r = staged_def<4, kO3>({&a, &b, &c, &d}, 3, kOrient3d);
  count(Pred::Orient3d, r.exact, r.dd);
  return r.sign;
}

int incircle(const PointDef& a, const PointDef& b, const PointDef& c, const PointDef& d) {
  const Staged o = staged_def<3, kO2>({&a, &b, &c}, 2, kOrient2d);
  if (o.sign == 0) {
    count(Pred::Incircle, o.exact, o.dd);
    return 0;
  }
  const Staged r = staged_def<4, kIC>({&a, &b, &c, &d}, 2, kIncircle);
  count(Pred::Incircle, o.exact || r.exact, o.dd || r.dd);
  return r.sign * o.sign;
}

int incircle_ccw(const PointDef& a, const PointDef& b, const PointDef& c, const PointDef& d) {
  const Staged r = staged_def<4, kIC>({&a, &b, &c, &d}, 2, kIncircle);
  count(Pred::Incircle, r.exact, r.dd);
  return r.sign;
}

int insphere(const PointDef& a, const PointDef& b, const PointDef& c, const PointDef& d, const PointDef& e) {
  const Staged o = staged_def<4, kO3>({&a, &b, &c, &d}, 3, kOrient3d);
  if (o.sign == 0) {
    count(Pred::Insphere, o.exact, o.dd);
    return 0;
  }
  const Staged r = staged_def<5, kIS>({&a, &b, &c, &d, &e}, 3, kInsphere);
  count(Pred::Insphere, o.exact || r.exact, o.dd || r.dd);
  return -r.sign * o.sign;
}

int insphere_pos(const PointDef& a, const PointDef& b, const PointDef& c, const PointDef& d, const PointDef& e) {
  const Staged r = staged_def<5, kIS>({&a, &b, &c, &d, &e}, 3, kInsphere);
  count(Pred::Insphere, r.exact, r.dd);
  return -r.sign;
}

// ---- predicates on filter coordinates, definitions on demand -------------------------------
FilterCoords filter_coords(const PointDef& p, int dim) {
  ErrF P[3];
  load_def(p, dim, P);
  FilterCoords f;
  for (int i = 0; i < dim; ++i) {
    f.v[i] = P[i].v;
    f.e[i] = P[i].e;
  }
  return f;
}

namespace {
template <int N>
void project_fc(const FilterCoords (&in)[N], int axis, FilterCoords (&out)[N]) {
  for (int j = 0; j < N; ++j)
    for (int i = 0, k = 0; i < 3; ++i) {
      if (i == axis) continue;
      out[j].v[k] = in[j].v[i];
      out[j].e[k] = in[j].e[i];
      ++k;
    }
}
// The projected definitions of another source (project(): the projection is exact).
class ProjectedDefs final : public DefSource {
 public:
  ProjectedDefs(const DefSource& in, int axis) : in_(in), axis_(axis) {}
  PointDef def(int j) const override { return project(in_.def(j), axis_); }

 private:
  const DefSource& in_;
  int axis_;
};
}  // namespace

int orient2d(const FilterCoords (&f)[3], const DefSource& defs) {
  const Staged r = staged_fc<3>(f, 2, defs, kOrient2d);
  count(Pred::Orient2d, r.exact, r.dd);
  return r.sign;
}

int orient3d(const FilterCoords (&f)[4], const DefSource& defs) {
  const Staged r = staged_fc<4>(f, 3, defs, kOrient3d);
  count(Pred::Orient3d, r.exact, r.dd);
  return r.sign;
}

namespace {
// incircle / insphere: the orientation of the first N - 1 points, then the ball determinant
// (0 for a degenerate orientation; otherwise the determinant's sign times the orientation's).
template <int N, class FO, class FB>
int oriented_ball(Pred id, const FilterCoords (&f)[N], int dim, const DefSource& defs, FO orient, FB ball) {
  FilterCoords first[N - 1];
  for (int j = 0; j < N - 1; ++j) first[j] = f[j];
  const Staged o = staged_fc<N - 1>(first, dim, defs, orient);
  if (o.sign == 0) {
    count(id, o.exact, o.dd);
    return 0;
  }
  const Staged r = staged_fc<N>(f, dim, defs, ball);
  count(id, o.exact || r.exact, o.dd || r.dd);
  return r.sign * o.sign;
}
}  // namespace

int incircle(const FilterCoords (&f)[4], const DefSource& defs) {
  return oriented_ball<4>(Pred::Incircle, f, 2, defs, kOrient2d, kIncircle);
}

int incircle_ccw(const FilterCoords (&f)[4], const DefSource& defs) {
  const Staged r = staged_fc<4>(f, 2, defs, kIncircle);
  count(Pred::Incircle, r.exact, r.dd);
  return r.sign;
}

int insphere(const FilterCoords (&f)[5], const DefSource& defs) {
  return -oriented_ball<5>(Pred::Insphere, f, 3, defs, kOrient3d, kInsphere);
}

int insphere_pos(const FilterCoords (&f)[5], const DefSource& defs) {
  const Staged r = staged_fc<5>(f, 3, defs, kInsphere);
  count(Pred::Insphere, r.exact, r.dd);
  return -r.sign;
}

int insphere_pos_filter(const FilterCoords (&f)[5]) { return -filter_fc<5>(f, 3, kInsphere); }

// The semi-static stage. Leaves: the computed differences d_i = fl(v_p - v_e) of the values
// (p = a..d, e the fifth point, as in insphere_expr); the exact differences D_i of the points
// satisfy |D_i - d_i| <= e_p + e_e + u |d_i| <= eta = 2 E + u M, with E the largest coordinate
// error and M the largest |d_i|. With P the formula's permanent as a polynomial in the leaves
// (non-negative coefficients, homogeneous of degree 5, P(t, ..., t) <= 72 t^5: the static
// bounds above),
//   |fl(insphere_expr(d)) - insphere_expr(D)| <= gamma_k P(|d|) + (P(|d| + eta) - P(|d|))
//                                             <= 72 ((k + 1) u M^5 + 5 eta (M + eta)^4),
// the first term the rounding of the evaluation on the leaves (filters.hpp, k = the formula's
// depth), the second the leaves' errors (a polynomial with non-negative coefficients grows most
// at the largest arguments, and (M + eta)^5 - M^5 <= 5 eta (M + eta)^4). The bound is computed
// from non-negative terms in a dozen rounded operations (the factor 1 + 2^-40 covers them), and
// with M <= 2^100 the underflow term of StaticF applies unchanged (same tree, leaves as small).
// The value is formulas_sse2's two-lane evaluation, bit for bit the scalar one.
namespace {
// The semi-static stages' leaves: M, the largest |fl(v_j - v_ref)| over the other points, and
// eta = 2 E + u M, E the largest coordinate error of all of them. false when M > 2^100 or NaN.
template <int N>
bool semi_static_leaves(const FilterCoords (&f)[N], int ref, double* M, double* eta) {
  double m = 0, E = 0;
  for (int j = 0; j < N; ++j) {
    for (int i = 0; i < 3; ++i) E = std::max(E, f[j].e[i]);
    if (j == ref) continue;
    for (int i = 0; i < 3; ++i) m = std::max(m, std::fabs(f[j].v[i] - f[ref].v[i]));
  }
  *M = m;
  *eta = 2 * E + kUnitRoundoff * m;
  return m <= 0x1p100;
}
}  // namespace

int insphere_pos_semi_static(const FilterCoords (&f)[5]) {
  double M, eta;
  if (!semi_static_leaves(f, 4, &M, &eta)) return 0;
  const double Me = M + eta, M2 = M * M, Me2 = Me * Me;
  const double bound =
      72 * ((kIS + 1) * kUnitRoundoff * (M2 * M2 * M) + 5 * eta * (Me2 * Me2)) * (1.0 + 0x1p-40) + kUnderflowBound;
  const double det = formulas::insphere_expr_sse2(f[0].v, f[1].v, f[2].v, f[3].v, f[4].v);
  if (std::fabs(det) > bound) return (det < 0) - (det > 0);
  return 0;
}

int insphere_pos_after_filter(const DefSource& defs) {
  const Staged r = exact_from_source<5>(defs, 3, kInsphere);
  count(Pred::Insphere, r.exact, r.dd);
  return -r.sign;
}

// Four points on a frame's plane. With e1 = p - o, e2 = q - o, n = e1 x e2 and M = [e1 e2 n]
// (columns), write every point as y = o + M (s, t, w). insphere_expr(a..e) is the lifted 5x5
// determinant det[y, |y|^2, 1] (rows a..e; subtracting row e and expanding along the last
// column gives the 4x4 form of formulas.hpp), which column operations keep equal when every y
// is replaced by y - o = M (s, t, w). Its first three columns are then the rows (s, t, w) times
// M^T, a factor det M = n . n, and the lift is |M (s, t, w)|^2 = Q(s, t) + w^2 (n . n) (n is
// orthogonal to e1, e2), Q the Gram form of e1, e2. The four points of the plane have w = 0,
// so the w column has the single entry w_x in row tau; expanding along it (column 3 of 5),
//   insphere_expr = (-1)^tau (n . n) w_x det4[s, t, Q(s, t), 1]   (rows: the four, in order),
// with (n . n) w_x = n . (x - o) = det[e1; e2; x - o] = orient3d_expr(o, p, q, x), and det4 =
// incircle_metric_expr of the four (subtract the last row: Q of a difference, the bilinear
// rest being a combination of the s, t columns). A degenerate frame (n = 0) makes both sides 0.
namespace {
constexpr auto kFrameIncircle = [](const auto& P) {
  // P[0..3]: the four points' frame coordinates; P[4], P[5], P[6]: o, p, q.
  const auto e1x = P[5][0] - P[4][0], e1y = P[5][1] - P[4][1], e1z = P[5][2] - P[4][2];
  const auto e2x = P[6][0] - P[4][0], e2y = P[6][1] - P[4][1], e2z = P[6][2] - P[4][2];
  const auto g11 = e1x * e1x + (e1y * e1y + e1z * e1z);
  const auto g12 = e1x * e2x + (e1y * e2y + e1z * e2z);
  const auto g22 = e2x * e2x + (e2y * e2y + e2z * e2z);
  return formulas::incircle_metric_expr(P[0], P[1], P[2], P[3], g11, g12, g22);
};
constexpr int kFI = depth_of<7>(kFrameIncircle);
}  // namespace

int insphere_pos_on_frame(const FilterCoords (&fx)[4], const DefSource& xdefs, const PointDef (&st)[4], int tau) {
  const Staged o = staged_fc<4>(fx, 3, xdefs, kOrient3d);
  if (o.sign == 0) {
    count(Pred::Insphere, o.exact, o.dd);
    return 0;
  }
  const PointDef frame[3] = {PointDef::input(fx[0].v, 3), PointDef::input(fx[1].v, 3), PointDef::input(fx[2].v, 3)};
  const Staged r = staged_def<7, kFI>({&st[0], &st[1], &st[2], &st[3], &frame[0], &frame[1], &frame[2]}, 3,
                                      kFrameIncircle);
  count(Pred::Insphere, o.exact || r.exact, o.dd || r.dd);
  const int parity = tau % 2 == 0 ? 1 : -1;
  return -parity * o.sign * r.sign;
}

int encroaches_segment(int dim, const FilterCoords (&f)[3], const DefSource& defs) {
  const Staged r = dim == 2 ? staged_fc<3>(f, 2, defs, kSegmentBall2) : staged_fc<3>(f, 3, defs, kSegmentBall3);
  count(Pred::EncroachesSegment, r.exact, r.dd);
  return -r.sign;
}

// The semi-static stage of encroaches_triangle on filter coordinates, as insphere_pos_semi_static:
// leaves b - a, c - a, p - a (|D - d| <= eta = 2 E + u M); triangle_ball_expr is homogeneous of
// degree 6 with permanent P(t, ..., t) = 108 t^6 (|p'|^2 |n|^2: 3 t^2 12 t^4; p'.w: 3 t 24 t^5), so
//   |fl(value) - exact| <= 108 ((k + 1) u M^6 + 6 eta (M + eta)^5)   (k = its depth),
// inflated by 1 + 2^-40 for the bound's own roundings, plus StaticF's underflow term (degree 6,
// leaves <= 2^100). A certified nonzero value also certifies a proper triangle (the polynomial
// vanishes on collinear a, b, c: see triangle_ball_exact_sign).
int encroaches_triangle_semi_static(const FilterCoords (&f)[4]) {
  double M, eta;
  if (!semi_static_leaves(f, 0, &M, &eta)) return 0;
  const double Me = M + eta, M3 = M * M * M, Me2 = Me * Me;
  const double bound =
      108 * ((kTB + 1) * kUnitRoundoff * (M3 * M3) + 6 * eta * (Me2 * Me2 * Me)) * (1.0 + 0x1p-40) + kUnderflowBound;
  const double v = formulas::triangle_ball_expr(f[0].v, f[1].v, f[2].v, f[3].v);
  if (std::fabs(v) > bound) return (v < 0) - (v > 0);
  return 0;
}

int encroaches_triangle(const FilterCoords (&f)[4], const DefSource& defs) {
  if (const int s = encroaches_triangle_semi_static(f)) {
    count(Pred::EncroachesTriangle, false);
    return s;
  }
  Staged r{0, false};
  {
    ErrF P[4][3];
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 3; ++i) P[j][i] = ErrF{f[j].v[i], f[j].e[i]};
    r.sign = -filter_sign(kTriangleBall(P));
  }
  if (r.sign == 0) {
    PointDef d[4];
    for (int j = 0; j < 4; ++j) d[j] = defs.def(j);
    r = encroaches_triangle_after_filter({&d[0], &d[1], &d[2], &d[3]});
  }
  count(Pred::EncroachesTriangle, r.exact, r.dd);
  return r.sign;
}

int orient2d_projected(const FilterCoords (&f)[3], const DefSource& defs, int axis) {
  FilterCoords g[3];
  project_fc(f, axis, g);
  const Staged r = staged_fc<3>(g, 2, ProjectedDefs(defs, axis), kOrient2d);
  count(Pred::Orient2dProjected, r.exact, r.dd);
  return r.sign;
}

int incircle_projected(const FilterCoords (&f)[4], const DefSource& defs, int axis) {
  FilterCoords g[4];
  project_fc(f, axis, g);
  return incircle(g, ProjectedDefs(defs, axis));
}

namespace {
// "R > B l" from the radius-edge terms (formulas.hpp): + when some term is +, 0 when the largest
// is 0, - when all are -; a zero denominator (a flat simplex: infinite circumradius) is +. The
// filter's version returns 0 when undecided (with the denominator certified nonzero, one
// certified positive term decides +1, and all K certified negative decide -1).
template <int K>
int filter_terms_sign(const ErrF& den, const ErrF (&S)[K]) {
  if (certified_sign(den) <= 0) return 0;
  int negative = 0;
  for (const ErrF& t : S) {
    const int k = certified_sign(t);
    if (k > 0) return 1;
    negative += k < 0;
  }
  return negative == K ? -1 : 0;
}

template <int K>
int exact_terms_sign(const BigFloat& den, const BigFloat (&S)[K]) {
  if (den.sign() == 0) return 1;
  int worst = -1;
  for (const BigFloat& t : S) worst = std::max(worst, t.sign());
  return worst;
}

// The bounds on a tetrahedron for any way of loading its four points' coordinates into a number
// type (point definitions of any kind, or the doubles of explicit points).
template <class Load>
int radius_edge_over_impl(const Load& load, double bound) {
  {
    ErrF P[4][3];
    for (int j = 0; j < 4; ++j) load(j, P[j]);
    ErrF S[6];
    const ErrF D2 = formulas::radius_edge_terms(P[0], P[1], P[2], P[3], ef_input(bound), S);
    const int s = filter_terms_sign(D2, S);
    count(Pred::RadiusEdgeOver, s == 0);
    if (s != 0) return s;
  }
  BigFloat P[4][3];
  for (int j = 0; j < 4; ++j) load(j, P[j]);
  BigFloat S[6];
  const BigFloat D2 = formulas::radius_edge_terms(P[0], P[1], P[2], P[3], BigFloat(bound), S);
  return exact_terms_sign(D2, S);
}

template <class Load>
int volume_over_impl(const Load& load, double bound) {
  {
    ErrF P[4][3];
    for (int j = 0; j < 4; ++j) load(j, P[j]);
    const int s = certified_sign(formulas::volume_bound_expr(P[0], P[1], P[2], P[3], ef_input(bound)));
    count(Pred::VolumeOver, s == 0);
    if (s != 0) return -s;  // 0: undecided by the filter
  }
  BigFloat P[4][3];
  for (int j = 0; j < 4; ++j) load(j, P[j]);
  return -formulas::volume_bound_expr(P[0], P[1], P[2], P[3], BigFloat(bound)).sign();
}

struct DefLoader {
  const PointDef* const* pts;
  int dim;
  template <class T>
  void operator()(int j, T* out) const { load_def(*pts[j], dim, out); }
};

struct XyzLoader {
  const double* const* pts;
  int dim;
  template <class T>
  void operator()(int j, T* out) const {
    for (int k = 0; k < dim; ++k) out[k] = num(pts[j][k], static_cast<const T*>(nullptr));
  }
};

template <class Load>
int triangle_radius_edge_over_impl(int dim, const Load& load, double bound) {
  {
    ErrF P[3][3];
    for (int j = 0; j < 3; ++j) load(j, P[j]);
    ErrF S[3];
    const ErrF N2 = formulas::triangle_radius_edge_terms(dim, P[0], P[1], P[2], ef_input(bound), S);
    const int s = filter_terms_sign(N2, S);
    count(Pred::TriangleRadiusEdgeOver, s == 0);
    if (s != 0) return s;
  }
  BigFloat P[3][3];
  for (int j = 0; j < 3; ++j) load(j, P[j]);
  BigFloat S[3];
  const BigFloat N2 = formulas::triangle_radius_edge_terms(dim, P[0], P[1], P[2], BigFloat(bound), S);
  return exact_terms_sign(N2, S);
}

template <class Load>
int area_over_impl(const Load& load, double bound) {
  {
    ErrF P[3][2];
    for (int j = 0; j < 3; ++j) load(j, P[j]);
    const int s = certified_sign(formulas::area_bound_expr(P[0], P[1], P[2], ef_input(bound)));
    count(Pred::AreaOver, s == 0);
    if (s != 0) return -s;
  }
  BigFloat P[3][2];
  for (int j = 0; j < 3; ++j) load(j, P[j]);
  return -formulas::area_bound_expr(P[0], P[1], P[2], BigFloat(bound)).sign();
}
}  // namespace

int radius_edge_over(const PointDef& a, const PointDef& b, const PointDef& c, const PointDef& d, double bound) {
  const PointDef* pts[4] = {&a, &b, &c, &d};
  return radius_edge_over_impl(DefLoader{pts, 3}, bound);
}

int volume_over(const PointDef& a, const PointDef& b, const PointDef& c, const PointDef& d, double bound) {
  const PointDef* pts[4] = {&a, &b, &c, &d};
  return volume_over_impl(DefLoader{pts, 3}, bound);
}

namespace {
// A static first stage for the bounds on explicit points (their doubles are exact). StaticF
// (filters.hpp) on the differences to the first point as leaves (one rounding each; the first
// point becomes the origin, so the formulas' own subtractions of it are exact, counted anyway)
// and the bound as a constant leaf (permanent |B|, no rounding); k, the formula's depth, from
// the same template in Depth. |fl(E) - E| <= (k + 1) u P as in filters.hpp, plus underflow:
// the formulas here have degree up to 8 in the differences and 2 in B, beyond StaticF's generic
// argument (degree <= 6), so the stage runs only for differences <= 2^100 and B <= 2^20 and
// adds its own term. A product that underflows errs by at most 2^-1075 beyond u |v| (sums
// whose result is subnormal are exact); on the way to the root the error is multiplied by the
// product of the sibling factors, each at most its permanent, together at most the root's
// permanent at every difference 2^101 and B = 2^20: below 2^860 for both formulas (radius-edge:
// 4 B^2 det^2 l^2 <= 2^2 2^40 (6 2^303)^2 12 2^202 < 2^859, |N|^2 <= 3 (18 2^404)^2 < 2^818;
// volume: (6 2^303)^2 + (6 2^20)^2 < 2^612). With fewer than 2^9 product nodes, all of them
// together stay below 2^-1075 2^860 2^9 = 2^-206 < kBoundsUnderflow.
constexpr double kBoundsUnderflow = 0x1p-200;

struct StaticPoints {
  StaticF P[4][3];
  bool ok = true;
};
StaticPoints static_points(const double* const (&pts)[4]) {
  StaticPoints sp;
  for (int k = 0; k < 3; ++k) sp.P[0][k] = StaticF{0.0, 0.0};
  for (int j = 1; j < 4; ++j)
    for (int k = 0; k < 3; ++k) {
      const double d = pts[j][k] - pts[0][k];
      sp.P[j][k] = StaticF{d, std::fabs(d)};
      sp.ok = sp.ok && std::fabs(d) <= 0x1p100;
    }
  return sp;
}
int static_bound_sign(const StaticF& r, int k) {
  const double bound = r.p * (static_cast<double>(k + 3) * kUnitRoundoff) + kBoundsUnderflow;
  if (std::fabs(r.v) > bound) return (r.v > 0) - (r.v < 0);
  return 0;
}
constexpr int kRadiusEdgeDepth = [] {
  Depth P[4][3] = {{{0}, {0}, {0}}, {{1}, {1}, {1}}, {{1}, {1}, {1}}, {{1}, {1}, {1}}};
  Depth S[6] = {};
  const Depth D2 = formulas::radius_edge_terms(P[0], P[1], P[2], P[3], Depth{0}, S);
  int k = D2.k;
  for (const Depth& t : S) k = k > t.k ? k : t.k;
  return k;
}();
constexpr int kVolumeDepth = [] {
  Depth P[4][3] = {{{0}, {0}, {0}}, {{1}, {1}, {1}}, {{1}, {1}, {1}}, {{1}, {1}, {1}}};
  return formulas::volume_bound_expr(P[0], P[1], P[2], P[3], Depth{0}).k;
}();

int radius_edge_static(const double* const (&pts)[4], double bound) {
  if (!(bound <= 0x1p20)) return 0;
  const StaticPoints sp = static_points(pts);
  if (!sp.ok) return 0;
  StaticF S[6];
  const StaticF D2 = formulas::radius_edge_terms(sp.P[0], sp.P[1], sp.P[2], sp.P[3], StaticF{bound, bound}, S);
  // filter_terms_sign's rule on the certified signs
  if (static_bound_sign(D2, kRadiusEdgeDepth) <= 0) return 0;
  int negative = 0;
  for (const StaticF& t : S) {
    const int k = static_bound_sign(t, kRadiusEdgeDepth);
    if (k > 0) return 1;
    negative += k < 0;
  }
  return negative == 6 ? -1 : 0;
}

int volume_static(const double* const (&pts)[4], double bound) {
  if (!(bound <= 0x1p20)) return 0;
  const StaticPoints sp = static_points(pts);
  if (!sp.ok) return 0;
  return -static_bound_sign(formulas::volume_bound_expr(sp.P[0], sp.P[1], sp.P[2], sp.P[3], StaticF{bound, bound}),
                            kVolumeDepth);
}
}  // namespace

int radius_edge_over(const double* a, const double* b, const double* c, const double* d, double bound) {
  const double* pts[4] = {a, b, c, d};
  if (const int s = radius_edge_static(pts, bound)) {
    count(Pred::RadiusEdgeOver, false);
    return s;
  }
  return radius_edge_over_impl(XyzLoader{pts, 3}, bound);
}

int volume_over(const double* a, const double* b, const double* c, const double* d, double bound) {
  const double* pts[4] = {a, b, c, d};
  if (const int s = volume_static(pts, bound)) {
    count(Pred::VolumeOver, false);
    return s;
  }
  return volume_over_impl(XyzLoader{pts, 3}, bound);
}

int triangle_radius_edge_over(int dim, const PointDef& a, const PointDef& b, const PointDef& c, double bound) {
  const PointDef* pts[3] = {&a, &b, &c};
  return triangle_radius_edge_over_impl(dim, DefLoader{pts, dim}, bound);
}

int area_over(const PointDef& a, const PointDef& b, const PointDef& c, double bound) {
  const PointDef* pts[3] = {&a, &b, &c};
  return area_over_impl(DefLoader{pts, 2}, bound);
}

int triangle_radius_edge_over(int dim, const double* a, const double* b, const double* c, double bound) {
  const double* pts[3] = {a, b, c};
  return triangle_radius_edge_over_impl(dim, XyzLoader{pts, dim}, bound);
}

int area_over(const double* a, const double* b, const double* c, double bound) {
  const double* pts[3] = {a, b, c};
  return area_over_impl(XyzLoader{pts, 2}, bound);
}

namespace {
// Any polynomial of N point definitions: the ErrF filter, then BigFloat.
template <int N, class F>
int def_sign(const PointDef* const (&pts)[N], int dim, const F& f) {
  {
    ErrF P[N][3];
    for (int j = 0; j < N; ++j) load_def(*pts[j], dim, P[j]);
    const int s = certified_sign(f(P));
    if (s != 0) return s;
  }
  if (const int s = dd_sign<N>(pts, dim, f)) return s;
  BigFloat P[N][3];
  for (int j = 0; j < N; ++j) load_def(*pts[j], dim, P[j]);
  return f(P).sign();
}
}  // namespace

int longer_than(int dim, const PointDef& c, const PointDef& d, double kc, const PointDef& a, const PointDef& b, double ka) {
  return def_sign<4>({&a, &b, &c, &d}, dim, [&](auto& P) {
    using T = std::decay_t<decltype(P[0][0])>;
    const T* tag = nullptr;
    return formulas::weighted_length_diff(dim, P[0], P[1], P[2], P[3], num(ka, tag), num(kc, tag));
  });
}

int shortest_edge_filtered(int dim, const FilterCoords* fc, int n) {
  ErrF len[6];
  int ne = 0;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      ErrF s{0.0, 0.0};
      for (int k = 0; k < dim; ++k) {
        const ErrF d = ErrF{fc[i].v[k], fc[i].e[k]} - ErrF{fc[j].v[k], fc[j].e[k]};
        s = s + d * d;
      }
      len[ne++] = s;
    }
  int m = 0;
  for (int k = 1; k < ne; ++k)
    if (len[k].v < len[m].v) m = k;
  for (int k = 0; k < ne; ++k)
    if (k != m && certified_sign(len[k] - len[m]) <= 0) return -1;
  return m;
}

int circumradius_below(const PointDef& a, const PointDef& b, const PointDef& c, const PointDef& p, const PointDef& q) {
  return def_sign<5>({&a, &b, &c, &p, &q}, 3,
                     [&](auto& P) { return formulas::circumradius_length_diff(P[0], P[1], P[2], P[3], P[4]); });
}

int encroaches_segment(int dim, const PointDef& a, const PointDef& b, const PointDef& p) {
  const Staged r = dim == 2 ? staged_def<3, kSB2>({&a, &b, &p}, 2, kSegmentBall2)
                            : staged_def<3, kSB3>({&a, &b, &p}, 3, kSegmentBall3);
  count(Pred::EncroachesSegment, r.exact, r.dd);
  return -r.sign;
}

int encroaches_triangle(const PointDef& a, const PointDef& b, const PointDef& c, const PointDef& p) {
  const Staged r = encroaches_triangle_staged({&a, &b, &c, &p});
  count(Pred::EncroachesTriangle, r.exact, r.dd);
  return r.sign;
}

int orient2d_projected(const PointDef& a, const PointDef& b, const PointDef& c, int axis) {
  const PointDef A = project(a, axis), B = project(b, axis), C = project(c, axis);
  const Staged r = staged_def<3, kO2>({&A, &B, &C}, 2, kOrient2d);
  count(Pred::Orient2dProjected, r.exact, r.dd);
  return r.sign;
}

int incircle_projected(const PointDef& a, const PointDef& b, const PointDef& c, const PointDef& d, int axis) {
  return incircle(project(a, axis), project(b, axis), project(c, axis), project(d, axis));
}

}  // namespace incremesh
