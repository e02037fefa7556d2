"""Bad input to incremesh.predicates: each case raises ValueError naming the argument and the
coordinate (bad input), and the process carries on afterwards.

Covers non-finite coordinates, magnitudes beyond MAX_ABS = 2**100 (and the boundary itself,
which is accepted), wrong point lengths, mixed dimensions, bad implicit-point fields and a bad
projection axis.
"""

from __future__ import annotations

import math
import re

import incremesh
import incremesh.predicates as P
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

NAMES = {
    "orient2d": "abc",
    "orient3d": "abcd",
    "incircle": "abcd",
    "insphere": "abcde",
    "encroaches_segment": "abp",
    "encroaches_triangle": "abcp",
    "orient2d_projected": "abc",
}
DIM = {
    "orient2d": 2,
    "orient3d": 3,
    "incircle": 2,
    "insphere": 3,
    "encroaches_segment": 3,
    "encroaches_triangle": 3,
    "orient2d_projected": 3,
}
GOOD3 = [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0), (0.25, 0.5, 0.125)]
BIG = math.nextafter(2.0**100, math.inf)
BAD_VALUES = [math.nan, math.inf, -math.inf, BIG, -BIG, 2.0**101, 1e300]


def _args(pred: str) -> list:
    n = len(NAMES[pred])
    pts = [list(p[: DIM[pred]]) for p in GOOD3[:n]]
    return pts


def _call(pred: str, pts: list) -> int:
    extra = (2,) if pred == "orient2d_projected" else ()
    return getattr(P, pred)(*[tuple(p) for p in pts], *extra)


def test_max_abs_is_documented_value() -> None:
    assert P.MAX_ABS == 2.0**100


@pytest.mark.sanitizer_subset
@pytest.mark.parametrize("pred", list(NAMES))
@pytest.mark.parametrize("bad", BAD_VALUES, ids=repr)
def test_bad_coordinate_names_argument_and_coordinate(pred: str, bad: float) -> None:
    names = NAMES[pred]
    for k, name in enumerate(names):
        for i in range(DIM[pred]):
            pts = _args(pred)
            pts[k][i] = bad
            with pytest.raises(ValueError) as info:
                _call(pred, pts)
            msg = str(info.value)
            assert f"'{name}'" in msg, msg
            assert re.search(rf"coordinate {i}\b", msg), msg
            assert pred in msg, msg
    assert _call(pred, _args(pred)) in (-1, 0, 1)  # the library carries on


@pytest.mark.parametrize("pred", list(NAMES))
def test_boundary_magnitude_is_accepted(pred: str) -> None:
    pts = _args(pred)
    pts[-1][0] = 2.0**100
    pts[0][1] = -(2.0**100)
    assert _call(pred, pts) in (-1, 0, 1)


@given(st.floats(allow_nan=True, allow_infinity=True))
def test_any_float_is_either_accepted_or_rejected_by_range(x: float) -> None:
    ok = math.isfinite(x) and abs(x) <= 2.0**100
    pts = [(x, 0.0), (1.0, 0.0), (0.0, 1.0)]
    if ok:
        assert P.orient2d(*pts) in (-1, 0, 1)
    else:
        with pytest.raises(ValueError, match="'a' coordinate 0"):
            P.orient2d(*pts)


@pytest.mark.parametrize(
    "bad",
    [(1.0,), (1.0, 2.0, 3.0, 4.0), (), "ab", 3.0, None, [[0.0, 0.0], [1.0, 1.0]]],
    ids=repr,
)
def test_not_a_point_names_the_argument(bad: object) -> None:
    with pytest.raises(ValueError, match="'b'"):
        P.orient2d((0.0, 0.0), bad, (0.0, 1.0))


def test_wrong_dimension_for_the_predicate() -> None:
    with pytest.raises(ValueError, match="'a'"):
        P.orient2d((0.0, 0.0, 0.0), (1.0, 0.0), (0.0, 1.0))
    with pytest.raises(ValueError, match="'d'"):
        P.orient3d((0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 1.0))
    with pytest.raises(ValueError, match="'e'"):
        P.insphere(*GOOD3[:4], (0.0, 0.0))
    with pytest.raises(ValueError, match="'c'"):
        P.incircle((0.0, 0.0), (1.0, 0.0), (0.0, 1.0, 0.0), (1.0, 1.0))
    with pytest.raises(ValueError, match="'p'"):
        P.encroaches_triangle(*GOOD3[:3], (0.5, 0.5))


def test_mixed_dimensions_in_encroaches_segment() -> None:
    with pytest.raises(ValueError, match="'b'|'p'"):
        P.encroaches_segment((0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0))
    with pytest.raises(ValueError, match="'p'"):
        P.encroaches_segment((0.0, 0.0), (1.0, 0.0), (0.0, 1.0, 0.0))


def test_mixed_dimensions_with_implicit_points() -> None:
    s2 = incremesh.SegmentPoint((0.0, 0.0), (1.0, 1.0), 0.5)
    with pytest.raises(ValueError, match="'d'"):
        P.orient3d(*GOOD3[:3], s2)
    with pytest.raises(ValueError, match="'a'|'b'"):
        incremesh.SegmentPoint((0.0, 0.0), (1.0, 1.0, 1.0), 0.5)


@pytest.mark.parametrize("bad", [math.nan, math.inf, BIG], ids=repr)
def test_bad_implicit_point_fields(bad: float) -> None:
    a, b = (0.0, 0.0, 0.0), (1.0, 2.0, 3.0)
    with pytest.raises(ValueError, match="'t'"):
        P.orient3d(*GOOD3[:3], incremesh.SegmentPoint(a, b, bad))
    with pytest.raises(ValueError, match="'a'"):
        P.orient3d(*GOOD3[:3], incremesh.SegmentPoint((bad, 0.0, 0.0), b, 0.5))
    o, p, q = GOOD3[:3]
    with pytest.raises(ValueError, match="'u'"):
        P.orient3d(*GOOD3[:3], incremesh.FacePoint(o, p, q, bad, 0.0))
    with pytest.raises(ValueError, match="'v'"):
        P.orient3d(*GOOD3[:3], incremesh.FacePoint(o, p, q, 0.0, bad))
    with pytest.raises(ValueError, match="'q'"):
        P.orient3d(*GOOD3[:3], incremesh.FacePoint(o, p, (0.0, bad, 0.0), 0.5, 0.5))


@pytest.mark.parametrize("axis", [-1, 3, 7])
def test_bad_projection_axis(axis: int) -> None:
    with pytest.raises(ValueError, match="axis"):
        P.orient2d_projected(*GOOD3[:3], axis)


def test_numpy_arrays_are_points_too() -> None:
    a, b, c = np.array([0.0, 0.0]), np.array([1.0, 0.0]), np.array([0.0, 1.0])
    assert P.orient2d(a, b, c) == 1
    with pytest.raises(ValueError, match="'c' coordinate 1"):
        P.orient2d(a, b, np.array([0.0, np.nan]))
    with pytest.raises(ValueError, match="'b'"):
        P.orient2d(a, np.zeros((2, 2)), c)
