"""Deterministic 2D input families (PSLGs) with dyadic coordinates.

Owns: the 2D analogues of the 3D families (squares, grids of squares, square annuli and
squares with an n-gon hole, cocircular point sets, many collinear segments, L-shapes, small
input angles), the dyadic helpers shared with :mod:`harness.generators.families3d`, and the
:class:`FamilyCase` record the catalogues (``catalogue()``) are made of.

Every coordinate is a dyadic rational (an integer times a power of two) small enough to be a
double exactly, so that degeneracies (collinear, cocircular) hold exactly in binary. Points
that are not dyadic by nature (on a circle, at an angle) are rounded to a grid of spacing
``2**-bits`` *before* the PSLG is built: the PSLG is then exactly what its coordinates say,
and every property a family promises is stated about the rounded coordinates.

Orientation convention, shared with the 3D prisms: an outer boundary loop is listed
counterclockwise, a hole loop clockwise (the domain is on the left of every directed edge).
Segments are written in loop order, so the loops can be read back from them.
"""

from __future__ import annotations

import functools
import math
from collections import defaultdict
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from fractions import Fraction

import numpy as np

from harness.plc import PLC, Region

Number = int | float | Fraction
Point2 = tuple[Fraction, Fraction]

# Largest exponent range we produce: |coordinate| < 2**20 with at most 2**-30 resolution,
# well inside the double mantissa and the predicates' range (|x| <= 2**100).
DEFAULT_BITS = 20


class NotDyadicError(ValueError):
    """A coordinate is not exactly a double (e.g. a Fraction with a denominator 3)."""


# --------------------------------------------------------------------------- dyadic helpers


def exact_float(x: Number, what: str = "coordinate") -> float:
    """``x`` as a double, raising :class:`NotDyadicError` if that would round."""
    f = float(x)
    if not math.isfinite(f) or Fraction(f) != Fraction(x):
        raise NotDyadicError(f"{what} = {x!r} is not exactly representable as a double")
    return f


def round_dyadic(x: float, bits: int = DEFAULT_BITS) -> Fraction:
    """The multiple of ``2**-bits`` nearest to ``x`` (ties to even), as a Fraction."""
    scale = 1 << bits
    return Fraction(round(Fraction(x) * scale), scale)


def is_dyadic(x: float, max_bits: int = 64) -> bool:
    """True iff ``x`` is an integer times ``2**-k`` for some ``k <= max_bits``."""
    d = Fraction(x).denominator
    return d & (d - 1) == 0 and d.bit_length() - 1 <= max_bits


def ngon(
    n: int, center: tuple[Number, Number], radius: float, *, bits: int = DEFAULT_BITS,
    phase: float = 0.0,
) -> list[Point2]:
    """Vertices of a regular n-gon (counterclockwise), each rounded to the ``2**-bits`` grid.

    The rounded polygon is not regular; what is promised (and tested) is that it is a simple
    counterclockwise polygon with distinct vertices whenever ``radius * 2**bits`` is large
    compared with ``n`` (the rounding moves each vertex by at most ``2**-bits / sqrt 2``).
    """
    if n < 3:
        raise ValueError(f"ngon: n = {n} must be at least 3")
    cx, cy = Fraction(center[0]), Fraction(center[1])
    pts = []
    for k in range(n):
        a = phase + 2.0 * math.pi * k / n
        pts.append((cx + round_dyadic(radius * math.cos(a), bits),
                    cy + round_dyadic(radius * math.sin(a), bits)))
    return pts


def shoelace(loop: Sequence[Sequence[Number]]) -> Fraction:
    """Exact signed area of a closed polygon (positive if counterclockwise)."""
    s = Fraction(0)
    n = len(loop)
    for i in range(n):
        x0, y0 = (Fraction(c) for c in loop[i][:2])
        x1, y1 = (Fraction(c) for c in loop[(i + 1) % n][:2])
        s += x0 * y1 - x1 * y0
    return s / 2


def rectangle_loop(x0: Number, y0: Number, x1: Number, y1: Number) -> list[Point2]:
    """Counterclockwise corners of the axis-parallel rectangle [x0, x1] x [y0, y1]."""
    a, b, c, d = (Fraction(v) for v in (x0, y0, x1, y1))
    return [(a, b), (c, b), (c, d), (a, d)]


# --------------------------------------------------------------------------- the record


@dataclass
class FamilyCase:
    """One deterministic family member, as the catalogues and ``writeout`` list it.

    ``measure`` is the area (2D) or volume (3D) the domain is meant to have, computed from the
    family's parameters by a formula independent of the PLC's elements (None if the family is
    not a closed domain, e.g. a point set). ``expected`` is the outcome the meshers should
    reach (``mesh``, or ``error:<ExceptionName>``) and ``reason`` says why.
    """

    name: str
    dim: int
    build: Callable[[], PLC]
    measure: Fraction | None = None
    expected: str = "mesh"
    reason: str = ""
    options: str = ""
    tags: tuple[str, ...] = field(default_factory=tuple)


# --------------------------------------------------------------------------- builder


class PSLGBuilder:
    """Accumulates vertices (deduplicated by exact coordinates) and segments."""

    def __init__(self) -> None:
        self._index: dict[tuple[float, float], int] = {}
        self.vertices: list[tuple[float, float]] = []
        self.segments: list[tuple[int, int]] = []
        self.segment_markers: list[int] = []
        self.holes: list[tuple[float, float]] = []
        self.regions: list[Region] = []

    def vertex(self, p: Sequence[Number]) -> int:
        key = (exact_float(p[0], "x"), exact_float(p[1], "y"))
        if key not in self._index:
            self._index[key] = len(self.vertices)
            self.vertices.append(key)
        return self._index[key]

    def segment(self, p: Sequence[Number], q: Sequence[Number], marker: int = 0) -> None:
        a, b = self.vertex(p), self.vertex(q)
        if a == b:
            raise ValueError(f"segment from {p} to itself")
        self.segments.append((a, b))
        self.segment_markers.append(marker)

    def loop(self, pts: Sequence[Sequence[Number]], marker: int = 0) -> None:
        for i in range(len(pts)):
            self.segment(pts[i], pts[(i + 1) % len(pts)], marker)

    def hole(self, p: Sequence[Number]) -> None:
        self.holes.append((exact_float(p[0], "hole x"), exact_float(p[1], "hole y")))

    def region(self, p: Sequence[Number], attribute: float = 0.0) -> None:
        pt = np.array([exact_float(p[0], "region x"), exact_float(p[1], "region y")])
        self.regions.append(Region(point=pt, attribute=attribute))

    def build(self, name: str) -> PLC:
        return PLC(
            dim=2,
            vertices=np.array(self.vertices, dtype=np.float64).reshape(-1, 2),
            segments=np.array(self.segments, dtype=np.int64).reshape(-1, 2),
            holes=np.array(self.holes, dtype=np.float64).reshape(-1, 2),
            regions=list(self.regions),
            segment_markers=np.array(self.segment_markers, dtype=np.int64),
            name=name,
        )


# --------------------------------------------------------------------------- families


def rectangle(width: Number = 1, height: Number = 1, origin: tuple[Number, Number] = (0, 0),
              name: str = "") -> PLC:
    """The rectangle [ox, ox + width] x [oy, oy + height]: 4 vertices, 4 segments."""
    ox, oy = Fraction(origin[0]), Fraction(origin[1])
    b = PSLGBuilder()
    b.loop(rectangle_loop(ox, oy, ox + Fraction(width), oy + Fraction(height)))
    return b.build(name or f"rect_{width}x{height}".replace("/", "_"))


def unit_square() -> PLC:
    return rectangle(1, 1, name="square")


def square_grid(k: int, size: Number = 1) -> PLC:
    """A k x k grid of squares of side ``size / k`` (size / k dyadic): every grid edge is a
    segment, every cell a region (attribute = its index)."""
    h = Fraction(size) / max(k, 1)
    if k < 1 or h.denominator & (h.denominator - 1):
        raise ValueError(f"square_grid: spacing size / k = {h} is not dyadic (k = {k})")
    b = PSLGBuilder()
    for i in range(k + 1):
        for j in range(k):
            b.segment((i * h, j * h), (i * h, (j + 1) * h))  # vertical edges
            b.segment((j * h, i * h), ((j + 1) * h, i * h))  # horizontal edges
    for i in range(k):
        for j in range(k):
            b.region(((i + Fraction(1, 2)) * h, (j + Fraction(1, 2)) * h), float(i * k + j))
    return b.build(f"square_grid_{k}")


def square_annulus(outer: Number = 1, inner: Number = Fraction(1, 2)) -> PLC:
    """The square [0, outer]^2 minus the concentric open square of side ``inner``."""
    o, i = Fraction(outer), Fraction(inner)
    if not 0 < i < o:
        raise ValueError(f"square_annulus: need 0 < inner < outer, got {inner}, {outer}")
    c = o / 2
    b = PSLGBuilder()
    b.loop(rectangle_loop(0, 0, o, o))
    b.loop(rectangle_loop(c - i / 2, c - i / 2, c + i / 2, c + i / 2)[::-1])
    b.hole((c, c))
    return b.build("square_annulus")


def ngon_annulus(n: int = 16, radius: float = 0.25, outer: Number = 1,
                 bits: int = DEFAULT_BITS) -> PLC:
    """The square [0, outer]^2 with an n-gon hole of circumradius ``radius`` at its centre
    (the n-gon's vertices rounded to the 2**-bits grid)."""
    c = Fraction(outer) / 2
    b = PSLGBuilder()
    b.loop(rectangle_loop(0, 0, outer, outer))
    b.loop(ngon(n, (c, c), radius, bits=bits)[::-1])
    b.hole((c, c))
    return b.build(f"ngon_annulus_{n}")


def ngon_annulus_area(n: int = 16, radius: float = 0.25, outer: Number = 1,
                      bits: int = DEFAULT_BITS) -> Fraction:
    """Area of :func:`ngon_annulus` (square minus the rounded n-gon, by the shoelace formula)."""
    c = Fraction(outer) / 2
    return Fraction(outer) ** 2 - shoelace(ngon(n, (c, c), radius, bits=bits))


def pythagorean_pairs(r2: int) -> list[tuple[int, int]]:
    """All integer (x, y) with x^2 + y^2 = r2, in a fixed order."""
    out = []
    r = math.isqrt(r2)
    for x in range(-r, r + 1):
        y2 = r2 - x * x
        y = math.isqrt(y2)
        if y * y == y2:
            out.extend([(x, y)] if y == 0 else [(x, -y), (x, y)])
    return out


def cocircular_points(r2: int = 65, shift: int = 4) -> PLC:
    """The integer points of the circle x^2 + y^2 = r2 scaled by 2**-shift, as free vertices
    inside a square box whose side is twice the radius plus a margin of a quarter radius.

    r2 = 65 = 5 * 13 has 16 such points; r2 = 325 has 24.
    """
    pts = pythagorean_pairs(r2)
    s = Fraction(1, 1 << shift)
    r = math.isqrt(r2) + 1  # strictly outside the circle
    half = Fraction(r) * s * Fraction(5, 4)
    b = PSLGBuilder()
    b.loop(rectangle_loop(-half, -half, half, half))
    for x, y in pts:
        b.vertex((x * s, y * s))
    return b.build(f"cocircular_{r2}")


def collinear_segments(n: int = 16) -> PLC:
    """The unit square whose bottom side is split into n collinear segments, plus a chain of n
    collinear segments along y = 1/2 and n disjoint collinear segments along y = 3/4 (with
    gaps), all endpoints dyadic (n a power of two)."""
    if n < 1 or n & (n - 1):
        raise ValueError(f"collinear_segments: n = {n} must be a power of two")
    b = PSLGBuilder()
    h = Fraction(1, n)
    for i in range(n):
        b.segment((i * h, 0), ((i + 1) * h, 0))
    b.segment((1, 0), (1, 1))
    b.segment((1, 1), (0, 1))
    b.segment((0, 1), (0, 0))
    inner = Fraction(3, 4) / n
    for i in range(n):  # a connected chain from 1/8 to 7/8
        x0 = Fraction(1, 8) + i * inner
        b.segment((x0, Fraction(1, 2)), (x0 + inner, Fraction(1, 2)))
    for i in range(n):  # disjoint pieces: each covers the left half of its slot
        x0 = Fraction(1, 8) + i * inner
        b.segment((x0, Fraction(3, 4)), (x0 + inner / 2, Fraction(3, 4)))
    return b.build(f"collinear_{n}")


def l_shape2d(size: Number = 1) -> PLC:
    """The L-shaped hexagon [0,s]^2 minus (s/2, s]^2 (a reflex corner at (s/2, s/2))."""
    s = Fraction(size)
    h = s / 2
    b = PSLGBuilder()
    b.loop([(0, 0), (s, 0), (s, h), (h, h), (h, s), (0, s)])
    return b.build("l_shape2d")


def thin_wedge_loop(angle_deg: float, length: Number = 1,
                    bits: int = DEFAULT_BITS) -> list[Point2]:
    """The triangle (0,0), (L,0), L(cos a, sin a) rounded: an input angle of about ``a``."""
    a = math.radians(angle_deg)
    L = Fraction(length)
    return [(Fraction(0), Fraction(0)), (L, Fraction(0)),
            (round_dyadic(float(L) * math.cos(a), bits), round_dyadic(float(L) * math.sin(a), bits))]


def thin_wedge2d(angle_deg: float = 5.0, bits: int = DEFAULT_BITS) -> PLC:
    """A thin triangular domain with an input angle of about ``angle_deg`` at the origin."""
    b = PSLGBuilder()
    b.loop(thin_wedge_loop(angle_deg, 1, bits))
    return b.build(f"thin_wedge2d_{angle_deg:g}")


def small_angle_fan(angles_deg: Sequence[float] = (1.0, 3.0, 10.0),
                    bits: int = DEFAULT_BITS) -> PLC:
    """The square [-1, 1]^2 with segments from its centre to points at the given angles
    (radius 1/2, rounded): neighbouring segments meet at small input angles."""
    b = PSLGBuilder()
    b.loop(rectangle_loop(-1, -1, 1, 1))
    cum = 0.0
    b.segment((0, 0), (Fraction(1, 2), 0))
    for a in angles_deg:
        cum += math.radians(a)
        b.segment((0, 0), (round_dyadic(0.5 * math.cos(cum), bits),
                           round_dyadic(0.5 * math.sin(cum), bits)))
    return b.build("small_angle_fan")


def nearly_collinear_vertex(ulps: int = 1) -> PLC:
    """The unit square with an interior segment (1/4, 1/2)-(3/4, 1/2) and a free vertex
    ``ulps`` units in the last place above the segment's midpoint: a segment and a vertex
    that almost, but not exactly, touch."""
    b = PSLGBuilder()
    b.loop(rectangle_loop(0, 0, 1, 1))
    b.segment((Fraction(1, 4), Fraction(1, 2)), (Fraction(3, 4), Fraction(1, 2)))
    y = 0.5
    for _ in range(ulps):
        y = float(np.nextafter(y, 1.0))
    b.vertex((Fraction(1, 2), Fraction(y)))
    return b.build(f"nearly_collinear_{ulps}ulp")


# --------------------------------------------------------------------------- catalogue


def catalogue() -> list[FamilyCase]:
    """Every deterministic 2D family member written to ``corpus/families/``."""
    from harness.generators import perturb

    q = "-pq20.7"
    cases = [
        FamilyCase("square", 2, unit_square, Fraction(1), options=q,
                   reason="unit square: four cocircular corners"),
        FamilyCase("rect_4x1", 2, lambda: rectangle(4, 1, name="rect_4x1"), Fraction(4),
                   options=q, reason="elongated rectangle"),
        FamilyCase("square_annulus", 2, square_annulus, Fraction(3, 4), options=q,
                   reason="square with a square hole (hole point)"),
        FamilyCase("ngon_annulus_16", 2, ngon_annulus, ngon_annulus_area(), options=q,
                   reason="square with a rounded 16-gon hole"),
        FamilyCase("l_shape2d", 2, l_shape2d, Fraction(3, 4), options=q,
                   reason="reflex corner of 270 degrees"),
        FamilyCase("collinear_16", 2, collinear_segments, Fraction(1), options=q,
                   reason="many collinear segments, chained and disjoint"),
        FamilyCase("thin_wedge2d_5", 2, thin_wedge2d,
                   abs(shoelace(thin_wedge_loop(5.0))), options=q,
                   reason="input angle of about 5 degrees (below 60: outside Theorem 5.2)"),
        FamilyCase("thin_wedge2d_10", 2, lambda: thin_wedge2d(10.0),
                   abs(shoelace(thin_wedge_loop(10.0))), options=q,
                   reason="input angle of about 10 degrees (outside Theorem 5.2)"),
        FamilyCase("thin_wedge2d_1", 2, lambda: thin_wedge2d(1.0),
                   abs(shoelace(thin_wedge_loop(1.0))), options=q,
                   reason="input angle of about 1 degree (outside Theorem 5.2)"),
        FamilyCase("small_angle_fan", 2, small_angle_fan, Fraction(4), options=q,
                   reason="segments meeting at 1, 3 and 10 degrees"),
        FamilyCase("nearly_collinear_1ulp", 2, nearly_collinear_vertex, Fraction(1), options=q,
                   reason="free vertex one ulp off an interior segment"),
    ]
    half65 = Fraction(math.isqrt(65) + 1, 16) * Fraction(5, 4)
    cases.append(FamilyCase(
        "cocircular_65_nudged", 2,
        lambda: perturb.nudge_at(cocircular_points(65), (0.25, 0.4375), 1, -1),
        (2 * half65) ** 2, options=q,
        reason="16 cocircular points, one moved one ulp inside the circle"))
    for k in (2, 4):
        cases.append(FamilyCase(f"square_grid_{k}", 2, functools.partial(square_grid, k), Fraction(1),
                                options=q, reason=f"{k}x{k} grid: cocircular cells, regions"))
    for r2 in (25, 65, 325):
        half = Fraction(math.isqrt(r2) + 1, 16) * Fraction(5, 4)
        cases.append(FamilyCase(f"cocircular_{r2}", 2, functools.partial(cocircular_points, r2),
                                (2 * half) ** 2, options=q,
                                reason=f"{len(pythagorean_pairs(r2))} exactly cocircular points"))
    return cases


# --------------------------------------------------------------------------- exact area


def _half(d: tuple[Fraction, Fraction]) -> int:
    """0 for directions in [0, pi), 1 for [pi, 2 pi): the first key of an exact angle sort."""
    return 0 if d[1] > 0 or (d[1] == 0 and d[0] > 0) else 1


def _winding(p: Point2, cycle: Sequence[Point2]) -> int:
    """Exact winding number of the closed polyline ``cycle`` about ``p`` (p not on it)."""
    w = 0
    n = len(cycle)
    for i in range(n):
        a, b = cycle[i], cycle[(i + 1) % n]
        cr = (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])
        if a[1] <= p[1] < b[1] and cr > 0:
            w += 1
        elif b[1] <= p[1] < a[1] and cr < 0:
            w -= 1
    return w


def pslg_domain_area(plc: PLC) -> Fraction:
    """The exact area a mesher must cover for a 2D PLC, as Triangle defines the domain: the
    cells of the segment arrangement, minus the unbounded cell and every cell containing a
    hole point. Assumes a valid PSLG (segments meet only at shared endpoints).

    The faces of each connected component are traced with the angular "next edge" rule
    (exact angle comparisons); a component's negative face is its outer face. A bounded face
    F of one component minus the outer regions of the components directly nested in F is a
    cell; nesting and hole membership are decided by exact winding numbers.
    """
    pts = [(Fraction(float(x)), Fraction(float(y))) for x, y in plc.vertices]
    nbrs: dict[int, set[int]] = defaultdict(set)
    for a, b in plc.segments:
        nbrs[int(a)].add(int(b))
        nbrs[int(b)].add(int(a))

    def ccw_cmp(v: int) -> Callable[[int, int], int]:
        def cmp(w1: int, w2: int) -> int:
            d1 = (pts[w1][0] - pts[v][0], pts[w1][1] - pts[v][1])
            d2 = (pts[w2][0] - pts[v][0], pts[w2][1] - pts[v][1])
            h1, h2 = _half(d1), _half(d2)
            if h1 != h2:
                return h1 - h2
            cr = d1[0] * d2[1] - d1[1] * d2[0]
            return -1 if cr > 0 else (1 if cr < 0 else 0)
        return cmp

    order = {v: sorted(ws, key=functools.cmp_to_key(ccw_cmp(v))) for v, ws in nbrs.items()}
    pos = {v: {w: i for i, w in enumerate(ws)} for v, ws in order.items()}
    seen: set[tuple[int, int]] = set()
    faces: list[tuple[list[Point2], Fraction, int]] = []  # (cycle, signed area, component)
    comp_of: dict[int, int] = {}
    for v in sorted(nbrs):
        if v in comp_of:
            continue
        stack = [v]
        comp_of[v] = v
        while stack:
            x = stack.pop()
            for y in nbrs[x]:
                if y not in comp_of:
                    comp_of[y] = v
                    stack.append(y)
    for u in sorted(nbrs):
        for v in order[u]:
            if (u, v) in seen:
                continue
            cyc, e = [], (u, v)
            while e not in seen:
                seen.add(e)
                cyc.append(pts[e[0]])
                a, b = e
                ws = order[b]
                e = (b, ws[(pos[b][a] - 1) % len(ws)])
            faces.append((cyc, shoelace(cyc), comp_of[u]))
    outer: dict[int, tuple[list[Point2], Fraction]] = {}
    for cyc, area, comp in faces:
        if area <= 0 and (comp not in outer or area < outer[comp][1]):
            outer[comp] = (cyc, area)
    bounded = [(cyc, area, comp) for cyc, area, comp in faces if area > 0]
    # the face directly containing each component: the smallest bounded face of another
    # component around one of its vertices
    parent: dict[int, int] = {}
    for comp, (cyc, _) in outer.items():
        probe = cyc[0]
        best = None
        for i, (fc, fa, fcomp) in enumerate(bounded):
            if fcomp != comp and _winding(probe, fc) != 0 and (best is None or fa < bounded[best][1]):
                best = i
        if best is not None:
            parent[comp] = best
    holes = [(Fraction(float(x)), Fraction(float(y)))
             for x, y in np.asarray(plc.holes).reshape(-1, 2)]
    total = Fraction(0)
    for i, (fc, fa, _) in enumerate(bounded):
        nested = [outer[c][0] for c, p in parent.items() if p == i]
        cell = fa + sum((outer[c][1] for c, p in parent.items() if p == i), Fraction(0))
        eaten = any(_winding(h, fc) != 0 and all(_winding(h, oc) == 0 for oc in nested)
                    for h in holes)
        if not eaten:
            total += cell
    return total
