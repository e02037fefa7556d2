"""Each 2D generator has the property it promises, checked exactly with Fractions.

Owns: the exact property checks of :mod:`harness.generators.families2d` and the 2D strategies
of :mod:`harness.generators.strategies`: dyadic distinct vertices, segments that meet only in
shared endpoints and pass through no vertex, the domain area (by the arrangement of the
segments, :func:`families2d.pslg_domain_area`) equal to the intended value, annuli that have
their hole, cocircular points on their circle. Each check is also fed a broken PSLG.
"""

from __future__ import annotations

import copy
import math
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given

from harness.checks import exact
from harness.generators import families2d as f2
from harness.generators import strategies
from harness.plc import PLC

CATALOGUE = {c.name: c for c in f2.catalogue()}

try:  # another engineer's exact PLC validator, used as a second opinion when present
    from harness.validate import validate
except ImportError:  # pragma: no cover
    validate = None

Vec = tuple[Fraction, ...]


def pts(plc: PLC) -> list[Vec]:
    return [exact.to_exact(tuple(float(c) for c in v)) for v in plc.vertices]


def pslg_problems(plc: PLC) -> list[str]:
    """Exact PSLG validity: distinct vertices, no zero-length or repeated segment, segments
    meeting only at shared endpoints, no vertex in a segment's relative interior."""
    P = pts(plc)
    out = []
    if len(set(P)) != len(P):
        out.append("duplicate vertices")
    segs = [(int(a), int(b)) for a, b in plc.segments]
    if len({frozenset(s) for s in segs}) != len(segs):
        out.append("a segment given twice")
    for i, (a, b) in enumerate(segs):
        if a == b:
            out.append(f"segment {i} has zero length")
            continue
        for w in range(len(P)):
            if w not in (a, b) and exact.orient2d(P[a], P[b], P[w]) == 0 \
                    and exact.dot(exact.sub(P[w], P[a]), exact.sub(P[w], P[b])) < 0:
                out.append(f"vertex {w} inside segment {i}")
        for j in range(i + 1, len(segs)):
            c, d = segs[j]
            if {a, b} & {c, d}:
                continue  # sharing an end: overlap would put a vertex inside the other
            o1, o2 = exact.orient2d(P[a], P[b], P[c]), exact.orient2d(P[a], P[b], P[d])
            o3, o4 = exact.orient2d(P[c], P[d], P[a]), exact.orient2d(P[c], P[d], P[b])
            if o1 * o2 < 0 and o3 * o4 < 0:
                out.append(f"segments {i} and {j} cross")
    return out


def dyadic_problems(plc: PLC, max_bits: int = 40) -> list[str]:
    out = []
    for i, v in enumerate(plc.vertices):
        for c in v:
            d = Fraction(float(c)).denominator
            if d & (d - 1) or d.bit_length() - 1 > max_bits:
                out.append(f"vertex {i}: {c!r}")
    return out


# --------------------------------------------------------------------------- catalogue


@pytest.mark.parametrize("name", sorted(CATALOGUE))
def test_family_is_a_valid_dyadic_pslg(name: str) -> None:
    plc = CATALOGUE[name].build()
    assert plc.dim == 2
    assert dyadic_problems(plc, max_bits=64 if ("ulp" in name or "nudged" in name) else 40) == []
    assert pslg_problems(plc) == []


@pytest.mark.parametrize("name", sorted(CATALOGUE))
def test_family_area_equals_intended(name: str) -> None:
    case = CATALOGUE[name]
    assert case.measure is not None
    assert f2.pslg_domain_area(case.build()) == case.measure


def test_square_annulus_has_its_hole() -> None:
    plc = f2.square_annulus()
    assert f2.pslg_domain_area(plc) == Fraction(3, 4)
    filled = copy.deepcopy(plc)
    filled.holes = np.zeros((0, 2))
    assert f2.pslg_domain_area(filled) == 1


def test_ngon_annulus_rounded_polygon_is_simple_and_not_regular() -> None:
    plc = f2.ngon_annulus(n=64, radius=0.3, bits=10)
    assert pslg_problems(plc) == []
    hole = f2.ngon(64, (Fraction(1, 2), Fraction(1, 2)), 0.3, bits=10)
    assert f2.shoelace(hole) > 0  # counterclockwise
    assert len({(x - Fraction(1, 2)) ** 2 + (y - Fraction(1, 2)) ** 2 for x, y in hole}) > 1
    assert f2.pslg_domain_area(plc) == 1 - f2.shoelace(hole)


@pytest.mark.parametrize("r2", [25, 65, 325])
def test_cocircular_points_exactly_on_circle(r2: int) -> None:
    plc = f2.cocircular_points(r2)
    used = {int(i) for s in plc.segments for i in s}
    free = [i for i in range(plc.n_vertices) if i not in used]
    assert len(free) == len(f2.pythagorean_pairs(r2)) >= 12
    P = pts(plc)
    a, b, c = P[free[0]], P[free[1]], P[free[2]]
    assert exact.orient2d(a, b, c) != 0
    assert all(exact.incircle(a, b, c, P[i]) == 0 for i in free)
    assert {exact.dot(P[i], P[i]) for i in free} == {Fraction(r2, 256)}


def test_nudged_cocircular_point_is_just_inside() -> None:
    plc = CATALOGUE["cocircular_65_nudged"].build()
    P = pts(plc)
    moved = P.index((Fraction(1, 4), Fraction(np.nextafter(0.4375, 0.0))))
    used = {int(i) for s in plc.segments for i in s}
    others = [i for i in range(plc.n_vertices) if i not in used and i != moved]
    a, b, c = (P[i] for i in others[:3])
    assert all(exact.incircle(a, b, c, P[i]) == 0 for i in others)
    assert exact.incircle(a, b, c, P[moved]) == 1


def test_collinear_family_has_many_collinear_segments() -> None:
    plc = f2.collinear_segments(16)
    P = pts(plc)
    on_mid = [s for s in plc.segments if P[int(s[0])][1] == P[int(s[1])][1] == Fraction(1, 2)]
    on_top = [s for s in plc.segments if P[int(s[0])][1] == P[int(s[1])][1] == Fraction(3, 4)]
    assert len(on_mid) == len(on_top) == 16
    ends = [int(i) for s in on_top for i in s]
    assert len(set(ends)) == 32  # disjoint pieces


@pytest.mark.parametrize("angle", [1.0, 5.0])
def test_thin_wedge2d_angle(angle: float) -> None:
    o, a, b = (tuple(map(Fraction, p)) for p in f2.thin_wedge_loop(angle))
    u, v = exact.sub(a, o), exact.sub(b, o)
    cosang = float(exact.dot(u, v)) / math.sqrt(float(exact.dot(u, u) * exact.dot(v, v)))
    assert abs(math.degrees(math.acos(cosang)) - angle) < 1e-2


def test_small_angle_fan_angles() -> None:
    plc = f2.small_angle_fan((1.0, 3.0, 10.0))
    P = pts(plc)
    centre = P.index((Fraction(0), Fraction(0)))
    tips = [int(b if a == centre else a) for a, b in plc.segments if centre in (a, b)]
    ang = sorted(math.degrees(math.atan2(float(P[t][1]), float(P[t][0]))) for t in tips)
    gaps = [round(y - x, 2) for x, y in zip(ang, ang[1:])]
    assert gaps == [1.0, 3.0, 10.0]


def test_nearly_collinear_vertex_is_one_ulp_off() -> None:
    plc = f2.nearly_collinear_vertex(1)
    P = pts(plc)
    seg = next(s for s in plc.segments if P[int(s[0])][1] == P[int(s[1])][1] == Fraction(1, 2))
    free = plc.n_vertices - 1
    assert exact.orient2d(P[int(seg[0])], P[int(seg[1])], P[free]) == 1
    assert P[free][1] - Fraction(1, 2) == Fraction(2.0**-53)


def test_square_grid_cells_and_regions() -> None:
    plc = f2.square_grid(4)
    assert plc.n_vertices == 25 and len(plc.segments) == 40 and len(plc.regions) == 16
    with pytest.raises(ValueError, match="not dyadic"):
        f2.square_grid(3)
    assert f2.pslg_domain_area(f2.square_grid(3, size=3)) == 9


# --------------------------------------------------------------------------- the checks fail


def test_checks_detect_broken_pslgs() -> None:
    sq = f2.unit_square()
    crossing = PLC(dim=2, vertices=np.vstack([sq.vertices, [[0.0, 0.5], [1.0, 0.25]]]),
                   segments=np.vstack([sq.segments, [[0, 2], [1, 3]]]))
    assert any("cross" in p for p in pslg_problems(crossing))
    through = PLC(dim=2, vertices=np.vstack([sq.vertices, [[0.5, 0.5]]]),
                  segments=np.vstack([sq.segments, [[0, 2]]]))
    assert any("inside segment" in p for p in pslg_problems(through))
    assert dyadic_problems(PLC(dim=2, vertices=[[0.1, 0.0]])) != []
    # area of the open boundary (no bounded face) is 0, not 1
    assert f2.pslg_domain_area(PLC(dim=2, vertices=sq.vertices, segments=sq.segments[:3])) == 0


# --------------------------------------------------------------------------- strategies


@given(strategies.pslgs())
def test_random_pslgs_are_valid(plc: PLC) -> None:
    assert pslg_problems(plc) == []
    assert dyadic_problems(plc) == []
    if validate is not None:  # the independent validator agrees
        validate(plc)


@given(strategies.pslgs(boxed=True))
def test_boxed_pslgs_cover_their_box(plc: PLC) -> None:
    lo, hi = plc.vertices.min(axis=0), plc.vertices.max(axis=0)
    box = Fraction(float(hi[0] - lo[0])) * Fraction(float(hi[1] - lo[1]))
    assert f2.pslg_domain_area(plc) == box


@given(strategies.point_sets(dim=2))
def test_point_sets_2d_distinct_and_spanning(plc: PLC) -> None:
    P = pts(plc)
    assert len(set(P)) == len(P)
    assert any(exact.orient2d(P[0], P[i], P[j]) != 0
               for i in range(len(P)) for j in range(i + 1, len(P)))


@given(strategies.holed_pslgs())
def test_holed_pslgs_valid_with_area_outer_minus_holes(plc: PLC) -> None:
    assert pslg_problems(plc) == []
    lo, hi = plc.vertices.min(axis=0), plc.vertices.max(axis=0)
    box = Fraction(float(hi[0] - lo[0])) * Fraction(float(hi[1] - lo[1]))
    # each hole is one loop of segments after the outer four; its shoelace area is negative
    P = pts(plc)
    loops_area = Fraction(0)
    segs = [tuple(int(i) for i in s) for s in plc.segments[4:]]
    start = 0
    for k, (a, b) in enumerate(segs):
        if b == segs[start][0]:  # loop closed
            loops_area += f2.shoelace([P[s[0]] for s in segs[start:k + 1]])
            start = k + 1
    assert loops_area < 0 or len(plc.holes) == 0
    assert f2.pslg_domain_area(plc) == box + loops_area
    if validate is not None:
        validate(plc)
