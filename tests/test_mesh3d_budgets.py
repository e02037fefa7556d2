"""The 3D mesher always ends on its own and says how: budgets and determinism.

- ``max_steiner`` and ``time_limit`` are hard budgets: running out returns the mesh so far
  with ``complete=False`` and the budget in ``stop_reason``; it never raises and never hangs
  (the time-limited run is in a child process with a wall-clock guard, so a hang fails the
  test instead of stalling the suite). A mesh returned on a budget is still a valid Delaunay
  tetrahedralization of its vertices (src_cpp/mesh3d/mesh3d.hpp), checked exactly.
- Determinism: the same input and options give the same output bit for bit, in one process
  and in another.
"""

from __future__ import annotations

import hashlib
import json
import subprocess
import sys
from pathlib import Path

import incremesh
import numpy as np
import pytest

from harness.checks import check_delaunay, check_validity
from harness.compare.ours import _exact_positions
from harness.generators.families3d import cube_minus_pyramid, thin_wedge, unit_cube
from harness.mesh import Mesh

ROOT = Path(__file__).resolve().parent.parent


def digest(r: incremesh.Mesh3DResult) -> str:
    """Every array of the result (dtype, shape, bytes), completion and stop reason."""
    h = hashlib.sha256()
    for name, v in sorted(vars(r).items()):
        if isinstance(v, np.ndarray):
            h.update(f"{name}{v.dtype}{v.shape}".encode())
            h.update(np.ascontiguousarray(v).tobytes())
    h.update(f"{r.complete}{r.stop_reason}".encode())
    return h.hexdigest()


def _child(code: str, timeout: float = 120.0) -> dict:
    out = subprocess.run(
        [sys.executable, "-c", code],
        check=False,
        capture_output=True,
        text=True,
        timeout=timeout,
        cwd=ROOT,
    )
    assert out.returncode == 0, out.stderr[-2000:]
    return json.loads(out.stdout.strip().splitlines()[-1])


@pytest.mark.sanitizer_subset
def test_same_input_same_output_bit_for_bit() -> None:
    plc = cube_minus_pyramid()
    a = incremesh.mesh3d(plc, max_volume=1 / 256, max_steiner=20000)
    b = incremesh.mesh3d(cube_minus_pyramid(), max_volume=1 / 256, max_steiner=20000)
    assert digest(a) == digest(b)
    code = (
        "import json, incremesh\n"
        "from harness.generators.families3d import cube_minus_pyramid\n"
        "from tests.test_mesh3d_budgets import digest\n"
        "r = incremesh.mesh3d(cube_minus_pyramid(), max_volume=1 / 256, max_steiner=20000)\n"
        "print(json.dumps({'digest': digest(r)}))\n"
    )
    assert _child(code)["digest"] == digest(a)


def _partial_mesh_problems(plc, r: incremesh.Mesh3DResult) -> list[str]:
    m = Mesh(
        r.vertices, r.tetrahedra, dim=3, exact_vertices=_exact_positions(plc, r, len(r.vertices))
    )
    bad = [
        c
        for c in (check_validity(m, None, strict_manifold=False), check_delaunay(m, None))
        if c.applicable and not c.passed
    ]
    return [f"{c.name}: {c.message}" for c in bad]


@pytest.mark.sanitizer_subset
@pytest.mark.parametrize("budget", [0, 25])
def test_max_steiner_stops_honestly(budget: int) -> None:
    plc = unit_cube()
    r = incremesh.mesh3d(plc, max_volume=1e-4, max_steiner=budget)
    assert r.complete is False and r.stop_reason == "max_steiner"
    assert len(r.vertices) - plc.n_vertices <= budget
    steiner = sum(r.stats[k] for k in ("segment_vertices", "face_vertices", "volume_vertices"))
    assert steiner == len(r.vertices) - plc.n_vertices
    assert _partial_mesh_problems(plc, r) == []


def test_time_limit_stops_honestly_and_never_hangs() -> None:
    code = (
        "import json, time, incremesh\n"
        "from harness.generators.families3d import unit_cube\n"
        "t = time.perf_counter()\n"
        "r = incremesh.mesh3d(unit_cube(), max_volume=1e-8, time_limit=0.5)\n"
        "print(json.dumps({'complete': r.complete, 'stop_reason': r.stop_reason,\n"
        "                  'n': len(r.vertices), 'wall': time.perf_counter() - t}))\n"
    )
    got = _child(code)  # a hang raises subprocess.TimeoutExpired: the test fails, it does not stall
    assert got["complete"] is False and got["stop_reason"] == "time_limit", got
    assert got["n"] > 8  # it worked until the limit


def test_budget_on_a_small_angle_input_returns() -> None:
    plc = thin_wedge(1.0)
    r = incremesh.mesh3d(plc, max_volume=1e-7, max_steiner=200)
    assert r.stop_reason in ("complete", "max_steiner") and r.complete == (
        r.stop_reason == "complete"
    )
    assert r.stop_reason == "max_steiner"  # 1e-7 on this wedge (volume 2e-3) needs thousands
