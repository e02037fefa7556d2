"""Tests of harness.checks.delaunay: Delaunay meshes (including exactly cocircular and
cospherical grids) pass both variants; a non-Delaunay pair in 2D and in 3D fails with the
offending cell and vertex; a constraint may shield a non-Delaunay pair in the constrained
variant only; a vertex one ulp inside a circumsphere is caught."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from harness.checks import check_constrained_delaunay, check_delaunay, exact
from harness.checks.samples import cube_grid, delaunay_mesh, orient_cells, square_grid
from harness.mesh import Mesh
from harness.plc import PLC


@pytest.mark.parametrize("mesh", [square_grid(1), square_grid(4), cube_grid(1), cube_grid(3)],
                         ids=["sq1", "sq4", "cube1", "cube3"])
def test_cocircular_grids_are_delaunay(mesh: Mesh) -> None:
    r = check_delaunay(mesh)
    assert r.passed, r.message
    assert r.metrics["cospherical_vertices"] > 0 or len(mesh.cells) <= 2
    assert check_constrained_delaunay(mesh).passed


# A kite: the circle through 0, 1, 2 contains 3, so diagonal 0-1 is not Delaunay.
KITE = np.array([[0.0, 0], [2, 0], [1, 1.75], [1, -0.25]])


def test_non_delaunay_pair_2d() -> None:
    bad = Mesh(KITE, orient_cells(KITE, [[0, 3, 1], [0, 1, 2]]))
    good = Mesh(KITE, orient_cells(KITE, [[3, 1, 2], [3, 2, 0]]))
    assert check_delaunay(good).passed and check_constrained_delaunay(good).passed
    r = check_delaunay(bad)
    assert not r.passed and r.metrics["violating_cells"] == 2
    w = r.witness["violations"][0]
    assert exact.incircle(*[KITE[i] for i in w["cell_vertices"]], KITE[w["vertex"]]) == 1
    r2 = check_constrained_delaunay(bad)
    assert not r2.passed and r2.witness["violations"][0]["facet"] == [0, 1]


def test_constraint_shields_a_non_delaunay_pair() -> None:
    bad = Mesh(KITE, orient_cells(KITE, [[0, 3, 1], [0, 1, 2]]))
    plc = PLC(dim=2, vertices=KITE, segments=np.array([[0, 3], [3, 1], [1, 2], [2, 0], [0, 1]]))
    assert check_constrained_delaunay(bad, plc).passed
    assert not check_delaunay(bad, plc).passed  # conforming: still a violation
    bad.edges = np.array([[0, 1]])  # without a PLC, the mesh's own constraint edges
    r = check_constrained_delaunay(bad)
    assert r.passed and r.metrics["constraints_from"] == "mesh.edges"


def test_non_delaunay_pair_3d() -> None:
    # two tets sharing triangle abc; e is inside the circumsphere of abcd (2-3 flip needed)
    V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0.25, 0.25, 1], [0.25, 0.25, -0.125]])
    cells = orient_cells(V, [[0, 1, 2, 3], [0, 1, 2, 4]])
    m = Mesh(V, cells)
    assert exact.insphere(*V[[0, 1, 2, 3]], V[4]) == 1
    r = check_delaunay(m)
    assert not r.passed
    assert {(w["cell"], w["vertex"]) for w in r.witness["violations"]} >= {(0, 4)}
    assert not check_constrained_delaunay(m).passed


def test_vertex_one_ulp_inside_a_circumsphere() -> None:
    m = cube_grid(1)
    assert check_delaunay(m).passed  # all 8 corners exactly cospherical
    # corner (1,0,0) one ulp inwards: strictly inside the sphere of the tets without it
    k = int(np.nonzero((m.vertices == [1.0, 0.0, 0.0]).all(axis=1))[0][0])
    m.vertices[k, 0] = np.nextafter(1.0, 0.0)
    r = check_delaunay(m)
    assert not r.passed
    assert k in {w["vertex"] for w in r.witness["violations"]}


def test_flat_cell_has_no_circumball() -> None:
    V = np.array([[0.0, 0], [1, 0], [2, 0], [1, 1]])
    r = check_delaunay(Mesh(V, np.array([[0, 1, 3], [0, 2, 1]])))
    assert not r.passed and r.witness["flat"][0]["cell"] == 1


def test_nearly_flat_cells_use_the_exact_centre() -> None:
    # four nearly coplanar points in a slanted plane: the float determinant cancels
    V = np.array([[0.0, 0, 0], [1, 0.5, 0.25], [0.5, 1, 0.75], [1.5, 1.5, 1 + 2.0**-45],
                  [0, 0, 5.0]])
    cells = orient_cells(V, [[0, 1, 2, 3]])
    m = Mesh(V, cells)
    r = check_delaunay(m)
    assert r.metrics["cells_with_exact_centre"] == 1
    inside = exact.insphere(*V[:4], V[4])
    assert r.passed == (inside != 1)


@given(st.integers(min_value=0, max_value=10**6))
def test_random_delaunay_passes_and_one_flip_fails(seed: int) -> None:
    rng = np.random.default_rng(seed)
    pts = np.round(rng.random((30, 2)) * 2**10) / 2**10
    pts = np.unique(pts, axis=0)
    m = delaunay_mesh(pts)
    r = check_delaunay(m)
    assert r.passed, r.message
    # flip one interior edge whose quadrilateral is strictly convex and not cocircular
    cells = m.cells
    edges: dict[tuple[int, int], list[tuple[int, int]]] = {}
    for c, t in enumerate(cells.tolist()):
        for i in range(3):
            e = tuple(sorted((t[(i + 1) % 3], t[(i + 2) % 3])))
            edges.setdefault(e, []).append((c, t[i]))
    for (a, b), lst in edges.items():
        if len(lst) != 2:
            continue
        (c0, p), (c1, q) = lst
        if exact.incircle(pts[a], pts[b], pts[p], pts[q]) != -1:
            continue
        if exact.orient2d(pts[p], pts[q], pts[a]) * exact.orient2d(pts[p], pts[q], pts[b]) >= 0:
            continue  # not strictly convex: the flip would fold
        new = cells.copy()
        new[c0], new[c1] = [p, q, a], [q, p, b]
        broken = Mesh(pts, orient_cells(pts, new))
        assert not check_delaunay(broken).passed
        assert not check_constrained_delaunay(broken).passed
        return


def test_chunks_and_stop_after() -> None:
    bad = Mesh(KITE, orient_cells(KITE, [[0, 3, 1], [0, 1, 2]]))
    r = check_delaunay(bad, chunk=1)
    assert r.metrics["violating_cells"] == 2 and not r.metrics["violations_is_lower_bound"]
    r = check_delaunay(bad, chunk=1, stop_after=1)
    assert not r.passed and r.metrics["violating_cells"] == 1 and r.metrics["violations_is_lower_bound"]


@given(st.integers(min_value=0, max_value=10**6))
def test_random_delaunay_3d_passes_and_moving_a_vertex_inside_fails(seed: int) -> None:
    rng = np.random.default_rng(seed)
    pts = np.unique(np.round(rng.random((25, 3)) * 2**10) / 2**10, axis=0)
    m = delaunay_mesh(pts)
    assert check_delaunay(m).passed
    assert check_constrained_delaunay(m).passed
    # move a vertex (keeping the combinatorics) to the circumcentre of a cell without it:
    # that cell's ball now strictly contains it
    c = m.cells[0]
    centre = exact.circumcenter3d(*[pts[i] for i in c])
    v = next(i for i in range(len(pts)) if i not in c)
    moved = pts.copy()
    moved[v] = [float(x) for x in centre]
    r = check_delaunay(Mesh(moved, m.cells))
    assert not r.passed


def test_engine_constraint_labels_off_the_input_are_not_trusted() -> None:
    # the engine labels the non-Delaunay edge (0, 1) a constraint, but the input has no such
    # segment: with the input, the label is not taken (it used to shield the edge)
    bad = Mesh(KITE, orient_cells(KITE, [[0, 3, 1], [0, 1, 2]]))
    plc = PLC(dim=2, vertices=KITE, segments=np.array([[0, 3], [3, 1], [1, 2], [2, 0]]))
    bad.edges = np.array([[0, 1]])
    r = check_constrained_delaunay(bad, plc)
    assert not r.passed
    assert r.metrics["labelled_constraints_not_on_input"] == 1
    assert r.witness["violations"][0]["engine_labels_it_a_constraint"] is True
