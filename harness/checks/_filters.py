"""Float prefilters with proven bounds: they choose candidates for exact decisions, never decide.

Owns: :class:`BoxIndex` (every point in an axis-aligned box, with no margin at all),
:func:`plane_candidates` (points that may lie exactly on a plane), :func:`cross2_bound` (the
rounding bound of a float 2D cross product) and :func:`upper_sqrt` (a rational upper bound on
a square root, verified exactly). Every other module that skips exact work on a float test
uses one of these, so the proofs live in one place.

The facts the proofs use (IEEE 754 binary64, round to nearest, u = 2^-53):

(R1) Rounding is monotone: x <= y implies fl(x) <= fl(y). So if an exact point q lies in an
     exact box [a, b], the correctly rounded fl(q) lies in [fl(a), fl(b)] coordinate by
     coordinate, and a float comparison against the rounded box loses nothing. This needs
     *the* correct rounding of each exact value (:func:`harness.checks.bulk.to_float`), never
     an engine's own rounded coordinates, which the checks do not trust.
(R2) For a correctly rounded value X = fl(x): |X - x| <= u |X| (normal range), and one
     operation on floats returns (a op b)(1 + d) with |d| <= u. Results in the subnormal
     range carry an absolute error of at most 2^-1075 instead; every bound below adds an
     absolute ``TINY`` (2^-1060, above the sum of those of a few dozen operations) for them.
(R3) Computing a bound in floats (a sum of k non-negative products) underestimates it by a
     relative error of at most about k u; the constants below are at least twice what the
     derivations need, which absorbs that.
"""

from __future__ import annotations

from fractions import Fraction
from math import isqrt

import numpy as np

__all__ = ["TINY", "BoxIndex", "U", "cross2_bound", "plane_candidates", "upper_sqrt"]

U = 2.0**-53
TINY = 2.0**-1060


class BoxIndex:
    """Every point of a fixed set inside a query box, found with float comparisons only.

    ``floats`` are the correctly rounded coordinates of exact points (R1). A query with
    ``lo = fl(a)`` and ``hi = fl(b)`` for an exact box [a, b] returns every point whose exact
    position lies in [a, b] (and possibly a few more, decided later exactly): the comparisons
    are exact and rounding is monotone, so no margin is needed. Points are sorted along the
    first axis; a query scans the slab ``lo[0] <= x <= hi[0]`` and filters the other axes.
    """

    def __init__(self, floats: np.ndarray) -> None:
        self.floats = np.asarray(floats, dtype=np.float64)
        self.order = np.argsort(self.floats[:, 0], kind="stable") if len(self.floats) else \
            np.zeros(0, np.int64)
        self.x = self.floats[self.order, 0] if len(self.floats) else np.zeros(0)

    def query(self, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
        """Sorted ids of the points p with lo <= p <= hi in every coordinate."""
        lo = np.asarray(lo, dtype=np.float64)
        hi = np.asarray(hi, dtype=np.float64)
        a = int(np.searchsorted(self.x, lo[0], side="left"))
        b = int(np.searchsorted(self.x, hi[0], side="right"))
        idx = self.order[a:b]
        if len(idx) and self.floats.shape[1] > 1:
            sub = self.floats[idx, 1:]
            idx = idx[np.all((sub >= lo[1:]) & (sub <= hi[1:]), axis=1)]
        return np.sort(idx)


def plane_candidates(floats: np.ndarray, origin: np.ndarray, normal: list[int]) -> np.ndarray:
    """Mask of the points that may lie exactly on the plane through ``origin`` with integer
    normal ``normal``; a point outside the mask provably does not.

    ``floats`` (k, 3) and ``origin`` (3,) are correctly rounded coordinates of exact points
    x and o. With m = max |n_i| and N_i = fl(n_i / m) (so |N_i| <= 1), the computed
    S = fl(sum_i N_i fl(X_i - O_i)) of a point exactly on the plane (sum n_i (x_i - o_i) = 0)
    obeys, by (R2) on each rounding (of x, o, n_i / m, the difference, the product, the two
    additions):

        |S| <= sum_i |N_i| [u (|X_i| + |O_i|)            (rounding of x and o)
                            + u (1 + u) (|X_i| + |O_i|)  (rounding of n_i / m)
                            + 4 u (|X_i| + |O_i|)]       (difference, product, two additions)
             <= 6.1 u sum_i |N_i| (|X_i| + |O_i|),

    so keeping |S| <= 16 u sum |N_i| (|X_i| + |O_i|) + TINY loses no point on the plane (R3).
    """
    x = np.asarray(floats, dtype=np.float64).reshape(-1, 3)
    if len(x) == 0:
        return np.zeros(0, dtype=bool)
    m = max(abs(int(v)) for v in normal)
    if m == 0:
        raise ValueError("zero normal")
    nf = np.asarray([int(v) / m for v in normal], dtype=np.float64)
    o = np.asarray(origin, dtype=np.float64).reshape(3)
    s = (x - o) @ nf
    bound = 16 * U * ((np.abs(x) + np.abs(o)) @ np.abs(nf)) + TINY
    return np.abs(s) <= bound


def cross2_bound(ax: np.ndarray, ay: np.ndarray, bx: np.ndarray, by: np.ndarray,
                 qx: np.ndarray, qy: np.ndarray) -> np.ndarray:
    """A bound on |C| for C = fl((bx - ax)(qy - ay) - (by - ay)(qx - ax)) evaluated in floats
    on correctly rounded coordinates of exact points a, b, q that are exactly collinear.

    Each difference D = fl(X - Y) of rounded values differs from the exact x - y by at most
    u |X - Y| + u (|X| + |Y|) <= 2 u M with M = |X| + |Y| (R2). A product of two such
    differences is then within 4 u (1 + 2 u) M1 M2 of the exact product, its own rounding
    adds u (1 + 2 u)^2 M1 M2, and the final subtraction u times the sum of the two products.
    Since the exact cross product is 0, |C| <= 6.1 u (M1 M2 + M3 M4); the returned bound
    16 u (M1 M2 + M3 M4) + TINY covers it (R3).
    """
    m1 = np.abs(bx) + np.abs(ax)
    m2 = np.abs(qy) + np.abs(ay)
    m3 = np.abs(by) + np.abs(ay)
    m4 = np.abs(qx) + np.abs(ax)
    return 16 * U * (m1 * m2 + m3 * m4) + TINY


def upper_sqrt(x: Fraction) -> Fraction:
    """A rational r >= sqrt(x) within a relative 2^-60 of it (x >= 0), checked exactly."""
    if x <= 0:
        return Fraction(0)
    # scale to an integer with plenty of bits, take the integer square root, round up
    k = max(0, 128 - (x.numerator.bit_length() - x.denominator.bit_length()))
    k += k % 2
    n = (x.numerator << k) // x.denominator + 1
    r = Fraction(isqrt(n) + 1, 1 << (k // 2))
    assert r * r >= x
    return r
