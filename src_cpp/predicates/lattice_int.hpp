// lattice_int.hpp: small exact integers for the exact stage on explicit points.
//
// When every coordinate a predicate reads is an integer multiple of one power of two 2^L
// and below 2^(L + 62) in magnitude, the points are integer points after scaling by 2^-L.
// orient2d, orient3d, incircle and insphere (formulas.hpp) are homogeneous polynomials in
// coordinate differences (degrees 2 to 5), so the scaled value has the true value's sign,
// and with differences below 2^63 every value in their trees is below 2^322: LatticeInt holds
// it exactly in at most six 64-bit limbs, without allocation and without the exponent
// alignment of BigFloat (bigfloat.hpp). A product that would need more than kLimbs limbs
// (not reached by those four formulas) marks the value as overflowed, and the caller then
// uses BigFloat instead: the stage is exact or it declines, it never guesses.
#pragma once

#include <algorithm>
#include <climits>
#include <cstdint>
#include <cstring>

#include "predicates/double_bits.hpp"

namespace incremesh {

struct LatticeInt {
  static constexpr int kLimbs = 8;
  uint64_t m[kLimbs];  // magnitude, little endian; m[0..n) meaningful
  int n = 0;           // limbs in use (0: zero); -1: overflowed
  bool neg = false;
};

inline LatticeInt lattice_int(int64_t v) {
  LatticeInt r;
  if (v == 0) return r;
  r.neg = v < 0;
  r.m[0] = r.neg ? uint64_t(0) - static_cast<uint64_t>(v) : static_cast<uint64_t>(v);
  r.n = 1;
  return r;
}

namespace detail {
using lattice_u128 = unsigned __int128;

// |a| + |b| (signs ignored), into r (r.neg untouched).
inline void lattice_add_mag(const LatticeInt& a, const LatticeInt& b, LatticeInt* r) {
  const LatticeInt& L = a.n >= b.n ? a : b;
  const LatticeInt& S = a.n >= b.n ? b : a;
  uint64_t carry = 0;
  int i = 0;
  for (; i < S.n; ++i) {
    const lattice_u128 t = static_cast<lattice_u128>(L.m[i]) + S.m[i] + carry;
    r->m[i] = static_cast<uint64_t>(t);
    carry = static_cast<uint64_t>(t >> 64);
  }
  for (; i < L.n; ++i) {
    const uint64_t t = L.m[i] + carry;
    carry = t < carry ? 1 : 0;
    r->m[i] = t;
  }
  r->n = L.n;
  if (carry != 0) {
    if (L.n == LatticeInt::kLimbs) {
      r->n = -1;
      return;
    }
    r->m[r->n++] = carry;
  }
}

// |a| against |b|: -1, 0, +1.
inline int lattice_cmp_mag(const LatticeInt& a, const LatticeInt& b) {
  if (a.n != b.n) return a.n < b.n ? -1 : 1;
  for (int i = a.n - 1; i >= 0; --i)
    if (a.m[i] != b.m[i]) return a.m[i] < b.m[i] ? -1 : 1;
  return 0;
}

// |L| - |S| for |L| > |S|, into r.
inline void lattice_sub_mag(const LatticeInt& L, const LatticeInt& S, LatticeInt* r) {
  uint64_t borrow = 0;
  for (int i = 0; i < L.n; ++i) {
    const uint64_t s = i < S.n ? S.m[i] : 0;
    const uint64_t d1 = L.m[i] - s;
    const uint64_t b1 = L.m[i] < s ? 1 : 0;
    r->m[i] = d1 - borrow;
    borrow = b1 | (d1 < borrow ? 1 : 0);
  }
  int n = L.n;
  while (n > 0 && r->m[n - 1] == 0) --n;
  r->n = n;
}

inline LatticeInt lattice_add(const LatticeInt& a, const LatticeInt& b, bool negate_b) {
  LatticeInt r;
  if (a.n < 0 || b.n < 0) {
    r.n = -1;
    return r;
  }
  const bool bneg = negate_b ? !b.neg : b.neg;
  if (b.n == 0) return a;
  if (a.n == 0) {
    r = b;
    r.neg = bneg;
    return r;
  }
  if (a.neg == bneg) {
    lattice_add_mag(a, b, &r);
    r.neg = a.neg;
    return r;
  }
  const int c = lattice_cmp_mag(a, b);
  if (c == 0) return r;
  if (c > 0) {
    lattice_sub_mag(a, b, &r);
    r.neg = a.neg;
  } else {
    lattice_sub_mag(b, a, &r);
    r.neg = bneg;
  }
  return r;
}
}  // namespace detail

inline LatticeInt operator+(const LatticeInt& a, const LatticeInt& b) { return detail::lattice_add(a, b, false); }
inline LatticeInt operator-(const LatticeInt& a, const LatticeInt& b) { return detail::lattice_add(a, b, true); }
inline LatticeInt operator-(const LatticeInt& a) {
  LatticeInt r = a;
  if (r.n > 0) r.neg = !r.neg;
  return r;
}
inline LatticeInt operator*(const LatticeInt& a, const LatticeInt& b) {
  LatticeInt r;
  if (a.n < 0 || b.n < 0 || a.n + b.n > LatticeInt::kLimbs) {
    r.n = a.n == 0 || b.n == 0 ? 0 : -1;
    return r;
  }
  if (a.n == 0 || b.n == 0) return r;
  r.neg = a.neg != b.neg;
  if (a.n == 1 && b.n == 1) {
    const detail::lattice_u128 t = static_cast<detail::lattice_u128>(a.m[0]) * b.m[0];
    r.m[0] = static_cast<uint64_t>(t);
    r.m[1] = static_cast<uint64_t>(t >> 64);
    r.n = r.m[1] != 0 ? 2 : 1;
    return r;
  }
  const int n = a.n + b.n;
  std::fill(r.m, r.m + n, uint64_t(0));
  for (int i = 0; i < a.n; ++i) {
    uint64_t carry = 0;
    const detail::lattice_u128 ai = a.m[i];
    for (int j = 0; j < b.n; ++j) {
      const detail::lattice_u128 t = ai * b.m[j] + r.m[i + j] + carry;
      r.m[i + j] = static_cast<uint64_t>(t);
      carry = static_cast<uint64_t>(t >> 64);
    }
    r.m[i + b.n] = carry;
  }
  int k = n;
  while (k > 0 && r.m[k - 1] == 0) --k;
  r.n = k;
  return r;
}

// The sign of an exact value (+1, -1, 0), or 2 for an overflowed one.
inline int lattice_sign(const LatticeInt& v) {
  if (v.n < 0) return 2;
  if (v.n == 0) return 0;
  return v.neg ? -1 : 1;
}

// Whether the n doubles (finite) all lie on the lattice 2^L Z with |x| < 2^(L + 62) for one L;
// then *L is set (the smallest lowest set bit of the nonzero ones; 0 when all are zero).
inline bool lattice_exponent(const double* x, int n, int* L) {
  int low = INT32_MAX, high = INT32_MIN;
  for (int i = 0; i < n; ++i) {
    uint64_t sig;
    int scale;
    bool neg;
    if (!double_parts(x[i], &sig, &scale, &neg)) continue;  // +-0
    low = std::min(low, scale + __builtin_ctzll(sig));
    high = std::max(high, scale + 63 - __builtin_clzll(sig));
  }
  if (low == INT32_MAX) {
    *L = 0;
    return true;
  }
  *L = low;
  return high - low <= 61;
}

// x / 2^L exactly, for x on the lattice of lattice_exponent (so |x / 2^L| < 2^62).
inline LatticeInt lattice_int_of(double x, int L) {
  LatticeInt r;
  uint64_t sig;
  int scale;
  if (!double_parts(x, &sig, &scale, &r.neg)) return r;
  const int up = scale - L;  // sig 2^up is an integer below 2^62 (its low bits below L are 0)
  r.m[0] = up >= 0 ? sig << up : sig >> (-up);
  r.n = 1;
  return r;
}

}  // namespace incremesh
