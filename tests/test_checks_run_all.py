"""Tests of harness.checks.run_all and the result API: every check runs once on a shared
context, results serialise to JSON, and exact vertex positions (a face point with
denominator 3 on a slanted facet) decide what their roundings cannot."""

from __future__ import annotations

import json
from fractions import Fraction

import numpy as np
import pytest

from harness.checks import CHECKS, CheckResult, run_all
from harness.checks.samples import cube_grid, cube_plc, square_grid, square_plc
from harness.mesh import Mesh
from harness.plc import PLC, Facet


def _tet_plc() -> PLC:
    V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]])
    faces = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]
    return PLC(dim=3, vertices=V, facets=[Facet([np.array(f)]) for f in faces])


def _split_slanted_face(exact: bool) -> Mesh:
    """The tetrahedron split into 3 by the centroid of its slanted face x + y + z = 1."""
    third = Fraction(1, 3)
    V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [1 / 3, 1 / 3, 1 / 3]])
    cells = np.array([[0, 1, 2, 4], [0, 2, 3, 4], [0, 3, 1, 4]])
    m = Mesh(V, cells)
    if exact:
        m.exact_vertices = [tuple(Fraction(float(x)) for x in v) for v in V[:4]]
        m.exact_vertices.append((third, third, third))
    return m


def test_face_point_exactly_on_a_slanted_facet() -> None:
    plc = _tet_plc()
    res = {r.name: r for r in run_all(_split_slanted_face(True), plc)}
    assert res["validity"].passed, res["validity"].message
    assert res["validity"].metrics["mesh_volume"] == Fraction(1, 6)
    assert res["conformity"].passed, res["conformity"].message
    # the rounded centroid is off the plane: the facet is no longer covered
    res = {r.name: r for r in run_all(_split_slanted_face(False), plc)}
    assert not res["conformity"].passed
    assert [w["facet"] for w in res["conformity"].witness["facets"]] == [3]
    assert not res["validity"].passed  # and the volume is off by the rounding


@pytest.mark.parametrize("mesh,plc", [(square_grid(2), square_plc()), (cube_grid(2), cube_plc())],
                         ids=["2d", "3d"])
def test_run_all_on_good_meshes(mesh: Mesh, plc: PLC) -> None:
    mesh.info = {"complete": True}
    results = run_all(mesh, plc, bounds={"max_radius_edge": 2.0})
    assert [r.name for r in results] == list(CHECKS)
    for r in results:
        assert isinstance(r, CheckResult)
        assert r.passed, (r.name, r.message)
        json.dumps(r.to_json())
    applicable = {r.name for r in results if r.applicable}
    assert {"validity", "conformity", "delaunay", "lfs", "quality", "termination"} <= applicable


def test_run_all_reports_failures_and_skips() -> None:
    m = cube_grid(2)
    m.cells[0] = m.cells[0][[1, 0, 2, 3]]
    results = run_all(m, cube_plc(), skip=["lfs"], options={"validity": {"strict_manifold": False}})
    names = [r.name for r in results]
    assert "lfs" not in names
    bad = {r.name for r in results if r.failed}
    assert "validity" in bad
    js = json.loads(json.dumps([r.to_json() for r in results]))
    assert js[0]["witness"]["negative"]["cell"] == 0
    with pytest.raises(ValueError, match="unknown check"):
        run_all(m, skip=["nope"])


def test_fractions_in_json_keep_their_exact_value() -> None:
    r = CheckResult("x", True, metrics={"v": Fraction(1, 3), "a": np.arange(3), "inf": float("inf")})
    js = r.to_json()
    assert js["metrics"]["v"] == {"fraction": "1/3", "float": 1 / 3}
    assert js["metrics"]["a"] == [0, 1, 2] and js["metrics"]["inf"] == "inf"
