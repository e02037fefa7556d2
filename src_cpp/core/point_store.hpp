// point_store.hpp: every vertex of a mesh, by id, with its exact definition.
//
// The combinatorial structures (triangulations, the mesher) only move vertex ids; this store
// knows what each id is (DESIGN.md section 2, STYLE.md point 2):
//   Input    the user's doubles (exact);
//   Segment  A + t (B - A), with A, B ids of input vertices (the end points of an input edge)
//            and t a double: exactly on the segment, hence on every face containing it;
//   Face     O + u (P - O) + v (Q - O), with O, P, Q ids of three fixed input vertices of a
//            face (its exact frame) and u, v doubles: exactly on the face's plane;
//   Volume   a tetrahedron circumcentre (or an interior point of a 2D mesh), rounded to
//            doubles: a free point, exact as stored.
// Input and Volume points are "explicit" (their doubles are their exact position). So is a
// segment or face point whose doubles happen to be its exact position: the store evaluates the
// definition with error-free transformations when the point is made (the ExactCheckF stage of
// filters.hpp) and, when nothing rounded, predicates take the point's doubles (the same exact
// value, a faster path). Axis-aligned inputs make most Steiner points of this sort; slanted
// faces keep theirs implicit. The definition is kept either way (segment_def, face_def).
// coords(i) holds rounded coordinates of every vertex (exact for inputs) for output, point
// location hints and constructions; predicates never use the rounded coordinates of an
// implicit point.
// Benchmark only, set_rounded_points(true): every segment and face point made afterwards is
// taken as explicit, its rounded doubles standing for it in every predicate (the definition
// and the kind are kept). This is the "same mesher with rounded points" that the cost of exact
// Steiner points is measured against (bench/bench_exact_points.py); its meshes are not
// exactly conforming and certify nothing (the 3D mesher keeps an exact twin store for its
// facet meshes: refine/engine.hpp, EngineOptions::rounded_points).
//
// The id-based predicates at the bottom take the fast inlined path when every argument is an
// input point, and build PointDefs otherwise.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/slot_array.hpp"
#include "predicates/predicates.hpp"

namespace incremesh {

enum class StoreStatus { Ok, NonFinite, OutOfRange, BadReference };

class PointStore {
 public:
  explicit PointStore(int dim) : dim_(dim) {}

  int dim() const { return dim_; }
  int size() const { return static_cast<int>(kind_.size()); }
  void reserve(int n);

  // Each add returns the new id; check_* tells whether a value is accepted (finite, |x| <= 2^100).
  // A segment or face point must be defined on input vertices (a frame of input points, so
  // that exactness never depends on another implicit point): otherwise the add refuses it and
  // returns -1.
  int add_input(const double* x);
  int add_volume_point(const double* x);
  int add_segment_point(int a, int b, double t);
  int add_face_point(int o, int p, int q, double u, double v);
  static StoreStatus check_value(double x);
  StoreStatus check_input(const double* x) const;

  PointKind kind(int i) const { return kind_[static_cast<size_t>(i)]; }
  const double* coords(int i) const { return &xyz_[static_cast<size_t>(i) * 3]; }
  // Segment points: (a, b, t); face points: (o, p, q, u, v). Undefined for other kinds.
  void segment_def(int i, int* a, int* b, double* t) const;
  void face_def(int i, int* o, int* p, int* q, double* u, double* v) const;
  PointDef def(int i) const;
  // The point's coordinates in the predicates' ErrF filter (predicates.hpp, FilterCoords):
  // its doubles with error 0 when explicit, otherwise kept from when it was made.
  void filter_coords(int i, FilterCoords* out) const;
  // An implicit point's coordinates in the double-double filter (DdF), kept from when it was
  // made: the definition evaluated in DdF (StoreDefs::dd_coords). false for explicit points.
  bool dd_coords(int i, DdF (&out)[3]) const;
  bool is_input(int i) const { return kind(i) == PointKind::Input; }
  // The stored doubles are the exact position (Input, Volume, or exactly representable).
  bool is_explicit(int i) const { return explicit_[static_cast<size_t>(i)] != 0; }

  // Degeneracies certified by the definitions alone (no arithmetic): every point lies on the
  // plane of one face frame (a face point of that frame, a frame vertex, or a segment point
  // between two frame vertices), resp. on the line of one segment point's end points (an end
  // point or a segment point of the same two). Exact: a face point is exactly on its frame's
  // plane, a segment point exactly on its line. false means "not known", not "not degenerate".
  template <int N>
  bool on_one_frame_plane(const int (&ids)[N]) const;
  template <int N>
  bool on_one_segment_line(const int (&ids)[N]) const;
  // Four of the five points on one face frame's plane by the same certificate: false when not
  // known; otherwise *tau is the index of the fifth (-1 when all five are on the plane), opq the
  // frame's vertices and st the four's frame coordinates (insphere_pos_on_frame, predicates.hpp).
  bool on_one_frame_plane_but_one(const int (&ids)[5], int* tau, int (&opq)[3], PointDef (&st)[4]) const;

  // Remove the most recently added points down to size n (abandoned Provisional insertions).
  void truncate(int n);

  // Benchmark only (see the header): round every later segment and face point.
  void set_rounded_points(bool on) { rounded_points_ = on; }
  bool rounded_points() const { return rounded_points_; }
  // Segment and face points whose doubles are not their exact position: the implicit ones,
  // or with rounded points the ones that were rounded.
  int64_t inexact_steiner() const { return inexact_steiner_; }

 private:
  struct SegmentRef {
    int32_t a, b;
    double t;
    FilterCoords fc;
    DdF dd[3];
  };
  struct FaceRef {
    int32_t o, p, q;
    double u, v;
    FilterCoords fc;
    DdF dd[3];
  };
  void push_steiner_exactness(bool exact);
  const FaceRef& face_ref(int i) const { return faces_[static_cast<size_t>(ref_[static_cast<size_t>(i)])]; }
  const SegmentRef& segment_ref(int i) const { return segs_[static_cast<size_t>(ref_[static_cast<size_t>(i)])]; }
  // Whether point i lies on frame f's plane by its definition (see on_one_frame_plane).
  bool on_frame(const FaceRef& f, int i) const;
  // The frame coordinates (s, t, 0) of a point on frame f's plane (on_frame(f, i)).
  PointDef frame_coords(const FaceRef& f, int i) const;
  int dim_;
  SlotArray<double> xyz_;  // 3 doubles per point (z = 0 in 2D); grows without copies
  std::vector<PointKind> kind_;
  std::vector<uint8_t> explicit_;  // 0 implicit, 1 exact doubles, 2 rounded (rounded_points_)
  std::vector<int32_t> ref_;  // index into segs_ / faces_ (or -1)
  std::vector<SegmentRef> segs_;
  std::vector<FaceRef> faces_;
  bool rounded_points_ = false;
  int64_t inexact_steiner_ = 0;
};

inline void PointStore::filter_coords(int i, FilterCoords* out) const {
  if (is_explicit(i)) {
    const double* x = coords(i);
    *out = FilterCoords{{x[0], x[1], x[2]}, {0, 0, 0}};
    return;
  }
  const size_t r = static_cast<size_t>(ref_[static_cast<size_t>(i)]);
  *out = kind(i) == PointKind::Segment ? segs_[r].fc : faces_[r].fc;
}

inline bool PointStore::dd_coords(int i, DdF (&out)[3]) const {
  if (is_explicit(i)) return false;
  const size_t r = static_cast<size_t>(ref_[static_cast<size_t>(i)]);
  const DdF* d = kind(i) == PointKind::Segment ? segs_[r].dd : faces_[r].dd;
  for (int k = 0; k < 3; ++k) out[k] = d[k];
  return true;
}

inline bool PointStore::on_frame(const FaceRef& f, int i) const {
  switch (kind(i)) {
    case PointKind::Face: {
      if (explicit_[static_cast<size_t>(i)] == 2) return false;  // rounded: off its plane
      const FaceRef& g = face_ref(i);
      return g.o == f.o && g.p == f.p && g.q == f.q;
    }
    case PointKind::Segment: {
      if (explicit_[static_cast<size_t>(i)] == 2) return false;
      const SegmentRef& g = segment_ref(i);
      return (g.a == f.o || g.a == f.p || g.a == f.q) && (g.b == f.o || g.b == f.p || g.b == f.q);
    }
    case PointKind::Input: return i == f.o || i == f.p || i == f.q;
    case PointKind::Volume: return false;
  }
  return false;
}

template <int N>
bool PointStore::on_one_frame_plane(const int (&ids)[N]) const {
  const FaceRef* frame = nullptr;
  for (const int i : ids)
    if (kind(i) == PointKind::Face) {
      frame = &face_ref(i);
      break;
    }
  if (!frame) return false;
  for (const int i : ids)
    if (!on_frame(*frame, i)) return false;
  return true;
}

template <int N>
bool PointStore::on_one_segment_line(const int (&ids)[N]) const {
  const SegmentRef* line = nullptr;
  for (const int i : ids)
    if (kind(i) == PointKind::Segment) {
      line = &segs_[static_cast<size_t>(ref_[static_cast<size_t>(i)])];
      break;
    }
  if (!line) return false;
  for (const int i : ids) {
    switch (kind(i)) {
      case PointKind::Segment: {
        const SegmentRef& g = segs_[static_cast<size_t>(ref_[static_cast<size_t>(i)])];
        if (!((g.a == line->a && g.b == line->b) || (g.a == line->b && g.b == line->a))) return false;
        break;
      }
      case PointKind::Input:
        if (i != line->a && i != line->b) return false;
        break;
      default: return false;
    }
  }
  return true;
}

// ---- predicates on vertex ids -------------------------------------------------------------
// When some argument is implicit, the filter stage reads the store's FilterCoords and the exact
// stages fetch definitions through StoreDefs (predicates.hpp).
class StoreDefs final : public DefSource {
 public:
  StoreDefs(const PointStore& s, const int* ids) : s_(s), ids_(ids) {}
  PointDef def(int j) const override { return s_.def(ids_[j]); }
  // def() gives explicit points as Input (PointStore::def), so the others are inexact.
  bool implicit_points_inexact() const override { return true; }
  bool dd_coords(int j, DdF (&out)[3]) const override { return s_.dd_coords(ids_[j], out); }

 private:
  const PointStore& s_;
  const int* ids_;
};
template <int N>
void load_filter_coords(const PointStore& s, const int (&ids)[N], FilterCoords (&out)[N]) {
  for (int j = 0; j < N; ++j) s.filter_coords(ids[j], &out[j]);
}
// f(filter coordinates, definition source) for the N vertex ids.
template <int N, class F>
int on_store(const PointStore& s, const int (&ids)[N], F f) {
  FilterCoords fc[N];
  load_filter_coords(s, ids, fc);
  return f(fc, StoreDefs(s, ids));
}

inline int orient2d(const PointStore& s, int a, int b, int c) {
  if (s.is_explicit(a) && s.is_explicit(b) && s.is_explicit(c)) return orient2d(s.coords(a), s.coords(b), s.coords(c));
  if (s.on_one_segment_line<3>({a, b, c})) {
    ++pred_stats(Pred::Orient2d).calls;  // collinear by the definitions
    return 0;
  }
  return on_store<3>(s, {a, b, c}, [](auto& f, const DefSource& d) { return orient2d(f, d); });
}
inline int orient3d(const PointStore& s, int a, int b, int c, int d) {
  if (s.is_explicit(a) && s.is_explicit(b) && s.is_explicit(c) && s.is_explicit(d))
    return orient3d(s.coords(a), s.coords(b), s.coords(c), s.coords(d));
  if (s.on_one_frame_plane<4>({a, b, c, d}) || s.on_one_segment_line<4>({a, b, c, d})) {
    ++pred_stats(Pred::Orient3d).calls;  // coplanar by the definitions
    return 0;
  }
  return on_store<4>(s, {a, b, c, d}, [](auto& f, const DefSource& g) { return orient3d(f, g); });
}
inline int incircle(const PointStore& s, int a, int b, int c, int d) {
  if (s.is_explicit(a) && s.is_explicit(b) && s.is_explicit(c) && s.is_explicit(d))
    return incircle(s.coords(a), s.coords(b), s.coords(c), s.coords(d));
  return on_store<4>(s, {a, b, c, d}, [](auto& f, const DefSource& g) { return incircle(f, g); });
}
inline int incircle_ccw(const PointStore& s, int a, int b, int c, int d) {
  if (s.is_explicit(a) && s.is_explicit(b) && s.is_explicit(c) && s.is_explicit(d))
    return incircle_ccw(s.coords(a), s.coords(b), s.coords(c), s.coords(d));
  return on_store<4>(s, {a, b, c, d}, [](auto& f, const DefSource& g) { return incircle_ccw(f, g); });
}
inline int insphere(const PointStore& s, int a, int b, int c, int d, int e) {
  if (s.is_explicit(a) && s.is_explicit(b) && s.is_explicit(c) && s.is_explicit(d) && s.is_explicit(e))
    return insphere(s.coords(a), s.coords(b), s.coords(c), s.coords(d), s.coords(e));
  return on_store<5>(s, {a, b, c, d, e}, [](auto& f, const DefSource& g) { return insphere(f, g); });
}
// Some point implicit; four on one frame's plane are decided by insphere_pos_on_frame.
int insphere_pos_implicit(const PointStore& s, const int (&ids)[5]);
inline int insphere_pos(const PointStore& s, int a, int b, int c, int d, int e) {
  if (s.is_explicit(a) && s.is_explicit(b) && s.is_explicit(c) && s.is_explicit(d) && s.is_explicit(e))
    return insphere_pos(s.coords(a), s.coords(b), s.coords(c), s.coords(d), s.coords(e));
  return insphere_pos_implicit(s, {a, b, c, d, e});
}
inline int encroaches_segment(const PointStore& s, int a, int b, int p) {
  if (s.is_explicit(a) && s.is_explicit(b) && s.is_explicit(p))
    return encroaches_segment(s.dim(), s.coords(a), s.coords(b), s.coords(p));
  const int dim = s.dim();
  return on_store<3>(s, {a, b, p}, [dim](auto& f, const DefSource& g) { return encroaches_segment(dim, f, g); });
}
inline int encroaches_triangle(const PointStore& s, int a, int b, int c, int p) {
  if (s.is_explicit(a) && s.is_explicit(b) && s.is_explicit(c) && s.is_explicit(p))
    return encroaches_triangle(s.coords(a), s.coords(b), s.coords(c), s.coords(p));
  return on_store<4>(s, {a, b, c, p}, [](auto& f, const DefSource& g) { return encroaches_triangle(f, g); });
}
inline int incircle_projected(const PointStore& s, int a, int b, int c, int d, int axis) {
  if (s.is_explicit(a) && s.is_explicit(b) && s.is_explicit(c) && s.is_explicit(d))
    return incircle_projected(s.coords(a), s.coords(b), s.coords(c), s.coords(d), axis);
  return on_store<4>(s, {a, b, c, d}, [axis](auto& f, const DefSource& g) { return incircle_projected(f, g, axis); });
}
inline int orient2d_projected(const PointStore& s, int a, int b, int c, int axis) {
  if (s.is_explicit(a) && s.is_explicit(b) && s.is_explicit(c))
    return orient2d_projected(s.coords(a), s.coords(b), s.coords(c), axis);
  if (s.on_one_segment_line<3>({a, b, c})) {
    ++pred_stats(Pred::Orient2dProjected).calls;  // collinear by the definitions
    return 0;
  }
  return on_store<3>(s, {a, b, c}, [axis](auto& f, const DefSource& g) { return orient2d_projected(f, g, axis); });
}

}  // namespace incremesh
