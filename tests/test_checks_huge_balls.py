"""Regression: nearly flat cells whose exact circumball is too large for floats.

Found by ``harness fuzz`` (corpus/regressions/fuzz_delaunay{2,3}d_check-error_*.node): the
Delaunay check converted the exact centre to float and raised OverflowError. Such a cell now
gets every vertex as a candidate, each decided exactly.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from harness.checks import check_delaunay, run_all
from harness.mesh import Mesh

REG = Path(__file__).resolve().parent.parent / "corpus" / "regressions"


def test_huge_ball_holding_a_vertex_fails() -> None:
    # The ball through (0,0), (1,0), (0.5, 2^-1074) is centred near (0.5, -2.5e322): it holds (0.5, -1).
    V = np.array([[0.0, 0.0], [1.0, 0.0], [0.5, 5e-324], [0.5, -1.0]])
    res = check_delaunay(Mesh(vertices=V, cells=[[0, 1, 2]], dim=2))
    assert not res.passed


def test_huge_ball_holding_no_vertex_passes() -> None:
    V = np.array([[0.0, 0.0], [1.0, 0.0], [0.5, 5e-324], [0.5, 1.0]])
    res = check_delaunay(Mesh(vertices=V, cells=[[0, 1, 2]], dim=2))
    assert res.passed


@pytest.mark.parametrize("name", ["fuzz_delaunay2d_check-error_9b3a3f4b96.node",
                                  "fuzz_delaunay3d_check-error_166c602140.node"])
def test_fuzz_regressions_check_without_error(name: str) -> None:
    incremesh = pytest.importorskip("incremesh")
    import harness.io as hio

    plc = hio.read(REG / name)
    d = plc.dim
    cells = incremesh.delaunay2d(plc.vertices) if d == 2 else incremesh.delaunay3d(plc.vertices)
    results = {r.name: r for r in run_all(Mesh(vertices=plc.vertices, cells=cells, dim=d))}
    assert results["delaunay"].passed and results["validity"].passed


def test_lfs_histogram_of_nearly_equal_ratios() -> None:
    # Regression (harness run on wedge_15deg): lfs/lfs_0 ratios within an ulp of each other
    # made numpy refuse 20 bins and the lfs check raise.
    from harness.checks.lfs import ratio_histogram

    counts, edges = ratio_histogram(np.array([1.0, 1.0 + 2.0**-52, 1.0]))
    assert counts.sum() == 3 and len(edges) == len(counts) + 1
    counts, _ = ratio_histogram(np.linspace(1, 2, 41))
    assert len(counts) == 20
