"""Vectorised exact arithmetic: points as integers over one common denominator.

Owns: :class:`ExactPoints` and the bulk sign kernels (orient2d/3d, incircle/insphere over
index arrays) that let the checks decide 10^5 signs exactly in well under a second.

Why not :mod:`harness.checks.exact` for everything: that module is the scalar Fraction oracle
(clear, slow on purpose). Here every coordinate of a set of points is written exactly as
``N / D`` with one common positive integer ``D`` (the lcm of all denominators; a power of two
for float or dyadic input), and the numerators ``N`` are Python integers held in numpy
``object`` arrays. Differences, products and determinants of numerators are then exact integer
arithmetic (numpy loops over Python ints), and the sign of a homogeneous polynomial in the
coordinates equals the sign of the same polynomial in the numerators because ``D > 0``. This
is exact rational arithmetic, only with a shared denominator; no float ever decides a sign.
The tests check every kernel against :mod:`harness.checks.exact`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from fractions import Fraction
from typing import Any

import numpy as np

__all__ = [
    "ExactPoints",
    "exact_frame",
    "incircle_signs",
    "insphere_signs",
    "orient2d_dets",
    "orient3d_dets",
    "signs",
    "to_float",
    "unit_vector",
]


class ExactPoints:
    """``n`` points of dimension ``dim``: coordinate ``(i, k)`` is exactly ``ints[i, k] / denom``."""

    def __init__(self, ints: np.ndarray, denom: int) -> None:
        self.ints = ints  # (n, dim) object array of Python ints
        self.denom = int(denom)

    @property
    def n(self) -> int:
        return int(self.ints.shape[0])

    @property
    def dim(self) -> int:
        return int(self.ints.shape[1])

    def fraction(self, i: int) -> tuple[Fraction, ...]:
        return tuple(Fraction(int(v), self.denom) for v in self.ints[i])

    def key(self, i: int) -> tuple[int, ...]:
        """A hashable exact key of point ``i`` (equal keys <=> equal points, same frame)."""
        return tuple(int(v) for v in self.ints[i])

    def floats(self) -> np.ndarray:
        """Rounded coordinates (for measures and prefilters only)."""
        d = self.denom
        return np.array([[int(v) / d for v in row] for row in self.ints], dtype=np.float64).reshape(
            self.ints.shape
        )


def _ratios_float(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Exact (numerator, power-of-two denominator exponent) of each float, vectorised."""
    if not np.all(np.isfinite(x)):
        bad = np.argwhere(~np.isfinite(x))[0]
        raise ValueError(f"non-finite coordinate at index {tuple(int(v) for v in bad)}")
    m, e = np.frexp(x)
    mant = (m * 2.0**53).astype(np.int64)
    ex = (e - 53).astype(np.int64)
    ex[mant == 0] = 0
    return mant, ex


def exact_frame(*sources: Any, dim: int) -> list[ExactPoints]:
    """Write every source (an (n, dim) float array, or a list of tuples of Fractions/numbers)
    over one common denominator, so that points from different sources compare exactly."""
    parts: list[tuple[str, Any]] = []
    dens: set[int] = set()
    min_exp = 0
    for src in sources:
        if isinstance(src, np.ndarray) and src.dtype != object:
            arr = np.asarray(src, dtype=np.float64).reshape(-1, dim)
            mant, ex = _ratios_float(arr)
            if ex.size:
                min_exp = min(min_exp, int(ex.min()))
            parts.append(("float", (mant, ex)))
        else:
            rows = [tuple(r) for r in src]
            nums = []
            for i, r in enumerate(rows):
                if len(r) != dim:
                    raise ValueError(f"point {i} has {len(r)} coordinates, expected {dim}")
                pr = []
                for v in r:
                    fv = v if isinstance(v, Fraction) else Fraction(v)
                    pr.append((fv.numerator, fv.denominator))
                    dens.add(fv.denominator)
                nums.append(pr)
            parts.append(("frac", nums))
    denom = 1 << (-min_exp)
    for d in dens:
        denom = denom * d // math.gcd(denom, d)
    out: list[ExactPoints] = []
    for kind, data in parts:
        if kind == "float":
            mant, ex = data
            shift = (ex - min_exp).astype(object)
            ints = np.left_shift(mant.astype(object), shift)
            # when denom has odd factors (Fraction sources), scale by them too
            odd = denom >> (-min_exp)
            if odd != 1:
                ints = ints * odd
            out.append(ExactPoints(ints.reshape(-1, dim), denom))
        else:
            ints = np.empty((len(data), dim), dtype=object)
            for i, pr in enumerate(data):
                for k, (num, den) in enumerate(pr):
                    ints[i, k] = num * (denom // den)
            out.append(ExactPoints(ints, denom))
    return out


def mesh_source(mesh: Any) -> Any:
    """The exact vertex positions of a :class:`harness.mesh.Mesh` (exact ones if it has them)."""
    if mesh.exact_vertices is not None:
        if len(mesh.exact_vertices) != len(mesh.vertices):
            raise ValueError(
                f"mesh.exact_vertices has {len(mesh.exact_vertices)} points, "
                f"mesh.vertices {len(mesh.vertices)}"
            )
        return mesh.exact_vertices
    return np.asarray(mesh.vertices, dtype=np.float64)


def to_float(obj: np.ndarray, denom: int) -> np.ndarray:
    """Correctly rounded float of each numerator / denom (for measures and prefilters).

    Fast path when ``denom`` is a power of two: int -> float is correctly rounded and the
    scaling by 2^-k is exact (barring underflow, which the slow path handles)."""
    if obj.size == 0:
        return np.zeros(obj.shape)
    k = denom.bit_length() - 1
    if denom == 1 << k and k < 900:
        try:
            out = obj.astype(np.float64)
            if np.all(np.isfinite(out)):
                out = out * 2.0**-k
                if not np.any((out != 0) & (np.abs(out) < 2.0**-1000)):
                    return out
        except OverflowError:
            pass
    return np.asarray(obj / denom, dtype=np.float64)


def unit_vector(v: list[int] | tuple[int, ...]) -> np.ndarray:
    """The float unit vector along an exact integer vector (no overflow for huge integers)."""
    m = max(abs(int(x)) for x in v)
    if m == 0:
        raise ValueError("zero vector has no direction")
    u = np.asarray([int(x) / m for x in v], dtype=np.float64)
    return u / np.linalg.norm(u)


def signs(x: np.ndarray) -> np.ndarray:
    """Sign (-1, 0, 1) of each Python int of an object array, as int8."""
    return (x > 0).astype(np.int8) - (x < 0).astype(np.int8)


def _det2(a0: np.ndarray, a1: np.ndarray, b0: np.ndarray, b1: np.ndarray) -> np.ndarray:
    return a0 * b1 - a1 * b0


def _det3(r0: Sequence[np.ndarray], r1: Sequence[np.ndarray], r2: Sequence[np.ndarray]) -> np.ndarray:
    return (
        r0[0] * _det2(r1[1], r1[2], r2[1], r2[2])
        - r0[1] * _det2(r1[0], r1[2], r2[0], r2[2])
        + r0[2] * _det2(r1[0], r1[1], r2[0], r2[1])
    )


def orient2d_dets(p: np.ndarray, a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
    """det[b-a; c-a] (times D^2) for index arrays a, b, c into the (n, 2) numerators ``p``."""
    pa = p[a]
    u = p[b] - pa
    v = p[c] - pa
    return u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]


def orient3d_dets(
    p: np.ndarray, a: np.ndarray, b: np.ndarray, c: np.ndarray, d: np.ndarray
) -> np.ndarray:
    """det[b-a; c-a; d-a] (rows, times D^3) for index arrays into the (n, 3) numerators ``p``."""
    pa = p[a]
    u = p[b] - pa
    v = p[c] - pa
    w = p[d] - pa
    return _det3((u[:, 0], u[:, 1], u[:, 2]), (v[:, 0], v[:, 1], v[:, 2]), (w[:, 0], w[:, 1], w[:, 2]))


def incircle_signs(
    p: np.ndarray, a: np.ndarray, b: np.ndarray, c: np.ndarray, q: np.ndarray
) -> np.ndarray:
    """+1 where point ``q`` is strictly inside the circle through a, b, c (any orientation),
    0 on it or when a, b, c are collinear, -1 outside (the convention of ``exact.incircle``).

    Lifted determinant of the rows (x - q, |x - q|^2) for x in a, b, c; its sign times the
    orientation of abc is "inside".
    """
    pq = p[q]
    rows = []
    for idx in (a, b, c):
        r = p[idx] - pq
        rows.append((r[:, 0], r[:, 1], r[:, 0] * r[:, 0] + r[:, 1] * r[:, 1]))
    det = _det3(rows[0], rows[1], rows[2])
    return signs(det) * signs(orient2d_dets(p, a, b, c))


def insphere_signs(
    p: np.ndarray, a: np.ndarray, b: np.ndarray, c: np.ndarray, d: np.ndarray, q: np.ndarray
) -> np.ndarray:
    """+1 where ``q`` is strictly inside the sphere through a, b, c, d (any orientation), 0 on
    it or when they are coplanar, -1 outside (the convention of ``exact.insphere``).

    Lifted 4x4 determinant of the rows (x - q, |x - q|^2), expanded along the lifted column;
    with our orientation sign (det[b-a; c-a; d-a]) "inside" is ``-sign(det4) * orient``.
    """
    pq = p[q]
    xyz = []
    lift = []
    for idx in (a, b, c, d):
        r = p[idx] - pq
        xyz.append((r[:, 0], r[:, 1], r[:, 2]))
        lift.append(r[:, 0] * r[:, 0] + r[:, 1] * r[:, 1] + r[:, 2] * r[:, 2])
    det4 = (
        -lift[0] * _det3(xyz[1], xyz[2], xyz[3])
        + lift[1] * _det3(xyz[0], xyz[2], xyz[3])
        - lift[2] * _det3(xyz[0], xyz[1], xyz[3])
        + lift[3] * _det3(xyz[0], xyz[1], xyz[2])
    )
    return -signs(det4) * signs(orient3d_dets(p, a, b, c, d))
