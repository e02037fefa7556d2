"""Tests of the proven float prefilters (harness.checks._filters) and of the candidate
searches built on them: no exact point in a box, on a plane or on a line is ever dropped
(checked against brute force on exact data built to sit on the boundary), and near misses
that the old relative margins let through are now found."""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial import cKDTree

from harness.checks import check_agreement, check_conformity
from harness.checks._context import CheckContext
from harness.checks._filters import BoxIndex, cross2_bound, plane_candidates, upper_sqrt
from harness.checks._planar import edge_chains
from harness.checks.bulk import exact_frame, to_float
from harness.checks.samples import cube_grid, cube_plc
from harness.mesh import Mesh

dyadic = st.integers(-(2**30), 2**30).map(lambda k: k * 2.0**-20)


@given(st.lists(st.tuples(dyadic, dyadic, dyadic), min_size=2, max_size=40),
       st.integers(0, 39), st.integers(0, 39))
def test_box_index_returns_exactly_the_points_in_the_box(pts, i, j) -> None:  # type: ignore[no-untyped-def]
    P = np.asarray(pts)
    i, j = i % len(P), j % len(P)
    lo, hi = np.minimum(P[i], P[j]), np.maximum(P[i], P[j])
    want = np.nonzero(np.all((P >= lo) & (P <= hi), axis=1))[0]
    assert BoxIndex(P).query(lo, hi).tolist() == want.tolist()


@given(st.integers(1, 2**20), st.integers(-(2**20), 2**20), st.integers(-(2**20), 2**20),
       st.lists(st.tuples(st.integers(-(2**40), 2**40), st.integers(-(2**40), 2**40)),
                min_size=1, max_size=20),
       st.integers(0, 60))
def test_plane_filter_keeps_every_exactly_coplanar_point(a, b, c, uv, e) -> None:  # type: ignore[no-untyped-def]
    # the plane a x + b y + c z = 0 through the origin, points x = (b u, ..) built exactly in
    # Fractions, then written over one common denominator and rounded correctly
    n = (a, b, c)
    s = Fraction(1, 3 * 2**e)  # a non-dyadic scale: the rounded points are off the plane
    pts = []
    for u, v in uv:
        p = (Fraction(b * u + c * v) * s, Fraction(-a * u) * s, Fraction(-a * v) * s)
        assert sum(x * y for x, y in zip(n, p)) == 0
        pts.append(p)
    (E,) = exact_frame(pts, dim=3)
    F = to_float(E.ints, E.denom)
    assert plane_candidates(F, np.zeros(3), list(n)).all()


@given(st.lists(st.integers(-(2**45), 2**45), min_size=5, max_size=5), st.integers(0, 60))
def test_cross_bound_covers_exactly_collinear_points(v, e) -> None:  # type: ignore[no-untyped-def]
    ax, ay, dx, dy, t0 = v
    s = Fraction(1, 7 * 2**e)
    A = (Fraction(ax) * s, Fraction(ay) * s)
    pts = [A, (A[0] + dx * s, A[1] + dy * s),
           (A[0] + Fraction(t0, 2**50) * dx * s, A[1] + Fraction(t0, 2**50) * dy * s)]
    (E,) = exact_frame(pts, dim=2)
    F = to_float(E.ints, E.denom)
    (fax, fay), (fbx, fby), (fqx, fqy) = F
    cross = (fbx - fax) * (fqy - fay) - (fby - fay) * (fqx - fax)
    assert abs(cross) <= cross2_bound(fax, fay, fbx, fby, fqx, fqy)


@given(st.fractions(min_value=0, max_value=10**30))
def test_upper_sqrt(x: Fraction) -> None:
    r = upper_sqrt(x)
    assert r * r >= x and (x == 0 or float(r) <= float(x) ** 0.5 * (1 + 2**-50))


def test_edge_chain_near_the_top_of_the_double_range() -> None:
    """A vertex exactly on an edge whose ends are near 1.5e308: the old search (a ball around
    the float midpoint, radius 1 + 1e-6 times half the length) overflowed computing the
    midpoint and could not even run; the box search, which computes nothing, finds it. (For
    finite float inputs the old margin happened to hold; this is where its reasoning, a
    relative guess, broke.)"""
    X = 1.5e308
    D = 2.0**980  # a multiple of the spacing of doubles at 1.5e308 (2^971)
    V = np.array([[X, 0.0], [X + 2 * D, 2.0], [X + D, 1.0]])
    (E,) = exact_frame(V, dim=2)
    assert edge_chains(E.ints, V, np.array([[0, 1]]))[(0, 1)] == [0, 2, 1]
    with np.errstate(over="ignore", invalid="ignore"):  # the old search, for the record
        mid = (V[0] + V[1]) / 2
        r = float(np.linalg.norm(V[0] - V[1])) / 2
        assert not np.isfinite(mid).all()
        with pytest.raises(ValueError):
            cKDTree(V).query_ball_point(mid, r * (1 + 1e-6) + 1e-300)


def test_facet_search_uses_the_exact_positions_not_the_engine_rounding() -> None:
    """An engine reports exact positions on the facets but rounded coordinates 1e-6 off:
    the old search (kd-tree ball and plane distance on ``mesh.vertices`` with a 2^-40
    margin) found no triangle on the facets; the search on the correctly rounded exact
    positions finds them all."""
    m, p = cube_grid(2), cube_plc()
    exact = [tuple(Fraction(float(x)) for x in row) for row in m.vertices]
    off = Mesh(m.vertices + 1e-6, m.cells, exact_vertices=exact)
    ctx_ref, ctx = CheckContext(m, p), CheckContext(off, p)
    for fi, info in ctx_ref.facet_triangles().items():
        assert np.array_equal(ctx.facet_triangles()[fi]["triangles"], info["triangles"])
    assert check_conformity(off, p).passed
    assert check_agreement(off, p).passed
