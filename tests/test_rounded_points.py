"""The benchmark-only rounded-points switch (``_rounded_points``) of incremesh.mesh2d / mesh3d.

bench/bench_exact_points.py measures what exact Steiner points cost against the same mesher
with every Steiner point rounded to its doubles and taken as exact (src_cpp/core/
point_store.hpp, PointStore::set_rounded_points). These tests check that the switch does what
it says (the rounded mesh is decided on the rounded doubles: Delaunay on its own output
coordinates, decided here with exact integers, where the exact mode's mesh is Delaunay on the
exact positions and not on their roundings), that it changes nothing where every Steiner point
is exact anyway, that the default path is the switch off, and that a rounded run that goes
wrong ends on its budget with an honest incomplete result.
"""

from __future__ import annotations

import hashlib
import math
from pathlib import Path
from typing import Any

import incremesh
import numpy as np
import numpy.typing as npt

from harness.checks.bulk import exact_frame, incircle_signs, insphere_signs, orient3d_dets

ROOT = Path(__file__).resolve().parents[1]
_CUBE = np.array([[x, y, z] for z in (0, 1) for y in (0, 1) for x in (0, 1)], dtype=np.float64)
_CUBE_FACES = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]]


def _digest(res: Any) -> str:
    """One hash of every array of a result, by field name."""
    h = hashlib.sha256()
    for k in sorted(vars(res)):
        v = getattr(res, k)
        if isinstance(v, np.ndarray):
            h.update(k.encode())
            h.update(str(v.dtype).encode())
            h.update(np.ascontiguousarray(v).tobytes())
    return h.hexdigest()


def _rotated_square(angle: float) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.int64]]:
    c, s = math.cos(angle), math.sin(angle)
    v = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=np.float64) @ np.array([[c, -s], [s, c]]).T
    return v, np.array([[0, 1], [1, 2], [2, 3], [3, 0]], dtype=np.int64)


def _rotated_cube_triangles() -> tuple[npt.NDArray[np.float64], list[list[int]]]:
    """The unit cube under a generic rotation in doubles, each face split into two triangles
    (the rounded corners of a square face are not coplanar)."""
    ax, ay, az = 0.3, 0.7, 1.1
    rx = np.array([[1, 0, 0], [0, math.cos(ax), -math.sin(ax)], [0, math.sin(ax), math.cos(ax)]])
    ry = np.array([[math.cos(ay), 0, math.sin(ay)], [0, 1, 0], [-math.sin(ay), 0, math.cos(ay)]])
    rz = np.array([[math.cos(az), -math.sin(az), 0], [math.sin(az), math.cos(az), 0], [0, 0, 1]])
    tris = [t for f in _CUBE_FACES for t in ([f[0], f[1], f[2]], [f[0], f[2], f[3]])]
    return _CUBE @ (rz @ ry @ rx).T, tris


def _interior_pairs(
    cells: npt.NDArray[np.int64],
) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.int64]]:
    """For every facet shared by two cells: (the first cell, the other cell's opposite vertex)."""
    k = cells.shape[1]
    seen: dict[tuple[int, ...], tuple[int, int]] = {}
    cell_of, apex = [], []
    for t, row in enumerate(cells.tolist()):
        for i in range(k):
            key = tuple(sorted(row[:i] + row[i + 1 :]))
            if key in seen:
                cell_of.append(seen[key][0])
                apex.append(row[i])
            else:
                seen[key] = (t, row[i])
    return np.array(cell_of, dtype=np.int64), np.array(apex, dtype=np.int64)


def _delaunay_violations_on_doubles(res: Any, dim: int) -> int:
    """Interior facets whose neighbour's apex is strictly inside the cell's circumball, decided
    exactly on the output's rounded coordinates (bulk integer arithmetic, not the library)."""
    cells = np.asarray(res.triangles if dim == 2 else res.tetrahedra, dtype=np.int64)
    P = exact_frame(np.asarray(res.vertices, dtype=np.float64), dim=dim)[0].ints
    t, q = _interior_pairs(cells)
    c = cells[t]
    if dim == 2:
        s = incircle_signs(P, c[:, 0], c[:, 1], c[:, 2], q)
    else:
        s = insphere_signs(P, c[:, 0], c[:, 1], c[:, 2], c[:, 3], q)
    return int(np.count_nonzero(s > 0))


def test_default_is_switch_off_and_exact_inputs_are_unchanged() -> None:
    """On the axis-aligned cube every Steiner point is exact in doubles: rounding changes
    nothing, so all three runs give the same arrays; the default is the switch off."""
    runs = [
        incremesh.mesh3d(_CUBE, _CUBE_FACES, max_volume=1e-3),
        incremesh.mesh3d(_CUBE, _CUBE_FACES, max_volume=1e-3, _rounded_points=False),
        incremesh.mesh3d(_CUBE, _CUBE_FACES, max_volume=1e-3, _rounded_points=True),
    ]
    assert all(r.complete for r in runs)
    assert len({_digest(r) for r in runs}) == 1
    assert [r.stats["rounded_points"] for r in runs] == [False, False, True]
    assert all(r.stats["inexact_steiner"] == 0 for r in runs)
    assert runs[0].stats["segment_vertices"] > 0 and runs[0].stats["face_vertices"] > 0
    v, s = _rotated_square(0.0)
    runs2 = [incremesh.mesh2d(v, s, max_area=1e-3, _rounded_points=m) for m in (False, True)]
    assert _digest(runs2[0]) == _digest(incremesh.mesh2d(v, s, max_area=1e-3)) == _digest(runs2[1])


def test_rounded_2d_is_decided_on_the_doubles() -> None:
    v, s = _rotated_square(0.7)
    exact = incremesh.mesh2d(v, s, max_area=1e-2)
    rounded = incremesh.mesh2d(v, s, max_area=1e-2, _rounded_points=True)
    assert exact.complete and rounded.complete
    # The slanted segments' points are implicit (exact mode) / rounded (rounded mode).
    assert exact.stats["inexact_steiner"] > 0 and rounded.stats["inexact_steiner"] > 0
    assert not exact.stats["rounded_points"] and rounded.stats["rounded_points"]
    # Exact mode: Delaunay on the exact positions, so not necessarily on their roundings (this
    # input has violations there); rounded mode: every decision on the doubles, so none.
    assert _delaunay_violations_on_doubles(exact, 2) > 0
    assert _delaunay_violations_on_doubles(rounded, 2) == 0


def test_rounded_3d_tetrahedra_are_decided_on_the_doubles() -> None:
    import harness.io as hio

    plc = hio.read(ROOT / "corpus" / "real" / "cgal__fandisk.off")
    exact = incremesh.mesh3d(plc)
    rounded = incremesh.mesh3d(plc, _rounded_points=True)
    assert exact.complete and rounded.complete
    assert exact.stats["inexact_steiner"] > 0 and rounded.stats["inexact_steiner"] > 0
    T = np.asarray(rounded.tetrahedra, dtype=np.int64)
    P = exact_frame(np.asarray(rounded.vertices, dtype=np.float64), dim=3)[0].ints
    assert np.all(orient3d_dets(P, T[:, 0], T[:, 1], T[:, 2], T[:, 3]) > 0)
    assert _delaunay_violations_on_doubles(rounded, 3) == 0
    assert _delaunay_violations_on_doubles(exact, 3) > 0


def test_rounded_3d_failure_ends_on_its_budget() -> None:
    """Rounded points off a slanted facet's plane break the refinement (measured: the rotated
    cube's rounded run never ends); it must stop on its budget with an honest result."""
    v, tris = _rotated_cube_triangles()
    exact = incremesh.mesh3d(v, tris, max_volume=1e-2)
    assert exact.complete
    rounded = incremesh.mesh3d(v, tris, max_volume=1e-2, max_steiner=20000, _rounded_points=True)
    assert not rounded.complete
    assert rounded.stop_reason == "max_steiner"
