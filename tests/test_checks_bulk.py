"""Tests of harness.checks.bulk: the vectorised integer kernels agree with the Fraction oracle
(harness.checks.exact) on random and degenerate dyadic inputs, including huge exponent
ranges and Fraction coordinates with odd denominators."""

from __future__ import annotations

from fractions import Fraction

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from harness.checks import exact
from harness.checks.bulk import (
    exact_frame,
    incircle_signs,
    insphere_signs,
    orient2d_dets,
    orient3d_dets,
    signs,
    to_float,
    unit_vector,
)

# small integer grids scaled by powers of two: plenty of exact degeneracies
coord = st.builds(lambda k, e: k * 2.0**e, st.integers(-4, 4), st.sampled_from([-3, 0, 2, 60]))


def pts(dim: int, n: int) -> st.SearchStrategy:
    return st.lists(st.tuples(*[coord] * dim), min_size=n, max_size=n)


@given(pts(2, 4))
def test_orient2d_and_incircle_match_the_oracle(p: list) -> None:
    (P,) = exact_frame(np.array(p, float), dim=2)
    idx = [np.array([i]) for i in range(4)]
    assert signs(orient2d_dets(P.ints, *idx[:3]))[0] == exact.orient2d(*p[:3])
    assert incircle_signs(P.ints, *idx)[0] == exact.incircle(*p)


@given(pts(3, 5))
def test_orient3d_and_insphere_match_the_oracle(p: list) -> None:
    (P,) = exact_frame(np.array(p, float), dim=3)
    idx = [np.array([i]) for i in range(5)]
    assert signs(orient3d_dets(P.ints, *idx[:4]))[0] == exact.orient3d(*p[:4])
    assert insphere_signs(P.ints, *idx)[0] == exact.insphere(*p)


def test_many_random_tests_at_once() -> None:
    rng = np.random.default_rng(5)
    X = rng.integers(-3, 4, size=(30, 3)) * 0.5
    (P,) = exact_frame(X, dim=3)
    idx = np.array([rng.choice(30, 5, replace=False) for _ in range(400)])
    got = insphere_signs(P.ints, *idx.T)
    want = [exact.insphere(*X[r]) for r in idx]
    assert (got == np.array(want)).all()
    assert set(want) == {-1, 0, 1}


def test_frames_with_mixed_sources_compare_exactly() -> None:
    a = np.array([[0.1, 2.0**-1074], [3.0, -(2.0**100)]])
    b = [(Fraction(1, 3), Fraction(0)), (Fraction(1, 10), Fraction(5, 7))]
    A, B = exact_frame(a, b, dim=2)
    assert A.denom == B.denom
    assert A.fraction(0) == (Fraction(0.1), Fraction(2.0**-1074))
    assert B.fraction(0) == (Fraction(1, 3), Fraction(0))
    assert A.key(0) != B.key(1)  # 0.1 (a double) is not 1/10
    assert to_float(A.ints, A.denom).tolist() == a.tolist()


def test_unit_vector_of_huge_integers() -> None:
    u = unit_vector([3 * 2**2000, 0, 4 * 2**2000])
    assert np.allclose(u, [0.6, 0.0, 0.8])
