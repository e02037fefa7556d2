"""Tests of the exact oracle (harness.checks.exact) and of the promises of the predicate
families (harness.generators.predicate_families).

The oracle is checked on hand-computed cases and against a second, independent formula
(the classical lifted determinants); each generator is checked for the property it promises,
and its near-degenerate twin is checked to break that property (so the promise tests can fail).
No incremesh import here.
"""

from __future__ import annotations

import itertools
import math
from fractions import Fraction as Fr

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from harness.checks import exact as E
from harness.generators import predicate_families as G

# --------------------------------------------------------------------------- hand-computed


@pytest.mark.sanitizer_subset
def test_orient2d_unit_triangle() -> None:
    assert E.orient2d((0, 0), (1, 0), (0, 1)) == 1
    assert E.orient2d((0, 0), (0, 1), (1, 0)) == -1
    assert E.orient2d((0, 0), (1, 1), (3, 3)) == 0
    assert E.orient2d((0, 0), (1, 0), (0.5, 2.0**-1074)) == 1


def test_orient3d_unit_tet() -> None:
    o, x, y, z = (0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)
    assert E.orient3d(o, x, y, z) == 1
    assert E.orient3d(o, y, x, z) == -1
    assert E.orient3d(o, x, y, (5, -7, 0)) == 0
    assert E.orient3d(o, x, y, (0.25, 0.25, -(2.0**-60))) == -1


def test_incircle_unit_triangle() -> None:
    # circle through (0,0), (1,0), (0,1): centre (1/2, 1/2), radius^2 1/2
    a, b, c = (0, 0), (1, 0), (0, 1)
    for tri in ((a, b, c), (a, c, b)):  # both orientations
        assert E.incircle(*tri, (1, 1)) == 0
        assert E.incircle(*tri, (0.5, 0.5)) == 1
        assert E.incircle(*tri, (2, 2)) == -1
        assert E.incircle(*tri, (1, 1 + 2.0**-52)) == -1
        assert E.incircle(*tri, (1, 1 - 2.0**-53)) == 1
    assert E.incircle((0, 0), (1, 1), (2, 2), (1, 0)) == 0  # collinear: no circle


def test_insphere_unit_tet() -> None:
    # sphere through the unit tet: centre (1/2,1/2,1/2), radius^2 3/4
    o, x, y, z = (0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)
    for tet in ((o, x, y, z), (o, y, x, z)):
        assert E.insphere(*tet, (1, 1, 1)) == 0
        assert E.insphere(*tet, (0.5, 0.5, 0.5)) == 1
        assert E.insphere(*tet, (2, 0, 0)) == -1
        assert E.insphere(*tet, (1, 1, 1 + 2.0**-52)) == -1
    assert E.insphere(o, x, y, (1, 1, 0), (0.5, 0.5, 0.5)) == 0  # coplanar: no sphere


def test_encroaches_segment_hand() -> None:
    a, b = (0, 0), (2, 0)
    assert E.encroaches_segment(a, b, (1, 0.5)) == 1
    assert E.encroaches_segment(a, b, (1, 1)) == 0
    assert E.encroaches_segment(a, b, (1, 2)) == -1
    assert E.encroaches_segment(a, b, a) == 0
    assert E.encroaches_segment((0, 0, 0), (2, 0, 0), (1, Fr(3, 5), Fr(4, 5))) == 0
    # the doubles 0.6 and 0.8 are not 3/5 and 4/5: their squares sum to slightly more than 1
    assert E.encroaches_segment((0, 0, 0), (2, 0, 0), (1, 0.6, 0.8)) == -1
    assert E.encroaches_segment((0, 0, 0), (2, 0, 0), (1, 0.5, 0.5)) == 1


def test_encroaches_triangle_hand() -> None:
    # equilateral (1,0,0),(0,1,0),(0,0,1): centre (1/3,1/3,1/3), radius^2 2/3
    a, b, c = (1, 0, 0), (0, 1, 0), (0, 0, 1)
    assert E.encroaches_triangle(a, b, c, (0, 0, 0)) == 1  # dist^2 1/3
    assert E.encroaches_triangle(a, b, c, (1, 1, 1)) == -1  # dist^2 4/3
    assert E.encroaches_triangle(a, b, c, (Fr(-1, 3), Fr(2, 3), Fr(2, 3))) == 0  # antipode of a
    # right triangle: centre (1,1,0), radius^2 2
    r = ((0, 0, 0), (2, 0, 0), (0, 2, 0))
    assert E.encroaches_triangle(*r, (1, 1, 1)) == 1
    assert E.encroaches_triangle(*r, (2, 2, 0)) == 0
    assert E.encroaches_triangle(*r, (1, 1, 2)) == -1
    assert E.encroaches_triangle((0, 0, 0), (1, 1, 1), (2, 2, 2), (1, 1, 1.5)) == 0


def test_orient2d_projected_hand() -> None:
    a, b, c = (0, 0, 5), (1, 0, 7), (0, 1, 9)
    assert E.orient2d_projected(a, b, c, 2) == 1  # (x,y): (0,0),(1,0),(0,1)
    assert E.orient2d_projected(a, b, c, 0) == -1  # (y,z): (0,5),(0,7),(1,9): det -2
    assert E.orient2d_projected(a, b, c, 1) == 1  # (x,z): (0,5),(1,7),(0,9): det 4
    with pytest.raises(ValueError, match="axis"):
        E.orient2d_projected(a, b, c, 3)


def test_circumcentres_hand() -> None:
    assert E.circumcenter2d((0, 0), (2, 0), (0, 2)) == (1, 1)
    assert E.circumcenter2d((0, 0), (1, 1), (2, 2)) is None
    h = Fr(1, 2)
    assert E.circumcenter3d((0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)) == (h, h, h)
    assert E.circumcenter3d((0, 0, 0), (1, 0, 0), (0, 1, 0), (1, 1, 0)) is None
    t = Fr(1, 3)
    assert E.triangle_circumcenter3d((1, 0, 0), (0, 1, 0), (0, 0, 1)) == (t, t, t)
    assert E.triangle_circumcenter3d((0, 0, 0), (2, 0, 0), (0, 2, 0)) == (1, 1, 0)
    assert E.triangle_circumcenter3d((0, 0, 0), (1, 1, 1), (3, 3, 3)) is None


def test_vector_helpers() -> None:
    assert E.dot((1, 2, 3), (4, 5, 6)) == 32
    assert E.cross((1, 0, 0), (0, 1, 0)) == (0, 0, 1)
    assert E.det3((1, 0, 0), (0, 1, 0), (0, 0, 1)) == 1
    assert E.det3((1, 2, 3), (4, 5, 6), (7, 8, 9)) == 0
    assert E.det2((1, 2), (3, 4)) == -2
    assert E.squared_distance((0, 0, 0), (1, 2, 2)) == 9
    assert E.sub((1, 2), (0.5, 0.25)) == (Fr(1, 2), Fr(7, 4))
    assert [E.sign(x) for x in (-3, 0, Fr(1, 10**30))] == [-1, 0, 1]
    with pytest.raises(ValueError):
        E.dot((1, 2), (1, 2, 3))


def test_to_exact_is_exact_for_floats_and_implicit_points() -> None:
    tenth = Fr(3602879701896397, 2**55)  # the double 0.1
    assert E.to_exact((0.1, 3)) == (tenth, 3)
    s = G.SegPt((0.0, 0.0), (1.0, 3.0), 0.1)
    assert E.to_exact(s) == (tenth, 3 * tenth)
    f = G.FacePt((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0), 0.1, 0.25)
    assert E.to_exact(f) == (1 - tenth - Fr(1, 4), tenth, Fr(1, 4))
    assert sum(E.to_exact(f)) == 1  # exactly on x + y + z = 1


def test_to_exact_accepts_numpy_numbers_exactly() -> None:
    import numpy as np

    assert E.to_exact(np.array([0.1, 2.0])) == (Fr(0.1), 2)
    assert E.to_exact(np.array([1, -2], dtype=np.int64)) == (1, -2)
    assert E.to_exact((np.float32(0.1), 0.0)) == (Fr(float(np.float32(0.1))), 0)
    third = np.longdouble(1) / 3  # wider than a double where the platform has it
    assert E.to_exact((third, 0.0))[0] == Fr(*third.as_integer_ratio())


@pytest.mark.parametrize(
    "bad",
    [(math.nan, 0.0), (0.0, math.inf), (1.0,), (1.0, 2.0, 3.0, 4.0), "ab", ("1", "2"), 3.0],
)
def test_to_exact_rejects_bad_points(bad: object) -> None:
    with pytest.raises(ValueError):
        E.to_exact(bad)


def test_mixed_dimensions_rejected() -> None:
    with pytest.raises(ValueError, match="mix"):
        E.encroaches_segment((0, 0), (1, 0, 0), (0, 1))
    with pytest.raises(ValueError, match="3D"):
        E.orient3d((0, 0), (1, 0), (0, 1), (1, 1))


# --------------------------------------------------------------------------- second formula
# The classical lifted determinants are an independent route to the same signs.


def _det4(m: list[list[Fr]]) -> Fr:
    total = Fr(0)
    for j in range(4):
        minor = [row[:j] + row[j + 1 :] for row in m[1:]]
        total += (-1) ** j * m[0][j] * E.det3(*minor)
    return total


def _incircle_lifted(a, b, c, d) -> int:  # type: ignore[no-untyped-def]
    pa, pb, pc, pd = (E.to_exact(p) for p in (a, b, c, d))
    rows = []
    for p in (pa, pb, pc):
        v = E.sub(p, pd)
        rows.append((v[0], v[1], E.dot(v, v)))
    return E.sign(E.det3(*rows)) * E.orient2d(pa, pb, pc)


def _insphere_lifted(a, b, c, d, e) -> int:  # type: ignore[no-untyped-def]
    pts = [E.to_exact(p) for p in (a, b, c, d, e)]
    rows = []
    for p in pts[:4]:
        v = E.sub(p, pts[4])
        rows.append([v[0], v[1], v[2], E.dot(v, v)])
    # det of the lifted 4x4 is positive when e is inside a negatively oriented abcd
    return -E.sign(_det4(rows)) * E.orient3d(*pts[:4])


small = st.integers(-6, 6)
pt2 = st.tuples(small, small)
pt3 = st.tuples(small, small, small)


@given(st.tuples(pt2, pt2, pt2, pt2))
def test_incircle_matches_lifted_determinant(c: tuple) -> None:
    assert E.incircle(*c) == _incircle_lifted(*c)


@given(st.tuples(pt3, pt3, pt3, pt3, pt3))
def test_insphere_matches_lifted_determinant(c: tuple) -> None:
    assert E.insphere(*c) == _insphere_lifted(*c)


@given(st.tuples(pt3, pt3, pt3, pt3))
def test_encroaches_triangle_coplanar_is_incircle(c: tuple) -> None:
    a, b, cc, p = c
    flat = [(x, y, 0) for x, y, _ in (a, b, cc, p)]
    assert E.encroaches_triangle(*flat) == E.incircle(*[q[:2] for q in (a, b, cc, p)])


@given(st.tuples(pt3, pt3, pt3))
def test_orient_antisymmetry(c: tuple) -> None:
    a, b, cc = c
    assert E.orient2d(a[:2], b[:2], cc[:2]) == -E.orient2d(b[:2], a[:2], cc[:2])
    d = (1, 2, 3)
    assert E.orient3d(a, b, cc, d) == -E.orient3d(a, cc, b, d)


# --------------------------------------------------------------------------- generator promises

PROMISED = [f for f in G.FAMILIES if f.promise is not None]


@pytest.mark.parametrize("fam", PROMISED, ids=lambda f: f"{f.predicate}-{f.name}")
def test_family_promise_holds(fam: G.Family) -> None:
    oracle = getattr(E, fam.predicate)

    # one test per family (100+ of them): half the profile's examples each
    @settings(max_examples=max(10, settings.default.max_examples // 2))
    @given(G.case_strategy(fam.predicate, fam.name))
    def check(case: G.Case) -> None:
        assert oracle(*case) == fam.promise

    check()


@pytest.mark.parametrize("fam", PROMISED, ids=lambda f: f"{f.predicate}-{f.name}")
def test_family_promise_holds_deterministic(fam: G.Family) -> None:
    oracle = getattr(E, fam.predicate)
    src = G.RandomSource(__import__("random").Random(7))
    for _ in range(40):
        assert oracle(*fam.generate(src)) == fam.promise


NEAR = [f for f in G.FAMILIES if f.name.startswith("near_")]


@pytest.mark.parametrize("fam", NEAR, ids=lambda f: f"{f.predicate}-{f.name}")
def test_near_family_breaks_the_degeneracy(fam: G.Family) -> None:
    """The perturbed twin is mostly not degenerate: the promise tests above can fail."""
    oracle = getattr(E, fam.predicate)
    src = G.RandomSource(__import__("random").Random(11))
    signs = [oracle(*fam.generate(src)) for _ in range(40)]
    assert sum(s != 0 for s in signs) >= 20


def test_every_predicate_has_families() -> None:
    for pred in G.PREDICATES:
        names = [f.name for f in G.families(pred)]
        assert len(names) == len(set(names))
        assert any(n.startswith("random") for n in names)
        assert any(f.promise == 0 for f in G.families(pred))
        assert any(n.startswith("near_") for n in names)


def _coords(case: G.Case):  # type: ignore[no-untyped-def]
    for a in case:
        if isinstance(a, tuple):
            yield from a
        elif isinstance(a, G.SegPt):
            yield from (*a.a, *a.b, a.t)
        elif isinstance(a, G.FacePt):
            yield from (*a.o, *a.p, *a.q, a.u, a.v)


@pytest.mark.sanitizer_subset
def test_deterministic_cases_are_deterministic_and_in_range() -> None:
    for pred in G.PREDICATES:
        one = G.deterministic_cases(pred, 60, seed=3)
        assert one == G.deterministic_cases(pred, 60, seed=3)
        assert one != G.deterministic_cases(pred, 60, seed=4)
        for _, case in one:
            for x in _coords(case):
                assert math.isfinite(x) and abs(x) <= 2.0**100


@given(G.point_set_strategy(lambda s, n: G.collinear_points(s, n, 2), 5))
def test_collinear_points_2d(pts: list) -> None:
    assert len(set(pts)) == 5
    for a, b, c in itertools.combinations(pts, 3):
        assert E.orient2d(a, b, c) == 0


@given(G.point_set_strategy(lambda s, n: G.collinear_points(s, n, 3), 4))
def test_collinear_points_3d(pts: list) -> None:
    a, b = pts[0], pts[1]
    for c in pts[2:]:
        assert E.cross(E.sub(b, a), E.sub(c, a)) == (0, 0, 0)


@given(
    st.sampled_from([G.coplanar_axis_points, G.coplanar_slanted_points]).flatmap(
        lambda g: G.point_set_strategy(g, 6)
    )
)
def test_coplanar_points(pts: list) -> None:
    for q in itertools.combinations(pts, 4):
        assert E.orient3d(*q) == 0


@given(G.point_set_strategy(G.coplanar_slanted_points, 4))
def test_slanted_planes_are_slanted_or_x_plus_y_plus_z_is_one(pts: list) -> None:
    ex = [E.to_exact(p) for p in pts]
    n = E.cross(E.sub(ex[1], ex[0]), E.sub(ex[2], ex[0]))
    assert all(sum(p) == 1 for p in ex) or n == (0, 0, 0) or sum(x != 0 for x in n) >= 2


@given(G.point_set_strategy(G.cocircular_points, 6))
def test_cocircular_points(pts: list) -> None:
    assert len(set(pts)) == 6
    for q in itertools.combinations(pts, 4):
        assert E.incircle(*q) == 0


@given(G.point_set_strategy(G.cocircular_points_3d, 5))
def test_cocircular_points_3d(pts: list) -> None:
    ctr = E.triangle_circumcenter3d(*pts[:3])
    assert ctr is not None
    r2 = E.squared_distance(pts[0], ctr)
    for p in pts:
        assert E.squared_distance(p, ctr) == r2
        assert E.orient3d(pts[0], pts[1], pts[2], p) == 0


@given(G.point_set_strategy(G.cospherical_points, 6))
def test_cospherical_points(pts: list) -> None:
    assert len(set(pts)) == 6
    for q in itertools.combinations(pts, 5):
        assert E.insphere(*q) == 0


def test_lattice_circles_and_spheres_are_nontrivial() -> None:
    for r in G.CIRCLE_RADII:
        pts = G.lattice_circle(r)
        assert all(x * x + y * y == r * r for x, y in pts)
        assert len(pts) > 4  # more than the four axis points: real Pythagorean triples
    for r in G.SPHERE_RADII:
        pts = G.lattice_sphere(r)
        assert all(x * x + y * y + z * z == r * r for x, y, z in pts)
        assert len(pts) > 6


def test_cube_and_grid() -> None:
    cube = G.cube_vertices((0.5, -0.25, 3.0), 0.125)
    assert len(set(cube)) == 8
    for q in itertools.combinations(cube, 5):
        assert E.insphere(*q) == 0
    face = [p for p in cube if p[2] == 3.0]
    assert len(face) == 4 and E.orient3d(*face) == 0
    grid = G.grid_points(3, 3, 0.5)
    assert len(set(grid)) == 27
    assert E.orient3d(grid[0], grid[1], grid[2], grid[3]) == 0  # a grid line plus one
    assert len(G.grid_points(4, 2)) == 16


@given(G.point_set_strategy(lambda s, n: G.face_points(s, n), 4))
def test_face_points_are_on_their_plane(fps: list) -> None:
    f = fps[0]
    for p in fps:
        assert E.orient3d(f.o, f.p, f.q, p) == 0


def test_segment_points_are_on_their_segment_line() -> None:
    src = G.RandomSource(__import__("random").Random(5))
    for _ in range(50):
        a, b = G.random_point(src, 2), G.random_point(src, 2)
        t = G.nondyadic_t(src)
        assert E.orient2d(a, b, G.SegPt(a, b, t)) == 0
        assert E.to_exact(G.SegPt(a, b, t)) == tuple(
            Fr(x) + Fr(t) * (Fr(y) - Fr(x)) for x, y in zip(a, b)
        )


def test_nudge_ulps() -> None:
    assert G.nudge_ulps(1.0, 1) == math.nextafter(1.0, 2.0)
    assert G.nudge_ulps(1.0, -2) == math.nextafter(math.nextafter(1.0, 0.0), 0.0)
    assert G.nudge_ulps(0.0, 1) == 5e-324
    assert G.nudge_ulps(3.5, 0) == 3.5


def test_perturb_moves_exactly_one_point() -> None:
    src = G.RandomSource(__import__("random").Random(2))
    for _ in range(30):
        case = tuple(G.cospherical_points(src, 5))
        moved = G.perturb(src, case)
        diff = [i for i in range(5) if case[i] != moved[i]]
        assert len(diff) == 1
        scale = max(abs(x) for x in case[diff[0]])
        rel = max(abs(x - y) for x, y in zip(case[diff[0]], moved[diff[0]])) / scale
        assert 0 < rel <= 2.0**-39
