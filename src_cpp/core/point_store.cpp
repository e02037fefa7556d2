// point_store.cpp: the vertex store (point_store.hpp).
#include "core/point_store.hpp"

#include <cmath>

#include "predicates/point_eval.hpp"

namespace incremesh {

void PointStore::reserve(int n) {
  xyz_.reserve(static_cast<size_t>(n) * 3);
  kind_.reserve(static_cast<size_t>(n));
  explicit_.reserve(static_cast<size_t>(n));
  ref_.reserve(static_cast<size_t>(n));
}

StoreStatus PointStore::check_value(double x) {
  if (!std::isfinite(x)) return StoreStatus::NonFinite;
  if (std::fabs(x) > kMaxAbs) return StoreStatus::OutOfRange;
  return StoreStatus::Ok;
}

StoreStatus PointStore::check_input(const double* x) const {
  for (int i = 0; i < dim_; ++i) {
    const StoreStatus s = check_value(x[i]);
    if (s != StoreStatus::Ok) return s;
  }
  return StoreStatus::Ok;
}

int PointStore::add_input(const double* x) {
  const int id = size();
  const double c[3] = {x[0], dim_ > 1 ? x[1] : 0.0, dim_ > 2 ? x[2] : 0.0};
  xyz_.append(c, 3);
  kind_.push_back(PointKind::Input);
  explicit_.push_back(1);
  ref_.push_back(-1);
  return id;
}

int PointStore::add_volume_point(const double* x) {
  const int id = add_input(x);
  kind_.back() = PointKind::Volume;
  return id;
}

void PointStore::push_steiner_exactness(bool exact) {
  if (!exact) ++inexact_steiner_;
  explicit_.push_back(exact ? 1 : (rounded_points_ ? 2 : 0));
}

int PointStore::add_segment_point(int a, int b, double t) {
  if (a < 0 || b < 0 || a >= size() || b >= size() || !is_input(a) || !is_input(b)) return -1;
  const int id = size();
  segs_.push_back({a, b, t, FilterCoords{}, {}});
  // Compute before pushing: push_back may reallocate xyz_, which A and B point into.
  const double* A = coords(a);
  const double* B = coords(b);
  double x[3] = {0, 0, 0};
  bool exact = true;
  for (int i = 0; i < dim_; ++i) {
    const ExactCheckF r = ExactCheckF{A[i], true} + ExactCheckF{t, true} * (ExactCheckF{B[i], true} - ExactCheckF{A[i], true});
    x[i] = r.v;
    exact = exact && r.exact;
  }
  const PointDef def = PointDef::segment(A, B, t, dim_);
  segs_.back().fc = incremesh::filter_coords(def, dim_);
  detail::load_def(def, dim_, segs_.back().dd);
  xyz_.append(x, 3);
  kind_.push_back(PointKind::Segment);
  push_steiner_exactness(exact);
  ref_.push_back(static_cast<int32_t>(segs_.size() - 1));
  return id;
}

int PointStore::add_face_point(int o, int p, int q, double u, double v) {
  for (const int w : {o, p, q})
    if (w < 0 || w >= size() || !is_input(w)) return -1;
  const int id = size();
  faces_.push_back({o, p, q, u, v, FilterCoords{}, {}});
  const double* O = coords(o);
  const double* P = coords(p);
  const double* Q = coords(q);
  double x[3] = {0, 0, 0};
  bool exact = true;
  for (int i = 0; i < dim_; ++i) {
    const ExactCheckF Oi{O[i], true};
    const ExactCheckF r = Oi + ExactCheckF{u, true} * (ExactCheckF{P[i], true} - Oi) +
                          ExactCheckF{v, true} * (ExactCheckF{Q[i], true} - Oi);
    x[i] = r.v;
    exact = exact && r.exact;
  }
  const PointDef def = PointDef::face(O, P, Q, u, v, dim_);
  faces_.back().fc = incremesh::filter_coords(def, dim_);
  detail::load_def(def, dim_, faces_.back().dd);
  xyz_.append(x, 3);
  kind_.push_back(PointKind::Face);
  push_steiner_exactness(exact);
  ref_.push_back(static_cast<int32_t>(faces_.size() - 1));
  return id;
}

void PointStore::segment_def(int i, int* a, int* b, double* t) const {
  const SegmentRef& s = segs_[static_cast<size_t>(ref_[static_cast<size_t>(i)])];
  *a = s.a;
  *b = s.b;
  *t = s.t;
}

void PointStore::face_def(int i, int* o, int* p, int* q, double* u, double* v) const {
  const FaceRef& f = faces_[static_cast<size_t>(ref_[static_cast<size_t>(i)])];
  *o = f.o;
  *p = f.p;
  *q = f.q;
  *u = f.u;
  *v = f.v;
}

PointDef PointStore::def(int i) const {
  if (is_explicit(i)) return PointDef::input(coords(i), dim_);  // its doubles are exact
  switch (kind(i)) {
    case PointKind::Input:
    case PointKind::Volume: return PointDef::input(coords(i), dim_);
    case PointKind::Segment: {
      const SegmentRef& s = segs_[static_cast<size_t>(ref_[static_cast<size_t>(i)])];
      return PointDef::segment(coords(s.a), coords(s.b), s.t, dim_);
    }
    case PointKind::Face: {
      const FaceRef& f = faces_[static_cast<size_t>(ref_[static_cast<size_t>(i)])];
      return PointDef::face(coords(f.o), coords(f.p), coords(f.q), f.u, f.v, dim_);
    }
  }
  return PointDef{};
}

PointDef PointStore::frame_coords(const FaceRef& f, int i) const {
  if (kind(i) == PointKind::Face) {
    const FaceRef& g = face_ref(i);
    const double st[3] = {g.u, g.v, 0};
    return PointDef::input(st, 3);
  }
  if (kind(i) == PointKind::Segment) {
    const SegmentRef& g = segment_ref(i);
    const PointDef a = frame_coords(f, g.a), b = frame_coords(f, g.b);
    return PointDef::segment(a.x, b.x, g.t, 3);
  }
  const double st[3] = {i == f.p ? 1.0 : 0.0, i == f.q && i != f.p ? 1.0 : 0.0, 0};  // o, p or q
  return PointDef::input(st, 3);
}

bool PointStore::on_one_frame_plane_but_one(const int (&ids)[5], int* tau, int (&opq)[3], PointDef (&st)[4]) const {
  // The frame of the first face point holds all but at most one of the points, or else that
  // face point is the one off the plane and the others must share the next face point's frame.
  int first = 0;
  while (first < 5 && kind(ids[first]) != PointKind::Face) ++first;
  if (first == 5) return false;
  const FaceRef* f = &face_ref(ids[first]);
  int off = -1, n_off = 0;
  for (int j = 0; j < 5; ++j)
    if (!on_frame(*f, ids[j])) {
      off = j;
      ++n_off;
    }
  if (n_off > 1) {
    int next = first + 1;
    while (next < 5 && kind(ids[next]) != PointKind::Face) ++next;
    if (next == 5) return false;
    f = &face_ref(ids[next]);
    for (int j = 0; j < 5; ++j)
      if (j != first && !on_frame(*f, ids[j])) return false;
    off = first;
    n_off = 1;
  }
  if (n_off == 0) {
    *tau = -1;
    return true;
  }
  *tau = off;
  opq[0] = f->o;
  opq[1] = f->p;
  opq[2] = f->q;
  for (int j = 0, k = 0; j < 5; ++j)
    if (j != off) st[k++] = frame_coords(*f, ids[j]);
  return true;
}

int insphere_pos_implicit(const PointStore& s, const int (&ids)[5]) {
  FilterCoords fc[5];
  load_filter_coords(s, ids, fc);
  if (const int r = insphere_pos_semi_static(fc)) {
    ++pred_stats(Pred::Insphere).calls;
    return r;
  }
  if (const int r = insphere_pos_filter(fc)) {
    ++pred_stats(Pred::Insphere).calls;
    return r;
  }
  int tau = 0, opq[3];
  PointDef st[4];
  if (!s.on_one_frame_plane_but_one(ids, &tau, opq, st)) return insphere_pos_after_filter(StoreDefs(s, ids));
  if (tau < 0) {
    ++pred_stats(Pred::Insphere).calls;  // five points of one plane: the lifted determinant vanishes
    return 0;
  }
  return on_store<4>(s, {opq[0], opq[1], opq[2], ids[tau]},
                     [&](auto& f, const DefSource& g) { return insphere_pos_on_frame(f, g, st, tau); });
}

void PointStore::truncate(int n) {
  while (size() > n) {
    const PointKind k = kind_.back();
    if (k == PointKind::Segment) segs_.pop_back();
    if (k == PointKind::Face) faces_.pop_back();
    if ((k == PointKind::Segment || k == PointKind::Face) && explicit_.back() != 1) --inexact_steiner_;
    kind_.pop_back();
    explicit_.pop_back();
    ref_.pop_back();
    xyz_.resize(xyz_.size() - 3);
  }
}

}  // namespace incremesh
