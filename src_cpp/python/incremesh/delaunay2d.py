"""2D Delaunay triangulations: planar point sets and exactly coplanar points in 3D.

Owns the Python face of the 2D Delaunay kernel: :func:`delaunay2d` for (n, 2)
points and :func:`triangulate_in_plane` for exactly coplanar 3D points given as plain
coordinates, :class:`incremesh.SegmentPoint` or :class:`incremesh.FacePoint` objects (the
per-face triangulations of Section 4.2 of Miller-Pav-Walkington 2002). Circumcircles are open;
every sign is decided exactly by the predicate layer.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Union

import numpy as np
import numpy.typing as npt

from incremesh import _core

__all__ = ["delaunay2d", "triangulate_in_plane"]

Triangles = npt.NDArray[np.int64]
Result = Union[Triangles, tuple[Triangles, npt.NDArray[np.int64]]]


def delaunay2d(points: npt.ArrayLike, *, order: str = "brio", merge_duplicates: bool = False) -> Result:
    """Exact Delaunay triangulation of ``points`` ((n, 2) floats).

    Returns an (m, 3) int64 array of counterclockwise triangles (indices into ``points``). For
    degenerate sets (cocircular points, grids) it is a Delaunay triangulation with no flat
    triangle in which no open circumcircle holds a point; which one depends on the insertion
    order: ``order="brio"`` (default, a space-filling curve with BRIO rounds) or ``"given"``.

    With ``merge_duplicates=True`` returns ``(triangles, index_map)``, ``index_map[i]`` being
    the smallest index of a point equal to point ``i``; otherwise duplicates raise
    ``ValueError`` naming both indices. Non-finite or out-of-range coordinates (|x| > 2**100),
    fewer than 3 points, or all points collinear raise ``ValueError``.
    """
    arr = np.asarray(points, dtype=np.float64)
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise ValueError(f"delaunay2d: points must be an (n, 2) array, got shape {arr.shape}")
    return _core.delaunay2d(np.ascontiguousarray(arr), order=order, merge_duplicates=merge_duplicates)


def _definition(p: Any, i: int) -> tuple[int, list[float], list[float]]:
    """(kind, 9 coordinates, 2 parameters) of one point for the core."""
    defs = [0.0] * 9
    params = [0.0, 0.0]
    if isinstance(p, _core.SegmentPoint):
        if p.dim != 3:
            raise ValueError(f"triangulate_in_plane: point {i} is a {p.dim}D SegmentPoint, expected 3D")
        defs[0:3], defs[3:6] = list(p.a), list(p.b)
        params[0] = p.t
        return 1, defs, params
    if isinstance(p, _core.FacePoint):
        if p.dim != 3:
            raise ValueError(f"triangulate_in_plane: point {i} is a {p.dim}D FacePoint, expected 3D")
        defs[0:3], defs[3:6], defs[6:9] = list(p.o), list(p.p), list(p.q)
        params[0], params[1] = p.u, p.v
        return 2, defs, params
    x = np.asarray(p, dtype=np.float64)
    if x.shape != (3,):
        raise ValueError(f"triangulate_in_plane: point {i} must have 3 coordinates, got {x.shape}")
    defs[0:3] = [float(c) for c in x]
    return 0, defs, params


def triangulate_in_plane(
    points: npt.ArrayLike | Sequence[Any], *, order: str = "brio", merge_duplicates: bool = False
) -> Result:
    """Delaunay triangulation of exactly coplanar 3D points inside their plane.

    ``points`` is an (n, 3) array or a sequence whose items are 3-float sequences,
    :class:`incremesh.SegmentPoint` or :class:`incremesh.FacePoint` objects (exact implicit
    points). Returns (m, 3) int64 triangles whose open diametral balls (the smallest balls
    through their vertices) hold no other point. Triangles are oriented consistently: the
    first non-collinear triple of ``points`` (in list order) has the orientation of every
    triangle. A point not exactly coplanar with that triple raises ``ValueError`` naming it;
    other errors as in :func:`delaunay2d`.
    """
    if isinstance(points, np.ndarray) and points.ndim == 2:
        items: Sequence[Any] = list(points)
    else:
        items = list(points)  # type: ignore[arg-type]
    n = len(items)
    kinds = np.zeros(n, dtype=np.int64)
    defs = np.zeros((n, 9), dtype=np.float64)
    params = np.zeros((n, 2), dtype=np.float64)
    for i, p in enumerate(items):
        k, d, q = _definition(p, i)
        kinds[i] = k
        defs[i] = d
        params[i] = q
    return _core.triangulate_in_plane_raw(kinds, defs, params, order=order, merge_duplicates=merge_duplicates)
