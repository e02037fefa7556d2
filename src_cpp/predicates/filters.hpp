// filters.hpp: the two floating-point filter number types of the predicate layer.
//
// Both evaluate a predicate's polynomial in binary64 (round to nearest, every operation
// rounded once: the library is compiled with -ffp-contract=off, see CMakeLists.txt) and
// carry what is needed to bound the rounding error, so that the sign of the computed value
// is certified whenever |value| exceeds the bound. When it does not, the caller falls back
// to the exact stage (bigfloat.hpp).
//
// StaticF: the semi-static filter for predicates on input points (plain doubles).
// ---------------------------------------------------------------------------------
// Carries the computed value v and the computed "permanent" p (the same expression tree
// evaluated with every leaf replaced by its absolute value and every subtraction by an
// addition). k, the largest number of rounded operations that any monomial of the expanded
// expression passes through, is a compile-time constant of each formula (depth_of below):
// leaves are differences of two inputs (one rounding, k = 1); a product has
// k = k_a + k_b + 1, a sum k = max(k_a, k_b) + 1.
//
// Bound (forward error analysis, Higham's gamma notation, u = 2^-53): every monomial of the
// computed value equals the exact monomial times a product of at most k factors (1 + d_i),
// |d_i| <= u, so |fl(E) - E| <= gamma_k P, with P the exact permanent and
// gamma_k = k u / (1 - k u). The computed permanent satisfies p >= (1 - gamma_k) P (sums
// and products of non-negative numbers), hence |fl(E) - E| <= gamma_k / (1 - gamma_k) p
// <= (k + 1) u p for k <= 1000; one more u covers the rounding of the bound product and one
// more its sum with the underflow term. Underflow: with gradual underflow a sum or difference
// is exact when its result is subnormal, and a product errs by at most 2^-1075 beyond u|v|.
// For inputs of magnitude <= MAX_ABS = 2^100 and polynomials of degree <= 6 in input
// differences (the highest is encroaches_triangle), such an error is multiplied on its way to
// the root by cofactors of magnitude at most 2^(4 * 101 + 12) and there are fewer than 2^9
// product nodes, so all underflow contributions together are below 2^-650 < kUnderflowBound.
// The certified test is therefore  |v| > (k + 3) u p + 2^-600.
//
// ErrF: the dynamic filter for predicates on implicit points (segment and face points).
// ---------------------------------------------------------------------------------
// Carries v and an upper bound e on |v - exact| that each operation updates:
//   x +- y : e = e_x + e_y + u |v|                      (exact rounding bound of a sum)
//   x * y  : e = |x| e_y + |y| e_x + e_x e_y + u |v|   (+ 2^-1075 for an underflowed product)
//   x / y  : e = (e_x + |v| e_y) / (|y| - e_y) + u |v|  (only when |y| > e_y)
// and every node adds kTiny = 2^-1070 so that the (at most four) roundings of its own bound
// computation that may underflow are covered where they happen. The bound computations are
// rounded too, each underestimating by a factor of at most (1 - u); a predicate's tree has
// far fewer than 2^12 of them in a chain, so the final test inflates e by (1 + 2^-40):
//   |v| > e (1 + 2^-40).
// Infinite or NaN values (overflow) never certify a sign and go to the exact stage.
//
// DdF: the same dynamic filter carried in double-double precision (third stage).
// ---------------------------------------------------------------------------------
// For implicit points that are nearly degenerate but not exactly so (points of a slanted
// facet that would be cocircular on an axis-aligned one: their insphere value is a few units
// in the last place of its terms, below ErrF's bound). A value is the unevaluated sum
// hi + lo of two doubles, carried with a bound e on |hi + lo - exact| that each operation
// updates from error-free transformations (Knuth's two-sum, Dekker's two-product) and the
// rounding bounds of the few operations that are rounded:
//   x +- y : (s, r) = two_sum(x.hi, +-y.hi) exactly; t = x.lo +- y.lo and w = r + t rounded
//            (each off by at most u times its computed magnitude; sums that underflow are
//            exact); result two_sum(s, w), again exact: e = e_x + e_y + u (|t| + |w|).
//   x * y  : (p, r) = two_product(x.hi, y.hi) exactly (Dekker's conditions of ExactCheckF
//            below; when they fail, e is infinite and the stage gives up); the cross terms
//            c1 = x.hi y.lo, c2 = x.lo y.hi, c3 = x.lo y.lo and their sums c = (c1 + c2) + c3,
//            w = r + c are rounded, each product off by at most u |computed| + 2^-1075, each
//            sum by u |computed|; result two_sum(p, w).
//            e = |x| e_y + |y| e_x + e_x e_y + u (|c1| + |c2| + |c3| + |c1 + c2| + |c| + |w|)
//                + 4 kTinyAbs, with |x| = |x.hi| + |x.lo|.
// The bound's own roundings are covered as for ErrF (final inflation by 1 + 2^-40, kTinyAbs
// per node). The value's sign is certified when |hi| (1 - 2^-50) > e (1 + 2^-40): a two_sum
// result has |lo| <= u |hi| (and hi = 0 only when lo = 0), so |hi + lo| >= |hi| (1 - u).
// Non-finite values never certify. The relative precision is about 2^-100 instead of 2^-50,
// at roughly ten times ErrF's cost and a small fraction of BigFloat's.
#pragma once

#include <algorithm>
#include <cmath>
#include <type_traits>

namespace incremesh {

constexpr double kUnitRoundoff = 0x1p-53;  // u
constexpr double kUnderflowBound = 0x1p-600;
constexpr double kMaxAbs = 0x1p100;  // largest accepted |coordinate| and |parameter|

// An input coordinate (exact). Only differences of inputs are formed from it, giving the
// StaticF leaves.
struct SFIn {
  double v;
};
struct StaticF {
  double v;  // computed value
  double p;  // computed permanent
};

// A "tight" value: its permanent equals its own absolute value, so it need not be stored.
// Differences of inputs are tight, and so is a product of tight values, because rounding is
// symmetric: fl(|a| |b|) = |fl(a b)|. Only sums of non-leaf terms need an explicit permanent.
struct Tight {
  double v;
};

inline SFIn sf_input(double x) { return {x}; }
inline Tight operator-(const SFIn& a, const SFIn& b) { return {a.v - b.v}; }
inline Tight operator*(const Tight& a, const Tight& b) { return {a.v * b.v}; }
inline Tight operator-(const Tight& a) { return {-a.v}; }
inline StaticF loosen(const Tight& a) { return {a.v, std::fabs(a.v)}; }
inline const StaticF& loosen(const StaticF& a) { return a; }
template <class X>
constexpr bool kIsStatic = std::is_same<X, Tight>::value || std::is_same<X, StaticF>::value;
template <class A, class B, class = std::enable_if_t<kIsStatic<A> && kIsStatic<B>>>
inline StaticF operator+(const A& a, const B& b) {
  const StaticF x = loosen(a), y = loosen(b);
  return {x.v + y.v, x.p + y.p};
}
template <class A, class B, class = std::enable_if_t<kIsStatic<A> && kIsStatic<B>>>
inline StaticF operator-(const A& a, const B& b) {
  const StaticF x = loosen(a), y = loosen(b);
  return {x.v - y.v, x.p + y.p};
}
inline StaticF operator*(const StaticF& a, const StaticF& b) { return {a.v * b.v, a.p * b.p}; }
inline StaticF operator*(const StaticF& a, const Tight& b) { return {a.v * b.v, a.p * std::fabs(b.v)}; }
inline StaticF operator*(const Tight& a, const StaticF& b) { return {a.v * b.v, std::fabs(a.v) * b.p}; }
inline StaticF operator-(const StaticF& a) { return {-a.v, a.p}; }

// The depth k of a formula (max rounded operations per monomial), computed at compile time by
// evaluating the same template in this type: leaves (differences of inputs) have k = 1, a
// product k_a + k_b + 1, a sum or difference max(k_a, k_b) + 1.
struct DepthIn {};
struct Depth {
  int k;
};
constexpr Depth operator-(DepthIn, DepthIn) { return {1}; }
constexpr Depth operator+(Depth a, Depth b) { return {(a.k > b.k ? a.k : b.k) + 1}; }
constexpr Depth operator-(Depth a, Depth b) { return {(a.k > b.k ? a.k : b.k) + 1}; }
constexpr Depth operator*(Depth a, Depth b) { return {a.k + b.k + 1}; }
constexpr Depth operator-(Depth a) { return a; }

// Depth of formula f over N points (f takes an array of N points of 3 coordinates).
template <int N, class F>
constexpr int depth_of(F f) {
  DepthIn P[N][3] = {};
  return f(P).k;
}

// +1/-1 when certified, 0 when the filter cannot decide; k from depth_of.
inline int certified_sign(const StaticF& r, int k) {
  const double bound = r.p * (static_cast<double>(k + 3) * kUnitRoundoff) + kUnderflowBound;
  // One well-predicted branch, then a branch-free sign (false for NaN).
  if (std::fabs(r.v) > bound) return (r.v > 0) - (r.v < 0);
  return 0;
}
inline int certified_sign(const Tight& r, int k) { return certified_sign(loosen(r), k); }

struct ErrF {
  double v;  // computed value
  double e;  // bound on |v - exact value|
};

constexpr double kTinyAbs = 0x1p-1070;  // 16 times the least subnormal

inline ErrF ef_input(double x) { return {x, 0.0}; }
inline ErrF operator+(const ErrF& a, const ErrF& b) {
  const double v = a.v + b.v;
  return {v, a.e + b.e + kUnitRoundoff * std::fabs(v) + kTinyAbs};
}
inline ErrF operator-(const ErrF& a, const ErrF& b) {
  const double v = a.v - b.v;
  return {v, a.e + b.e + kUnitRoundoff * std::fabs(v) + kTinyAbs};
}
inline ErrF operator*(const ErrF& a, const ErrF& b) {
  const double v = a.v * b.v;
  return {v, std::fabs(a.v) * b.e + std::fabs(b.v) * a.e + a.e * b.e + kUnitRoundoff * std::fabs(v) +
                 kTinyAbs};
}
inline ErrF operator-(const ErrF& a) { return {-a.v, a.e}; }
// Division (constructions only). Returns an infinite bound when the divisor's interval holds 0.
inline ErrF operator/(const ErrF& a, const ErrF& b) {
  const double v = a.v / b.v;
  const double room = std::fabs(b.v) - b.e;
  if (!(room > 0.0)) return {v, HUGE_VAL};
  return {v, (a.e + std::fabs(v) * b.e) / room * (1.0 + 4 * kUnitRoundoff) + kUnitRoundoff * std::fabs(v) +
                 kTinyAbs};
}

// ExactCheckF: the second stage. Evaluates the same polynomial in plain doubles but verifies,
// operation by operation, that nothing was rounded: a sum's rounding error is recovered exactly
// by Knuth's two-sum, a product's by Dekker's two-product (valid when no factor exceeds 2^995
// in magnitude and the product is 0 with a zero factor or at least 2^-969, so that neither the
// splitting overflows nor the partial products underflow). If every operation was exact, the
// computed value IS the exact value and its sign is certified. This decides the degenerate
// cases of grid and other low-bit inputs (integers, dyadic coordinates) at a fraction of the
// cost of the arbitrary-precision stage; anything else falls through to BigFloat.
struct ExactCheckF {
  double v;
  bool exact;
};

inline ExactCheckF xf_input(double x) { return {x, true}; }
[[gnu::always_inline]] inline bool two_sum_exact(double a, double b, double s) {
  const double bv = s - a;
  const double av = s - bv;
  return ((a - av) + (b - bv)) == 0.0;
}
[[gnu::always_inline]] inline bool two_product_exact(double a, double b, double p) {
  if (!(std::fabs(a) <= 0x1p995) || !(std::fabs(b) <= 0x1p995)) return false;
  if (p == 0.0) return a == 0.0 || b == 0.0;
  if (!(std::fabs(p) >= 0x1p-969)) return false;
  constexpr double kSplit = 134217729.0;  // 2^27 + 1
  const double ca = kSplit * a, ah = ca - (ca - a), al = a - ah;
  const double cb = kSplit * b, bh = cb - (cb - b), bl = b - bh;
  const double err = ((ah * bh - p) + ah * bl + al * bh) + al * bl;
  return err == 0.0;
}
[[gnu::always_inline]] inline ExactCheckF operator+(const ExactCheckF& a, const ExactCheckF& b) {
  const double s = a.v + b.v;
  return {s, a.exact && b.exact && std::isfinite(s) && two_sum_exact(a.v, b.v, s)};
}
[[gnu::always_inline]] inline ExactCheckF operator-(const ExactCheckF& a, const ExactCheckF& b) {
  const double s = a.v - b.v;
  return {s, a.exact && b.exact && std::isfinite(s) && two_sum_exact(a.v, -b.v, s)};
}
[[gnu::always_inline]] inline ExactCheckF operator*(const ExactCheckF& a, const ExactCheckF& b) {
  const double p = a.v * b.v;
  return {p, a.exact && b.exact && two_product_exact(a.v, b.v, p)};
}
inline ExactCheckF operator-(const ExactCheckF& a) { return {-a.v, a.exact}; }
// +1/-1/0 when every operation was exact (0 is then a certified zero); kUndecided otherwise.
constexpr int kUndecided = 2;
inline int certified_sign(const ExactCheckF& r) {
  if (!r.exact) return kUndecided;
  return (r.v > 0) - (r.v < 0);
}

inline double final_bound(const ErrF& r) { return r.e * (1.0 + 0x1p-40); }

inline int certified_sign(const ErrF& r) {
  const double bound = final_bound(r);
  if (std::fabs(r.v) > bound) return (r.v > 0) - (r.v < 0);  // false for NaN and an infinite bound
  return 0;
}

// ---- DdF (see the header) ---------------------------------------------------------------
struct DdF {
  double hi, lo;  // value hi + lo (hi + lo is a two_sum result: |lo| <= u |hi|)
  double e;       // bound on |hi + lo - exact value|
};

[[gnu::always_inline]] inline void two_sum(double a, double b, double& s, double& r) {
  s = a + b;
  const double bv = s - a;
  const double av = s - bv;
  r = (a - av) + (b - bv);
}
// Dekker's product; false (nothing written) when its exactness conditions fail.
[[gnu::always_inline]] inline bool two_product(double a, double b, double& p, double& r) {
  p = a * b;
  if (!(std::fabs(a) <= 0x1p995) || !(std::fabs(b) <= 0x1p995)) return false;
  if (p == 0.0) {
    r = 0.0;
    return a == 0.0 || b == 0.0;
  }
  if (!(std::fabs(p) >= 0x1p-969)) return false;
  constexpr double kSplit = 134217729.0;  // 2^27 + 1
  const double ca = kSplit * a, ah = ca - (ca - a), al = a - ah;
  const double cb = kSplit * b, bh = cb - (cb - b), bl = b - bh;
  r = ((ah * bh - p) + ah * bl + al * bh) + al * bl;
  return true;
}

inline DdF dd_input(double x) { return {x, 0.0, 0.0}; }
[[gnu::always_inline]] inline DdF dd_add(const DdF& a, double bhi, double blo, double be) {
  double s, r;
  two_sum(a.hi, bhi, s, r);
  const double t = a.lo + blo;
  const double w = r + t;
  DdF out;
  two_sum(s, w, out.hi, out.lo);
  out.e = a.e + be + kUnitRoundoff * (std::fabs(t) + std::fabs(w)) + kTinyAbs;
  return out;
}
[[gnu::always_inline]] inline DdF operator+(const DdF& a, const DdF& b) { return dd_add(a, b.hi, b.lo, b.e); }
[[gnu::always_inline]] inline DdF operator-(const DdF& a, const DdF& b) { return dd_add(a, -b.hi, -b.lo, b.e); }
inline DdF operator-(const DdF& a) { return {-a.hi, -a.lo, a.e}; }
[[gnu::always_inline]] inline DdF operator*(const DdF& a, const DdF& b) {
  double p, r;
  if (!two_product(a.hi, b.hi, p, r)) return {a.hi * b.hi, 0.0, HUGE_VAL};
  const double c1 = a.hi * b.lo, c2 = a.lo * b.hi, c3 = a.lo * b.lo;
  const double c12 = c1 + c2;
  const double c = c12 + c3;
  const double w = r + c;
  DdF out;
  two_sum(p, w, out.hi, out.lo);
  const double ma = std::fabs(a.hi) + std::fabs(a.lo), mb = std::fabs(b.hi) + std::fabs(b.lo);
  out.e = ma * b.e + mb * a.e + a.e * b.e +
          kUnitRoundoff * (std::fabs(c1) + std::fabs(c2) + std::fabs(c3) + std::fabs(c12) + std::fabs(c) +
                           std::fabs(w)) +
          4 * kTinyAbs;
  return out;
}

inline int certified_sign(const DdF& r) {
  // An overflow leaves hi or e infinite or NaN (both absorb under the updates): never certified.
  if (!std::isfinite(r.hi) || !std::isfinite(r.e)) return 0;
  const double bound = r.e * (1.0 + 0x1p-40);
  // hi = 0 means the value 0, which is never certified.
  if (std::fabs(r.hi) * (1.0 - 0x1p-50) > bound) return (r.hi > 0) - (r.hi < 0);
  return 0;
}

}  // namespace incremesh
