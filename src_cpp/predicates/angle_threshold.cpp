// angle_threshold.cpp: exact comparisons of input angles with a threshold (angle_threshold.hpp).
//
// Each comparison is evaluated first with the ErrF filter (filters.hpp: a running bound on the
// rounding error), then, when a sign the decision needs is not certified, in BigFloat (exact).
#include "predicates/angle_threshold.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "predicates/bigfloat.hpp"
#include "predicates/filters.hpp"
#include "predicates/point_eval.hpp"

namespace incremesh {

namespace {

using detail::num;

constexpr int kUnknown = 5;  // a sign the filter could not certify

// The angles in (0, 180) degrees whose cosine squared is rational: {degrees, p, q}, cos^2 = p / q.
constexpr double kRationalCos2[][3] = {{30, 3, 4},  {45, 1, 2},  {60, 1, 4}, {90, 0, 1},
                                       {120, 1, 4}, {135, 1, 2}, {150, 3, 4}};

int sgn(const ErrF& r) {
  const int s = certified_sign(r);
  return s == 0 ? kUnknown : s;  // the filter never certifies a zero
}
int sgn(const BigFloat& r) { return r.sign(); }

// Interval arithmetic in doubles, each bound moved one ulp outwards after rounding to nearest:
// the exact result of the operation on any values of the operands' intervals is inside.
struct Iv {
  double lo, hi;
};
double down(double x) { return std::nextafter(x, -HUGE_VAL); }
double up(double x) { return std::nextafter(x, HUGE_VAL); }
Iv iv_mul(const Iv& a, const Iv& b) {
  const double p[4] = {a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi};
  return {down(*std::min_element(p, p + 4)), up(*std::max_element(p, p + 4))};
}
Iv iv_add(const Iv& a, const Iv& b) { return {down(a.lo + b.lo), up(a.hi + b.hi)}; }
Iv iv_div(const Iv& a, double k) {  // k > 0, exact
  return {down(a.lo / k), up(a.hi / k)};
}

// cos x for x in [0, 4] enclosed: Taylor series at 0; after the last term added, the next
// term's magnitude bounds the remainder (Lagrange: |cos^(n)| <= 1).
Iv cos_enclosure(const Iv& x) {
  const Iv x2 = iv_mul(x, x);
  Iv term{1, 1}, sum{0, 0};
  for (int j = 0; j < 40; ++j) {
    sum = iv_add(sum, term);
    term = iv_div(iv_mul(term, x2), static_cast<double>((2 * j + 1) * (2 * j + 2)));
    term = {-term.hi, -term.lo};
  }
  const double r = std::max(std::fabs(term.lo), std::fabs(term.hi));
  return iv_add(sum, {-r, r});
}

// Inlined: each comparison's filter stage is a few dozen ErrF operations, which calls to
// these helpers (returning the two-double ErrF through memory) made several times dearer.
template <class T>
[[gnu::always_inline]] inline void diff(int dim, const double* a, const double* b, T* out) {
  const T* tag = nullptr;
  for (int k = 0; k < 3; ++k) out[k] = k < dim ? num(a[k], tag) - num(b[k], tag) : num(0.0, tag);
}
template <class T>
[[gnu::always_inline]] inline T dot(const T* a, const T* b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
template <class T>
[[gnu::always_inline]] inline void cross(const T* a, const T* b, T* out) {
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}

}  // namespace

AngleThreshold::AngleThreshold(double degrees) : deg_(degrees) {
  for (const auto& r : kRationalCos2)
    if (degrees == r[0]) {
      rational_ = true;
      p_ = r[1];
      q_ = r[2];
    }
  if (!rational_ && degrees > 0 && degrees < 180) {
    // pi is between the double below it and the next one up.
    const Iv pi{0x1.921fb54442d18p+1, 0x1.921fb54442d19p+1};
    const Iv x = iv_div(iv_mul({degrees, degrees}, pi), 180.0);
    const Iv c = cos_enclosure(x);
    Iv c2;
    if (c.lo >= 0) c2 = {down(c.lo * c.lo), up(c.hi * c.hi)};
    else if (c.hi <= 0) c2 = {down(c.hi * c.hi), up(c.lo * c.lo)};
    else c2 = {0.0, up(std::max(c.lo * c.lo, c.hi * c.hi))};
    lo_ = std::max(0.0, c2.lo);
    hi_ = std::min(1.0, c2.hi);
  }
}

namespace {

// sign(phi - theta) where cos phi = c / sqrt(D), D > 0 (kUnknown: a needed sign is uncertain).
template <class T>
int cos_form(double deg, bool rational, double p, double q, double lo, double hi, const T& c, const T& D) {
  const T* tag = nullptr;
  const T c2 = c * c;
  if (deg <= 0 || deg >= 180) {
    if (deg != 0 && deg != 180) return deg < 0 ? 1 : -1;
    const int sc = sgn(c), se = sgn(c2 - D);
    if (sc == kUnknown || (se == kUnknown && sc == (deg == 0 ? 1 : -1))) return kUnknown;
    const bool equal = sc == (deg == 0 ? 1 : -1) && se == 0;
    return equal ? 0 : (deg == 0 ? 1 : -1);
  }
  const int sc = sgn(c);
  if (sc == kUnknown) return kUnknown;
  if (deg == 90) return -sc;
  // dir: sign(phi - theta) = dir * sign(c^2 - cos^2(theta) D) once c has the sign of cos theta.
  int dir;
  if (deg < 90) {
    if (sc <= 0) return 1;
    dir = -1;
  } else {
    if (sc >= 0) return -1;
    dir = 1;
  }
  if (rational) {
    const int s = sgn(num(q, tag) * c2 - num(p, tag) * D);
    return s == kUnknown ? kUnknown : dir * s;
  }
  const int below = sgn(c2 - num(lo, tag) * D);
  if (below == kUnknown) return kUnknown;
  if (below < 0) return -dir;
  const int above = sgn(c2 - num(hi, tag) * D);
  if (above == kUnknown) return kUnknown;
  if (above > 0) return dir;
  // Inside the enclosure: phi may still be one of the angles of rational cos^2 (exactly),
  // then it compares with theta as those numbers do.
  if (!std::is_same<T, BigFloat>::value) return kUnknown;
  for (const auto& r : kRationalCos2)
    if (r[0] > 0 && r[0] < 180 && sc == (r[0] < 90 ? 1 : (r[0] > 90 ? -1 : 0)) &&
        sgn(num(r[2], tag) * c2 - num(r[1], tag) * D) == 0)
      return r[0] > deg ? 1 : -1;
  return kAngleUndecided;
}

// sign(psi - theta) for psi in [0, 90] with sin^2 psi = s2 / D.
template <class T>
int sin_form(double deg, bool rational, double p, double q, double lo, double hi, const T& s2, const T& D) {
  const T* tag = nullptr;
  const int zs = sgn(s2);
  if (zs == kUnknown) return kUnknown;
  if (deg <= 0) return (deg == 0 && zs == 0) ? 0 : 1;
  if (zs == 0) return -1;  // psi = 0 < theta
  if (deg > 90) return -1;
  if (deg == 90) {
    const int s = sgn(s2 - D);
    return s == kUnknown ? kUnknown : (s == 0 ? 0 : -1);
  }
  // sin^2 theta = 1 - cos^2 theta: (q - p) / q, or within [1 - hi, 1 - lo] (rounded outwards)
  if (rational) {
    const int s = sgn(num(q, tag) * s2 - num(q - p, tag) * D);
    return s;
  }
  const double slo = std::max(0.0, down(1.0 - hi)), shi = std::min(1.0, up(1.0 - lo));
  const int below = sgn(s2 - num(slo, tag) * D);
  if (below == kUnknown) return kUnknown;
  if (below < 0) return -1;
  const int above = sgn(s2 - num(shi, tag) * D);
  if (above == kUnknown) return kUnknown;
  if (above > 0) return 1;
  if (!std::is_same<T, BigFloat>::value) return kUnknown;
  for (const auto& r : kRationalCos2)  // psi = 30, 45 or 60 degrees exactly?
    if (r[0] > 0 && r[0] < 90 && sgn(num(r[2], tag) * s2 - num(r[2] - r[1], tag) * D) == 0)
      return r[0] > deg ? 1 : -1;
  return kAngleUndecided;
}

// The filter, then exact: f(tag) returns the decision for the number type of tag.
template <class F>
int staged(const F& f) {
  const int s = f(static_cast<const ErrF*>(nullptr));
  if (s != kUnknown) return s;
  return f(static_cast<const BigFloat*>(nullptr));
}

}  // namespace

int AngleThreshold::compare_at(int dim, const double* z, const double* x, const double* y) const {
  return staged([&](auto tag) {
    using T = std::remove_const_t<std::remove_pointer_t<decltype(tag)>>;
    T a[3], b[3];
    diff(dim, x, z, a);
    diff(dim, y, z, b);
    return cos_form(deg_, rational_, p_, q_, lo_, hi_, dot(a, b), dot(a, a) * dot(b, b));
  });
}

int AngleThreshold::compare_to_plane(const double* o, const double* p, const double* q, const double* z,
                                     const double* x) const {
  return staged([&](auto tag) {
    using T = std::remove_const_t<std::remove_pointer_t<decltype(tag)>>;
    T u[3], w[3], n[3], d[3];
    diff(3, p, o, u);
    diff(3, q, o, w);
    cross(u, w, n);
    diff(3, x, z, d);
    const T s = dot(d, n);
    return sin_form(deg_, rational_, p_, q_, lo_, hi_, s * s, dot(n, n) * dot(d, d));
  });
}

namespace {

// FilterVector from and to the filter's numbers: the squared length is dot(a, a), as the direct
// forms compute it.
AngleThreshold::FilterVector keep(const ErrF (&a)[3]) {
  const ErrF aa = dot(a, a);
  AngleThreshold::FilterVector f;
  for (int k = 0; k < 3; ++k) f.v[k] = a[k].v, f.err[k] = a[k].e;
  f.len2 = aa.v, f.len2_err = aa.e;
  return f;
}
void load(const AngleThreshold::FilterVector& f, ErrF (&a)[3], ErrF* len2) {
  for (int k = 0; k < 3; ++k) a[k] = {f.v[k], f.err[k]};
  *len2 = {f.len2, f.len2_err};
}

}  // namespace

AngleThreshold::Ray AngleThreshold::ray(int dim, const double* z, const double* x) {
  ErrF a[3];
  diff(dim, x, z, a);
  return {dim, z, x, keep(a)};
}

int AngleThreshold::compare_at(const Ray& r, const Ray& s) const {
  // compare_at()'s filter stage with each ray's part done: the same ErrF operations in the same
  // order on the same values.
  ErrF a[3], b[3], aa, bb;
  load(r.a, a, &aa);
  load(s.a, b, &bb);
  const int c = cos_form(deg_, rational_, p_, q_, lo_, hi_, dot(a, b), aa * bb);
  if (c != kUnknown) return c;
  return compare_at(r.dim, r.z, r.x, s.x);  // (the filter again, then exact)
}

AngleThreshold::Plane AngleThreshold::plane(const double* o, const double* p, const double* q) {
  ErrF u[3], w[3], n[3];
  diff(3, p, o, u);
  diff(3, q, o, w);
  cross(u, w, n);
  return {o, p, q, keep(n)};
}

int AngleThreshold::compare_to_plane(const Plane& pl, const double* z, const double* x) const {
  // compare_to_plane()'s filter stage with the plane's part done: the same ErrF operations in
  // the same order on the same values.
  ErrF n[3], nn, d[3];
  load(pl.n, n, &nn);
  diff(3, x, z, d);
  const ErrF s = dot(d, n);
  const int r = sin_form(deg_, rational_, p_, q_, lo_, hi_, s * s, nn * dot(d, d));
  if (r != kUnknown) return r;
  return compare_to_plane(pl.o, pl.p, pl.q, z, x);  // (the filter again, then exact)
}

int AngleThreshold::compare_dihedral(const double* o1, const double* p1, const double* q1, int s1,
                                     const double* o2, const double* p2, const double* q2, int s2,
                                     const double* a, const double* b) const {
  return staged([&](auto tag) {
    using T = std::remove_const_t<std::remove_pointer_t<decltype(tag)>>;
    T u[3], w[3], n1[3], n2[3], d[3], m1[3], m2[3];
    diff(3, b, a, d);
    diff(3, p1, o1, u);
    diff(3, q1, o1, w);
    cross(u, w, n1);
    diff(3, p2, o2, u);
    diff(3, q2, o2, w);
    cross(u, w, n2);
    cross(n1, d, m1);
    cross(n2, d, m2);
    T c = dot(m1, m2);
    if (s1 * s2 < 0) c = -c;
    return cos_form(deg_, rational_, p_, q_, lo_, hi_, c, dot(m1, m1) * dot(m2, m2));
  });
}

}  // namespace incremesh
