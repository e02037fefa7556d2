"""The families with a feature of size eps = 2**-k have the feature they promise, exactly.

Owns: the exact checks of :data:`harness.generators.families3d.EPS_FAMILIES` (every member
k = 1..10): a valid closed PLC (the independent validator, and the divergence-theorem volume
equal to the family's volume formula), dyadic and exactly planar, and the small feature
itself measured with Fractions (the gap between the boxes, the slot's width, the short
edge's length, the step's height, the notch's edges, the vertex's distance to the facet, the
needle's base), plus each family's Theorem 5.2 classification; and of
:func:`harness.generators.families3d.affine_image` and the rectilinear
:func:`~harness.generators.families3d.orthogonal_polyhedron`.
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest
from test_generators3d import (
    closed_problems,
    divergence_volume,
    dyadic_problems,
    hole_problems,
    loop_problems,
    planarity_problems,
    pts,
    t_junction_problems,
)

from harness.generators import families3d as f3
from harness.generators.families2d import NotDyadicError
from harness.plc import PLC
from harness.validate import validate

MEMBERS = [(name, k) for name in f3.EPS_FAMILIES for k in f3.EPS_KS]


def ids(m: tuple[str, int]) -> str:
    return f"{m[0]}_{m[1]}"


def facet_points(plc: PLC, fi: int) -> list[tuple[Fraction, ...]]:
    P = pts(plc)
    return [P[int(v)] for poly in plc.facets[fi].polygons for v in poly]


def edges_sq(plc: PLC) -> dict[tuple[int, int], Fraction]:
    P = pts(plc)
    return {(a, b): sum((P[a][i] - P[b][i]) ** 2 for i in range(3))
            for a, b in plc.facet_edges()}


@pytest.mark.parametrize("member", MEMBERS, ids=ids)
def test_eps_member_is_a_valid_closed_dyadic_plc_of_the_promised_volume(member: tuple) -> None:
    name, k = member
    fam = f3.EPS_FAMILIES[name]
    plc = fam.build(k)
    assert plc.name == f"{name}_{k}"
    assert dyadic_problems(plc) == []
    assert planarity_problems(plc) == [] and loop_problems(plc) == []
    assert closed_problems(plc) == [] and t_junction_problems(plc) == []
    assert hole_problems(plc) == []
    assert divergence_volume(plc) == fam.volume(k)
    rep = validate(plc, volume=True)
    assert rep.ok
    assert rep.satisfies_theorem_5_2 == fam.theorem_5_2, rep.angles.violations


@pytest.mark.parametrize("k", f3.EPS_KS)
def test_gap_boxes_are_exactly_eps_apart_along_a_segment(k: int) -> None:
    eps = f3.eps_of(k)
    P = pts(f3.gap_boxes(k))
    a, b = P[:8], P[8:]
    lo_a = [min(p[i] for p in a) for i in range(3)]
    hi_a = [max(p[i] for p in a) for i in range(3)]
    lo_b = [min(p[i] for p in b) for i in range(3)]
    hi_b = [max(p[i] for p in b) for i in range(3)]
    gaps = [max(Fraction(0), lo_b[i] - hi_a[i], lo_a[i] - hi_b[i]) for i in range(3)]
    assert sum(g * g for g in gaps) == eps * eps  # the distance between the boxes is eps
    # attained on a segment: the boxes' ranges touch in y at one value and overlap in z
    assert gaps == [eps, 0, 0]
    assert hi_a[1] == lo_b[1] and min(hi_a[2], hi_b[2]) - max(lo_a[2], lo_b[2]) == 1


@pytest.mark.parametrize("k", f3.EPS_KS)
def test_thin_slot_walls_are_eps_apart(k: int) -> None:
    eps, d = f3.eps_of(k), f3.thin_slot_depth(k)
    plc = f3.thin_slot(k)
    walls = []
    for fi in range(len(plc.facets)):
        xs = {p[0] for p in facet_points(plc, fi)}
        if len(xs) == 1 and (xs == {Fraction(1, 2) - eps / 2} or xs == {Fraction(1, 2) + eps / 2}):
            fp = facet_points(plc, fi)
            walls.append((xs.pop(), {p[1] for p in fp}, {p[2] for p in fp}))
    assert len(walls) == 2
    (x0, y0, z0), (x1, y1, z1) = sorted(walls, key=lambda w: w[0])
    assert x1 - x0 == eps
    assert y0 == y1 == {Fraction(1, 4), Fraction(3, 4)}  # length 1/2
    assert z0 == z1 == {1 - d, Fraction(1)}  # depth d = min(1/2, 4 eps)


@pytest.mark.parametrize("k", f3.EPS_KS)
def test_short_edge_has_length_eps_sqrt2(k: int) -> None:
    eps = f3.eps_of(k)
    plc = f3.short_edge(k)
    P = pts(plc)
    sq = edges_sq(plc)
    chamfer = {e: v for e, v in sq.items()
               if {P[e[0]][:2], P[e[1]][:2]} == {(Fraction(1), 1 - eps), (1 - eps, Fraction(1))}}
    assert sorted(chamfer.values()) == [2 * eps * eps] * 2  # top and bottom
    if k >= 2:  # then they are the shortest edges (for k = 1, 1 - eps = eps)
        assert min(v for e, v in sq.items() if e not in chamfer) > 2 * eps * eps


@pytest.mark.parametrize("k", f3.EPS_KS)
def test_small_step_has_height_eps(k: int) -> None:
    eps = f3.eps_of(k)
    plc = f3.small_step(k)
    risers = [fi for fi in range(len(plc.facets))
              if {p[0] for p in facet_points(plc, fi)} == {Fraction(1, 2)}]
    assert len(risers) == 1
    zs = {p[2] for p in facet_points(plc, risers[0])}
    assert zs == {Fraction(1), 1 + eps}


@pytest.mark.parametrize("k", f3.EPS_KS)
def test_corner_notch_edges_have_length_eps(k: int) -> None:
    eps = f3.eps_of(k)
    lengths = sorted(edges_sq(f3.corner_notch(k)).values())
    assert lengths.count(eps * eps) == 9 or (k == 1 and lengths.count(eps * eps) >= 9)
    assert lengths[0] == eps * eps


@pytest.mark.parametrize("k", f3.EPS_KS)
def test_vertex_near_facet_is_eps_below_the_top_facet(k: int) -> None:
    plc = f3.vertex_near_facet(k)
    P = pts(plc)
    used = {int(v) for f in plc.facets for p in f.polygons for v in p}
    free = [i for i in range(plc.n_vertices) if i not in used]
    assert len(free) == 1
    x, y, z = P[free[0]]
    assert (x, y) == (Fraction(1, 2), Fraction(1, 2)) and 1 - z == f3.eps_of(k)


def test_vertex_near_facet_lfs_is_eps_there() -> None:
    """A measurement cross-check: the harness's lfs (Definition 5.1) at the free vertex."""
    from harness.checks._context import get_context
    from harness.checks.lfs import lfs_at
    from harness.mesh import Mesh

    for k in (1, 5, 10):
        plc = f3.vertex_near_facet(k)
        ctx = get_context(Mesh(vertices=plc.vertices, cells=np.zeros((0, 4), np.int64)), plc)
        got = lfs_at(ctx, np.array([[0.5, 0.5, 1 - 2.0**-k]]))[0]
        assert got == pytest.approx(2.0**-k, rel=1e-12)


@pytest.mark.parametrize("k", f3.EPS_KS)
def test_needle_base_legs_are_eps(k: int) -> None:
    e, z = f3.eps_of(k), Fraction(0)
    assert set(pts(f3.needle(k))) == {(z, z, z), (e, z, z), (z, e, z), (z, z, Fraction(1))}


def test_the_families_inside_and_outside_theorem_5_2() -> None:
    inside = {n for n, f in f3.EPS_FAMILIES.items() if f.theorem_5_2}
    assert inside == {"gap_boxes", "thin_slot", "short_edge", "small_step", "corner_notch",
                      "vertex_near_facet"}


def test_eps_cases_tag_slow_members() -> None:
    cases = {c.name: c for c in f3.eps_cases((3, 10), slow_ks=(10,))}
    assert len(cases) == 2 * len(f3.EPS_FAMILIES)
    assert cases["gap_boxes_10"].options.split() == ["-pq2.0", "slow"]
    assert cases["gap_boxes_3"].options == "-pq2.0"
    assert cases["thin_slot_3"].measure == f3.EPS_FAMILIES["thin_slot"].volume(3)


def test_rectilinear_grid_matches_its_volume_and_rejects_bad_grids() -> None:
    grid = [[0, Fraction(1, 4), 1], [0, 1], [0, Fraction(1, 1024), Fraction(3, 2)]]
    cells = [(0, 0, 0), (1, 0, 0), (1, 0, 1)]
    plc = f3.orthogonal_polyhedron(cells, grid=grid, name="rect")
    assert closed_problems(plc) == [] and t_junction_problems(plc) == []
    assert divergence_volume(plc) == f3.rectilinear_volume(cells, grid)
    validate(plc, volume=True)
    with pytest.raises(ValueError, match="not increasing"):
        f3.orthogonal_polyhedron(cells, grid=[[0, 1, 1], [0, 1], [0, 1, 2]])
    with pytest.raises(ValueError, match="coordinates"):
        f3.orthogonal_polyhedron([(0, 0, 5)], grid=[[0, 1], [0, 1], [0, 1]])


def test_affine_image_keeps_planarity_and_scales_volume_by_the_determinant() -> None:
    m = ((1, 1, 0), (0, 2, 1), (1, 0, 1))
    assert f3.det3_int(m) == 3
    for base, vol in ((f3.cube_minus_pyramid(), Fraction(23, 24)), (f3.annulus_slab(),
                                                                     Fraction(1, 4))):
        img = f3.affine_image(base, m, Fraction(1, 4), (Fraction(1, 8), 0, -1))
        assert planarity_problems(img) == [] and closed_problems(img) == []
        assert hole_problems(img) == []
        assert divergence_volume(img) == vol * 3 * Fraction(1, 4) ** 3
        validate(img, volume=True)
    with pytest.raises(ValueError, match="not positive"):
        f3.affine_image(f3.unit_cube(), ((0, 1, 0), (1, 0, 0), (0, 0, 1)))
    with pytest.raises(NotDyadicError):
        f3.affine_image(f3.unit_cube(), ((1, 0, 0), (0, 1, 0), (0, 0, 1)), Fraction(1, 3))
