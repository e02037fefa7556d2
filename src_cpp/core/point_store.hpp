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
  bool is_input(int i) const { return kind(i) == PointKind::Input; }
  // The stored doubles are the exact position (Input, Volume, or exactly representable).
  bool is_explicit(int i) const { return explicit_[static_cast<size_t>(i)] != 0; }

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
  };
  struct FaceRef {
    int32_t o, p, q;
    double u, v;
  };
  void push_steiner_exactness(bool exact);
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

// ---- predicates on vertex ids -------------------------------------------------------------
inline int orient2d(const PointStore& s, int a, int b, int c) {
  if (s.is_explicit(a) && s.is_explicit(b) && s.is_explicit(c)) return orient2d(s.coords(a), s.coords(b), s.coords(c));
  return orient2d(s.def(a), s.def(b), s.def(c));
}
inline int orient3d(const PointStore& s, int a, int b, int c, int d) {
  if (s.is_explicit(a) && s.is_explicit(b) && s.is_explicit(c) && s.is_explicit(d))
    return orient3d(s.coords(a), s.coords(b), s.coords(c), s.coords(d));
  return orient3d(s.def(a), s.def(b), s.def(c), s.def(d));
}
inline int incircle(const PointStore& s, int a, int b, int c, int d) {
  if (s.is_explicit(a) && s.is_explicit(b) && s.is_explicit(c) && s.is_explicit(d))
    return incircle(s.coords(a), s.coords(b), s.coords(c), s.coords(d));
  return incircle(s.def(a), s.def(b), s.def(c), s.def(d));
}
inline int incircle_ccw(const PointStore& s, int a, int b, int c, int d) {
  if (s.is_explicit(a) && s.is_explicit(b) && s.is_explicit(c) && s.is_explicit(d))
    return incircle_ccw(s.coords(a), s.coords(b), s.coords(c), s.coords(d));
  return incircle_ccw(s.def(a), s.def(b), s.def(c), s.def(d));
}
inline int insphere(const PointStore& s, int a, int b, int c, int d, int e) {
  if (s.is_explicit(a) && s.is_explicit(b) && s.is_explicit(c) && s.is_explicit(d) && s.is_explicit(e))
    return insphere(s.coords(a), s.coords(b), s.coords(c), s.coords(d), s.coords(e));
  return insphere(s.def(a), s.def(b), s.def(c), s.def(d), s.def(e));
}
inline int insphere_pos(const PointStore& s, int a, int b, int c, int d, int e) {
  if (s.is_explicit(a) && s.is_explicit(b) && s.is_explicit(c) && s.is_explicit(d) && s.is_explicit(e))
    return insphere_pos(s.coords(a), s.coords(b), s.coords(c), s.coords(d), s.coords(e));
  return insphere_pos(s.def(a), s.def(b), s.def(c), s.def(d), s.def(e));
}
inline int encroaches_segment(const PointStore& s, int a, int b, int p) {
  if (s.is_explicit(a) && s.is_explicit(b) && s.is_explicit(p))
    return encroaches_segment(s.dim(), s.coords(a), s.coords(b), s.coords(p));
  return encroaches_segment(s.dim(), s.def(a), s.def(b), s.def(p));
}
inline int encroaches_triangle(const PointStore& s, int a, int b, int c, int p) {
  if (s.is_explicit(a) && s.is_explicit(b) && s.is_explicit(c) && s.is_explicit(p))
    return encroaches_triangle(s.coords(a), s.coords(b), s.coords(c), s.coords(p));
  return encroaches_triangle(s.def(a), s.def(b), s.def(c), s.def(p));
}
inline int incircle_projected(const PointStore& s, int a, int b, int c, int d, int axis) {
  if (s.is_explicit(a) && s.is_explicit(b) && s.is_explicit(c) && s.is_explicit(d))
    return incircle_projected(s.coords(a), s.coords(b), s.coords(c), s.coords(d), axis);
  return incircle_projected(s.def(a), s.def(b), s.def(c), s.def(d), axis);
}
inline int orient2d_projected(const PointStore& s, int a, int b, int c, int axis) {
  if (s.is_explicit(a) && s.is_explicit(b) && s.is_explicit(c))
    return orient2d_projected(s.coords(a), s.coords(b), s.coords(c), axis);
  return orient2d_projected(s.def(a), s.def(b), s.def(c), axis);
}

}  // namespace incremesh
