"""Constructions of incremesh (segment_midpoint, facet_circumcenter, circumcenter) against
exact rational constructions (harness.checks.exact).

Properties: a segment midpoint is exactly the parameter mean (and exactly on its segment); a
facet circumcentre is a FacePoint of the given frame, exactly on its plane, within its reported
error bound of the exact circumcentre; 2D/3D circumcentres are within their reported bounds;
the bounds are finite and small on well-shaped input (so the containment tests can fail).
"""

from __future__ import annotations

import math
import random
from fractions import Fraction

import incremesh
import incremesh.predicates as P
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from harness.checks import exact as E
from harness.generators import predicate_families as G


def _within(point: object, centre: tuple[Fraction, ...], err: float) -> bool:
    """|point - centre| <= err, decided exactly."""
    assert math.isfinite(err) and err >= 0
    return E.squared_distance(point, centre) <= Fraction(err) ** 2


coord = st.floats(-8.0, 8.0, allow_nan=False, allow_infinity=False)
pt2 = st.tuples(coord, coord)
pt3 = st.tuples(coord, coord, coord)
param = st.floats(0.0, 1.0)


# --------------------------------------------------------------------------- segment_midpoint


@pytest.mark.sanitizer_subset
@given(st.one_of(pt2, pt3).flatmap(lambda a: st.tuples(st.just(a), st.tuples(*[coord] * len(a)))))
def test_midpoint_of_end_points_is_exactly_their_mean(ab: tuple) -> None:
    a, b = ab
    assume(a != b)
    m, err = incremesh.segment_midpoint(a, b, return_error=True)
    assert isinstance(m, incremesh.SegmentPoint) and err == 0.0
    want = tuple((x + y) / 2 for x, y in zip(E.to_exact(a), E.to_exact(b)))
    assert E.to_exact(m) == want
    assert E.to_exact(incremesh.segment_midpoint((a, b))) == want


@given(pt2, pt2, st.integers(0, 30), st.data())
def test_midpoint_of_dyadic_segment_points_is_exact(a: tuple, b: tuple, m: int, data) -> None:  # type: ignore[no-untyped-def]
    assume(a != b)
    k0 = data.draw(st.integers(0, 2**m))
    k1 = data.draw(st.integers(0, 2**m))
    t0, t1 = math.ldexp(k0, -m), math.ldexp(k1, -m)
    s0, s1 = incremesh.SegmentPoint(a, b, t0), incremesh.SegmentPoint(a, b, t1)
    mid, err = incremesh.segment_midpoint(s0, s1, return_error=True)
    assert Fraction(mid.t) == (Fraction(t0) + Fraction(t1)) / 2
    if t0 + t1 != 0.0:
        assert err == 0.0  # see test_midpoint_of_zero_parameters_reports_zero_error
    want = tuple((x + y) / 2 for x, y in zip(E.to_exact(s0), E.to_exact(s1)))
    assert E.to_exact(mid) == want
    assert E.orient2d(a, b, mid) == 0


@given(pt3, pt3, param, param)
def test_midpoint_of_any_segment_points_is_within_bound_and_on_the_segment(
    a: tuple, b: tuple, t0: float, t1: float
) -> None:
    assume(a != b)
    s0, s1 = incremesh.SegmentPoint(a, b, t0), incremesh.SegmentPoint(a, b, t1)
    mid, err = incremesh.segment_midpoint(s0, s1, return_error=True)
    assert tuple(mid.a) == a and tuple(mid.b) == b
    exact_mean = tuple((x + y) / 2 for x, y in zip(E.to_exact(s0), E.to_exact(s1)))
    assert _within(mid, exact_mean, err)
    assert E.cross(E.sub(b, a), E.sub(E.to_exact(mid), a)) == (0, 0, 0)  # on the line, exactly


def test_midpoint_of_zero_parameters_reports_zero_error() -> None:
    # regression: the halving term was added for any sum below 2^-1021, even an exact 0
    a, b = (0.0, 0.0), (0.0, 1.0)
    s = incremesh.SegmentPoint(a, b, 0.0)
    mid, err = incremesh.segment_midpoint(s, s, return_error=True)
    assert mid.t == 0.0
    assert err == 0.0


def test_midpoint_of_an_end_point_and_a_segment_point() -> None:
    a, b = (0.0, 0.0, 0.0), (3.0, -1.0, 2.0)
    s = incremesh.SegmentPoint(a, b, 0.75)
    assert incremesh.segment_midpoint(a, s).t == 0.375
    assert incremesh.segment_midpoint(s, b).t == 0.875


def test_repeated_bisection_stays_exact() -> None:
    a, b = (0.1, 0.7), (-3.3, 1.9)
    lo, hi = incremesh.SegmentPoint(a, b, 0.0), incremesh.SegmentPoint(a, b, 1.0)
    for level in range(50):  # interval width 2^-50 near 2/3: every mean is still a double
        mid, err = incremesh.segment_midpoint(lo, hi, return_error=True)
        assert err == 0.0 and Fraction(mid.t) == (Fraction(lo.t) + Fraction(hi.t)) / 2
        assert P.orient2d(a, b, mid) == 0 == E.orient2d(a, b, mid)
        lo, hi = (lo, mid) if level % 2 else (mid, hi)


def test_midpoint_rejects_points_of_different_segments() -> None:
    s = incremesh.SegmentPoint((0.0, 0.0), (1.0, 0.0), 0.25)
    t = incremesh.SegmentPoint((0.0, 0.0), (0.0, 1.0), 0.25)
    with pytest.raises(ValueError):
        incremesh.segment_midpoint(s, t)
    with pytest.raises(ValueError):
        incremesh.segment_midpoint(s, (5.0, 5.0))
    with pytest.raises(ValueError):
        incremesh.segment_midpoint((1.0, 1.0), (1.0, 1.0))


# --------------------------------------------------------------------------- facet_circumcenter


def _frame_and_triangle(src: G.Source) -> tuple:
    o, p, q = G.face_frame(src)
    kinds = []
    for _ in range(3):
        if src.integer(0, 3) == 0:
            kinds.append(G.SegPt(o, p, G.any_t(src)))  # on the edge op of the face
        else:
            kinds.append(G.FacePt(o, p, q, *G.any_uv(src)))
    return (o, p, q), kinds


@st.composite
def face_triangles(draw):  # type: ignore[no-untyped-def]
    return _frame_and_triangle(G.DrawSource(draw))


@given(face_triangles())
def test_facet_circumcenter_is_on_the_plane_and_within_bound(ft: tuple) -> None:
    (o, p, q), tri = ft
    centre = E.triangle_circumcenter3d(*tri)
    assume(centre is not None)  # collinear triangles have no circumcentre
    lib_tri = [G.to_library(x) for x in tri]
    try:
        f, err = incremesh.facet_circumcenter(*lib_tri, o, p, q, return_error=True)
    except ValueError:
        # allowed only for triangles too flat for a bounded double result
        assume(False)
    assert isinstance(f, incremesh.FacePoint)
    assert (tuple(f.o), tuple(f.p), tuple(f.q)) == (o, p, q)
    assert E.orient3d(o, p, q, f) == 0  # exactly on the face's plane
    assert P.orient3d(o, p, q, f) == 0
    assert _within(f, centre, err)


def test_facet_circumcenter_hand_case() -> None:
    # right triangle on z = 0: circumcentre (1, 1, 0), the midpoint of the hypotenuse
    o, p, q = (0.0, 0.0, 0.0), (2.0, 0.0, 0.0), (0.0, 2.0, 0.0)
    f, err = incremesh.facet_circumcenter(o, p, q, o, p, q, return_error=True)
    assert _within(f, (Fraction(1), Fraction(1), Fraction(0)), err)
    assert err < 1e-12
    with pytest.raises(ValueError):
        incremesh.facet_circumcenter(o, (1.0, 0.0, 0.0), p, o, p, q)


def test_facet_circumcenter_bounds_are_small_on_well_shaped_triangles() -> None:
    """The containment test above is meaningful only if the bounds are not huge."""
    src = G.RandomSource(random.Random(4))
    worst = 0.0
    for _ in range(200):
        o, p, q = (G.random_point(src, 3) for _ in range(3))  # unit-scale frames
        tri = [G.FacePt(o, p, q, *G.any_uv(src)) for _ in range(3)]
        ex = [E.to_exact(x) for x in tri]
        area2 = E.dot(*(2 * [E.cross(E.sub(ex[1], ex[0]), E.sub(ex[2], ex[0]))]))
        edges = [E.squared_distance(ex[i], ex[j]) for i, j in ((0, 1), (1, 2), (0, 2))]
        if area2 < max(edges) ** 2 / 100:  # keep triangles with no tiny angle
            continue
        centre = E.triangle_circumcenter3d(*ex)
        f, err = incremesh.facet_circumcenter(
            *[G.to_library(x) for x in tri], o, p, q, return_error=True
        )
        assert _within(f, centre, err)
        worst = max(worst, err / math.sqrt(float(max(edges))))
    assert 0.0 < worst < 1e-9  # relative to the longest edge


# --------------------------------------------------------------------------- circumcenter


@given(pt2, pt2, pt2)
def test_circumcenter_2d_within_bound(a: tuple, b: tuple, c: tuple) -> None:
    centre = E.circumcenter2d(a, b, c)
    if centre is None:
        with pytest.raises(ValueError):
            incremesh.circumcenter(a, b, c)
        return
    try:
        x, err = incremesh.circumcenter(a, b, c, return_error=True)
    except ValueError:
        assume(False)  # too flat for a bounded result
    assert len(x) == 2 and _within(x, centre, err)
    assert tuple(incremesh.circumcenter(a, b, c)) == tuple(x)


@given(pt3, pt3, pt3, pt3)
def test_circumcenter_3d_within_bound(a: tuple, b: tuple, c: tuple, d: tuple) -> None:
    centre = E.circumcenter3d(a, b, c, d)
    if centre is None:
        with pytest.raises(ValueError):
            incremesh.circumcenter(a, b, c, d)
        return
    try:
        x, err = incremesh.circumcenter(a, b, c, d, return_error=True)
    except ValueError:
        assume(False)
    assert len(x) == 3 and _within(x, centre, err)


@given(G.point_set_strategy(G.cospherical_points, 4))
def test_circumcenter_3d_of_cospherical_lattice_points(pts: list) -> None:
    centre = E.circumcenter3d(*pts)
    assume(centre is not None)
    x, err = incremesh.circumcenter(*pts, return_error=True)
    assert _within(x, centre, err)


def test_circumcenter_with_implicit_points() -> None:
    src = G.RandomSource(random.Random(8))
    for _ in range(50):
        case = G._mixed_3d(src, 4)
        centre = E.circumcenter3d(*case)
        if centre is None:
            continue
        try:
            x, err = incremesh.circumcenter(*[G.to_library(a) for a in case], return_error=True)
        except ValueError:
            continue
        assert _within(x, centre, err)


def test_circumcenter_hand_cases_and_bound_size() -> None:
    x, err = incremesh.circumcenter((0.0, 0.0), (2.0, 0.0), (0.0, 2.0), return_error=True)
    assert _within(x, (Fraction(1), Fraction(1)), err) and err < 1e-12
    t = (0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)
    x, err = incremesh.circumcenter(*t, return_error=True)
    assert _within(x, (Fraction(1, 2),) * 3, err) and err < 1e-12
    with pytest.raises(ValueError):
        incremesh.circumcenter((0.0, 0.0), (1.0, 1.0), (2.0, 2.0))
    with pytest.raises(ValueError):
        incremesh.circumcenter((0.0, 0.0), (1.0, 1.0))


# --------------------------------------------------------------------------- scale


def _unit_simplices(s: float) -> tuple[list, list]:
    tri = [(0.0, 0.0), (2 * s, 0.0), (0.0, 2 * s)]
    tet = [(0.0, 0.0, 0.0), (s, 0.0, 0.0), (0.0, s, 0.0), (0.0, 0.0, s)]
    return tri, tet


def _check_scaled(e: int) -> None:
    """Circumcentres of a right triangle / corner tet scaled by 2^e: within a bound that is
    small relative to the size (the constructions are scale-invariant in exact arithmetic)."""
    s = 2.0**e
    tri, tet = _unit_simplices(s)
    x, err = incremesh.circumcenter(*tri, return_error=True)
    assert _within(x, (Fraction(s), Fraction(s)), err) and err <= 1e-12 * s
    x, err = incremesh.circumcenter(*tet, return_error=True)
    assert _within(x, (Fraction(s) / 2,) * 3, err) and err <= 1e-12 * s
    o, p, q = (0.0, 0.0, 0.0), (2 * s, 0.0, 0.0), (0.0, 2 * s, 0.0)
    f, err = incremesh.facet_circumcenter(o, p, q, o, p, q, return_error=True)
    assert _within(f, (Fraction(s), Fraction(s), Fraction(0)), err) and err <= 1e-12 * s


@pytest.mark.parametrize("e", [-200, -100, -30, 0, 30, 60, 95])
def test_circumcenter_at_ordinary_and_large_scales(e: int) -> None:
    _check_scaled(e)


@pytest.mark.parametrize("e", [-300, -600, -1000])
def test_circumcenter_at_tiny_scales(e: int) -> None:
    # regression: unscaled ErrF bounds became vacuous below ~2^-250 and the constructions
    # refused simplices below ~2^-400 as 'flat'; they now run on power-of-two-rescaled points
    _check_scaled(e)
