"""The 3D PLC strategies for the 3D mesher have the properties they promise, exactly.

Owns: the exact checks of the strategies :func:`harness.generators.strategies.plc3_inputs`
draws from: every drawn PLC is valid for the independent validator (closed volume), dyadic,
exactly planar and closed, with the exact volume it records; and each strategy's own promise
(cospherical and coplanar free vertices exactly on their sphere or plane and strictly inside
the box; grids of cubes with shared internal facets; slanted facets of exact affine images;
thin slabs of thickness exactly 2**-j; small dihedral angles with tangent exactly 2**-j;
one-ulp perturbations that move exactly the vertices they record by exactly the ulps they
record and break the degeneracy they came from).
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np
from hypothesis import given, settings
from test_generators3d import (
    closed_problems,
    divergence_volume,
    dyadic_problems,
    hole_problems,
    planarity_problems,
    pts,
)

from harness.checks import exact
from harness.generators import perturb
from harness.generators import strategies as S
from harness.plc import PLC
from harness.validate import validate


def free_vertices(plc: PLC) -> list[int]:
    used = {int(v) for f in plc.facets for p in f.polygons for v in p}
    return [i for i in range(plc.n_vertices) if i not in used]


def box_bounds(plc: PLC) -> tuple[list[Fraction], list[Fraction]]:
    P = pts(plc)
    used = [P[int(v)] for f in plc.facets for p in f.polygons for v in p]
    return ([min(p[i] for p in used) for i in range(3)],
            [max(p[i] for p in used) for i in range(3)])


def solid_problems(plc: PLC) -> list[str]:
    """What every drawn PLC promises: valid (closed), dyadic, planar, closed and oriented,
    hole points in their holes, and the recorded exact volume (when it records one)."""
    multi = bool(plc.info.get("multi_region")) or len(plc.regions) > 1
    rep = validate(plc, volume=True, multi_region=multi, raise_errors=False, angles=False)
    out = [f"validate: {e}" for e in rep.errors]
    out += dyadic_problems(plc, max_bits=1074)  # (one-ulp moves need the whole mantissa)
    out += planarity_problems(plc) + hole_problems(plc)
    if not plc.name.startswith("cube_grid"):  # grids: internal facets, oriented +axis
        out += closed_problems(plc)
    if ("volume" in plc.info and not plc.name.startswith("cube_grid")
            and divergence_volume(plc) != Fraction(plc.info["volume"])):
        out.append(f"volume {divergence_volume(plc)} != promised {plc.info['volume']}")
    return out


def strictly_inside(p: tuple[Fraction, ...], lo: list[Fraction], hi: list[Fraction]) -> bool:
    return all(lo[i] < p[i] < hi[i] for i in range(3))


@settings(max_examples=30)
@given(S.cospherical_plcs())
def test_cospherical_plcs_points_exactly_on_their_sphere(plc: PLC) -> None:
    assert solid_problems(plc) == []
    P = pts(plc)
    c = [Fraction(x) for x in plc.info["sphere_centre"]]
    r2 = Fraction(plc.info["sphere_r2"])
    free = free_vertices(plc)
    assert len(free) == plc.info["free_vertices"] >= 4
    lo, hi = box_bounds(plc)
    for i in free:
        assert sum((P[i][k] - c[k]) ** 2 for k in range(3)) == r2
        assert strictly_inside(P[i], lo, hi)


@settings(max_examples=30)
@given(S.coplanar_plcs())
def test_coplanar_plcs_points_exactly_on_their_plane(plc: PLC) -> None:
    assert solid_problems(plc) == []
    P = pts(plc)
    free = [P[i] for i in free_vertices(plc)]
    n = tuple(Fraction(x) for x in plc.info["plane_normal"])
    o = tuple(Fraction(x) for x in plc.info["plane_point"])
    assert n != (0, 0, 0)
    assert all(exact.dot(n, exact.sub(p, o)) == 0 for p in free)
    assert any(exact.cross(exact.sub(free[1], free[0]), exact.sub(p, free[0])) != (0, 0, 0)
               for p in free[2:])  # not all collinear
    lo, hi = box_bounds(plc)
    assert all(strictly_inside(p, lo, hi) for p in free)


@settings(max_examples=15)
@given(S.cube_grids())
def test_cube_grids_share_internal_facets(plc: PLC) -> None:
    assert solid_problems(plc) == []
    k = round(len(plc.regions) ** (1 / 3))
    assert k ** 3 == len(plc.regions)
    assert len(plc.facets) == 3 * (k + 1) * k * k  # every unit square once, shared inside
    lo, hi = box_bounds(plc)
    assert all(hi[i] - lo[i] == hi[0] - lo[0] for i in range(3))
    assert (hi[0] - lo[0]) ** 3 == Fraction(plc.info["volume"])


@settings(max_examples=40)
@given(S.slanted_polyhedra())
def test_slanted_polyhedra_are_exact_affine_images(plc: PLC) -> None:
    assert solid_problems(plc) == []  # planar, closed, and volume = det(M) s^3 vol(base)
    m = plc.info["matrix"]
    assert len(m) == 3 and all(len(r) == 3 for r in m)


@settings(max_examples=20)
@given(S.thin_slabs())
def test_thin_slabs_have_the_promised_thickness(plc: PLC) -> None:
    assert solid_problems(plc) == []
    lo, hi = box_bounds(plc)
    t = Fraction(plc.info["thickness"])
    assert hi[2] - lo[2] == t and t.denominator >= 4 and t.numerator == 1


@settings(max_examples=30)
@given(S.small_dihedral_wedges())
def test_wedges_have_a_dihedral_angle_of_tangent_exactly_2_pow_minus_j(plc: PLC) -> None:
    assert solid_problems(plc) == []
    t = Fraction(plc.info["tan_dihedral"])
    P = pts(plc)
    axis = [r[2] for r in plc.info["edge_axis"]].index(1)  # the image of the z-axis
    # the sharp edge is the one along ``axis`` through the origin; its two facets' directions
    # away from it, in the cap plane (perpendicular to ``axis``), make an angle of tan t
    origin = P.index((Fraction(0),) * 3)
    dirs = []
    for f in plc.facets:
        loop = [int(v) for v in f.polygons[0]]
        if origin in loop and len(loop) == 4:
            q = [P[v] for v in loop if P[v][axis] == 0 and v != origin]
            assert len(q) == 1
            dirs.append(q[0])
    assert len(dirs) == 2
    a, b = dirs
    cr = exact.cross(a, b)
    assert exact.dot(cr, cr) == (t * exact.dot(a, b)) ** 2 and exact.dot(a, b) > 0
    rep = validate(plc, volume=True)
    assert abs(rep.angles.min_dihedral - float(np.degrees(np.arctan(float(t))))) < 1e-9


def _undo(plc: PLC) -> PLC:
    nd = plc.info["nudge"]
    out = plc
    for v in nd["vertices"]:
        out = perturb.nudge(out, v, nd["axis"], -nd["ulps"])
    return out


@settings(max_examples=30)
@given(S.ulp_perturbed_plcs())
def test_ulp_perturbations_move_what_they_record_and_break_the_degeneracy(plc: PLC) -> None:
    assert solid_problems(plc) == []
    nd = plc.info["nudge"]
    assert nd["ulps"] in (1, -1, 2, -2) and nd["vertices"]
    back = _undo(plc)
    moved = np.flatnonzero((back.vertices != plc.vertices).any(axis=1)).tolist()
    assert moved == sorted(nd["vertices"])
    # undoing the move restores a dyadic 2**-40-grid input (what the unperturbed one was)
    assert dyadic_problems(back, max_bits=40) == []
    P, Q = pts(plc), pts(back)
    if nd["kind"] == "free" and "sphere_r2" in plc.info:
        c = [Fraction(x) for x in plc.info["sphere_centre"]]
        r2 = Fraction(plc.info["sphere_r2"])
        v = nd["vertices"][0]
        assert sum((Q[v][k] - c[k]) ** 2 for k in range(3)) == r2
        assert sum((P[v][k] - c[k]) ** 2 for k in range(3)) != r2  # off its sphere
    if nd["kind"] == "plane":  # the whole plane moved together: one common new coordinate
        assert len({P[v][nd["axis"]] for v in nd["vertices"]}) == 1


@settings(max_examples=25)
@given(S.plc3_inputs())
def test_plc3_inputs_are_valid_inputs(plc: PLC) -> None:
    assert plc.dim == 3
    assert solid_problems(plc) == []


def test_solid_problems_fails_on_a_broken_plc() -> None:
    """The shared promise check can fail: a non-closed box, a wrong recorded volume."""
    from harness.generators import families3d as f3

    box = f3.box(1, 1, Fraction(1, 4))
    box.info["volume"] = "1/4"
    assert solid_problems(box) == []
    box.info["volume"] = "1/2"
    assert any("volume" in p for p in solid_problems(box))
    open_box = f3.box(1, 1, 1)
    open_box.facets = open_box.facets[:-1]
    assert solid_problems(open_box) != []
