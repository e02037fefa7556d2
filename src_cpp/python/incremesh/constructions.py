"""Constructions of Steiner points, each with a bound on its rounding error.

- :func:`segment_midpoint` -- the midpoint of two points of one input segment as an exact
  :class:`~incremesh.SegmentPoint` (the mean of their parameters; exact whenever that mean is a
  double, which it always is for parameters produced by midpoint splitting).
- :func:`facet_circumcenter` -- the circumcentre of a triangle lying on a face, as a
  :class:`~incremesh.FacePoint` of the face's frame (o, p, q): exactly on the face's plane,
  with its parameters (u, v) rounded.
- :func:`circumcenter` -- circumcentre of a triangle (3 points, 2D) or a tetrahedron (4 points,
  3D) in doubles.

With ``return_error=True`` each returns ``(point, error_bound)``: an upper bound on the
Euclidean distance between the returned point and the ideal construction.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

from incremesh import _core

SegmentPoint = _core.SegmentPoint
FacePoint = _core.FacePoint
circumcenter = _core.circumcenter
facet_circumcenter = _core.facet_circumcenter


def _as_tuple(p: Any) -> tuple[float, ...] | None:
    if isinstance(p, (SegmentPoint, FacePoint)):
        return None
    return tuple(float(x) for x in p)


def _param_on(p: Any, a: tuple[float, ...], b: tuple[float, ...]) -> float:
    """The parameter of point ``p`` on segment (a, b): its t, or 0/1 for the end points."""
    if isinstance(p, SegmentPoint):
        if p.a == a and p.b == b:
            return p.t
        raise ValueError(f"segment_midpoint: {p!r} is not on the segment {a} -> {b}")
    q = _as_tuple(p)
    if q == a:
        return 0.0
    if q == b:
        return 1.0
    raise ValueError(f"segment_midpoint: {p!r} is neither an end point of nor a point on the segment {a} -> {b}")


def segment_midpoint(s: Sequence[Any], q: Any = None, *, return_error: bool = False) -> Any:
    """The midpoint of two points on one segment, as an exact SegmentPoint.

    ``segment_midpoint((p, q))`` or ``segment_midpoint(p, q)``. ``p`` and ``q`` are either the
    segment's two end points (plain points; the result is ``SegmentPoint(p, q, 0.5)``), or
    SegmentPoints of the same segment, or one of each. The result's parameter is the mean of
    the two parameters.
    """
    if q is None:
        if len(s) != 2:
            raise ValueError("segment_midpoint: give two points (p, q) on one segment")
        p, q = s
    else:
        p = s
    seg = next((x for x in (p, q) if isinstance(x, SegmentPoint)), None)
    if seg is None:
        a, b = _as_tuple(p), _as_tuple(q)
        if a is None or b is None:
            raise ValueError("segment_midpoint: FacePoints are not points of a segment")
        if a == b:
            raise ValueError(f"segment_midpoint: the two end points coincide: {a}")
        m = SegmentPoint(a, b, 0.5)
        return (m, 0.0) if return_error else m
    a, b = seg.a, seg.b
    t0, t1 = _param_on(p, a, b), _param_on(q, a, b)
    t, t_err = _core._segment_midpoint_param(t0, t1)
    m = SegmentPoint(a, b, t)
    if not return_error:
        return m
    # |point error| = |t error| * |b - a|; bound |b - a| by the sum of |components| (rounded up).
    length = math.fsum(abs(y - x) for x, y in zip(a, b)) * (1 + 2.0**-40)
    return m, t_err * length


__all__ = ["FacePoint", "SegmentPoint", "circumcenter", "facet_circumcenter", "segment_midpoint"]
