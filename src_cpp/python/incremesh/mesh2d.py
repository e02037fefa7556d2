"""The 2D quality mesher: the incremental Ruppert algorithm of Section 3 of Miller-Pav-Walkington.

Owns :func:`mesh2d` and its result :class:`Mesh2DResult`. The output is a
conforming Delaunay triangulation of the domain bounded by the input segments (holes and the
exterior removed): no vertex strictly inside any triangle's open circumcircle, every input
segment a union of output edges, every triangle within the quality bound unless it is listed in
``unrefined`` with a reason. Segment vertices are exact points of their input segment:
``vertices[a] + s * (vertices[b] - vertices[a])`` with ``(a, b) = vertex_segment_ab[i]`` and
``s = vertex_segment_s[i]`` (``vertices[i]`` is its rounding).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt

from incremesh import _core

__all__ = ["UNREFINED_REASONS", "VERTEX_KINDS", "Mesh2DResult", "mesh2d"]

VERTEX_KINDS = {0: "input", 1: "segment", 2: "interior"}
UNREFINED_REASONS = {1: "small_input_angle", 2: "precision", 3: "budget"}


@dataclass
class Mesh2DResult:
    """What :func:`mesh2d` returns; arrays are numpy, indices int64."""

    vertices: npt.NDArray[np.float64]  # (n, 2) rounded coordinates
    triangles: npt.NDArray[np.int64]  # (m, 3) counterclockwise
    vertex_kind: npt.NDArray[np.int8]  # 0 input, 1 segment, 2 interior (VERTEX_KINDS)
    vertex_segment: npt.NDArray[np.int64]  # input segment of a segment vertex, else -1
    vertex_segment_ab: npt.NDArray[np.int64]  # (n, 2) input vertices (a, b) of the exact definition
    vertex_segment_s: npt.NDArray[np.float64]  # exact parameter s from a towards b
    vertex_segment_t: npt.NDArray[np.float64]  # parameter from the segment's first vertex (rounded)
    segments: npt.NDArray[np.int64]  # (m', 2) the input segments, then hull segments (convex_hull)
    subsegments: npt.NDArray[np.int64]  # (k, 2) vertex pairs
    subsegment_ids: npt.NDArray[np.int64]  # input segment of each subsegment
    triangle_region: npt.NDArray[np.int64]  # 0 default, r+1 for regions[r]
    triangle_attribute: npt.NDArray[np.float64]
    unrefined: npt.NDArray[np.int64]  # triangles left above a bound
    unrefined_reason: npt.NDArray[np.int8]  # UNREFINED_REASONS
    complete: bool
    stop_reason: str  # "complete", "max_steiner" or "time_limit"
    stats: dict[str, Any] = field(default_factory=dict)


def _as_float_array(x: Any, cols: int, what: str) -> npt.NDArray[np.float64]:
    if x is None:
        return np.zeros((0, cols), dtype=np.float64)
    a = np.asarray(x, dtype=np.float64)
    if a.size == 0:
        return np.zeros((0, cols), dtype=np.float64)
    if a.ndim != 2 or a.shape[1] != cols:
        raise ValueError(f"mesh2d: {what} must be an (k, {cols}) array, got shape {a.shape}")
    return np.ascontiguousarray(a)


def mesh2d(
    vertices: npt.ArrayLike,
    segments: npt.ArrayLike | None = None,
    *,
    holes: npt.ArrayLike | None = None,
    regions: npt.ArrayLike | None = None,
    min_angle: float | None = None,
    max_radius_edge: float | None = None,
    max_area: float | None = None,
    max_steiner: int | None = None,
    time_limit: float | None = None,
    small_angle: float = 60.0,
    convex_hull: bool = False,
    offcenters: bool = False,
    self_check: bool = False,
    _rounded_points: bool = False,
) -> Mesh2DResult:
    """Quality conforming Delaunay mesh of a planar straight-line graph.

    ``vertices`` (n, 2) floats; ``segments`` (m, 2) vertex indices; ``holes`` (h, 2) seed
    points; ``regions`` rows ``(x, y, attribute[, max_area])``. Quality: ``min_angle`` in
    degrees (at most 30; radius-edge bound 1 / (2 sin angle)) and/or ``max_radius_edge`` (at
    least 1); default radius-edge sqrt(2) (20.7 degrees). ``max_area`` bounds every triangle,
    a region's max_area its own. Budgets: ``max_steiner`` (default 10**7) and ``time_limit``
    seconds; running out is reported in ``complete`` / ``stop_reason``. Input angles below
    ``small_angle`` degrees are protected (triangles they force are reported in ``unrefined``).
    ``convex_hull=True`` (Triangle's ``-c``) makes every convex hull edge a segment (appended
    to ``segments`` of the result; always so without segments); otherwise the exterior is
    eaten up to the segments. ``offcenters=True`` inserts Ungor's off-centres (Triangle's
    default) instead of the paper's circumcentres (same exact checks; not fewer vertices on
    the inputs measured so far). ``self_check=True`` runs the triangulation's own exact
    validity check (adjacency, orientation, local Delaunay) at the end: ``stats["self_check"]``.
    Bad input raises ``ValueError`` naming the vertex, segment or seed.
    ``_rounded_points`` is benchmark only, not a user option (bench/bench_exact_points.py):
    every segment point is rounded to its doubles and taken as exact; the mesh is then not
    exactly conforming and nothing above is certified.
    """
    v = np.asarray(vertices, dtype=np.float64)
    if v.ndim != 2 or v.shape[1] != 2:
        raise ValueError(f"mesh2d: vertices must be an (n, 2) array, got shape {v.shape}")
    if segments is None or np.asarray(segments).size == 0:
        s = np.zeros((0, 2), dtype=np.int64)
    else:
        s = np.asarray(segments)
        if s.ndim != 2 or s.shape[1] != 2 or not np.issubdtype(s.dtype, np.integer):
            raise ValueError(f"mesh2d: segments must be an (m, 2) integer array, got {s.dtype} {s.shape}")
        s = np.ascontiguousarray(s, dtype=np.int64)
    h = _as_float_array(holes, 2, "holes")
    if regions is None or np.asarray(regions).size == 0:
        r = np.zeros((0, 4), dtype=np.float64)
    else:
        r0 = np.asarray(regions, dtype=np.float64)
        if r0.ndim != 2 or r0.shape[1] not in (3, 4):
            raise ValueError("mesh2d: regions must be rows (x, y, attribute[, max_area])")
        r = np.full((r0.shape[0], 4), -1.0)
        r[:, : r0.shape[1]] = r0
    bound = -1.0
    if min_angle is not None:
        if not (0 < min_angle <= 30):
            raise ValueError(f"mesh2d: min_angle must be in (0, 30] degrees, got {min_angle}")
        bound = 1.0 / (2.0 * math.sin(math.radians(min_angle)))
    if max_radius_edge is not None:
        if not (max_radius_edge >= 1.0):
            raise ValueError(f"mesh2d: max_radius_edge must be >= 1, got {max_radius_edge}")
        bound = max_radius_edge if bound < 0 else min(bound, max_radius_edge)
    if bound < 0:
        bound = math.sqrt(2.0)
    if max_area is not None and not (max_area > 0):
        raise ValueError(f"mesh2d: max_area must be > 0, got {max_area}")
    if max_steiner is not None and max_steiner < 0:
        raise ValueError(f"mesh2d: max_steiner must be >= 0, got {max_steiner}")
    if time_limit is not None and not (time_limit > 0):
        raise ValueError(f"mesh2d: time_limit must be > 0, got {time_limit}")
    d = _core.mesh2d_raw(
        np.ascontiguousarray(v), s, h, r,
        max_radius_edge=bound,
        max_area=-1.0 if max_area is None else float(max_area),
        max_steiner=10**7 if max_steiner is None else int(max_steiner),
        time_limit=-1.0 if time_limit is None else float(time_limit),
        small_angle=float(small_angle),
        convex_hull=bool(convex_hull),
        offcenters=bool(offcenters),
        self_check=bool(self_check),
        rounded_points=bool(_rounded_points),
    )
    return Mesh2DResult(**d)
