"""Exact geometric predicates.

Every function returns an ``int`` in {-1, 0, +1} decided exactly for the exact positions of
its arguments. A point argument is a sequence of 2 or 3 floats (an input point) or an exact
implicit point, :class:`incremesh.SegmentPoint` (``a + t (b - a)``) or
:class:`incremesh.FacePoint` (``o + u (p - o) + v (q - o)``).

=========================================  =====================================================
function                                   meaning of +1
=========================================  =====================================================
``orient2d(a, b, c)``                      det[b-a; c-a] > 0 (counterclockwise)
``orient3d(a, b, c, d)``                   det[b-a; c-a; d-a] > 0 (rows)
``incircle(a, b, c, d)``                   d strictly inside the circle through a, b, c (either
                                           orientation); **0 when a, b, c are collinear**
``insphere(a, b, c, d, e)``                e strictly inside the sphere through a, b, c, d (either
                                           orientation); **0 when a, b, c, d are coplanar**
``encroaches_segment(a, b, p)``            p strictly inside the diametral ball of ab (2D or 3D);
                                           -1 outside, 0 on the sphere
``encroaches_triangle(a, b, c, p)``        p strictly inside the smallest ball whose sphere passes
                                           through a, b, c (3D); 0 on it or when a, b, c are
                                           collinear; for p in the plane of abc, the in-circle test
``orient2d_projected(a, b, c, axis)``      orient2d after dropping coordinate ``axis`` (0: (y, z);
                                           1: (x, z); 2: (x, y))
``radius_edge_over(a, b, c, d, bound)``    circumradius > bound * shortest edge (tetrahedron; a
                                           flat one is +1): the 3D mesher's quality decision
``volume_over(a, b, c, d, bound)``         abs(volume) > bound: the 3D mesher's size decision
``triangle_radius_edge_over(...)``         (a, b, c, bound): circumradius > bound * shortest edge
                                           (triangle in 2D or 3D; degenerate is +1)
``area_over(a, b, c, bound)``              abs(area) > bound (2D): the 2D mesher's size decision
=========================================  =====================================================

Balls are open: 0 means on the circle or sphere, which does not encroach.

Evaluation is staged: a floating-point filter with a proven error bound, then, when the filter
cannot decide, an exact evaluation in arbitrary-precision binary arithmetic (our own). The exact
stage is exact for every finite double; the accepted range is nevertheless limited to finite
values with ``|x| <= MAX_ABS = 2**100`` for coordinates and the parameters t, u, v, because the
filters' underflow analysis is proven for that range. Anything else raises ``ValueError`` naming
the function, the argument and the coordinate.

:func:`stats` returns, per predicate, the number of calls, of exact-stage evaluations and of
decisions by the double-double filter that precedes the exact stage on implicit points (counted
by the library, including calls made by the meshers, but not those of ``mesh3d``'s input checks
and set-up with ``threads=2``, while two threads run); :func:`reset_stats` clears them.
"""

from __future__ import annotations

from incremesh._core import predicates as _p

orient2d = _p.orient2d
orient3d = _p.orient3d
incircle = _p.incircle
insphere = _p.insphere
encroaches_segment = _p.encroaches_segment
encroaches_triangle = _p.encroaches_triangle
orient2d_projected = _p.orient2d_projected
radius_edge_over = _p.radius_edge_over
volume_over = _p.volume_over
triangle_radius_edge_over = _p.triangle_radius_edge_over
area_over = _p.area_over
reset_stats = _p.reset_stats
MAX_ABS: float = _p.MAX_ABS


def stats() -> dict[str, dict[str, int]]:
    """Per predicate: ``{"calls": n, "exact": m, "dd": k}`` since the last :func:`reset_stats`."""
    return _p.stats()


__all__ = [
    "MAX_ABS",
    "area_over",
    "encroaches_segment",
    "encroaches_triangle",
    "incircle",
    "insphere",
    "orient2d",
    "orient2d_projected",
    "orient3d",
    "radius_edge_over",
    "reset_stats",
    "stats",
    "triangle_radius_edge_over",
    "volume_over",
]
