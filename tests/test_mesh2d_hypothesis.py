"""Hypothesis-generated PSLGs for the 2D mesher, checked exactly.

A PSLG is a square (side 2**k) with dyadic interior points, and a random subset of the edges
of their Delaunay triangulation as segments (triangulation edges never cross and never pass
through a vertex, so the PSLG is valid by construction). The mesh must satisfy the exact
checks of tests/test_mesh2d.py at 20.7 and 30 degrees within a budget. A failing example is
meant to be shrunk by Hypothesis and saved under corpus/ as a named entry.
"""

from __future__ import annotations

from fractions import Fraction

import incremesh
import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from tests.test_mesh2d import check_all


@st.composite
def pslgs(draw: st.DrawFn) -> tuple[np.ndarray, np.ndarray]:
    pts = draw(st.lists(st.tuples(st.integers(1, 63), st.integers(1, 63)), min_size=1, max_size=12, unique=True))
    v = np.array([[0, 0], [64, 0], [64, 64], [0, 64]] + [list(p) for p in pts], dtype=np.float64) / 8.0
    tris = incremesh.delaunay2d(v, order="given")
    edges = sorted({(int(min(a, b)), int(max(a, b))) for t in tris for a, b in ((t[0], t[1]), (t[1], t[2]), (t[2], t[0]))})
    box = {(0, 1), (1, 2), (2, 3), (0, 3)}
    inner = [e for e in edges if e not in box]
    chosen = draw(st.lists(st.sampled_from(inner), unique=True, max_size=6)) if inner else []
    segs = [[0, 1], [1, 2], [2, 3], [3, 0]] + [list(e) for e in chosen]
    return v, np.array(segs, dtype=np.int64)


@settings(max_examples=25)
@given(pslgs(), st.sampled_from([(None, Fraction(2)), (30.0, Fraction(1))]))
def test_random_dyadic_pslg_meshes_exactly(pslg: tuple[np.ndarray, np.ndarray], q: tuple) -> None:
    v, s = pslg
    angle, b2 = q
    r = incremesh.mesh2d(v, s, min_angle=angle, max_steiner=20000, time_limit=10)
    assert r.complete, r.stop_reason
    assert check_all(r, v, s, b2) == []
    assert {int(x) for x in r.unrefined_reason} <= {1}
