"""Tests of harness.checks.validity: correct meshes pass, meshes broken on purpose fail with a
witness naming the offending cell (flipped, flat, duplicated, overlapping), a non-manifold
boundary, and a total area/volume that differs from the PLC's domain by as little as one ulp."""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from harness.checks import check_validity, run_all
from harness.checks.samples import (
    cube_grid,
    cube_plc,
    delaunay_mesh,
    square_grid,
    square_plc,
)
from harness.mesh import Mesh
from harness.plc import PLC, Facet


@pytest.mark.parametrize("k", [1, 3])
def test_square_grid_is_valid_and_fills_the_square(k: int) -> None:
    r = check_validity(square_grid(k), square_plc())
    assert r.passed, r.message
    assert r.metrics["mesh_area"] == r.metrics["domain_area"] == 1


@pytest.mark.parametrize("k", [1, 2])
def test_cube_grid_is_valid_and_fills_the_cube(k: int) -> None:
    r = check_validity(cube_grid(k), cube_plc())
    assert r.passed, r.message
    assert r.metrics["mesh_volume"] == r.metrics["domain_volume"] == 1


def test_scipy_delaunay_of_dyadic_points_is_valid() -> None:
    rng = np.random.default_rng(7)
    pts = np.round(rng.random((60, 3)) * 2**12) / 2**12
    r = check_validity(delaunay_mesh(pts))
    assert r.passed, r.message


def test_flipped_tet_is_named() -> None:
    m = cube_grid(2)
    m.cells[5] = m.cells[5][[1, 0, 2, 3]]
    r = check_validity(m, cube_plc())
    assert not r.passed
    assert r.witness["negative"]["cell"] == 5
    assert r.metrics["negative_cells"] == 1


def test_flipped_triangle_is_named() -> None:
    m = square_grid(2)
    m.cells[3] = m.cells[3][[0, 2, 1]]
    r = check_validity(m)
    assert not r.passed and r.witness["negative"]["cell"] == 3


def test_flat_cell_is_degenerate() -> None:
    m = Mesh(np.array([[0.0, 0], [1, 0], [2, 0], [0, 1]]), np.array([[0, 1, 3], [0, 1, 2]]))
    r = check_validity(m)
    assert not r.passed and r.witness["degenerate"]["cell"] == 1


def test_duplicated_cell_fails() -> None:
    m = cube_grid(1)
    m.cells = np.vstack([m.cells, m.cells[2:3]])
    r = check_validity(m)
    assert not r.passed
    assert r.metrics["duplicated_cells"] == 2
    assert {w["cell"] for w in r.witness["duplicate"]} == {2, 6}


def test_overlapping_cells_on_one_side_of_a_facet_fail() -> None:
    # two triangles on the same side of edge 0-1: they overlap
    V = np.array([[0.0, 0], [1, 0], [0.5, 1], [0.25, 0.5]])
    m = Mesh(V, np.array([[0, 1, 2], [0, 1, 3]]))
    r = check_validity(m)
    assert not r.passed
    assert r.witness["overlap"]["facet"] == [0, 1]


def test_facet_on_three_cells_fails() -> None:
    V = np.array([[0.0, 0], [1, 0], [0.5, 1], [0.5, -1], [0.5, 2]])
    m = Mesh(V, np.array([[0, 1, 2], [1, 0, 3], [0, 1, 4]]))
    r = check_validity(m, strict_manifold=False)
    assert not r.passed
    assert r.witness["nonmanifold_facet"]["facet"] == [0, 1]


def test_pinched_boundary_fails_unless_allowed() -> None:
    # two triangles touching at one vertex
    V = np.array([[0.0, 0], [1, 0], [0, 1], [-1, 0], [0, -1]])
    m = Mesh(V, np.array([[0, 1, 2], [0, 3, 4]]))
    r = check_validity(m)
    assert not r.passed and r.witness["nonmanifold_ridge"]["ridge"] == [0]
    assert check_validity(m, strict_manifold=False).passed


def test_wrong_total_volume_fails_and_reports_both() -> None:
    m = cube_grid(1, size=1.0)
    r = check_validity(m, cube_plc(size=2.0))
    assert not r.passed
    assert r.witness["measure"]["mesh"] == 1 and r.witness["measure"]["domain"] == 8


def test_one_ulp_off_the_domain_fails() -> None:
    m = cube_grid(1)
    corner = int(np.nonzero((m.vertices == 1.0).all(axis=1))[0][0])
    m.vertices[corner, 0] = np.nextafter(1.0, 2.0)
    r = check_validity(m, cube_plc())
    assert not r.passed
    assert r.witness["measure"]["difference"] > 0


def test_missing_cell_makes_a_hole_in_the_volume() -> None:
    m = cube_grid(2)
    m.cells = m.cells[1:]
    r = check_validity(m, cube_plc())
    assert not r.passed and "measure" in r.witness


def test_cube_with_cavity_and_hole_point() -> None:
    outer = cube_plc(size=4.0)
    inner_v = np.array([(x, y, z) for x in (1, 2) for y in (1, 2) for z in (1, 2)], float)
    quads = [[0, 1, 3, 2], [4, 5, 7, 6], [0, 1, 5, 4], [2, 3, 7, 6], [0, 2, 6, 4], [1, 3, 7, 5]]
    plc = PLC(
        dim=3,
        vertices=np.vstack([outer.vertices, inner_v]),
        facets=outer.facets + [Facet([np.asarray(q) + 8]) for q in quads],
        holes=np.array([[1.5, 1.5, 1.5]]),
    )
    full = cube_grid(1, size=4.0)
    r = check_validity(full, plc)
    assert not r.passed
    assert r.witness["measure"]["domain"] == 63 and r.witness["measure"]["mesh"] == 64


def test_square_with_hole_domain_area() -> None:
    V = np.array([[0, 0], [4, 0], [4, 4], [0, 4], [1, 1], [3, 1], [3, 3], [1, 3]], float)
    S = np.array([[0, 1], [1, 2], [2, 3], [3, 0], [4, 5], [5, 6], [6, 7], [7, 4]])
    with_hole = PLC(dim=2, vertices=V, segments=S, holes=np.array([[2.0, 2.0]]))
    r = check_validity(square_grid(4, size=4.0), with_hole)
    assert not r.passed
    assert r.witness["measure"]["domain"] == 12


def test_malformed_mesh_fails_validity_and_skips_the_rest() -> None:
    m = Mesh(np.array([[0.0, 0], [1, 0], [0, 1]]), np.array([[0, 1, 7]]))
    r = check_validity(m)
    assert not r.passed and "cell 0" in r.message
    results = run_all(m)
    assert results[0].name == "validity" and not results[0].passed
    assert all(not x.applicable for x in results[1:] if x.name != "termination")


def test_pinch_of_the_input_is_accepted_with_the_plc() -> None:
    # two unit cubes sharing only the edge x = y = 1: the domain itself is pinched there
    a = cube_grid(1)
    off = np.array([1.0, 1.0, 0.0])
    V = np.vstack([a.vertices, a.vertices + off])
    C = np.vstack([a.cells, a.cells + 8])
    # weld the shared edge's two vertices
    keep = {}
    for i, v in enumerate(V):
        keep.setdefault(tuple(v), i)
    remap = np.array([keep[tuple(v)] for v in V])
    used = np.unique(remap)
    new_id = {old: k for k, old in enumerate(used)}
    mesh = Mesh(V[used], np.vectorize(new_id.get)(remap[C]))
    p1, p2 = cube_plc(), cube_plc()
    p2.vertices = p2.vertices + off
    verts = np.vstack([p1.vertices, p2.vertices])
    pk = {}
    for i, v in enumerate(verts):
        pk.setdefault(tuple(v), i)
    pmap = np.array([pk[tuple(v)] for v in verts])
    pused = np.unique(pmap)
    pid = {old: k for k, old in enumerate(pused)}
    facets = [Facet([np.array([pid[pmap[i]] for i in f.polygons[0]])]) for f in p1.facets]
    facets += [Facet([np.array([pid[pmap[i + 8]] for i in f.polygons[0]])]) for f in p2.facets]
    plc = PLC(dim=3, vertices=verts[pused], facets=facets)
    assert not check_validity(mesh).passed  # without the input, a pinch is a defect
    r = check_validity(mesh, plc)
    assert r.passed, r.message
    assert r.metrics["nonmanifold_boundary_ridges_on_input_features"] == 1
    assert r.metrics["mesh_volume"] == 2


def test_ill_defined_domain_is_reported_not_raised() -> None:
    p = square_plc()
    p.holes = np.array([[0.5, 0.0]])  # on a segment
    r = check_validity(square_grid(1), p)
    assert r.passed and "hole point 0" in r.metrics["domain_area_undefined"]


def test_star_wrapping_twice_fails() -> None:
    # a fan of 7 triangles around the origin whose outer vertices form the heptagram {7/2}:
    # every cell positive, every interior edge on two cells on opposite sides, the boundary
    # a closed manifold polygon; only the winding of the star (2) shows the double cover
    ang = 4 * np.pi * np.arange(7) / 7
    V = np.vstack([[0.0, 0.0], np.stack([np.cos(ang), np.sin(ang)], axis=1)])
    cells = np.array([[0, 1 + k, 1 + (k + 1) % 7] for k in range(7)])
    r = check_validity(Mesh(V, cells))
    assert not r.passed
    assert r.witness["winding"] == {"vertex": 0, "winding": 2, "point": [0.0, 0.0]}
    assert check_validity(square_grid(3)).metrics["interior_vertices_not_winding_once"] == 0


@given(st.sets(st.integers(0, 47), min_size=1, max_size=5))
def test_removing_cells_changes_the_volume(removed: set) -> None:
    m = cube_grid(2)  # 48 tets
    keep = [c for c in range(48) if c not in removed]
    r = check_validity(Mesh(m.vertices, m.cells[keep]), cube_plc(), strict_manifold=False)
    assert not r.passed
    assert r.witness["measure"]["domain"] - r.witness["measure"]["mesh"] == Fraction(len(removed), 48)
