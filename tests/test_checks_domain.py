"""Tests of the exact PLC domain geometry (harness.checks._planar, _domain): areas of 2D
domains with holes, nested components and dangling segments; facet regions; enclosed
volumes of nested surfaces with hole points; undefined volumes reported, bad holes raised."""

from __future__ import annotations

import itertools
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from harness.checks import DomainError, check_validity
from harness.checks._context import CheckContext
from harness.checks.samples import cube_grid, cube_plc, square_grid
from harness.mesh import Mesh
from harness.plc import PLC, Facet

RING = [[0, 1], [1, 2], [2, 3], [3, 0]]


def _area(V: list, S: list, holes: list | None = None) -> Fraction:
    plc = PLC(dim=2, vertices=np.array(V, float), segments=np.array(S),
              holes=None if holes is None else np.array(holes, float))
    return CheckContext(square_grid(1), plc).geom.area()


def test_square_area_and_orientation_independence() -> None:
    V = [[0, 0], [3, 0], [3, 2], [0, 2]]
    assert _area(V, RING) == 6
    assert _area(V, [[1, 0], [2, 1], [3, 2], [0, 3]]) == 6


def test_holes_nesting_and_dangling_segments() -> None:
    V = [[0, 0], [4, 0], [4, 4], [0, 4], [1, 1], [3, 1], [3, 3], [1, 3], [2, 0.5], [0.5, 0.5]]
    S = RING + [[4, 5], [5, 6], [6, 7], [7, 4], [8, 9]]  # inner square + a dangling segment
    assert _area(V, S) == 16
    assert _area(V, S, [[2, 2]]) == 12
    assert _area(V, S, [[0.25, 3.5]]) == 4  # the ring removed, the inner square kept
    assert _area(V, S, [[2, 2], [3.5, 3.5]]) == 0
    assert _area(V, S, [[9, 9]]) == 16  # a hole outside the domain removes nothing


def test_vertex_on_a_segment_splits_it() -> None:
    V = [[0, 0], [2, 0], [2, 2], [0, 2], [1, 0], [1, 2]]
    S = RING + [[4, 5]]  # 4 lies inside segment 0-1, 5 inside 2-3
    assert _area(V, S) == 4
    assert _area(V, S, [[0.5, 1]]) == 2


def test_hole_on_a_segment_raises() -> None:
    with pytest.raises(DomainError, match="hole point 0"):
        _area([[0, 0], [1, 0], [1, 1], [0, 1]], RING, [[0.5, 0.0]])


def test_open_pslg_encloses_nothing() -> None:
    assert _area([[0, 0], [1, 0], [1, 1]], [[0, 1], [1, 2]]) == 0


def test_cube_volume_and_undefined_volumes() -> None:
    ctx = CheckContext(cube_grid(1), cube_plc(size=2.0))
    assert ctx.geom.volume() == (Fraction(8), "")
    p = cube_plc()
    p.facets = p.facets[:5]
    vol, why = CheckContext(cube_grid(1), p).geom.volume()
    assert vol is None and "lies on 1 facet" in why
    # an internal facet (the diagonal plane x = y) whose edges 0-3 and 4-7 are diagonals of
    # the bottom and top faces, split along them: every edge lies on 2 or 3 facets, none
    # dangles, and the divergence theorem does not apply
    q = cube_plc()
    q.facets[0:2] = [Facet([np.array(t)]) for t in ([0, 1, 3], [0, 3, 2], [4, 5, 7], [4, 7, 6])]
    q.facets.append(Facet([np.array([0, 3, 7, 4])]))
    vol, why = CheckContext(cube_grid(1), q).geom.volume()
    assert vol is None and "lies on 3 facet boundaries" in why
    # unsplit, the diagonal facet dangles (its diagonals are on no other facet's boundary): set
    # aside, and classified inside
    r = cube_plc()
    r.facets.append(Facet([np.array([0, 3, 7, 4])]))
    g = CheckContext(cube_grid(1), r).geom
    assert g.volume() == (Fraction(1), "") and g.exterior_facets == frozenset()


def _nested(holes: list) -> PLC:
    outer = cube_plc(size=4.0)
    inner_v = np.array([(x, y, z) for x in (1, 2) for y in (1, 2) for z in (1, 3)], float)
    quads = [[0, 1, 3, 2], [4, 5, 7, 6], [0, 1, 5, 4], [2, 3, 7, 6], [0, 2, 6, 4], [1, 3, 7, 5]]
    return PLC(dim=3, vertices=np.vstack([outer.vertices, inner_v]),
               facets=outer.facets + [Facet([np.asarray(q) + 8]) for q in quads],
               holes=np.array(holes, float).reshape(-1, 3))


def test_nested_surfaces_and_hole_points() -> None:
    def vol(h: list) -> Fraction | None:
        return CheckContext(cube_grid(1), _nested(h)).geom.volume()[0]

    assert vol([]) == 64
    assert vol([[1.5, 1.5, 2]]) == 62  # the inner box 1 x 1 x 2 carved out
    assert vol([[3.5, 3.5, 3.5]]) == 2  # the shell carved out, the inner box kept
    assert vol([[5, 5, 5]]) == 64


def test_hole_point_on_a_facet_is_reported() -> None:
    vol, why = CheckContext(cube_grid(1), _nested([[1.5, 1.5, 1.0]])).geom.volume()
    assert vol is None and "hole point 0" in why


def _windowed_cube() -> PLC:
    """The cube [0, 4]^3 whose facet z = 0 has a square window [1, 3]^2 (inner loop, hole point)."""
    p = cube_plc(size=4.0)
    win = np.array([[1, 1, 0], [3, 1, 0], [3, 3, 0], [1, 3, 0]], float)
    p.vertices = np.vstack([p.vertices, win])
    p.facets[4] = Facet([np.array([0, 2, 6, 4]), np.arange(8, 12)], holes=np.array([[2, 2, 0.0]]))
    return p


def test_facet_with_hole_area() -> None:
    g = CheckContext(cube_grid(1), _windowed_cube()).geom
    proj, factor = g.facet_area(4)
    assert proj == 12 and factor == 1
    # the window's hole makes the surface open: no volume
    assert g.volume()[0] is None


@given(st.integers(1, 4), st.sets(st.tuples(st.integers(0, 3), st.integers(0, 3)), max_size=6))
def test_grid_pslg_with_holed_cells(k: int, holed: set) -> None:
    """The k x k grid of unit squares as a PSLG (every grid line a chain of segments) with hole
    points in some cells: the domain's exact area is the number of remaining cells; the grid
    mesh without the holed cells' triangles is valid against it, the full grid is not."""
    holed = {(i, j) for i, j in holed if i < k and j < k}
    idx = {(i, j): i * (k + 1) + j for i in range(k + 1) for j in range(k + 1)}
    V = np.array([(i, j) for i in range(k + 1) for j in range(k + 1)], float)
    S = [(idx[i, j], idx[i + 1, j]) for i in range(k) for j in range(k + 1)]
    S += [(idx[i, j], idx[i, j + 1]) for i in range(k + 1) for j in range(k)]
    holes = np.array([(i + 0.5, j + 0.5) for i, j in sorted(holed)], float).reshape(-1, 2)
    plc = PLC(dim=2, vertices=V, segments=np.array(S), holes=holes)
    full = square_grid(k, size=float(k))
    ctx = CheckContext(full, plc)
    assert ctx.geom.area() == k * k - len(holed)
    # square_grid numbers its cells two per square, square (i, j) -> cells 2 (i k + j) + {0, 1}
    keep = [c for c in range(2 * k * k) if ((c // 2) // k, (c // 2) % k) not in holed]
    part = Mesh(full.vertices, full.cells[keep])
    assert check_validity(part, plc, strict_manifold=False).passed == bool(keep)
    assert check_validity(full, plc).passed == (not holed)


def _flap(apex: list, hinge: tuple[int, int] = (0, 1), size: float = 4.0,
          holes: list | None = None, base: PLC | None = None) -> PLC:
    p = base if base is not None else cube_plc(size=size)
    p.vertices = np.vstack([p.vertices, np.asarray([apex], float)])
    p.facets = p.facets + [Facet([np.array([hinge[0], hinge[1], len(p.vertices) - 1])])]
    if holes is not None:
        p.holes = np.asarray(holes, float).reshape(-1, 3)
    return p


def test_dangling_facets_are_set_aside_and_classified() -> None:
    # cube_plc's vertex ids are 4x + 2y + z (harness.checks.samples): the hinge is x = y = 0
    out = CheckContext(cube_grid(1), _flap([2, -3, -3])).geom
    assert out.volume() == (Fraction(64), "") and out.exterior_facets == {6}
    inside = CheckContext(cube_grid(1), _flap([2, 2, 2])).geom
    assert inside.volume() == (Fraction(64), "") and inside.exterior_facets == frozenset()
    # a flap inside a volume hole: the hole on both sides
    hole = _flap([1.5, 1.5, 1.5], hinge=(8, 9), base=_nested([[1.5, 1.8, 2]]))
    g = CheckContext(cube_grid(1), hole).geom
    assert g.volume() == (Fraction(62), "") and g.exterior_facets == {12}
    # ... and in the shell around the (kept) inner box: inside the domain
    shell = _flap([1.5, 0.5, 0.5], hinge=(8, 9), base=_nested([[1.5, 1.8, 2]]))
    g = CheckContext(cube_grid(1), shell).geom
    assert g.volume() == (Fraction(62), "") and g.exterior_facets == frozenset()


def test_a_flap_on_a_flap_dangles_too_and_open_surfaces_stay_undefined() -> None:
    p = _flap([2, -3, -3])
    p.vertices = np.vstack([p.vertices, [[6, -3, -3]]])
    p.facets.append(Facet([np.array([1, 8, 9])]))  # hinged on the first flap's free edge
    g = CheckContext(cube_grid(1), p).geom
    assert g.volume()[0] == 64 and g.exterior_facets == {6, 7}
    q = cube_plc()
    q.facets = q.facets[:5]
    g = CheckContext(cube_grid(1), q).geom
    assert g.volume()[0] is None and g.exterior_facets == frozenset()


def test_open_point_of_a_holed_facet_is_in_its_open_region() -> None:
    g = CheckContext(cube_grid(1), _windowed_cube()).geom
    for f in g.facets:
        q, s = g._open_point(f)
        assert f.contains(q, s, closed=False)[0]
        assert not f.region.on_edges(q[:, f.keep], s)[0]


@pytest.mark.parametrize("s", [1, 2, 7])
def test_point_in_surface_takes_points_over_any_denominator(s: int) -> None:
    g = CheckContext(cube_grid(1), cube_plc(size=2.0)).geom
    assert g.volume()[0] == 8
    D = g.pts.denom  # frame units: an input coordinate x is x * D

    def inside(c: tuple[int, int, int]) -> bool:  # the point c / s
        p = np.asarray([[ci * D for ci in c]], dtype=object)
        return g._innermost_component(p, s, exclude=-1) >= 0

    # near the faces and corners (a ray hit computed at the wrong distance leaves its face)
    for c in itertools.product([1, s, 2 * s - 1], repeat=3):
        assert inside(c), c
    for c in ((2 * s + 1, s, s), (s, -1, s), (s, s, 2 * s + 1), (-1, -1, -1)):
        assert not inside(c), c
