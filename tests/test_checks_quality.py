"""Tests of harness.checks.quality: measured ratios and angles of known cells, exact decisions
at the bound (a cell exactly at ratio rho passes, one ulp of rho below fails), bad
radius-edge ratios, oversized cells and small angles fail with the worst cell named, exempt
cells reported by the mesher are counted and verified (see test_checks_excuses.py)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from harness.checks import Bounds, check_quality
from harness.checks.samples import cube_grid, orient_cells, square_grid
from harness.compare.base import Bounds as CompareBounds
from harness.mesh import Mesh


def test_right_triangles_measures() -> None:
    r = check_quality(square_grid(2))
    assert r.passed
    assert r.metrics["radius_edge"]["max"] == pytest.approx(math.sqrt(2) / 2)
    assert r.metrics["min_angle"] == pytest.approx(45.0)
    assert r.metrics["max_angle"] == pytest.approx(90.0)
    assert sum(r.metrics["angle_histogram"]["counts"]) == 3 * 8


def test_kuhn_tets_measures() -> None:
    r = check_quality(cube_grid(2))
    assert r.metrics["radius_edge"]["max"] == pytest.approx(math.sqrt(3) / 2)
    assert r.metrics["min_dihedral"] == pytest.approx(45.0)
    assert r.metrics["max_dihedral"] == pytest.approx(90.0)
    assert sum(r.metrics["radius_edge"]["histogram"]["counts"]) == 48


def test_ratio_at_the_bound_is_decided_exactly() -> None:
    # right isosceles triangles: R / l = sqrt(2)/2, irrational; with the two floats around
    # it as bounds, the one above passes and the one below fails, decided by exact rationals
    m = square_grid(1)
    above = float(np.nextafter(math.sqrt(2) / 2, 1))
    below = float(np.nextafter(math.sqrt(2) / 2, 0))
    lo, hi = sorted((above, below))
    ra = check_quality(m, bounds={"max_radius_edge": hi})
    rb = check_quality(m, bounds={"max_radius_edge": lo})
    assert ra.passed and not rb.passed
    # whichever of the two floats straddles the true value, both were decided exactly
    assert ra.metrics["radius_edge_exact_decisions"] == 2
    assert rb.metrics["radius_edge_exact_decisions"] == 2


def test_flat_isosceles_ratio() -> None:
    # (0,0), (4,0), (2,1): R = 2.5, l_min = sqrt(5), ratio sqrt(5)/2 ~ 1.118
    V = np.array([[0.0, 0], [4, 0], [2, 1]])
    m = Mesh(V, np.array([[0, 1, 2]]))
    r = check_quality(m, bounds={"max_radius_edge": 1.2})
    assert r.metrics["radius_edge"]["max"] == pytest.approx(math.sqrt(5) / 2)
    assert r.passed
    assert not check_quality(m, bounds={"max_radius_edge": 1.1}).passed


def test_bad_radius_edge_ratio_names_the_worst_cell() -> None:
    V = np.array([[0.0, 0], [1, 0], [0, 1], [1, 1], [0.5, 1.0 + 2.0**-6]])
    cells = orient_cells(V, [[0, 1, 2], [1, 3, 2], [2, 3, 4]])
    r = check_quality(Mesh(V, cells), bounds={"max_radius_edge": 2.0})
    assert not r.passed
    assert r.witness["radius_edge"][0]["cell"] == 2
    assert r.metrics["radius_edge_violations"] == 1


def test_sliver_tet_has_small_dihedral_and_bad_ratio() -> None:
    V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 2.0**-8]])
    m = Mesh(V, orient_cells(V, [[0, 1, 2, 3]]))
    r = check_quality(m, bounds={"min_angle": 10.0})
    assert not r.passed and r.metrics["min_dihedral"] < 1.0
    # a sliver has a good radius-edge ratio (why Delaunay refinement leaves slivers)
    r = check_quality(m, bounds={"max_radius_edge": 2.0})
    assert r.passed and r.metrics["radius_edge"]["max"] == pytest.approx(math.sqrt(2) / 2, 1e-3)


def test_tet_with_a_short_edge_has_a_bad_ratio() -> None:
    V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [2.0**-8, 0, 2.0**-8], [0, 0, 1]])
    cells = orient_cells(V, [[0, 1, 2, 4], [0, 1, 2, 3]])
    r = check_quality(Mesh(V, cells), bounds={"max_radius_edge": 2.0})
    assert not r.passed
    assert [w["cell"] for w in r.witness["radius_edge"]] == [1]


def test_max_size_exact() -> None:
    m = square_grid(2)  # triangles of area 1/8 exactly
    assert check_quality(m, bounds={"max_size": 0.125}).passed
    r = check_quality(m, bounds={"max_size": float(np.nextafter(0.125, 0))})
    assert not r.passed and r.metrics["size_violations"] == 8


def test_claimed_exemptions_are_counted_and_verified() -> None:
    # a skinny triangle claimed exempt with nothing to justify it (no input): still a failure,
    # with the claim named (the rules are tested in test_checks_excuses.py)
    V = np.array([[0.0, 0], [1, 0], [0.5, 2.0**-8]])
    m = Mesh(V, np.array([[0, 1, 2]]))
    assert not check_quality(m, bounds={"max_radius_edge": 2.0}).passed
    m.info["unimproved_cells"] = [0]
    r = check_quality(m, bounds={"max_radius_edge": 2.0})
    assert not r.passed
    assert r.metrics["exempt_cells"] == 1 and r.metrics["exemptions"]["unjustified"] == 1
    assert r.witness["unjustified_exemptions"][0]["cell"] == 0


def test_bounds_from_the_comparators() -> None:
    b = Bounds.coerce(CompareBounds(radius_edge=1.5, max_size=0.5).to_json())
    assert b == Bounds(max_radius_edge=1.5, min_angle=None, max_size=0.5)
    with pytest.raises(ValueError, match="unknown quality bound"):
        Bounds.coerce({"max_ratio": 2})
