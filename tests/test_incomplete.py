"""The verdict ``incomplete``: a real run of our 2D mesher stopped on its Steiner budget is
judged incomplete (its quality and termination checks could not pass, nothing is wrong with
the mesh), never a pass; an engine that claims completion for the same mesh fails; a stopped
mesh that is also broken fails; a run over its reported budget fails; and ``harness run``
counts an incomplete record of ours as fatal unless its case expects it
(:func:`harness.report.verdicts.is_fatal`)."""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from harness.compare.base import Bounds
from harness.compare.ours import Ours2DEngine
from harness.io import read
from harness.report.checking import judge
from harness.report.verdicts import grade, is_fatal

ROOT = Path(__file__).resolve().parent.parent
SQUARE = ROOT / "corpus" / "families" / "fam2d_square.poly"
BOUNDS = Bounds(radius_edge=2**0.5, max_size=0.001)


@pytest.fixture(scope="module")
def stopped():
    """The unit square meshed by ours with max_area 0.001 but at most 5 Steiner points."""
    import incremesh

    plc = read(SQUARE)
    real = incremesh.mesh2d
    mp = pytest.MonkeyPatch()
    mp.setattr(incremesh, "mesh2d", lambda *a, **k: real(*a, **{**k, "max_steiner": 5}))
    try:
        mesh = Ours2DEngine().mesh(plc, BOUNDS, 30.0)
    finally:
        mp.undo()
    assert mesh.info["complete"] is False and mesh.info["stop_reason"] == "max_steiner"
    return plc, mesh


def _judge(plc, mesh):
    return judge(mesh, plc, BOUNDS, promised=Ours2DEngine.promised)


def _outcomes(j) -> dict[str, str]:
    return {r["name"]: r["outcome"] for r in j.results}


def test_a_budget_stop_is_incomplete_not_pass_not_fail(stopped):
    j = _judge(*stopped)
    got = _outcomes(j)
    assert got["quality"] == "incomplete" and got["termination"] == "incomplete"
    assert {got[k] for k in ("validity", "conformity", "delaunay")} == {"pass"}
    assert j.verdict == "incomplete"
    assert j.summary["incomplete"] == 2 and j.summary["fail"] == 0


def test_the_same_mesh_claimed_complete_fails(stopped):
    plc, mesh = stopped
    liar = dataclasses.replace(
        mesh, info={**mesh.info, "complete": True, "stop_reason": "complete"}
    )
    j = _judge(plc, liar)
    assert _outcomes(j)["quality"] == "fail" and j.verdict == "fail"


def test_a_stopped_mesh_that_is_broken_fails(stopped):
    plc, mesh = stopped
    cells = np.array(mesh.cells, copy=True)
    cells[0, [1, 2]] = cells[0, [2, 1]]  # one triangle turned clockwise
    broken = dataclasses.replace(mesh, cells=cells)
    j = _judge(plc, broken)
    assert _outcomes(j)["validity"] == "fail" and j.verdict == "fail"


def test_a_run_over_its_reported_budget_fails(stopped):
    plc, mesh = stopped
    over = dataclasses.replace(
        mesh, info={**mesh.info, "budget": {"steiner_points": 5}, "steiner_points": 9}
    )
    j = _judge(plc, over)
    got = _outcomes(j)
    assert got["termination"] == "fail" and got["quality"] == "fail" and j.verdict == "fail"


def _record(verdict: str, expected: str, as_expected: bool | None) -> dict[str, Any]:
    return {"engine": "incremesh", "status": "ok", "verdict": verdict, "expected": expected,
            "as_expected": as_expected}  # fmt: skip


def test_an_incomplete_record_of_ours_fails_the_run_unless_expected():
    assert is_fatal(_record("incomplete", "meshes", True))
    assert grade(_record("incomplete", "meshes", True)) == "incomplete"
    assert not is_fatal(_record("incomplete", "incomplete", True))
    assert grade(_record("incomplete", "incomplete", True)) == "pass"
    assert is_fatal(_record("fail", "incomplete", False))  # stopped, but wrong: never excused
    assert not is_fatal({**_record("incomplete", "meshes", True), "engine": "triangle"})
