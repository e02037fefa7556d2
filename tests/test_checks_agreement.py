"""Tests of harness.checks.agreement. (a) a facet mesh equal to the 3D mesh's triangles on that
facet passes; a flipped diagonal, a missing triangle and an unknown facet id fail with the
differing triangles named. (b) the 3D mesh's triangles on each facet are an exact Delaunay
triangulation of the vertices on it: a non-Delaunay diagonal, a hole and a vertex left out
fail; cocircular ties pass either way; TetGen and CGAL meshes are checked too."""

from __future__ import annotations

import numpy as np

from harness.checks import check_agreement, check_validity
from harness.checks._context import CheckContext
from harness.checks.samples import cube_grid, cube_plc, orient_cells, square_grid
from harness.mesh import Mesh
from harness.plc import PLC, Facet


def _facet_meshes(mesh, plc) -> dict[int, np.ndarray]:  # type: ignore[no-untyped-def]
    ctx = CheckContext(mesh, plc)
    return {fi: ctx.topology.facets[info["triangles"]] for fi, info in ctx.facet_triangles().items()}


def test_matching_facet_triangulations_pass() -> None:
    m, p = cube_grid(2), cube_plc()
    m.facet_triangulations = _facet_meshes(m, p)
    r = check_agreement(m, p)
    assert r.passed, r.message
    assert r.metrics["facets_compared"] == 6
    # orientation and order of the triangles do not matter
    m.facet_triangulations = {k: v[::-1, ::-1] for k, v in m.facet_triangulations.items()}
    assert check_agreement(m, p).passed


def test_flipped_diagonal_in_a_facet_mesh_fails() -> None:
    m, p = cube_grid(1), cube_plc()
    ft = _facet_meshes(m, p)
    (a, b, c), (d, e, f) = ft[0].tolist()
    shared = sorted({a, b, c} & {d, e, f})
    apex = sorted({a, b, c, d, e, f} - set(shared))
    ft[0] = np.array([[apex[0], apex[1], shared[0]], [apex[0], apex[1], shared[1]]])
    m.facet_triangulations = ft
    r = check_agreement(m, p)
    assert not r.passed
    (w,) = r.witness["facets"]
    assert w["facet"] == 0 and len(w["only_in_facet_mesh"]) == 2 and len(w["only_in_3d_mesh"]) == 2


def test_missing_triangle_and_unknown_facet_fail() -> None:
    m, p = cube_grid(2), cube_plc()
    ft = _facet_meshes(m, p)
    ft[3] = ft[3][1:]
    ft[17] = ft[0]
    m.facet_triangulations = ft
    r = check_agreement(m, p)
    assert not r.passed
    assert {w["facet"] for w in r.witness["facets"]} == {3, 17}


def test_without_plc_uses_marked_faces() -> None:
    m, p = cube_grid(1), cube_plc()
    ft = _facet_meshes(m, p)
    m.faces = np.concatenate(list(ft.values()))
    m.face_markers = np.concatenate([[k] * len(v) for k, v in ft.items()])
    m.facet_triangulations = ft
    r = check_agreement(m)
    assert r.passed and r.metrics["against"] == "mesh.faces"
    m.face_markers = m.face_markers[::-1].copy()
    assert not check_agreement(m).passed


def test_own_face_meshes_from_the_info_keys() -> None:
    # what our mesh3d reports: facet_triangles (k, 3) with facet_triangle_facet (k,)
    m, p = cube_grid(2), cube_plc()
    ft = _facet_meshes(m, p)
    m.info["facet_triangles"] = np.concatenate(list(ft.values()))
    m.info["facet_triangle_facet"] = np.concatenate([[k] * len(v) for k, v in ft.items()])
    r = check_agreement(m, p)
    assert r.passed and r.metrics["facets_compared"] == 6
    m.info["facet_triangles"] = m.info["facet_triangles"][1:]
    m.info["facet_triangle_facet"] = m.info["facet_triangle_facet"][1:]
    r = check_agreement(m, p)
    assert not r.passed and r.witness["facets"][0]["facet"] == 0


def test_not_applicable_cases() -> None:
    assert not check_agreement(square_grid(1)).applicable
    assert not check_agreement(cube_grid(1)).applicable  # nothing to compare, no input
    # with an input, part (b) always applies
    r = check_agreement(cube_grid(1), cube_plc())
    assert r.applicable and r.passed and r.metrics["facets_delaunay_checked"] == 6


# --- part (b): the 3D mesh's facet triangles are an exact Delaunay triangulation ---------


def _pyramid(delaunay_base: bool) -> tuple[Mesh, PLC]:
    """A square pyramid; the base holds an extra vertex q = (1/2, 1/16, 0) near its front
    edge. With ``delaunay_base=False`` the base is split by the diagonal (0,0)-(1,1), whose
    triangle (0,0), (1,1), (0,1) has q strictly inside its circumcircle."""
    V = np.array([[0.0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0.5, 0.5, 1], [0.5, 0.0625, 0]])
    q = 5
    if delaunay_base:
        base = [[0, 1, q], [1, 2, q], [q, 2, 3], [0, q, 3]]
    else:
        base = [[0, 1, q], [1, 2, q], [0, q, 2], [0, 2, 3]]
    cells = orient_cells(V, [t + [4] for t in base])
    facets = [Facet(polygons=[np.array([0, 1, 2, 3])])] + [
        Facet(polygons=[np.array([i, (i + 1) % 4, 4])]) for i in range(4)]
    return Mesh(V, cells), PLC(dim=3, vertices=V[:5], facets=facets)


def test_delaunay_base_passes_and_a_bad_diagonal_fails() -> None:
    m, p = _pyramid(True)
    assert check_validity(m, p).passed
    r = check_agreement(m, p)
    assert r.passed, r.witness
    m, p = _pyramid(False)
    assert check_validity(m, p).passed  # a valid mesh, conforming ...
    r = check_agreement(m, p)
    assert not r.passed  # ... whose base triangulation is not Delaunay
    (w,) = r.witness["not_delaunay_triangulation"]
    assert w["facet"] == 0 and w["delaunay"][0]["vertex"] == 5
    assert sorted(w["delaunay"][0]["triangle"]) == [0, 2, 3]


def test_cocircular_ties_either_way_pass() -> None:
    # the cube's square faces: both diagonals are Delaunay (four cocircular corners)
    m, p = cube_grid(1), cube_plc()
    assert check_agreement(m, p).passed
    flipped = Mesh(m.vertices[:, [1, 0, 2]].copy(), orient_cells(m.vertices[:, [1, 0, 2]],
                                                                   m.cells))
    assert check_agreement(flipped, p).passed


def test_missing_triangle_and_unused_vertex_fail() -> None:
    m, p = _pyramid(True)
    m2 = Mesh(m.vertices, m.cells[1:])  # a hole in the base
    r = check_agreement(m2, p)
    assert not r.passed
    assert "boundary_mismatch" in r.witness["not_delaunay_triangulation"][0]
    # a vertex on the base used by a cell, but corner of no base triangle
    V = np.vstack([m.vertices, [[0.25, 0.75, 0.0], [0.5, 0.5, 0.5]]])
    cells = np.vstack([m.cells, orient_cells(V, [[6, 2, 4, 7]])])
    r = check_agreement(Mesh(V, cells), p)
    w = r.witness["not_delaunay_triangulation"][0]
    assert w["vertices_not_in_a_triangle"] == [6]


def test_part_b_on_tetgen_and_cgal_meshes() -> None:
    # TetGen's facet triangles of the cube (axis-aligned, so its Steiner points on them are
    # exact) are an exact Delaunay triangulation; CGAL Mesh_3 approximates the boundary, so
    # its triangles are (mostly) not even on the facets: part (b) reports it
    from harness.compare import get_engine
    from harness.compare.base import Bounds

    plc = cube_plc()
    tg = get_engine("tetgen")
    if tg.available()[0]:
        m = tg.mesh(plc, Bounds(radius_edge=2.0, max_size=0.01), 60)
        r = check_agreement(m, plc)
        assert r.applicable and r.metrics["facets_delaunay_checked"] == 6
        assert r.passed, r.witness
    cg = get_engine("cgal-mesh3")
    if cg.available()[0]:
        m = cg.mesh(plc, Bounds(radius_edge=2.0, max_size=0.01), 60)
        r = check_agreement(m, plc)
        assert r.applicable and r.metrics["facets_delaunay_checked"] == 6
