// formulas_sse2.hpp — formulas::insphere_expr<double> evaluated two lanes at a time.
//
// Owns: one evaluation of the insphere determinant (formulas.hpp) in SSE2 (the x86-64
// baseline: no build flag needed), for the hot path of Bowyer–Watson insertion (paper
// Section 2.2: every tetrahedron tested against the new point costs one insphere filter).
//
// Same value, bit for bit: every lane performs exactly the rounded operations of
// formulas::insphere_expr on the same operands, in the same tree. IEEE 754 rounds each lane's
// operation like the scalar one, and the only rewritings used are exact ones: a product's
// operands commuted (x * y == y * x), x + y computed as x - (-y) (IEEE defines subtraction as
// that addition) and -(x * y) as (-x) * y (rounding is symmetric). So the value carries the
// scalar formula's certificates unchanged (the static bound of predicates.hpp, the lattice
// rule), and a certified sign is the same sign. Elsewhere (no SSE2) the scalar formula itself
// is used. The test test_insphere_sse2 compares the two values on random, lattice and
// near-degenerate inputs.
#pragma once

#include "predicates/formulas.hpp"

#if defined(__SSE2__) || defined(_M_X64)
#include <emmintrin.h>
#define INCREMESH_HAVE_SSE2 1
#endif

namespace incremesh {
namespace formulas {

#if defined(INCREMESH_HAVE_SSE2)
inline double insphere_expr_sse2(const double* a, const double* b, const double* c, const double* d,
                                 const double* e) {
  // Lanes (a, c) and (b, d): the differences to e, one vector per coordinate.
  const __m128d ex = _mm_set1_pd(e[0]), ey = _mm_set1_pd(e[1]), ez = _mm_set1_pd(e[2]);
  const __m128d xac = _mm_sub_pd(_mm_loadh_pd(_mm_load_sd(a), c), ex);      // (aex, cex)
  const __m128d yac = _mm_sub_pd(_mm_loadh_pd(_mm_load_sd(a + 1), c + 1), ey);  // (aey, cey)
  const __m128d zac = _mm_sub_pd(_mm_loadh_pd(_mm_load_sd(a + 2), c + 2), ez);  // (aez, cez)
  const __m128d xbd = _mm_sub_pd(_mm_loadh_pd(_mm_load_sd(b), d), ex);      // (bex, dex)
  const __m128d ybd = _mm_sub_pd(_mm_loadh_pd(_mm_load_sd(b + 1), d + 1), ey);  // (bey, dey)
  const __m128d zbd = _mm_sub_pd(_mm_loadh_pd(_mm_load_sd(b + 2), d + 2), ez);  // (bez, dez)
  const __m128d neg_hi = _mm_set_pd(-0.0, 0.0);  // xor: negates lane 1
  auto swap = [](__m128d v) { return _mm_shuffle_pd(v, v, 1); };
  // 2x2 minors of the (x, y) columns:
  //   (ab, cd) = (aex bey - bex aey, cex dey - dex cey)
  const __m128d m_ab_cd = _mm_sub_pd(_mm_mul_pd(xac, ybd), _mm_mul_pd(xbd, yac));
  //   (bc, da) = (bex cey - cex bey, dex aey - aex dey)
  const __m128d m_bc_da = _mm_sub_pd(_mm_mul_pd(xbd, swap(yac)), _mm_mul_pd(swap(xac), ybd));
  //   (ac, bd) = (aex cey - cex aey, bex dey - dex bey)
  const __m128d xab = _mm_unpacklo_pd(xac, xbd), xcd = _mm_unpackhi_pd(xac, xbd);
  const __m128d yab = _mm_unpacklo_pd(yac, ybd), ycd = _mm_unpackhi_pd(yac, ybd);
  const __m128d m_ac_bd = _mm_sub_pd(_mm_mul_pd(xab, ycd), _mm_mul_pd(xcd, yab));
  const __m128d ac2 = _mm_unpacklo_pd(m_ac_bd, m_ac_bd);  // (ac, ac)
  const __m128d bd2 = _mm_unpackhi_pd(m_ac_bd, m_ac_bd);  // (bd, bd)
  // 3x3 minors:
  //   abc = (aez bc - bez ac) + cez ab,  cda = (cez da + dez ac) + aez cd
  //       = (cez da - (-dez) ac) + aez cd
  const __m128d m_abc_cda = _mm_add_pd(
      _mm_sub_pd(_mm_mul_pd(zac, m_bc_da), _mm_mul_pd(_mm_xor_pd(zbd, neg_hi), ac2)),
      _mm_mul_pd(swap(zac), m_ab_cd));
  //   bcd = (bez cd - cez bd) + dez bc,  dab = (dez ab + aez bd) + bez da
  //       = (dez ab - (-aez) bd) + bez da
  const __m128d m_bcd_dab = _mm_add_pd(
      _mm_sub_pd(_mm_mul_pd(zbd, swap(m_ab_cd)), _mm_mul_pd(_mm_xor_pd(swap(zac), neg_hi), bd2)),
      _mm_mul_pd(swap(zbd), m_bc_da));
  // Lifts (alift, clift) and (blift, dlift): (x^2 + y^2) + z^2.
  const __m128d l_ac =
      _mm_add_pd(_mm_add_pd(_mm_mul_pd(xac, xac), _mm_mul_pd(yac, yac)), _mm_mul_pd(zac, zac));
  const __m128d l_bd =
      _mm_add_pd(_mm_add_pd(_mm_mul_pd(xbd, xbd), _mm_mul_pd(ybd, ybd)), _mm_mul_pd(zbd, zbd));
  // (dlift abc - clift dab, blift cda - alift bcd), then lane 0 + lane 1.
  const __m128d t = _mm_sub_pd(_mm_mul_pd(swap(l_bd), m_abc_cda), _mm_mul_pd(swap(l_ac), swap(m_bcd_dab)));
  return _mm_cvtsd_f64(_mm_add_sd(t, _mm_unpackhi_pd(t, t)));
}
#else
inline double insphere_expr_sse2(const double* a, const double* b, const double* c, const double* d,
                                 const double* e) {
  return insphere_expr(a, b, c, d, e);
}
#endif

}  // namespace formulas
}  // namespace incremesh
