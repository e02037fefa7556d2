"""Tests of the 2D Delaunay kernel: incremesh.delaunay2d and triangulate_in_plane.

Each test names the property it checks. Oracles: scipy.spatial.Delaunay for points in general
position (identical triangle sets), and exact Fraction arithmetic (harness.checks.exact, with a
local fallback) for degenerate sets: every triangle strictly counterclockwise, no point
strictly inside any open circumcircle, and the triangles tile the convex hull exactly.
"""

from __future__ import annotations

from fractions import Fraction
from itertools import product

import incremesh
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from incremesh import _core

try:  # the independent exact oracle (another engineer's module)
    from harness.checks import exact as ex

    def orient2d_q(a, b, c) -> int:
        return ex.orient2d(a, b, c)

    def incircle_q(a, b, c, d) -> int:
        return ex.incircle(a, b, c, d)

    def encroaches_triangle_q(a, b, c, p) -> int:
        return ex.encroaches_triangle(a, b, c, p)

    def to_q(p) -> tuple[Fraction, ...]:
        return tuple(ex.to_exact(p))

except ImportError:  # pragma: no cover - local fallback, same definitions

    def _s(x: Fraction) -> int:
        return (x > 0) - (x < 0)

    def to_q(p) -> tuple[Fraction, ...]:
        if hasattr(p, "t") and hasattr(p, "a"):
            a, b, t = [Fraction(x) for x in p.a], [Fraction(x) for x in p.b], Fraction(p.t)
            return tuple(x + t * (y - x) for x, y in zip(a, b))
        if hasattr(p, "u"):
            o, q1, q2 = ([Fraction(x) for x in v] for v in (p.o, p.p, p.q))
            u, v = Fraction(p.u), Fraction(p.v)
            return tuple(x + u * (y - x) + v * (z - x) for x, y, z in zip(o, q1, q2))
        return tuple(Fraction(float(x)) for x in p)

    def orient2d_q(a, b, c) -> int:
        a, b, c = to_q(a), to_q(b), to_q(c)
        return _s((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))

    def _cc(a, b, c):
        # circumcentre of a 3D (or 2D) triangle, exactly
        u = [y - x for x, y in zip(a, b)]
        v = [y - x for x, y in zip(a, c)]
        uu = sum(x * x for x in u)
        vv = sum(x * x for x in v)
        uv = sum(x * y for x, y in zip(u, v))
        den = 2 * (uu * vv - uv * uv)
        if den == 0:
            return None
        s = vv * (uu - uv) / den
        t = uu * (vv - uv) / den
        return [x + s * p + t * q for x, p, q in zip(a, u, v)]

    def incircle_q(a, b, c, d) -> int:
        a, b, c, d = to_q(a), to_q(b), to_q(c), to_q(d)
        o = _cc(a, b, c)
        if o is None:
            return 0
        r2 = sum((x - y) ** 2 for x, y in zip(a, o))
        return _s(r2 - sum((x - y) ** 2 for x, y in zip(d, o)))

    encroaches_triangle_q = incircle_q


def tri_set(t: np.ndarray) -> set[tuple[int, ...]]:
    return {tuple(sorted(int(v) for v in row)) for row in t}


def hull_area_exact(pts: list[tuple[Fraction, ...]]) -> Fraction:
    """Twice the area of the convex hull, exactly (monotone chain with exact orientations)."""
    p = sorted(set(pts))

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list = []
    for q in p:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], q) <= 0:
            lower.pop()
        lower.append(q)
    upper: list = []
    for q in reversed(p):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], q) <= 0:
            upper.pop()
        upper.append(q)
    h = lower[:-1] + upper[:-1]
    return sum((h[i][0] * h[(i + 1) % len(h)][1] - h[(i + 1) % len(h)][0] * h[i][1] for i in range(len(h))),
               Fraction(0))


def _near(pf: np.ndarray, a: int, b: int, c: int) -> list[int]:
    """Candidates for the exact in-circle test: a float prefilter that only discards points
    far outside the circumcircle (10% margin on the radius); the decision stays exact."""
    pa, pb, pc = pf[a], pf[b], pf[c]
    d = 2 * ((pb[0] - pa[0]) * (pc[1] - pa[1]) - (pb[1] - pa[1]) * (pc[0] - pa[0]))
    if d == 0:
        return list(range(len(pf)))
    bb, cc = np.dot(pb - pa, pb - pa), np.dot(pc - pa, pc - pa)
    ux = ((pc[1] - pa[1]) * bb - (pb[1] - pa[1]) * cc) / d
    uy = ((pb[0] - pa[0]) * cc - (pc[0] - pa[0]) * bb) / d
    r = np.hypot(ux, uy)
    dist = np.hypot(pf[:, 0] - pa[0] - ux, pf[:, 1] - pa[1] - uy)
    return [int(i) for i in np.nonzero(dist <= 1.1 * r + 1e-300)[0]]


def check_delaunay_exact(points: np.ndarray, tris: np.ndarray) -> list[str]:
    """Exact Delaunay check of a planar triangulation; returns the list of violations."""
    q = [to_q(p) for p in points]
    errors = []
    area2 = Fraction(0)
    pf = np.asarray(points, dtype=np.float64)
    for k, (a, b, c) in enumerate(tris):
        o = orient2d_q(q[a], q[b], q[c])
        if o != 1:
            errors.append(f"triangle {k} not strictly ccw")
            continue
        a2 = (q[b][0] - q[a][0]) * (q[c][1] - q[a][1]) - (q[b][1] - q[a][1]) * (q[c][0] - q[a][0])
        area2 += a2
        for i in _near(pf, a, b, c):
            if i in (a, b, c):
                continue
            if incircle_q(q[a], q[b], q[c], q[i]) > 0:
                errors.append(f"point {i} strictly inside circumcircle of triangle {k}")
    if area2 != hull_area_exact(q):
        errors.append("triangles do not tile the convex hull")
    used = {int(v) for v in np.ravel(tris)}
    if len(used) != len({tuple(x) for x in q}):
        errors.append("not every distinct point is a vertex")
    return errors


# ---- general position: identical to scipy ----------------------------------------------------

@pytest.mark.parametrize("n", [3, 4, 10, 100, 2000])
@pytest.mark.parametrize("order", ["brio", "given"])
def test_random_points_same_triangles_as_scipy(n: int, order: str) -> None:
    from scipy.spatial import Delaunay

    rng = np.random.default_rng(n)
    pts = rng.random((n, 2))
    ours = incremesh.delaunay2d(pts, order=order)
    assert ours.dtype == np.int64 and ours.shape[1] == 3
    assert tri_set(ours) == tri_set(Delaunay(pts).simplices)


@given(st.lists(st.tuples(st.integers(-2**20, 2**20), st.integers(-2**20, 2**20)), min_size=3, max_size=25,
                unique=True))
def test_hypothesis_integer_points_exactly_delaunay(raw: list[tuple[int, int]]) -> None:
    pts = np.array(raw, dtype=np.float64) / 1024.0
    if orient_all_collinear(pts):
        with pytest.raises(ValueError, match="collinear"):
            incremesh.delaunay2d(pts)
        return
    tris = incremesh.delaunay2d(pts)
    assert check_delaunay_exact(pts, tris) == []


def orient_all_collinear(pts: np.ndarray) -> bool:
    q = [to_q(p) for p in pts]
    return all(orient2d_q(q[0], q[1], r) == 0 for r in q[2:])


# ---- degenerate families -----------------------------------------------------------------------

def pythagorean_circle(r: int) -> np.ndarray:
    pts = [(x, y) for x in range(-r, r + 1) for y in range(-r, r + 1) if x * x + y * y == r * r]
    return np.array(pts, dtype=np.float64)


@pytest.mark.parametrize("order", ["brio", "given"])
@pytest.mark.parametrize("r", [5, 25, 65])
def test_cocircular_integer_points_exact_delaunay_no_flat(r: int, order: str) -> None:
    pts = pythagorean_circle(r)
    pts = np.vstack([pts, [[0.0, 0.0]]]) if r == 25 else pts  # with and without the centre
    tris = incremesh.delaunay2d(pts, order=order)
    assert check_delaunay_exact(pts, tris) == []
    assert _core._delaunay2d_is_valid(pts, order, 1) == ""


@pytest.mark.parametrize("order", ["brio", "given"])
@pytest.mark.parametrize("k", [2, 5, 9])
def test_grid_exact_delaunay_no_flat(k: int, order: str) -> None:
    pts = np.array(list(product(range(k), range(k))), dtype=np.float64) * 0.5
    tris = incremesh.delaunay2d(pts, order=order)
    assert len(tris) == 2 * (k - 1) ** 2
    assert check_delaunay_exact(pts, tris) == []


@pytest.mark.parametrize("order", ["brio", "given"])
def test_collinear_points_plus_one(order: str) -> None:
    pts = np.array([[i, 0.0] for i in range(9)] + [[3.5, 1.0]])
    tris = incremesh.delaunay2d(pts, order=order)
    assert len(tris) == 8
    assert check_delaunay_exact(pts, tris) == []


def test_collinear_then_points_on_both_sides() -> None:
    pts = np.array([[i, i] for i in range(6)] + [[0.0, 5.0], [5.0, 0.0], [2.5, 2.5 + 2**-30]])
    for order in ("brio", "given"):
        tris = incremesh.delaunay2d(pts, order=order)
        assert check_delaunay_exact(pts, tris) == []


def test_is_valid_passes_and_detects_corruption() -> None:
    rng = np.random.default_rng(7)
    pts = rng.random((200, 2))
    assert _core._delaunay2d_is_valid(pts, "brio", 1) == ""
    assert _core._delaunay2d_is_valid(pts, "brio", 0, corrupt=1) != ""
    assert _core._delaunay2d_is_valid(pts, "brio", 0, corrupt=2) == ""  # a flip keeps level 0
    assert "Delaunay" in _core._delaunay2d_is_valid(pts, "brio", 1, corrupt=2)


def test_exact_checker_detects_a_non_delaunay_triangulation() -> None:
    pts = np.array([[0, 0], [1, 0], [1, 1], [0, 1.1]])
    good = incremesh.delaunay2d(pts)
    assert check_delaunay_exact(pts, good) == []
    other = {tuple(sorted(t)) for t in [(0, 1, 2), (0, 2, 3)]}
    bad = np.array([[0, 1, 3], [1, 2, 3]]) if tri_set(good) == other else np.array([[0, 1, 2], [0, 2, 3]])
    assert check_delaunay_exact(pts, bad) != []


# ---- bad input -----------------------------------------------------------------------------------

@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf, 2.0**101])
def test_bad_coordinate_names_the_point(bad: float) -> None:
    pts = np.array([[0, 0], [1, 0], [0, 1], [1, 1.0]])
    pts[2, 1] = bad
    with pytest.raises(ValueError, match="point 2 coordinate 1"):
        incremesh.delaunay2d(pts)


def test_duplicates_named_or_merged() -> None:
    pts = np.array([[0, 0], [1, 0], [0, 1], [1, 1], [1, 0.0], [0.25, 0.25]])
    with pytest.raises(ValueError, match="point 4 duplicates point 1"):
        incremesh.delaunay2d(pts, order="given")
    tris, imap = incremesh.delaunay2d(pts, merge_duplicates=True)
    assert list(imap) == [0, 1, 2, 3, 1, 5]
    assert 4 not in set(np.ravel(tris))
    assert check_delaunay_exact(pts, tris) == []


@pytest.mark.parametrize("pts", [[[0, 0], [1, 1]], [[0, 0], [1, 1], [2, 2], [3, 3]], [[1, 1]] * 5])
def test_degenerate_sets_rejected(pts: list) -> None:
    with pytest.raises(ValueError, match="at least 3|collinear"):
        incremesh.delaunay2d(np.array(pts, dtype=np.float64))


def test_bad_shape_and_order_rejected() -> None:
    with pytest.raises(ValueError, match=r"\(n, 2\)"):
        incremesh.delaunay2d(np.zeros((4, 3)))
    with pytest.raises(ValueError, match="order"):
        incremesh.delaunay2d(np.eye(3)[:, :2], order="random")


# ---- in a slanted plane in 3D ----------------------------------------------------------------------

O3 = np.array([1.0, -2.0, 0.5])
U3 = np.array([3.0, 1.0, -2.0])
V3 = np.array([-1.0, 2.0, 5.0])


def plane_point(i: float, j: float) -> np.ndarray:
    return O3 + i * U3 + j * V3  # exact: small dyadic i, j and integer vectors


def check_in_plane_exact(items: list, tris: np.ndarray) -> list[str]:
    q = [to_q(p) for p in items]
    errs = []
    for k, (a, b, c) in enumerate(tris):
        for i in range(len(q)):
            if i not in (a, b, c) and encroaches_triangle_q(q[a], q[b], q[c], q[i]) > 0:
                errs.append(f"point {i} in the open diametral ball of triangle {k}")
    return errs


def test_slanted_plane_grid_and_random_agree_with_exact_oracle() -> None:
    rng = np.random.default_rng(3)
    ij = [(i / 2, j / 2) for i in range(5) for j in range(5)]
    ij += [tuple(x) for x in (rng.integers(0, 64, size=(20, 2)) / 16.0)]
    ij = list(dict.fromkeys(ij))
    pts = np.array([plane_point(i, j) for i, j in ij])
    tris = incremesh.triangulate_in_plane(pts)
    assert check_in_plane_exact(list(pts), tris) == []
    # same combinatorics as the planar triangulation of the (i, j) parameters, which is the
    # affine image; affine maps do not preserve circles, so only compare the counts
    assert len(tris) == len(incremesh.delaunay2d(np.array(ij)))
    # consistent orientation: every triangle's normal points the same way
    n = [np.cross(pts[b] - pts[a], pts[c] - pts[a]) for a, b, c in tris]
    ref = np.cross(pts[1] - pts[0], pts[5] - pts[0])
    assert all(np.dot(x, ref) > 0 for x in n)


def test_slanted_plane_with_segment_and_face_points() -> None:
    corners = [plane_point(0, 0), plane_point(1, 0), plane_point(1, 1), plane_point(0, 1)]
    items: list = [tuple(c) for c in corners]
    items.append(incremesh.SegmentPoint(tuple(corners[0]), tuple(corners[2]), 0.3))  # on the diagonal
    items.append(incremesh.SegmentPoint(tuple(corners[1]), tuple(corners[2]), 0.5))
    items.append(incremesh.FacePoint(tuple(corners[0]), tuple(corners[1]), tuple(corners[3]), 0.1, 0.7))
    items.append(incremesh.FacePoint(tuple(corners[0]), tuple(corners[1]), tuple(corners[3]), 0.55, 0.45))
    tris = incremesh.triangulate_in_plane(items)
    assert check_in_plane_exact(items, tris) == []
    assert set(np.ravel(tris)) == set(range(len(items)))


def test_off_plane_point_named() -> None:
    pts = [plane_point(0, 0), plane_point(1, 0), plane_point(0, 1), plane_point(1, 1) + np.array([0, 0, 2**-40])]
    with pytest.raises(ValueError, match="point 3 is not exactly coplanar"):
        incremesh.triangulate_in_plane(pts)


def test_in_plane_checker_detects_violation() -> None:
    pts = [plane_point(0, 0), plane_point(1, 0), plane_point(1, 1), plane_point(0, 1.125)]
    tris = incremesh.triangulate_in_plane(pts)
    assert check_in_plane_exact(pts, tris) == []
    diag02 = {(0, 1, 2), (0, 2, 3)}
    other = np.array([[0, 1, 3], [1, 2, 3]]) if tri_set(tris) == diag02 else np.array([[0, 1, 2], [0, 2, 3]])
    assert check_in_plane_exact(pts, other) != []
