"""Regression: small-angle protection excuses a triangle from the radius-edge bound only.

The mesher's promise (``help(incremesh.mesh2d)``): ``max_area`` bounds every triangle and a
region's max area every triangle of that region. Near an input angle below ``small_angle``
the mesher may leave a triangle skinny (its shape is forced by the angle), but it must still
refine it for size, and the refinement must end. A 15-degree wedge of area 0.1294 with
``max_area=0.005`` used to come back as one triangle of area 0.1294 with ``complete=True``.

Areas are compared exactly: twice the area of a triangle of output doubles is an exact
rational, so ``|cross| <= 2 max_area`` is decided with Fractions.
"""

from __future__ import annotations

import math
from fractions import Fraction

import incremesh
import numpy as np
import pytest

from tests.test_mesh2d import check_all


def _area_violations(r: incremesh.Mesh2DResult, bound_of: np.ndarray) -> list[int]:
    """Triangles whose exact area exceeds their bound (``bound_of[k]``; <= 0: no bound)."""
    bad = []
    for k, (a, b, c) in enumerate(r.triangles):
        if bound_of[k] <= 0:
            continue
        A, B, C = ([Fraction(float(x)) for x in r.vertices[v]] for v in (a, b, c))
        cross = (B[0] - A[0]) * (C[1] - A[1]) - (B[1] - A[1]) * (C[0] - A[0])
        if abs(cross) > 2 * Fraction(float(bound_of[k])):
            bad.append(k)
    return bad


def _wedge(deg: float) -> tuple[np.ndarray, np.ndarray]:
    t = math.radians(deg)
    return np.array([[0.0, 0.0], [1.0, 0.0], [math.cos(t), math.sin(t)]]), np.array(
        [[0, 1], [1, 2], [2, 0]]
    )


def test_the_reported_15_degree_wedge_respects_max_area() -> None:
    v, s = _wedge(15.0)
    r = incremesh.mesh2d(v, s, max_area=0.005)
    assert r.complete and r.stop_reason == "complete"
    assert len(r.triangles) > 1
    assert _area_violations(r, np.full(len(r.triangles), 0.005)) == []
    # the triangles it still excuses are excused for their shape, not their size
    assert {int(x) for x in r.unrefined_reason} <= {1}
    assert check_all(r, v, s, Fraction(2) * Fraction(1 + 2**-40)) == []


@pytest.mark.parametrize("deg", [0.5, 2.0, 5.0, 15.0, 40.0])
@pytest.mark.parametrize("max_area", [0.005, 2e-4])
@pytest.mark.parametrize("min_angle", [None, 30.0])
def test_size_refinement_happens_and_ends_at_small_angles(
    deg: float, max_area: float, min_angle: float | None
) -> None:
    v, s = _wedge(deg)
    r = incremesh.mesh2d(
        v, s, max_area=max_area, min_angle=min_angle, max_steiner=200_000, time_limit=30
    )
    assert r.complete, r.stop_reason
    assert _area_violations(r, np.full(len(r.triangles), max_area)) == []
    assert {int(x) for x in r.unrefined_reason} <= {1}


def test_a_regions_max_area_is_not_excused_by_a_small_angle() -> None:
    # a 10-degree wedge cut in two by a segment: the inner region (at the apex) has its own,
    # smaller area bound; the outer one only the global bound
    t = math.radians(10.0)
    v = np.array(
        [
            [0, 0],
            [1, 0],
            [math.cos(t), math.sin(t)],
            [0.5, 0],
            [0.5 * math.cos(t), 0.5 * math.sin(t)],
        ]
    )
    s = np.array([[0, 3], [3, 1], [1, 2], [2, 4], [4, 0], [3, 4]])
    regions = [[0.2, 0.01, 1.0, 1e-4], [0.8, 0.05, 2.0, -1.0]]
    r = incremesh.mesh2d(v, s, regions=regions, max_area=0.01)
    assert r.complete
    assert set(np.unique(r.triangle_region)) == {1, 2}
    bound = np.where(r.triangle_region == 1, 1e-4, 0.01)
    assert _area_violations(r, bound) == []
    assert {int(x) for x in r.unrefined_reason} <= {1}


def test_the_area_check_of_this_file_can_fail() -> None:
    v, s = _wedge(15.0)
    r = incremesh.mesh2d(v, s, max_area=0.005)
    assert _area_violations(r, np.full(len(r.triangles), 0.001)) != []
