"""Tests of harness.checks.termination: a complete run passes, an incomplete run or one over
its budget fails, no report is n/a; Theorem 5.2's hypotheses are reported for the input."""

from __future__ import annotations

import numpy as np

from harness.checks import check_termination
from harness.checks.samples import cube_grid, cube_plc, square_grid, square_plc
from harness.plc import PLC


def test_complete_run_passes() -> None:
    m = square_grid(1)
    m.info = {"complete": True, "stop_reason": "done"}
    assert check_termination(m).passed


def test_incomplete_run_fails_with_reason() -> None:
    m = square_grid(1)
    m.info = {"complete": False, "stop_reason": "steiner budget exhausted"}
    r = check_termination(m)
    assert not r.passed and "steiner budget exhausted" in r.message


def test_over_budget_fails() -> None:
    m = square_grid(1)
    m.info = {"complete": True, "budget": {"seconds": 1.0}, "elapsed": 2.5}
    r = check_termination(m)
    assert not r.passed and r.metrics["seconds_used"] == 2.5


def test_no_report_is_not_applicable() -> None:
    assert not check_termination(square_grid(1)).applicable


def test_theorem_5_2_hypotheses_reported() -> None:
    m = cube_grid(1)
    m.info = {"complete": True}
    r = check_termination(m, cube_plc(), bounds={"max_radius_edge": 3.0})
    t = r.metrics["theorem_5_2"]
    assert t["computed"] and t["satisfied"]
    assert r.metrics["radius_edge_bound_meets_theorem"]
    # a 2D wedge of 30 degrees violates the 60-degree hypothesis; the check still passes
    a = np.radians(30)
    wedge = PLC(dim=2, vertices=np.array([[0, 0], [1, 0], [np.cos(a), np.sin(a)]]),
                segments=np.array([[0, 1], [1, 2], [2, 0]]))
    m2 = square_grid(1)
    m2.info = {"complete": True}
    r2 = check_termination(m2, wedge, bounds={"max_radius_edge": 1.0})
    assert r2.passed
    assert r2.metrics["theorem_5_2"]["satisfied"] is False
    assert r2.metrics["radius_edge_bound_meets_theorem"] is False
    assert check_termination(m2, square_plc()).metrics["theorem_5_2"]["computed"]
