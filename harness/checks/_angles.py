"""Exact comparison of an angle given by an exact cosine with a threshold given in degrees.

Owns: :class:`AngleThreshold`. An angle phi in [0, 180] degrees is known exactly through
cos phi = c / sqrt(D) with rationals c and D > 0 (a dot product over the product of two
lengths, squared lengths being rational); the threshold theta is a float number of degrees,
i.e. an exact rational T. Deciding phi < theta is deciding c / sqrt(D) > cos(T pi / 180),
with the irrational cos theta on the right.

For T in {0, 30, 45, 60, 90, 120, 135, 150, 180} cos^2 theta is rational (1, 3/4, 1/2, 1/4,
0, ...) and the comparison c^2 / D against it is exact. For every other rational T,
cos^2 theta is irrational (Niven: cos 2 theta is rational for a rational number of degrees
only at multiples of 60 and 90 degrees), so it never equals the rational c^2 / D and a
rational enclosure of it, narrowed until it excludes c^2 / D, decides the comparison in
finitely many steps. Enclosures come from pi bracketed by Machin's formula and cosine's
Taylor series with its Lagrange remainder, all in Fractions rounded outwards to dyadics.
"""

from __future__ import annotations

from fractions import Fraction

__all__ = ["AngleThreshold"]

# T (degrees) -> cos^2 T, for the angles whose cosine squared is rational
_RATIONAL_COS2 = {0: Fraction(1), 30: Fraction(3, 4), 45: Fraction(1, 2), 60: Fraction(1, 4),
                  90: Fraction(0), 120: Fraction(1, 4), 135: Fraction(1, 2), 150: Fraction(3, 4),
                  180: Fraction(1)}
MAX_BITS = 4096  # beyond that the comparison is reported as undecided (never seen)


def _down(x: Fraction, bits: int) -> Fraction:
    return Fraction((x.numerator << bits) // x.denominator, 1 << bits)


def _up(x: Fraction, bits: int) -> Fraction:
    return Fraction(-((-x.numerator << bits) // x.denominator), 1 << bits)


def _atan_inv(k: int, bits: int) -> tuple[Fraction, Fraction]:
    """An enclosure of atan(1/k), k >= 2: the alternating series' partial sums bracket it
    within the first omitted term; each term is rounded down to bits + 16 fractional bits,
    and the roundings (one ulp of that grid per term) are added to the enclosure."""
    q = bits + 16
    s, j, n = Fraction(0), 0, 0
    eps = Fraction(1, 1 << (bits + 8))
    while True:
        term = Fraction(1, (2 * j + 1) * k ** (2 * j + 1))
        if term < eps:
            slack = term + Fraction(n, 1 << q)
            return s - slack, s + slack
        t = _down(term, q)
        s += t if j % 2 == 0 else -t
        n += 1
        j += 1


def _pi(bits: int) -> tuple[Fraction, Fraction]:
    """pi = 16 atan(1/5) - 4 atan(1/239), enclosed and rounded outwards."""
    a_lo, a_hi = _atan_inv(5, bits)
    b_lo, b_hi = _atan_inv(239, bits)
    return _down(16 * a_lo - 4 * b_hi, bits + 4), _up(16 * a_hi - 4 * b_lo, bits + 4)


def _cos(r: Fraction, bits: int) -> tuple[Fraction, Fraction]:
    """An enclosure of cos r for 0 <= r <= 4.

    The Taylor terms t_k = (-1)^k r^(2k) / (2k)! are summed up to the first one below
    2^-(bits + 8); the remainder after them is at most that term (Lagrange, |cos''| <= 1).
    Each term is computed from the previous, rounded one and rounded to a dyadic of
    bits + 16 fractional bits; ``err`` accumulates a bound on the difference between the
    computed and the true terms (the previous term's error times r^2 / ((2k+1)(2k+2)) plus
    the new rounding), so the returned enclosure is rigorous."""
    q = bits + 16
    s, term, k = Fraction(0), Fraction(1), 0
    e_term, err = Fraction(0), Fraction(0)
    eps = Fraction(1, 1 << (bits + 8))
    r2 = r * r
    while abs(term) + e_term >= eps or k <= 2:
        s += term
        err += e_term
        f = r2 / ((2 * k + 1) * (2 * k + 2))
        exact_next = -term * f
        term = _down(exact_next, q)
        e_term = _up(e_term * f + (exact_next - term), q)
        k += 1
    tail = abs(term) + e_term  # bounds the true remainder term
    return _down(s - err - tail, bits + 4), _up(s + err + tail, bits + 4)


class AngleThreshold:
    """``theta_deg`` (a float or a Fraction) as an exact rational number of degrees, compared
    exactly with angles."""

    def __init__(self, theta_deg: float | Fraction) -> None:
        self.T = Fraction(theta_deg)
        self.deg = float(self.T)
        self._exact = _RATIONAL_COS2.get(int(self.T)) if self.T.denominator == 1 else None
        self._encl: tuple[int, Fraction, Fraction] | None = None  # bits, lo, hi of cos^2

    def _cos2(self, bits: int) -> tuple[Fraction, Fraction]:
        if self._encl is not None and self._encl[0] >= bits:
            return self._encl[1], self._encl[2]
        p_lo, p_hi = _pi(bits)
        # theta in radians, enclosed by dyadics (0 < T < 180, so 0 < x < pi)
        x_lo, x_hi = _down(self.T * p_lo / 180, bits + 8), _up(self.T * p_hi / 180, bits + 8)
        c_lo = _cos(x_hi, bits)[0]  # cos decreases on [0, pi]
        c_hi = _cos(x_lo, bits)[1]
        if c_lo <= 0 <= c_hi:
            lo, hi = Fraction(0), max(c_lo * c_lo, c_hi * c_hi)
        else:
            lo, hi = sorted((c_lo * c_lo, c_hi * c_hi))
        self._encl = (bits, lo, hi)
        return lo, hi

    def _cmp_cos2(self, q: Fraction) -> int:
        """Sign of q - cos^2 theta, exactly."""
        if self._exact is not None:
            return (q > self._exact) - (q < self._exact)
        bits = 128
        while bits <= MAX_BITS:
            lo, hi = self._cos2(bits)
            if q > hi:
                return 1
            if q < lo:
                return -1
            bits *= 2
        raise ArithmeticError(f"could not separate {q} from cos^2 of {self.deg} degrees")

    def compare(self, c: Fraction | int, D: Fraction | int) -> int:
        """Sign of phi - theta, exactly, where cos phi = c / sqrt(D) (D > 0, c^2 <= D)."""
        c, D = Fraction(c), Fraction(D)
        if D <= 0:
            raise ValueError("D must be positive")
        q = c * c / D  # cos^2 phi
        T = self.T
        if T <= 0:
            return 0 if (T == 0 and c > 0 and q == 1) else 1
        if T >= 180:
            return 0 if (T == 180 and c < 0 and q == 1) else -1
        if T == 90:
            return -((c > 0) - (c < 0))
        if T < 90:  # cos theta > 0
            return 1 if c <= 0 else -self._cmp_cos2(q)
        return -1 if c >= 0 else self._cmp_cos2(q)  # cos theta < 0

    def below(self, c: Fraction | int, D: Fraction | int) -> bool:
        """True iff phi < theta, where cos phi = c / sqrt(D) (D > 0, c^2 <= D)."""
        return self.compare(c, D) < 0
