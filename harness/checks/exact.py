"""Exact rational oracle for every geometric sign the harness decides.

Owns: the independent reference implementation of the predicate layer and the
exact helpers the other checks build on (vectors, determinants, circumcentres, distances).

Every value here is a :class:`fractions.Fraction`; floats and ints are converted exactly
with ``Fraction(x)`` (a float is a dyadic rational, so nothing is rounded). Implicit points
are evaluated exactly from their definition (DESIGN.md section 2):

* a segment point (attributes ``a, b, t``) is ``a + t (b - a)``;
* a face point (attributes ``o, p, q, u, v``) is ``o + u (p - o) + v (q - o)``.

The formulas follow the definitions literally (a circle test computes the circumcentre and
compares squared distances, an orientation is a determinant of edge vectors) so that the
oracle is obviously right; it is slow on purpose and shares no code with :mod:`incremesh`,
which it must never import.

Sign conventions (identical to ``incremesh.predicates``):

* ``orient2d(a, b, c)``: +1 if det[b-a; c-a] > 0 (counterclockwise);
* ``orient3d(a, b, c, d)``: +1 if det[b-a; c-a; d-a] > 0 (rows);
* ``incircle(a, b, c, d)`` / ``insphere(a, b, c, d, e)``: +1 if the last point is strictly
  inside the circle / sphere through the others, whatever their orientation; 0 on it, or
  when the first points are collinear / coplanar (there is no circle / sphere);
* ``encroaches_segment(a, b, p)``: sign of -(p-a).(p-b) (+1 strictly inside the open
  diametral ball of ab);
* ``encroaches_triangle(a, b, c, p)``: +1 if p is strictly inside the smallest ball through
  a, b, c (centred at the circumcentre of the triangle, in its plane); 0 on its sphere or if
  a, b, c are collinear;
* ``orient2d_projected(a, b, c, axis)``: orient2d after dropping coordinate ``axis`` of 3D
  points, the other two kept in order;
* ``radius_edge_over(a, b, c, d, bound)`` / ``triangle_radius_edge_over(a, b, c, bound)``:
  sign of R - bound * l (circumradius, shortest edge), +1 when degenerate (R infinite);
* ``volume_over(a, b, c, d, bound)`` / ``area_over(a, b, c, bound)``: sign of |volume| -
  bound, |area| - bound.
"""

from __future__ import annotations

import numbers
from collections.abc import Sequence
from fractions import Fraction
from typing import Any, Union

Number = Union[int, float, Fraction]
Vec = tuple[Fraction, ...]

__all__ = [
    "Vec",
    "add",
    "area_over",
    "circumcenter2d",
    "circumcenter3d",
    "cross",
    "det2",
    "det3",
    "dot",
    "encroaches_segment",
    "encroaches_triangle",
    "incircle",
    "insphere",
    "orient2d",
    "orient2d_projected",
    "orient3d",
    "project",
    "radius_edge_over",
    "scale",
    "sign",
    "squared_distance",
    "sub",
    "to_exact",
    "triangle_circumcenter3d",
    "triangle_radius_edge_over",
    "volume_over",
]


# --------------------------------------------------------------------------- conversion


def _frac(x: Any, what: str) -> Fraction:
    """Exact rational value of one coordinate or parameter.

    Accepts Fractions, ints (and numpy integers), and floats of any width (Python and numpy
    floats, through their exact ``as_integer_ratio``). Strings, nan and infinities are refused.
    """
    if isinstance(x, Fraction):
        return x
    if isinstance(x, (str, bytes)):
        raise ValueError(f"exact: {what} = {x!r} is not a number")  # noqa: TRY004 - as the library
    try:
        if isinstance(x, numbers.Integral):
            return Fraction(int(x))
        if hasattr(x, "as_integer_ratio"):
            n, d = x.as_integer_ratio()
            return Fraction(n, d)
        return Fraction(x)
    except (ValueError, OverflowError, TypeError) as exc:
        raise ValueError(f"exact: {what} = {x!r} has no exact rational value") from exc


def _plain(p: Any, what: str) -> Vec:
    try:
        coords = list(p)
    except TypeError as exc:
        raise ValueError(f"exact: {what} is not a point: {p!r}") from exc
    if len(coords) not in (2, 3):
        raise ValueError(f"exact: {what} has {len(coords)} coordinates (need 2 or 3)")
    return tuple(_frac(x, f"{what}[{i}]") for i, x in enumerate(coords))


def to_exact(p: Any, what: str = "point") -> Vec:
    """The exact position of ``p`` as a tuple of Fractions.

    ``p`` is a sequence of 2 or 3 numbers, a segment point (attributes ``a, b, t``), or a
    face point (attributes ``o, p, q, u, v``); the implicit kinds are evaluated exactly.
    """
    if all(hasattr(p, n) for n in ("o", "p", "q", "u", "v")):
        o = _plain(p.o, f"{what}.o")
        pp = _plain(p.p, f"{what}.p")
        q = _plain(p.q, f"{what}.q")
        u = _frac(p.u, f"{what}.u")
        v = _frac(p.v, f"{what}.v")
        if not len(o) == len(pp) == len(q):
            raise ValueError(f"exact: {what} mixes dimensions in o, p, q")
        return tuple(oi + u * (pi - oi) + v * (qi - oi) for oi, pi, qi in zip(o, pp, q))
    if all(hasattr(p, n) for n in ("a", "b", "t")):
        a = _plain(p.a, f"{what}.a")
        b = _plain(p.b, f"{what}.b")
        t = _frac(p.t, f"{what}.t")
        if len(a) != len(b):
            raise ValueError(f"exact: {what} mixes dimensions in a, b")
        return tuple(ai + t * (bi - ai) for ai, bi in zip(a, b))
    return _plain(p, what)


def _points(names: str, pts: Sequence[Any], dim: int | None) -> list[Vec]:
    """Convert the arguments of a predicate and check they share one dimension."""
    out = [to_exact(p, repr(n)) for n, p in zip(names, pts)]
    dims = {len(v) for v in out}
    if len(dims) != 1:
        raise ValueError(f"exact: arguments {names} mix dimensions {sorted(dims)}")
    if dim is not None and dims != {dim}:
        raise ValueError(f"exact: arguments {names} must be {dim}D points, got {dims.pop()}D")
    return out


# --------------------------------------------------------------------------- vectors


def _zip(a: Sequence[Number], b: Sequence[Number]) -> zip:
    if len(a) != len(b):
        raise ValueError(f"exact: vectors of different lengths {len(a)} and {len(b)}")
    return zip(a, b)


def _f(x: Number) -> Fraction:
    """x as a Fraction (no copy when it already is one)."""
    return x if isinstance(x, Fraction) else Fraction(x)


def sign(x: Number) -> int:
    """-1, 0 or +1."""
    return (x > 0) - (x < 0)


def sub(a: Sequence[Number], b: Sequence[Number]) -> Vec:
    """a - b, exactly."""
    return tuple(_f(x) - _f(y) for x, y in _zip(a, b))


def add(a: Sequence[Number], b: Sequence[Number]) -> Vec:
    """a + b, exactly."""
    return tuple(_f(x) + _f(y) for x, y in _zip(a, b))


def scale(s: Number, a: Sequence[Number]) -> Vec:
    """s * a, exactly."""
    return tuple(_f(s) * _f(x) for x in a)


def dot(a: Sequence[Number], b: Sequence[Number]) -> Fraction:
    """Inner product, exactly."""
    return sum((_f(x) * _f(y) for x, y in _zip(a, b)), Fraction(0))


def cross(a: Sequence[Number], b: Sequence[Number]) -> Vec:
    """Cross product of two 3-vectors, exactly."""
    ax, ay, az = (_f(x) for x in a)
    bx, by, bz = (_f(x) for x in b)
    return (ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx)


def det2(r0: Sequence[Number], r1: Sequence[Number]) -> Fraction:
    """Determinant of the 2x2 matrix with rows r0, r1."""
    return _f(r0[0]) * _f(r1[1]) - _f(r0[1]) * _f(r1[0])


def det3(r0: Sequence[Number], r1: Sequence[Number], r2: Sequence[Number]) -> Fraction:
    """Determinant of the 3x3 matrix with rows r0, r1, r2 (triple product r0 . (r1 x r2))."""
    return dot(r0, cross(r1, r2))


def squared_distance(a: Any, b: Any) -> Fraction:
    """|a - b|^2 exactly (points of any supported kind)."""
    d = sub(to_exact(a, "a"), to_exact(b, "b"))
    return dot(d, d)


# --------------------------------------------------------------------------- circumcentres


def circumcenter2d(a: Any, b: Any, c: Any) -> Vec | None:
    """Exact circumcentre of triangle abc in 2D, or None if a, b, c are collinear.

    The centre x = a + w satisfies |x - a| = |x - b| = |x - c|, i.e. the linear system
    w.(b-a) = |b-a|^2 / 2, w.(c-a) = |c-a|^2 / 2, solved by Cramer's rule.
    """
    pa, pb, pc = _points("abc", (a, b, c), 2)
    e1, e2 = sub(pb, pa), sub(pc, pa)
    d = det2(e1, e2)
    if d == 0:
        return None
    r1, r2 = dot(e1, e1) / 2, dot(e2, e2) / 2
    wx = det2((r1, e1[1]), (r2, e2[1])) / d
    wy = det2((e1[0], r1), (e2[0], r2)) / d
    return (pa[0] + wx, pa[1] + wy)


def circumcenter3d(a: Any, b: Any, c: Any, d: Any) -> Vec | None:
    """Exact circumcentre of tetrahedron abcd, or None if the four points are coplanar.

    x = a + w with w.(b-a) = |b-a|^2/2, w.(c-a) = |c-a|^2/2, w.(d-a) = |d-a|^2/2 (Cramer).
    """
    pa, pb, pc, pd = _points("abcd", (a, b, c, d), 3)
    rows = [sub(pb, pa), sub(pc, pa), sub(pd, pa)]
    det = det3(*rows)
    if det == 0:
        return None
    rhs = [dot(r, r) / 2 for r in rows]
    w = []
    for k in range(3):
        m = [tuple(rhs[i] if j == k else rows[i][j] for j in range(3)) for i in range(3)]
        w.append(det3(*m) / det)
    return tuple(pa[i] + w[i] for i in range(3))


def triangle_circumcenter3d(a: Any, b: Any, c: Any) -> Vec | None:
    """Exact circumcentre of triangle abc (2D or 3D), in the plane of abc; None if collinear.

    x = a + s (b-a) + r (c-a) with (x-a).(b-a) = |b-a|^2/2 and (x-a).(c-a) = |c-a|^2/2:
    a 2x2 system with the Gram matrix of the edge vectors (singular iff collinear).
    """
    pa, pb, pc = _points("abc", (a, b, c), None)
    e1, e2 = sub(pb, pa), sub(pc, pa)
    g11, g12, g22 = dot(e1, e1), dot(e1, e2), dot(e2, e2)
    g = g11 * g22 - g12 * g12
    if g == 0:
        return None
    r1, r2 = g11 / 2, g22 / 2
    s = (r1 * g22 - g12 * r2) / g
    r = (g11 * r2 - g12 * r1) / g
    return tuple(pa[i] + s * e1[i] + r * e2[i] for i in range(len(pa)))


# --------------------------------------------------------------------------- predicates


def orient2d(a: Any, b: Any, c: Any) -> int:
    """Sign of det[b-a; c-a] for 2D points (+1 counterclockwise)."""
    pa, pb, pc = _points("abc", (a, b, c), 2)
    return sign(det2(sub(pb, pa), sub(pc, pa)))


def orient3d(a: Any, b: Any, c: Any, d: Any) -> int:
    """Sign of det[b-a; c-a; d-a] (rows) for 3D points."""
    pa, pb, pc, pd = _points("abcd", (a, b, c, d), 3)
    return sign(det3(sub(pb, pa), sub(pc, pa), sub(pd, pa)))


def incircle(a: Any, b: Any, c: Any, d: Any) -> int:
    """+1 if d is strictly inside the circle through a, b, c; 0 on it or if abc collinear."""
    pa, pb, pc, pd = _points("abcd", (a, b, c, d), 2)
    x = circumcenter2d(pa, pb, pc)
    if x is None:
        return 0
    return sign(dot(sub(pa, x), sub(pa, x)) - dot(sub(pd, x), sub(pd, x)))


def insphere(a: Any, b: Any, c: Any, d: Any, e: Any) -> int:
    """+1 if e is strictly inside the sphere through a, b, c, d; 0 on it or if coplanar."""
    pa, pb, pc, pd, pe = _points("abcde", (a, b, c, d, e), 3)
    x = circumcenter3d(pa, pb, pc, pd)
    if x is None:
        return 0
    return sign(dot(sub(pa, x), sub(pa, x)) - dot(sub(pe, x), sub(pe, x)))


def encroaches_segment(a: Any, b: Any, p: Any) -> int:
    """Sign of -(p-a).(p-b): +1 iff p is strictly inside the diametral ball of ab."""
    pa, pb, pp = _points("abp", (a, b, p), None)
    return sign(-dot(sub(pp, pa), sub(pp, pb)))


def encroaches_triangle(a: Any, b: Any, c: Any, p: Any) -> int:
    """+1 iff p is strictly inside the diametral ball of triangle abc (3D points).

    The ball is centred at the circumcentre of abc (in its plane) with the circumradius;
    0 if p is on its sphere or if a, b, c are collinear (no such ball).
    """
    pa, pb, pc, pp = _points("abcp", (a, b, c, p), 3)
    x = triangle_circumcenter3d(pa, pb, pc)
    if x is None:
        return 0
    return sign(dot(sub(pa, x), sub(pa, x)) - dot(sub(pp, x), sub(pp, x)))


def project(p: Sequence[Fraction], axis: int) -> Vec:
    """Drop coordinate ``axis`` of a 3D point, keeping the other two in order."""
    if axis not in (0, 1, 2):
        raise ValueError(f"exact: axis must be 0, 1 or 2, got {axis!r}")
    return tuple(x for i, x in enumerate(p) if i != axis)


def orient2d_projected(a: Any, b: Any, c: Any, axis: int) -> int:
    """orient2d of 3D points a, b, c after dropping coordinate ``axis``."""
    pa, pb, pc = _points("abc", (a, b, c), 3)
    return orient2d(project(pa, axis), project(pb, axis), project(pc, axis))


# --------------------------------------------------------------------------- the meshers' bounds


def _shortest_squared(pts: Sequence[Vec]) -> Fraction:
    return min(dot(sub(p, q), sub(p, q)) for i, p in enumerate(pts) for q in pts[i + 1:])


def radius_edge_over(a: Any, b: Any, c: Any, d: Any, bound: Number) -> int:
    """Sign of R - bound * l for tetrahedron abcd (R its circumradius, l its shortest edge);
    +1 for a flat tetrahedron (no circumsphere: R infinite)."""
    pts = _points("abcd", (a, b, c, d), 3)
    x = circumcenter3d(*pts)
    if x is None:
        return 1
    B = _f(bound)
    return sign(dot(sub(pts[0], x), sub(pts[0], x)) - B * B * _shortest_squared(pts))


def volume_over(a: Any, b: Any, c: Any, d: Any, bound: Number) -> int:
    """Sign of |volume of abcd| - bound (volume = det[b-a; c-a; d-a] / 6)."""
    pa, pb, pc, pd = _points("abcd", (a, b, c, d), 3)
    return sign(abs(det3(sub(pb, pa), sub(pc, pa), sub(pd, pa))) / 6 - _f(bound))


def triangle_radius_edge_over(a: Any, b: Any, c: Any, bound: Number) -> int:
    """Sign of R - bound * l for triangle abc (2D or 3D; R its circumradius, l its shortest
    edge); +1 for collinear points (R infinite)."""
    pts = _points("abc", (a, b, c), None)
    x = triangle_circumcenter3d(*pts)
    if x is None:
        return 1
    B = _f(bound)
    return sign(dot(sub(pts[0], x), sub(pts[0], x)) - B * B * _shortest_squared(pts))


def area_over(a: Any, b: Any, c: Any, bound: Number) -> int:
    """Sign of |area of abc| - bound for 2D points (area = det[b-a; c-a] / 2)."""
    pa, pb, pc = _points("abc", (a, b, c), 2)
    return sign(abs(det2(sub(pb, pa), sub(pc, pa))) / 2 - _f(bound))
