"""Degenerate, near-degenerate and implicit-point inputs for the predicate layer.

Owns: deterministic families and Hypothesis strategies of point tuples on which the exact
predicates are certified (``harness selfcert``, ``tests/test_predicates.py``).

Every exactly degenerate family is built from dyadic coordinates (integer mantissas of at
most ~30 bits times a common power of two), so that the degeneracy (collinear, coplanar,
cocircular, cospherical) holds exactly in binary: integer combinations of such numbers are
computed without rounding. Circles and spheres come from integer points of x^2+y^2 = r^2
(Pythagorean triples) and x^2+y^2+z^2 = r^2 (Pythagorean quadruples). The promise of each
family (for instance "the oracle returns 0") is stated in :class:`Family` and tested with the
exact oracle in ``tests/test_exact_oracle.py``.

Each generator is written once against a tiny :class:`Source` of randomness, which is either
a seeded :class:`random.Random` (deterministic families, :func:`deterministic_cases`) or a
Hypothesis ``draw`` (strategies that shrink, :func:`case_strategy`).

Implicit points are the local dataclasses :class:`SegPt` (a, b, t) and :class:`FacePt`
(o, p, q, u, v): they carry the same attribute names as ``incremesh.SegmentPoint`` and
``incremesh.FacePoint``, so the oracle evaluates them without the library;
:func:`to_library` converts them (used only by tests and selfcert, which certify the library).
"""

from __future__ import annotations

import math
import random
import zlib
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import cache
from typing import Any, Protocol, Union

from hypothesis import strategies as st

Point = tuple[float, ...]


@dataclass(frozen=True)
class SegPt:
    """Exactly a + t (b - a)."""

    a: Point
    b: Point
    t: float


@dataclass(frozen=True)
class FacePt:
    """Exactly o + u (p - o) + v (q - o)."""

    o: Point
    p: Point
    q: Point
    u: float
    v: float


Arg = Union[Point, SegPt, FacePt, int, float]  # int: an axis (orient2d_projected); float: a bound
Case = tuple[Arg, ...]

PREDICATES: tuple[str, ...] = (
    "orient2d",
    "orient3d",
    "incircle",
    "insphere",
    "encroaches_segment",
    "encroaches_triangle",
    "orient2d_projected",
    "radius_edge_over",
    "volume_over",
    "triangle_radius_edge_over",
    "area_over",
)


# --------------------------------------------------------------------------- randomness


class Source(Protocol):
    """Where a generator takes its choices from."""

    def integer(self, lo: int, hi: int) -> int:
        """Uniform integer in [lo, hi]."""
        ...

    def unit(self) -> float:
        """A float in [0, 1)."""
        ...


class RandomSource:
    """Source backed by a seeded :class:`random.Random` (deterministic families)."""

    def __init__(self, rng: random.Random) -> None:
        self.rng = rng

    def integer(self, lo: int, hi: int) -> int:
        return self.rng.randint(lo, hi)

    def unit(self) -> float:
        return self.rng.random()


class DrawSource:
    """Source backed by Hypothesis' ``draw`` (shrinkable strategies)."""

    def __init__(self, draw: Callable[[st.SearchStrategy[Any]], Any]) -> None:
        self.draw = draw

    def integer(self, lo: int, hi: int) -> int:
        return int(self.draw(st.integers(lo, hi)))

    def unit(self) -> float:
        return float(self.draw(st.floats(0.0, 1.0, exclude_max=True)))


def _choice(src: Source, seq: Sequence[Any]) -> Any:
    return seq[src.integer(0, len(seq) - 1)]


def _sample(src: Source, seq: Sequence[Any], k: int) -> list[Any]:
    """k distinct elements of seq (by position), in random order."""
    pool = list(seq)
    out = []
    for _ in range(k):
        out.append(pool.pop(src.integer(0, len(pool) - 1)))
    return out


def _sign(src: Source) -> int:
    return 1 if src.integer(0, 1) else -1


# --------------------------------------------------------------------------- dyadic pieces


def _scale(src: Source) -> int:
    """A common binary exponent for a degenerate tuple: usually in [-30, 30]; one time in
    four near the ends of the accepted range, [-1040, -1000] (products underflow; integer
    mantissas below 2^27 stay exact, the last bit at 2^-1040 >= 2^-1074) or [60, 70]
    (magnitudes below 2^97 < MAX_ABS)."""
    k = src.integer(0, 7)
    if k == 0:
        return src.integer(-1040, -1000)
    if k == 1:
        return src.integer(60, 70)
    return src.integer(-30, 30)


def _ints_to_point(v: Sequence[int], e: int) -> Point:
    return tuple(math.ldexp(float(x), e) for x in v)


def _int_vec(src: Source, dim: int, bound: int) -> list[int]:
    return [src.integer(-bound, bound) for _ in range(dim)]


def random_float(src: Source, wide: bool = False, tiny: bool = False) -> float:
    """A random double: uniform in [-1, 1); or (``wide``) a 53-bit mantissa times 2^e,
    e in [-100, 99], so magnitudes stay below incremesh.predicates.MAX_ABS = 2^100; or
    (``tiny``) near the bottom of the double range, e in [-1074, -950] (subnormals included),
    where products underflow and a filter needs an absolute error term."""
    if tiny:
        return _sign(src) * math.ldexp(src.unit() + 0.5, src.integer(-1074, -950))
    if not wide:
        return 2.0 * src.unit() - 1.0
    m = src.unit() + 0.5  # [0.5, 1.5)
    return _sign(src) * math.ldexp(m, src.integer(-100, 99))


def extreme_float(src: Source) -> float:
    """A double near the top of the accepted range, magnitude in [2^89, 2^100)."""
    return _sign(src) * math.ldexp(src.unit() + 0.5, src.integer(90, 99))


def extreme_param(src: Source) -> float:
    """A parameter t, u or v anywhere up to the accepted range, |x| in [2^-6, 2^100)."""
    return _sign(src) * math.ldexp(src.unit() + 0.5, src.integer(-5, 99))


def extreme_args(src: Source, k: int, dim: int) -> Case:
    """k arguments of dimension dim at the top of the accepted range: plain points, segment
    points and (3D) face points with huge coordinates and huge parameters, where products of
    the predicate formulas approach the double overflow threshold."""

    def pt(d: int) -> Point:
        return tuple(extreme_float(src) for _ in range(d))

    out: list[Arg] = []
    for _ in range(k):
        kind = src.integer(0, 2 if dim == 3 else 1)
        if kind == 0:
            out.append(pt(dim))
        elif kind == 1:
            out.append(SegPt(pt(dim), pt(dim), extreme_param(src)))
        else:
            out.append(FacePt(pt(3), pt(3), pt(3), extreme_param(src), extreme_param(src)))
    return tuple(out)


SPECIAL_VALUES: tuple[float, ...] = (
    0.0,
    -0.0,
    1.0,
    -1.0,
    0.5,
    5e-324,
    -5e-324,
    2.0**-1022,
    2.0**100,
    -(2.0**100),
    1.0 / 3.0,
    0.1,
    2.0**-52,
    1.0 + 2.0**-52,
)


def special_args(src: Source, k: int, dim: int) -> Case:
    """k arguments built from special values (signed zeros, subnormals, the range boundary
    2^100, 1 + ulp, ...) with repeated arguments, degenerate segments (a == b) and
    degenerate face frames (o == p) mixed in."""

    def num() -> float:
        if src.integer(0, 9) < 7:
            return _choice(src, SPECIAL_VALUES)
        return 4.0 * src.unit() - 2.0

    def pt(d: int) -> Point:
        return tuple(num() for _ in range(d))

    out: list[Arg] = []
    for _ in range(k):
        if out and src.integer(0, 3) == 0:
            out.append(_choice(src, out))  # a repeated argument
            continue
        kind = src.integer(0, 2 if dim == 3 else 1)
        if kind == 0:
            out.append(pt(dim))
        elif kind == 1:
            a = pt(dim)
            out.append(SegPt(a, a if src.integer(0, 4) == 0 else pt(dim), num()))
        else:
            o = pt(3)
            out.append(FacePt(o, o if src.integer(0, 4) == 0 else pt(3), pt(3), num(), num()))
    return tuple(out)


def random_point(src: Source, dim: int, wide: bool = False, tiny: bool = False) -> Point:
    return tuple(random_float(src, wide, tiny) for _ in range(dim))


# --------------------------------------------------------------------------- point sets


def collinear_points(src: Source, n: int, dim: int) -> list[Point]:
    """n distinct points (A + k D) 2^e on one line, k distinct integers in [-64, 64]."""
    a = _int_vec(src, dim, 2**24)
    d = _int_vec(src, dim, 2**20)
    if not any(d):
        d[0] = 1
    e = _scale(src)
    ks = _sample(src, range(-64, 65), n)
    return [_ints_to_point([ai + k * di for ai, di in zip(a, d)], e) for k in ks]


def coplanar_axis_points(src: Source, n: int) -> list[Point]:
    """n random dyadic 3D points sharing one coordinate (a plane x_i = c)."""
    axis = src.integer(0, 2)
    c = src.integer(-(2**24), 2**24)
    e = _scale(src)
    out = []
    for _ in range(n):
        v = _int_vec(src, 3, 2**24)
        v[axis] = c
        out.append(_ints_to_point(v, e))
    return out


def coplanar_slanted_points(src: Source, n: int) -> list[Point]:
    """n dyadic points exactly on a slanted plane.

    Either on x + y + z = 1 (x = X/2^m, y = Y/2^m, z = 1 - x - y, all exact), or on the
    integer lattice O + i U + j W of a plane with integer directions U, W (scaled by 2^e).
    """
    if src.integer(0, 1):
        m = src.integer(1, 30)
        out = []
        for _ in range(n):
            x, y = src.integer(-(2**m), 2**m), src.integer(-(2**m), 2**m)
            out.append((math.ldexp(x, -m), math.ldexp(y, -m), math.ldexp(2**m - x - y, -m)))
        return out
    o = _int_vec(src, 3, 2**24)
    u = _int_vec(src, 3, 2**10)
    w = _int_vec(src, 3, 2**10)
    if not any(u[i] * w[j] - u[j] * w[i] for i, j in ((0, 1), (1, 2), (0, 2))):
        u, w = [1, 2, 3], [3, -1, 2]
    e = _scale(src)
    out = []
    for _ in range(n):
        i, j = src.integer(-(2**10), 2**10), src.integer(-(2**10), 2**10)
        out.append(_ints_to_point([o[k] + i * u[k] + j * w[k] for k in range(3)], e))
    return out


@cache
def lattice_circle(r: int) -> tuple[tuple[int, int], ...]:
    """All integer points with x^2 + y^2 = r^2 (from the Pythagorean triples of r)."""
    return tuple(
        (x, y) for x in range(-r, r + 1) for y in range(-r, r + 1) if x * x + y * y == r * r
    )


@cache
def lattice_sphere(r: int) -> tuple[tuple[int, int, int], ...]:
    """All integer points with x^2 + y^2 + z^2 = r^2 (from the Pythagorean quadruples of r)."""
    rng = range(-r, r + 1)
    return tuple((x, y, z) for x in rng for y in rng for z in rng if x * x + y * y + z * z == r * r)


CIRCLE_RADII = (5, 25, 65, 85)  # 65 and 85 have four primitive representations
SPHERE_RADII = (3, 7, 9, 11)
# orthogonal integer frames of equal length (similarities Z^2 -> a slanted plane of Z^3)
PLANE_FRAMES = (((1, 2, 2), (2, 1, -2)), ((2, 3, 6), (3, -6, 2)), ((1, 0, 0), (0, 1, 0)))


def cocircular_points(src: Source, n: int) -> list[Point]:
    """n distinct points on one circle: integer points of x^2+y^2=r^2, translated by an
    integer centre, times 2^e."""
    r = _choice(src, CIRCLE_RADII)
    c = _int_vec(src, 2, 2**24)
    e = _scale(src)
    return [_ints_to_point([c[0] + x, c[1] + y], e) for x, y in _sample(src, lattice_circle(r), n)]


def cocircular_points_3d(src: Source, n: int) -> list[Point]:
    """n distinct points on one circle in a (usually slanted) plane of 3D: a cocircular
    lattice set mapped by O + x U + y W with U, W orthogonal of equal length."""
    r = _choice(src, CIRCLE_RADII[:2])
    u, w = _choice(src, PLANE_FRAMES)
    o = _int_vec(src, 3, 2**24)
    e = _scale(src)
    pts = _sample(src, lattice_circle(r), n)
    return [_ints_to_point([o[k] + x * u[k] + y * w[k] for k in range(3)], e) for x, y in pts]


def cospherical_points(src: Source, n: int) -> list[Point]:
    """n distinct points on one sphere (integer points of radius r, translated, times 2^e)."""
    r = _choice(src, SPHERE_RADII)
    c = _int_vec(src, 3, 2**24)
    e = _scale(src)
    pts = _sample(src, lattice_sphere(r), n)
    return [_ints_to_point([c[k] + p[k] for k in range(3)], e) for p in pts]


def cube_vertices(lo: Sequence[float] = (0.0, 0.0, 0.0), side: float = 1.0) -> list[Point]:
    """The 8 vertices of an axis-aligned cube (exact when lo and side are dyadic)."""
    return [
        (lo[0] + i * side, lo[1] + j * side, lo[2] + k * side)
        for i in (0, 1)
        for j in (0, 1)
        for k in (0, 1)
    ]


def grid_points(n: int, dim: int, step: float = 1.0) -> list[Point]:
    """All vertices of the n x ... x n integer grid (dim 2 or 3), times ``step``."""
    if dim == 2:
        return [(i * step, j * step) for i in range(n) for j in range(n)]
    return [(i * step, j * step, k * step) for i in range(n) for j in range(n) for k in range(n)]


def _cube_sample(src: Source, k: int) -> list[Point]:
    e = _scale(src)
    lo = [math.ldexp(x, e) for x in _int_vec(src, 3, 2**20)]
    side = math.ldexp(src.integer(1, 2**10), e)
    return _sample(src, cube_vertices(lo, side), k)


def _grid_sample(src: Source, k: int, dim: int) -> list[Point]:
    e = _scale(src)
    return _sample(src, grid_points(4, dim, math.ldexp(1.0, e)), k)


# --------------------------------------------------------------------------- perturbation


def nudge_ulps(x: float, k: int) -> float:
    """x moved by |k| ulps (k > 0 up, k < 0 down) with math.nextafter."""
    toward = math.inf if k > 0 else -math.inf
    for _ in range(abs(k)):
        x = math.nextafter(x, toward)
    return x


def perturb(src: Source, case: Case) -> Case:
    """Move one plain point of the case off its exact position: each coordinate by 0..4
    ulps (math.nextafter), or by a relative amount 2^-k, k in [40, 52] (rounded to the
    nearest double). At least one coordinate moves."""
    idx = [i for i, a in enumerate(case) if isinstance(a, tuple)]
    if not idx:
        return case
    i = _choice(src, idx)
    pt = list(case[i])  # type: ignore[arg-type]
    scale = max(abs(c) for c in pt) or 1.0
    forced = src.integer(0, len(pt) - 1)
    for j, x in enumerate(pt):
        if src.integer(0, 1):
            k = src.integer(0 if j != forced else 1, 4)
            pt[j] = nudge_ulps(x, _sign(src) * k)
        elif j == forced or src.integer(0, 1):
            mag = abs(x) if x != 0.0 else scale
            pt[j] = x + _sign(src) * math.ldexp(mag, -src.integer(40, 52))
    return case[:i] + (tuple(pt),) + case[i + 1 :]


# --------------------------------------------------------------------------- implicit points


def dyadic_t(src: Source) -> float:
    """k / 2^m in [0, 1]."""
    m = src.integer(0, 20)
    return math.ldexp(src.integer(0, 2**m), -m)


def nondyadic_t(src: Source) -> float:
    """A parameter whose exact value has a long binary expansion (0.1, 1/3, random)."""
    return _choice(src, (0.1, 1.0 / 3.0, 0.7, 2.0 / 3.0, src.unit(), 1.0 - 2.0**-40 * src.unit()))


def any_t(src: Source) -> float:
    return dyadic_t(src) if src.integer(0, 1) else nondyadic_t(src)


def any_uv(src: Source) -> tuple[float, float]:
    """(u, v) anywhere near the triangle: arbitrary floats in [-1, 2)."""
    return 3.0 * src.unit() - 1.0, 3.0 * src.unit() - 1.0


PointMaker = Callable[[Source, int], Point]


def _wide_point(src: Source, dim: int) -> Point:
    return random_point(src, dim, wide=True)


def _tiny_point(src: Source, dim: int) -> Point:
    return random_point(src, dim, tiny=True)


def face_frame(src: Source, rp: PointMaker = random_point) -> tuple[Point, Point, Point]:
    """o, p, q of a face: random points (from ``rp``), or dyadic points of x + y + z = 1."""
    if src.integer(0, 1):
        return rp(src, 3), rp(src, 3), rp(src, 3)
    o, p, q = coplanar_slanted_points(src, 3)
    return o, p, q


def face_points(src: Source, n: int) -> list[FacePt]:
    """n face points of one face (all exactly on the plane of o, p, q)."""
    o, p, q = face_frame(src)
    out = []
    for _ in range(n):
        u, v = any_uv(src)
        out.append(FacePt(o, p, q, u, v))
    return out


# --------------------------------------------------------------------------- families


@dataclass(frozen=True)
class Family:
    """A named way of drawing a whole argument tuple of one predicate.

    ``promise``: the sign the exact oracle must return on every case of the family
    (None: no promise, any sign).
    """

    predicate: str
    name: str
    generate: Callable[[Source], Case]
    promise: int | None = None


def _seg_mixed_2d(src: Source, k: int, rp: PointMaker = random_point) -> Case:
    """k args in 2D: a, b plain; the rest random or segment points on ab or on a random segment."""
    a, b = rp(src, 2), rp(src, 2)
    out: list[Arg] = [a, b]
    while len(out) < k:
        sel = src.integer(0, 2)
        if sel == 0:
            out.append(SegPt(a, b, any_t(src)))
        elif sel == 1:
            out.append(SegPt(rp(src, 2), rp(src, 2), any_t(src)))
        else:
            out.append(rp(src, 2))
    return _shuffle(src, out)


def _mixed_3d(src: Source, k: int, rp: PointMaker = random_point) -> Case:
    """k 3D args mixing plain, segment and face points."""
    out: list[Arg] = []
    o, p, q = face_frame(src, rp)
    for _ in range(k):
        sel = src.integer(0, 3)
        if sel == 0:
            out.append(rp(src, 3))
        elif sel == 1:
            out.append(SegPt(rp(src, 3), rp(src, 3), any_t(src)))
        elif sel == 2:
            out.append(SegPt(o, p, any_t(src)))
        else:
            out.append(FacePt(o, p, q, *any_uv(src)))
    return tuple(out)


def _shuffle(src: Source, xs: list[Arg]) -> Case:
    return tuple(_sample(src, xs, len(xs)))


def _great_circle_triangle(src: Source) -> tuple[Point, Point, Point, Point]:
    """a, b, c on a sphere and coplanar with its centre, p on the same sphere: the diametral
    ball of abc is the ball of the sphere, so p is on its boundary."""
    r = _choice(src, SPHERE_RADII)
    pts = lattice_sphere(r)
    a, b = _sample(src, pts, 2)
    cands = [
        c
        for c in pts
        if c not in (a, b)
        and a[0] * (b[1] * c[2] - b[2] * c[1])
        - a[1] * (b[0] * c[2] - b[2] * c[0])
        + a[2] * (b[0] * c[1] - b[1] * c[0])
        == 0
    ]
    c = _choice(src, cands)
    p = _choice(src, pts)
    ctr = _int_vec(src, 3, 2**24)
    e = _scale(src)
    return tuple(_ints_to_point([ctr[k] + v[k] for k in range(3)], e) for v in (a, b, c, p))  # type: ignore[return-value]


def _thales(src: Source, dim: int) -> Case:
    """a, b antipodal on a circle/sphere, p on it: p is on the diametral sphere of ab."""
    if dim == 2:
        r = _choice(src, CIRCLE_RADII)
        pts: Sequence[Sequence[int]] = lattice_circle(r)
    else:
        r = _choice(src, SPHERE_RADII)
        pts = lattice_sphere(r)
    a = _choice(src, pts)
    b = tuple(-x for x in a)
    p = _choice(src, pts)
    ctr = _int_vec(src, dim, 2**24)
    e = _scale(src)
    return tuple(_ints_to_point([ctr[k] + v[k] for k in range(dim)], e) for v in (a, b, p))


def _on_segment(src: Source, dim: int) -> Case:
    """p on the line of ab (dyadic, collinear): inside, at an end, or beyond."""
    a, b, p = collinear_points(src, 3, dim)
    return (a, b, p)


def _axis_edge_projection(src: Source) -> Case:
    """Three points of a plane x_j = c projected along axis i != j: collinear in 2D."""
    axis = src.integer(0, 2)
    j = _choice(src, [k for k in range(3) if k != axis])
    c = src.integer(-(2**24), 2**24)
    e = _scale(src)
    pts = []
    for _ in range(3):
        v = _int_vec(src, 3, 2**24)
        v[j] = c
        pts.append(_ints_to_point(v, e))
    return (*pts, axis)


# --------------------------------------------------------------------------- the meshers' bounds
#
# Arguments: the points, then the bound (a float > 0). Exact ties place a shape whose ratio or
# size is a known dyadic number with a random axis permutation and reflection, a dyadic scale
# and an integer offset (all exact), so that R = bound * l or |size| = bound holds exactly.

# (a, b, c, d) with a^2 + b^2 + c^2 = d^2 and d / (2 min(a, b, c)) dyadic: the corner
# tetrahedron with legs a, b, c has R = d / 2 and shortest edge min(a, b, c).
PYTHAGOREAN_QUADRUPLES = ((1, 2, 2, 3), (2, 3, 6, 7), (1, 4, 8, 9), (4, 4, 7, 9), (2, 6, 9, 11),
                          (1, 12, 12, 17), (8, 9, 12, 17), (2, 10, 11, 15))
# triangles (integer vertices) with R / l dyadic: isosceles (-1, 0), (1, 0), (0, h), h = 2^k
# ((1 + h^2) / (4 h)); right triangles with legs 8, 15 and 16, 63 (17 / 16, 65 / 32)
RATIO_TRIANGLES = (
    (((-1, 0), (1, 0), (0, 2)), 0.625),
    (((-1, 0), (1, 0), (0, 4)), 1.0625),
    (((-1, 0), (1, 0), (0, 8)), 2.03125),
    (((-1, 0), (1, 0), (0, 16)), 4.015625),
    (((0, 0), (8, 0), (0, 15)), 1.0625),
    (((0, 0), (16, 0), (0, 63)), 2.03125),
)


def _place(src: Source, vecs: Sequence[Sequence[int]], dim: int, e: int) -> list[Point]:
    """Integer vectors (dim coordinates) permuted, reflected and offset as integers, then
    scaled by 2^e: exact, and distances scale by 2^e exactly."""
    perm = _sample(src, list(range(dim)), dim)
    flips = [_sign(src) for _ in range(dim)]
    off = _int_vec(src, dim, 1 << 10)
    out = []
    for v in vecs:
        w = [flips[k] * v[perm[k]] + off[k] for k in range(dim)]
        out.append(_ints_to_point(w, e))
    return _sample(src, out, len(out))


def _size_scale(src: Source) -> int:
    """A binary exponent for size ties: the bound (scaled by 2^(3e) or 2^(2e)) stays a normal
    or exactly representable subnormal double."""
    k = src.integer(0, 7)
    if k == 0:
        return src.integer(-340, -320)
    if k == 1:
        return src.integer(20, 30)
    return src.integer(-30, 30)


def _bound(src: Source, lo: float, hi: float) -> float:
    return lo + (hi - lo) * src.unit()


def corner_tetrahedron_tie(src: Source) -> Case:
    """A tetrahedron with R = bound * l exactly (bound = d / (2 min(a, b, c)))."""
    a, b, c, d = _choice(src, PYTHAGOREAN_QUADRUPLES)
    legs = _sample(src, [a, b, c], 3)
    vecs = [(0, 0, 0), (legs[0], 0, 0), (0, legs[1], 0), (0, 0, legs[2])]
    return (*_place(src, vecs, 3, _scale(src)), d / (2 * min(a, b, c)))


def volume_tie(src: Source) -> Case:
    """An integer tetrahedron (scaled by 2^e) and bound = its exact |volume|: rows (a, 0, 0),
    (x, b, 0), (y, z, c) from a vertex, det = a b c with c a multiple of 3 (volume dyadic)."""
    a, b, c = src.integer(1, 64), src.integer(1, 64), 3 * src.integer(1, 21)
    x, y, z = (src.integer(-64, 64) for _ in range(3))
    vecs = [(0, 0, 0), (a, 0, 0), (x, b, 0), (y, z, c)]
    e = _size_scale(src)
    return (*_place(src, vecs, 3, e), math.ldexp(a * b * c // 3, 3 * e - 1))


def triangle_ratio_tie(src: Source, dim: int) -> Case:
    """A triangle with R = bound * l exactly, in 2D or in a coordinate plane of 3D."""
    tri, ratio = _choice(src, RATIO_TRIANGLES)
    vecs = [(*v, 0) for v in tri] if dim == 3 else [tuple(v) for v in tri]
    return (*_place(src, vecs, dim, _scale(src)), ratio)


def area_tie(src: Source) -> Case:
    """An integer triangle (scaled by 2^e) and bound = its exact |area|: (0, 0), (a, 0),
    (x, b), det = a b."""
    a, b, x = src.integer(1, 64), src.integer(1, 64), src.integer(-64, 64)
    e = _size_scale(src)
    return (*_place(src, [(0, 0), (a, 0), (x, b)], 2, e), math.ldexp(a * b, 2 * e - 1))


def _bound_families() -> list[Family]:
    F = Family
    rho = (lambda s: _bound(s, 0.5, 4.0))
    return [
        # radius_edge_over
        F("radius_edge_over", "random",
          lambda s: (*(random_point(s, 3) for _ in range(4)), rho(s))),
        F("radius_edge_over", "random_wide",
          lambda s: (*(random_point(s, 3, True) for _ in range(4)), rho(s))),
        F("radius_edge_over", "corner_tie", corner_tetrahedron_tie, 0),
        F("radius_edge_over", "coplanar_flat",
          lambda s: (*coplanar_slanted_points(s, 4), rho(s)), 1),
        F("radius_edge_over", "face_points_flat", lambda s: (*face_points(s, 4), rho(s)), 1),
        F("radius_edge_over", "mixed_implicit", lambda s: (*_mixed_3d(s, 4), rho(s))),
        F("radius_edge_over", "special_values", lambda s: (*special_args(s, 4, 3), rho(s))),
        # volume_over
        F("volume_over", "random",
          lambda s: (*(random_point(s, 3) for _ in range(4)), _bound(s, 1e-3, 0.3))),
        F("volume_over", "volume_tie", volume_tie, 0),
        F("volume_over", "mixed_implicit",
          lambda s: (*_mixed_3d(s, 4), _bound(s, 1e-3, 0.3))),
        F("volume_over", "special_values",
          lambda s: (*special_args(s, 4, 3), _bound(s, 1e-3, 0.3))),
        # triangle_radius_edge_over
        F("triangle_radius_edge_over", "random",
          lambda s: (*(random_point(s, 2) for _ in range(3)), rho(s))),
        F("triangle_radius_edge_over", "random3d",
          lambda s: (*(random_point(s, 3) for _ in range(3)), rho(s))),
        F("triangle_radius_edge_over", "ratio_tie", lambda s: triangle_ratio_tie(s, 2), 0),
        F("triangle_radius_edge_over", "ratio_tie3d", lambda s: triangle_ratio_tie(s, 3), 0),
        F("triangle_radius_edge_over", "collinear",
          lambda s: (*collinear_points(s, 3, s.integer(2, 3)), rho(s)), 1),
        F("triangle_radius_edge_over", "segment_points",
          lambda s: (*_seg_mixed_2d(s, 3), rho(s))),
        F("triangle_radius_edge_over", "face_points",
          lambda s: (*face_points(s, 3), rho(s))),
        F("triangle_radius_edge_over", "mixed_implicit",
          lambda s: (*_mixed_3d(s, 3), rho(s))),
        # area_over
        F("area_over", "random",
          lambda s: (*(random_point(s, 2) for _ in range(3)), _bound(s, 1e-3, 1.0))),
        F("area_over", "area_tie", area_tie, 0),
        F("area_over", "segment_points",
          lambda s: (*_seg_mixed_2d(s, 3), _bound(s, 1e-3, 1.0))),
        F("area_over", "special_values",
          lambda s: (*special_args(s, 3, 2), _bound(s, 1e-3, 1.0))),
    ]


def _families() -> list[Family]:
    F = Family
    fams: list[Family] = [
        # orient2d
        F("orient2d", "random", lambda s: tuple(random_point(s, 2) for _ in range(3))),
        F("orient2d", "random_wide", lambda s: tuple(random_point(s, 2, True) for _ in range(3))),
        F("orient2d", "collinear", lambda s: tuple(collinear_points(s, 3, 2)), 0),
        F("orient2d", "grid", lambda s: tuple(_grid_sample(s, 3, 2))),
        F("orient2d", "cocircular", lambda s: tuple(cocircular_points(s, 3))),
        F("orient2d", "segment_points", lambda s: _seg_mixed_2d(s, 3)),
        F(
            "orient2d",
            "segment_points_collinear",
            lambda s: _seg_collinear(s, 2),
            0,
        ),
        # orient3d
        F("orient3d", "random", lambda s: tuple(random_point(s, 3) for _ in range(4))),
        F("orient3d", "random_wide", lambda s: tuple(random_point(s, 3, True) for _ in range(4))),
        F("orient3d", "coplanar_axis", lambda s: tuple(coplanar_axis_points(s, 4)), 0),
        F("orient3d", "coplanar_slanted", lambda s: tuple(coplanar_slanted_points(s, 4)), 0),
        F(
            "orient3d",
            "collinear_plus_one",
            lambda s: _shuffle(s, [*collinear_points(s, 3, 3), random_point(s, 3)]),
            0,
        ),
        F("orient3d", "cube", lambda s: tuple(_cube_sample(s, 4))),
        F("orient3d", "grid", lambda s: tuple(_grid_sample(s, 4, 3))),
        F("orient3d", "face_points_one_plane", lambda s: tuple(face_points(s, 4)), 0),
        F("orient3d", "face_points_with_frame", _face_with_frame, 0),
        F("orient3d", "mixed_implicit", lambda s: _mixed_3d(s, 4)),
        # incircle
        F("incircle", "random", lambda s: tuple(random_point(s, 2) for _ in range(4))),
        F("incircle", "random_wide", lambda s: tuple(random_point(s, 2, True) for _ in range(4))),
        F("incircle", "cocircular", lambda s: tuple(cocircular_points(s, 4)), 0),
        F(
            "incircle",
            "collinear_first",
            lambda s: (*collinear_points(s, 3, 2), random_point(s, 2)),
            0,
        ),
        F("incircle", "grid", lambda s: tuple(_grid_sample(s, 4, 2))),
        F("incircle", "segment_points", lambda s: _seg_mixed_2d(s, 4)),
        # insphere
        F("insphere", "random", lambda s: tuple(random_point(s, 3) for _ in range(5))),
        F("insphere", "random_wide", lambda s: tuple(random_point(s, 3, True) for _ in range(5))),
        F("insphere", "cospherical", lambda s: tuple(cospherical_points(s, 5)), 0),
        F(
            "insphere",
            "coplanar_first",
            lambda s: (*coplanar_slanted_points(s, 4), random_point(s, 3)),
            0,
        ),
        F("insphere", "cube", lambda s: tuple(_cube_sample(s, 5)), 0),
        F("insphere", "grid", lambda s: tuple(_grid_sample(s, 5, 3))),
        F(
            "insphere",
            "face_points_first",
            lambda s: (*face_points(s, 4), random_point(s, 3)),
            0,
        ),
        F("insphere", "mixed_implicit", lambda s: _mixed_3d(s, 5)),
        F("insphere", "near_cospherical_face_points", _near_cospherical_face),
        # encroaches_segment
        F("encroaches_segment", "random2d", lambda s: tuple(random_point(s, 2) for _ in range(3))),
        F("encroaches_segment", "random3d", lambda s: tuple(random_point(s, 3) for _ in range(3))),
        F(
            "encroaches_segment",
            "random_wide",
            lambda s: tuple(random_point(s, 3, True) for _ in range(3)),
        ),
        F("encroaches_segment", "thales2d", lambda s: _thales(s, 2), 0),
        F("encroaches_segment", "thales3d", lambda s: _thales(s, 3), 0),
        F("encroaches_segment", "collinear", lambda s: _on_segment(s, s.integer(2, 3))),
        F("encroaches_segment", "grid", lambda s: tuple(_grid_sample(s, 3, 3))),
        F("encroaches_segment", "segment_points", lambda s: _seg_on_own_segment(s)),
        F("encroaches_segment", "mixed_implicit", lambda s: _mixed_3d(s, 3)),
        # encroaches_triangle
        F(
            "encroaches_triangle",
            "random",
            lambda s: tuple(random_point(s, 3) for _ in range(4)),
        ),
        F(
            "encroaches_triangle",
            "random_wide",
            lambda s: tuple(random_point(s, 3, True) for _ in range(4)),
        ),
        F("encroaches_triangle", "great_circle", _great_circle_triangle, 0),
        F(
            "encroaches_triangle",
            "cocircular_slanted",
            lambda s: tuple(cocircular_points_3d(s, 4)),
            0,
        ),
        F(
            "encroaches_triangle",
            "collinear_first",
            lambda s: (*collinear_points(s, 3, 3), random_point(s, 3)),
            0,
        ),
        F("encroaches_triangle", "cube", lambda s: tuple(_cube_sample(s, 4))),
        F("encroaches_triangle", "grid", lambda s: tuple(_grid_sample(s, 4, 3))),
        F("encroaches_triangle", "face_point_p", _face_point_p),
        F(
            "encroaches_triangle",
            "near_cocircular_face_points",
            lambda s: tuple(near_cocircular_face_points(s, 4)),
        ),
        F("encroaches_triangle", "mixed_implicit", lambda s: _mixed_3d(s, 4)),
        # orient2d_projected
        F(
            "orient2d_projected",
            "random",
            lambda s: (*(random_point(s, 3) for _ in range(3)), s.integer(0, 2)),
        ),
        F(
            "orient2d_projected",
            "collinear",
            lambda s: (*collinear_points(s, 3, 3), s.integer(0, 2)),
            0,
        ),
        F("orient2d_projected", "axis_plane_edge_on", _axis_edge_projection, 0),
        F(
            "orient2d_projected",
            "coplanar_slanted",
            lambda s: (*coplanar_slanted_points(s, 3), s.integer(0, 2)),
        ),
        F(
            "orient2d_projected",
            "segment_points_collinear",
            lambda s: (*_seg_collinear(s, 3), s.integer(0, 2)),
            0,
        ),
        F(
            "orient2d_projected",
            "face_points",
            lambda s: (*face_points(s, 3), s.integer(0, 2)),
        ),
        F("orient2d_projected", "grid", lambda s: (*_grid_sample(s, 3, 3), s.integer(0, 2))),
    ]
    # tiny magnitudes (underflow in the filter): one family per predicate
    tiny = [
        F(
            "orient2d",
            "random_tiny",
            lambda s: tuple(random_point(s, 2, tiny=True) for _ in range(3)),
        ),
        F(
            "orient3d",
            "random_tiny",
            lambda s: tuple(random_point(s, 3, tiny=True) for _ in range(4)),
        ),
        F(
            "incircle",
            "random_tiny",
            lambda s: tuple(random_point(s, 2, tiny=True) for _ in range(4)),
        ),
        F(
            "insphere",
            "random_tiny",
            lambda s: tuple(random_point(s, 3, tiny=True) for _ in range(5)),
        ),
        F(
            "encroaches_segment",
            "random_tiny",
            lambda s: tuple(random_point(s, 3, tiny=True) for _ in range(3)),
        ),
        F(
            "encroaches_triangle",
            "random_tiny",
            lambda s: tuple(random_point(s, 3, tiny=True) for _ in range(4)),
        ),
        F(
            "orient2d_projected",
            "random_tiny",
            lambda s: (*(random_point(s, 3, tiny=True) for _ in range(3)), s.integer(0, 2)),
        ),
    ]
    fams += tiny
    # implicit points with wide and tiny magnitudes (the dynamic filter of implicit points)
    for mk, tag in ((_wide_point, "wide"), (_tiny_point, "tiny")):
        fams += [
            F("orient2d", f"segment_points_{tag}", lambda s, mk=mk: _seg_mixed_2d(s, 3, mk)),
            F("incircle", f"segment_points_{tag}", lambda s, mk=mk: _seg_mixed_2d(s, 4, mk)),
            F("orient3d", f"mixed_implicit_{tag}", lambda s, mk=mk: _mixed_3d(s, 4, mk)),
            F("insphere", f"mixed_implicit_{tag}", lambda s, mk=mk: _mixed_3d(s, 5, mk)),
            F("encroaches_segment", f"mixed_implicit_{tag}", lambda s, mk=mk: _mixed_3d(s, 3, mk)),
            F("encroaches_triangle", f"mixed_implicit_{tag}", lambda s, mk=mk: _mixed_3d(s, 4, mk)),
            F(
                "orient2d_projected",
                f"mixed_implicit_{tag}",
                lambda s, mk=mk: (*_mixed_3d(s, 3, mk), s.integer(0, 2)),
            ),
            F(
                "orient3d",
                f"face_points_one_plane_{tag}",
                lambda s, mk=mk: tuple(_face_points_rp(s, 4, mk)),
                0,
            ),
        ]
    # face points of a frame moved by a few ulps: near-coplanar with exact implicit points
    fams += [
        F("orient3d", "near_face_points_other_frame", lambda s: _face_points_nudged_frame(s, 4)),
        F(
            "insphere",
            "near_face_points_other_frame",
            lambda s: (*_face_points_nudged_frame(s, 4), random_point(s, 3)),
        ),
    ]
    # the top of the accepted range, with implicit points (overflow of the filter's products)
    fams += [
        F("orient2d", "extreme_range", lambda s: extreme_args(s, 3, 2)),
        F("orient3d", "extreme_range", lambda s: extreme_args(s, 4, 3)),
        F("incircle", "extreme_range", lambda s: extreme_args(s, 4, 2)),
        F("insphere", "extreme_range", lambda s: extreme_args(s, 5, 3)),
        F("encroaches_segment", "extreme_range", lambda s: extreme_args(s, 3, s.integer(2, 3))),
        F("encroaches_triangle", "extreme_range", lambda s: extreme_args(s, 4, 3)),
        F(
            "orient2d_projected",
            "extreme_range",
            lambda s: (*extreme_args(s, 3, 3), s.integer(0, 2)),
        ),
    ]
    # special values, repeated arguments, degenerate segments and frames
    fams += [
        F("orient2d", "special_values", lambda s: special_args(s, 3, 2)),
        F("orient3d", "special_values", lambda s: special_args(s, 4, 3)),
        F("incircle", "special_values", lambda s: special_args(s, 4, 2)),
        F("insphere", "special_values", lambda s: special_args(s, 5, 3)),
        F("encroaches_segment", "special_values", lambda s: special_args(s, 3, s.integer(2, 3))),
        F("encroaches_triangle", "special_values", lambda s: special_args(s, 4, 3)),
        F(
            "orient2d_projected",
            "special_values",
            lambda s: (*special_args(s, 3, 3), s.integer(0, 2)),
        ),
    ]
    fams += _bound_families()
    # near-degenerate twins of every exactly degenerate family made of plain points
    near = []
    for f in fams:
        if f.promise is not None and f.name not in NO_NEAR:
            near.append(F(f.predicate, "near_" + f.name, _near(f.generate)))
    return fams + near


NO_NEAR = {
    "face_points_flat",
    "face_points_one_plane",
    "face_points_one_plane_wide",
    "face_points_one_plane_tiny",
    "face_points_first",
}  # no plain point to move (or moving it cannot break the degeneracy)


def _near(gen: Callable[[Source], Case]) -> Callable[[Source], Case]:
    return lambda s: perturb(s, gen(s))


def _face_points_rp(src: Source, n: int, rp: PointMaker) -> list[FacePt]:
    o, p, q = face_frame(src, rp)
    return [FacePt(o, p, q, *any_uv(src)) for _ in range(n)]


def _face_points_nudged_frame(src: Source, n: int) -> list[FacePt]:
    """n face points of one face, except one whose frame has one coordinate moved 1..4 ulps."""
    pts = face_points(src, n)
    i = src.integer(0, n - 1)
    f = pts[i]
    frame = [list(f.o), list(f.p), list(f.q)]
    k, j = src.integer(0, 2), src.integer(0, 2)
    frame[k][j] = nudge_ulps(frame[k][j], _sign(src) * src.integer(1, 4))
    pts[i] = FacePt(tuple(frame[0]), tuple(frame[1]), tuple(frame[2]), f.u, f.v)
    return pts


def _seg_collinear(src: Source, dim: int) -> Case:
    """Three args on the segment line ab: a, b and segment points of ab, in random order."""
    a, b = random_point(src, dim), random_point(src, dim)
    pool: list[Arg] = [a, b, SegPt(a, b, any_t(src)), SegPt(a, b, any_t(src))]
    return tuple(_sample(src, pool, 3))


def _seg_on_own_segment(src: Source) -> Case:
    """(a, b, SegPt(a, b, t)): +1 for 0 < t < 1, 0 at t in {0, 1}."""
    dim = src.integer(2, 3)
    a, b = random_point(src, dim), random_point(src, dim)
    return (a, b, SegPt(a, b, any_t(src)))


def _face_with_frame(src: Source) -> Case:
    """Two of o, p, q plus two face points of their face (all on one plane)."""
    o, p, q = face_frame(src)
    pool: list[Arg] = [o, p, q, FacePt(o, p, q, *any_uv(src)), FacePt(o, p, q, *any_uv(src))]
    return tuple(_sample(src, pool, 4))


def near_cocircular_face_points(src: Source, n: int) -> list[FacePt]:
    """n face points of a rounded rotated unit frame whose (u, v) lie on one circle: on an
    exactly orthonormal frame they would be cocircular; on the rounded one they miss by about
    an ulp (the points of a slanted facet that would be degenerate on an axis-aligned one)."""
    a, b = 2 * math.pi * src.unit(), 2 * math.pi * src.unit()
    e1 = (math.cos(a), math.sin(a), 0.0)
    e2 = (-math.sin(a) * math.cos(b), math.cos(a) * math.cos(b), math.sin(b))
    o = random_point(src, 3)
    p = tuple(o[i] + e1[i] for i in range(3))
    q = tuple(o[i] + e2[i] for i in range(3))
    r = _choice(src, CIRCLE_RADII[:2])
    ring = _sample(src, list(lattice_circle(r)), n)
    cu, cv = src.integer(-8, 8) / 32, src.integer(-8, 8) / 32
    return [FacePt(o, p, q, cu + x / (4 * r), cv + y / (4 * r)) for x, y in ring]


def _near_cospherical_face(src: Source) -> Case:
    """insphere: three near-cocircular face points, an apex off their plane, a fourth one."""
    f = near_cocircular_face_points(src, 4)
    o = f[0].o
    apex = (o[0] + 0.3 * src.unit(), o[1] + 0.3 * src.unit(), o[2] + 0.5 + 0.3 * src.unit())
    return (f[0], f[1], f[2], apex, f[3])


def _face_point_p(src: Source) -> Case:
    """Triangle abc = (o, p, q) of a face and p a face point of it (coplanar in-circle)."""
    o, p, q = face_frame(src)
    return (o, p, q, FacePt(o, p, q, *any_uv(src)))


FAMILIES: tuple[Family, ...] = tuple(_families())


def families(predicate: str) -> list[Family]:
    """The families of one predicate."""
    if predicate not in PREDICATES:
        raise ValueError(f"unknown predicate {predicate!r}")
    return [f for f in FAMILIES if f.predicate == predicate]


def family(predicate: str, name: str) -> Family:
    for f in families(predicate):
        if f.name == name:
            return f
    raise ValueError(f"no family {name!r} for predicate {predicate!r}")


# --------------------------------------------------------------------------- drivers


def deterministic_cases(predicate: str, count: int, seed: int = 0) -> list[tuple[str, Case]]:
    """``count`` cases of ``predicate``, round-robin over its families, from ``seed``.

    The same (predicate, count, seed) always gives the same cases.
    """
    fams = families(predicate)
    rng = random.Random(seed * 1_000_003 + zlib.crc32(predicate.encode()))
    src = RandomSource(rng)
    return [(fams[i % len(fams)].name, fams[i % len(fams)].generate(src)) for i in range(count)]


def case_strategy(predicate: str, name: str | None = None) -> st.SearchStrategy[Case]:
    """Hypothesis strategy of argument tuples of ``predicate`` (one family, or all)."""
    fams = [family(predicate, name)] if name is not None else families(predicate)
    return st.one_of(
        *(st.composite(lambda draw, f=f: f.generate(DrawSource(draw)))() for f in fams)
    )


def point_set_strategy(gen: Callable[[Source, int], list[Point]], n: int) -> st.SearchStrategy:
    """Hypothesis strategy of the point sets of a generator such as :func:`cospherical_points`."""
    return st.composite(lambda draw: gen(DrawSource(draw), n))()


# --------------------------------------------------------------------------- the library


def to_library(arg: Arg) -> Any:
    """Convert a generated argument to what ``incremesh.predicates`` takes (tests only)."""
    import incremesh

    if isinstance(arg, SegPt):
        return incremesh.SegmentPoint(arg.a, arg.b, arg.t)
    if isinstance(arg, FacePt):
        return incremesh.FacePoint(arg.o, arg.p, arg.q, arg.u, arg.v)
    return arg


def case_to_library(case: Case) -> tuple[Any, ...]:
    return tuple(to_library(a) for a in case)
