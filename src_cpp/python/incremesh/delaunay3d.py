"""3D Delaunay tetrahedralization of a point set.

Owns the Python face of the 3D Delaunay kernel: :func:`delaunay3d`. The kernel is
Bowyer-Watson insertion (Miller-Pav-Walkington 2002, Section 2.2) with open circumballs
(Section 2.3) and exact predicates; the work is done in C++ (``incremesh._core``) with the
GIL released.
"""

from __future__ import annotations

from typing import Union

import numpy as np
import numpy.typing as npt

from incremesh import _core

__all__ = ["delaunay3d"]

Tets = npt.NDArray[np.int64]
Result = Union[Tets, tuple[Tets, npt.NDArray[np.int64]]]


def delaunay3d(
    points: npt.ArrayLike, *, order: str = "brio", merge_duplicates: bool = False
) -> Result:
    """Exact Delaunay tetrahedralization of ``points`` ((n, 3) floats).

    Returns an (m, 4) int64 array of tetrahedra (indices into ``points``), each positively
    oriented: ``orient3d`` = +1, i.e. det[b-a; c-a; d-a] > 0. For points in general position
    this is the unique Delaunay tetrahedralization; for degenerate sets (grids, cospherical
    points) it is a Delaunay tetrahedralization with no flat tetrahedron in which no open
    circumball holds a point, and which one depends on the insertion order:
    ``order="brio"`` (default: BRIO rounds along a Hilbert curve, deterministic) or
    ``"given"`` (the first four affinely independent points first, then the others in index
    order).

    With ``merge_duplicates=True`` returns ``(tets, index_map)``, ``index_map[i]`` being the
    smallest index of a point equal to point ``i`` (tets use those indices); otherwise a
    duplicate raises ``ValueError`` naming both indices. Non-finite or out-of-range
    coordinates (|x| > 2**100) raise ``ValueError`` naming the point and coordinate, and so do
    fewer than 4 affinely independent points.
    """
    arr = np.asarray(points, dtype=np.float64)
    if arr.ndim != 2 or arr.shape[1] != 3:
        raise ValueError(f"delaunay3d: points must be an (n, 3) array, got shape {arr.shape}")
    result: Result = _core.delaunay3d(
        np.ascontiguousarray(arr), order=order, merge_duplicates=merge_duplicates
    )
    return result
