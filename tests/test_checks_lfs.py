"""Tests of harness.checks.lfs: the local feature size of Definition 5.1 at points where it is
known by hand (including where the nearest features intersect and so do not count, and a
vertex lying inside a facet without being one of its polygon's vertices), lfs/lfs_0 on grids,
the Monte Carlo integral against an independent quadrature, and a ratio bound that fails."""

from __future__ import annotations

import numpy as np
import pytest

from harness.checks import check_lfs
from harness.checks._context import CheckContext
from harness.checks.lfs import lfs_at
from harness.checks.samples import cube_grid, cube_plc, square_grid, square_plc
from harness.plc import PLC, Facet


def test_lfs_of_the_unit_square() -> None:
    ctx = CheckContext(square_grid(1), square_plc())
    x = np.array([[0.5, 0.5], [0.1, 0.5], [0.1, 0.1], [0.0, 0.0], [0.5, 0.0]])
    # (0.1, 0.5): the left side (0.1) meets the top and bottom sides (0.5 each), which are
    # disjoint from each other; (0.1, 0.1): all near features meet at the corner, the far
    # sides at 0.9 are the first disjoint pair; a corner: the opposite sides at 1.
    assert lfs_at(ctx, x) == pytest.approx([0.5, 0.5, 0.9, 1.0, 0.5])


def test_lfs_of_the_unit_cube() -> None:
    ctx = CheckContext(cube_grid(1), cube_plc())
    x = np.array([[0.5, 0.5, 0.5], [0.1, 0.5, 0.5], [0.0, 0.0, 0.0], [0.5, 0.5, 0.0]])
    assert lfs_at(ctx, x) == pytest.approx([0.5, 0.5, 1.0, 0.5])


def test_isolated_vertex_is_a_feature() -> None:
    p = square_plc()
    p.vertices = np.vstack([p.vertices, [[0.25, 0.5]]])
    ctx = CheckContext(square_grid(1), p)
    # at the vertex itself: it is disjoint from every side; the nearest side is at 0.25
    # near it: the vertex (0.05) and the left side (0.2) are disjoint
    assert lfs_at(ctx, np.array([[0.25, 0.5], [0.2, 0.5]])) == pytest.approx([0.25, 0.2])


def test_vertex_inside_a_facet_intersects_it_even_if_not_listed() -> None:
    p = cube_plc()
    p.vertices = np.vstack([p.vertices, [[0.5, 0.5, 0.0]]])  # in facet z = 0, not listed
    ctx = CheckContext(cube_grid(1), p)
    assert lfs_at(ctx, np.array([[0.5, 0.5, 0.0]])) == pytest.approx([0.5])
    # the same vertex one ulp above the facet is disjoint from it: lfs is (about) that ulp
    q = cube_plc()
    q.vertices = np.vstack([q.vertices, [[0.5, 0.5, 2.0**-1074]]])
    ctx = CheckContext(cube_grid(1), q)
    assert lfs_at(ctx, np.array([[0.5, 0.5, 0.0]]))[0] < 1e-300


def test_grid_ratio_and_integral() -> None:
    m, p = square_grid(4), square_plc()
    r = check_lfs(m, p, samples=2000, seed=1)
    assert r.passed
    assert r.metrics["lfs_ratio_max"] == pytest.approx(4.0)  # a corner: lfs 1, lfs_0 1/4
    est = r.metrics["lfs_integral"]
    assert est["seed"] == 1 and est["samples"] == 2000
    again = check_lfs(m, p, samples=2000, seed=1).metrics["lfs_integral"]["estimate"]
    assert again == est["estimate"]  # deterministic
    # independent midpoint quadrature of the integral of lfs^-2 over the square
    k = 100
    g = (np.arange(k) + 0.5) / k
    pts = np.stack(np.meshgrid(g, g), axis=-1).reshape(-1, 2)
    quad = float(np.mean(lfs_at(CheckContext(m, p), pts) ** -2.0))
    assert abs(est["estimate"] - quad) < 5 * est["stderr"] + 0.02 * quad


def test_ratio_bound_fails_on_a_crowded_vertex() -> None:
    V = np.array([[0.0, 0], [1, 0], [1, 1], [0, 1], [0.5, 0.5], [0.5, 0.5 + 2.0**-20]])
    from harness.checks.samples import delaunay_mesh

    m = delaunay_mesh(V)
    r = check_lfs(m, square_plc(), max_lfs_ratio=10.0, samples=200)
    assert not r.passed
    assert r.witness["vertex"] in (4, 5)
    assert r.witness["lfs"] / r.witness["lfs0"] > 10.0


def test_not_applicable_without_plc() -> None:
    assert not check_lfs(square_grid(1)).applicable


def test_box_with_a_slit_facet_3d() -> None:
    # a facet inside the cube (a square membrane at z = 1/2 touching nothing): near it the
    # lfs is the distance to the membrane's features that are disjoint from each other
    p = cube_plc()
    mem = np.array([[0.25, 0.25, 0.5], [0.75, 0.25, 0.5], [0.75, 0.75, 0.5], [0.25, 0.75, 0.5]])
    p.vertices = np.vstack([p.vertices, mem])
    p.facets.append(Facet([np.arange(8, 12)]))
    ctx = CheckContext(cube_grid(1), p)
    # just above the membrane's centre: the membrane (0.125) meets its own edges, but two
    # opposite edges (each at sqrt(0.125^2 + 0.25^2)) are disjoint, and nearer than the top
    # face (0.375) which is disjoint from the membrane
    assert lfs_at(ctx, np.array([[0.5, 0.5, 0.625]])) == pytest.approx([np.hypot(0.125, 0.25)])
    # at the membrane's centre: the membrane is at 0, its edges at 0.25, opposite edges
    # disjoint: lfs = 0.25 (the cube's faces are at 0.5)
    assert lfs_at(ctx, np.array([[0.5, 0.5, 0.5]])) == pytest.approx([0.25])
    assert isinstance(p, PLC)


def test_first_radius_changes_work_not_result() -> None:
    p = cube_plc()
    mem = np.array([[0.25, 0.25, 0.5], [0.75, 0.25, 0.5], [0.75, 0.75, 0.5], [0.25, 0.75, 0.5]])
    p.vertices = np.vstack([p.vertices, mem])
    p.facets.append(Facet([np.arange(8, 12)]))
    ctx = CheckContext(cube_grid(1), p)
    rng = np.random.default_rng(2)
    x = rng.random((300, 3))
    ref = lfs_at(ctx, x)
    for g in (rng.random(300) * 1e-3, rng.random(300), np.full(300, 10.0)):
        assert np.array_equal(lfs_at(ctx, x, guess=g), ref)
