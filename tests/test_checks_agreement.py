"""Tests of harness.checks.agreement: a facet triangulation equal to the 3D mesh's triangles
on that facet passes; a flipped diagonal, a missing triangle and an unknown facet id fail with
the differing triangles named; 2D meshes and meshes without facet triangulations are n/a."""

from __future__ import annotations

import numpy as np

from harness.checks import check_agreement
from harness.checks._context import CheckContext
from harness.checks.samples import cube_grid, cube_plc, square_grid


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


def test_not_applicable_cases() -> None:
    assert not check_agreement(square_grid(1)).applicable
    assert not check_agreement(cube_grid(1), cube_plc()).applicable
