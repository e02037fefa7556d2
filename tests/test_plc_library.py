"""The library's own exact input checks (incremesh.plc.analyze_plc) against the harness.

Two oracles that share no code: the library decides with its predicate layer, the harness
(harness.validate, harness.checks.exact) with Fractions. On every deterministic 3D family the
two agree on validity, and the library's relations are checked exactly: frames are exactly
non-collinear, every facet vertex is exactly on its frame's plane, the edge list is the PLC's.
"""

from __future__ import annotations

import numpy as np
import pytest
from incremesh import plc as L

from harness.checks import exact
from harness.generators import families3d

CASES = families3d.catalogue()


@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_library_agrees_with_harness_on_families(case) -> None:  # type: ignore[no-untyped-def]
    plc = case.build()
    if case.expected.startswith("error:NonPlanarFacet"):
        with pytest.raises(L.NonPlanarFacetError) as info:
            L.analyze_plc(plc)
        assert "not planar" in str(info.value) and "vertex" in str(info.value)
        return
    rel = L.analyze_plc(plc)
    V = [tuple(map(float, v)) for v in plc.vertices]
    for f, facet in enumerate(plc.facets):
        o, p, q = (V[i] for i in rel.frames[f])
        assert any(exact.orient2d_projected(o, p, q, ax) != 0 for ax in range(3)), f"frame of facet {f} collinear"
        for poly in facet.polygons:
            for v in poly:
                assert exact.orient3d(o, p, q, V[int(v)]) == 0
    assert np.array_equal(rel.edges, plc.all_edges())
    for e, fs in enumerate(rel.edge_facets):
        a, b = map(int, rel.edges[e])
        for f in fs:  # the edge is an edge of some polygon of facet f
            loops = [list(map(int, p)) for p in plc.facets[f].polygons]
            assert any(
                (len(lp) >= 2 and any({lp[i], lp[(i + 1) % len(lp)]} == {a, b} for i in range(len(lp))))
                for lp in loops
            )
    assert (rel.containing_dim == 0).all() and len(rel.containing_dim) == plc.n_vertices


def _cube() -> tuple[np.ndarray, list]:
    V = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1.0]])
    F = [[[0, 1, 2, 3]], [[4, 5, 6, 7]], [[0, 1, 5, 4]], [[1, 2, 6, 5]], [[2, 3, 7, 6]], [[3, 0, 4, 7]]]
    return V, F


def test_one_ulp_off_plane_is_named() -> None:
    V, F = _cube()
    V[6, 2] = np.nextafter(1.0, 2.0)
    with pytest.raises(L.NonPlanarFacetError, match="facet [1-4] is not planar: vertex [4-7]"):
        L.analyze_plc(V, None, F)


@pytest.mark.parametrize(
    ("edit", "error", "text"),
    [
        (lambda V, F, S: V.__setitem__((3, 1), np.nan), L.NonFiniteError, "vertex 3 coordinate 1"),
        (lambda V, F, S: V.__setitem__((2, 0), 2.0**101), L.OutOfRangeError, "vertex 2 coordinate 0"),
        (lambda V, F, S: V.__setitem__(7, V[0]), L.DuplicateVertexError, "vertices 0 and 7"),
        (lambda V, F, S: F.append([[0, 1, 9]]), L.BadIndexError, "vertex 9"),
        (lambda V, F, S: S.append([2, 2]), L.ZeroLengthEdgeError, "segment 0"),
        (lambda V, F, S: F.append([[0, 1, 1, 0]]), L.ZeroLengthEdgeError, "facet 6"),
        (lambda V, F, S: F.append([[0, 1]]), L.DegenerateFacetError, "facet 6"),
    ],
)
def test_bad_input_raises_named_error(edit, error, text) -> None:  # type: ignore[no-untyped-def]
    V, F = _cube()
    S: list = []
    edit(V, F, S)
    with pytest.raises(error, match=text):
        L.analyze_plc(V, S if S else None, F)


def test_collinear_facet_is_degenerate() -> None:
    V = np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0.0]])
    with pytest.raises(L.DegenerateFacetError, match="collinear"):
        L.analyze_plc(V, None, [[[0, 1, 2]]])


def test_errors_are_value_errors_with_ids() -> None:
    V, F = _cube()
    V[5] = V[1]
    with pytest.raises(ValueError) as info:
        L.analyze_plc(V, None, F)
    assert isinstance(info.value, L.PLCError) and {info.value.element, info.value.other} == {1, 5}
