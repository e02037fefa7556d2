"""Each 3D generator has the property it promises, checked exactly with Fractions.

Owns: the exact property checks of :mod:`harness.generators.families3d`,
:mod:`harness.generators.perturb` and the 3D strategies of
:mod:`harness.generators.strategies`: dyadic coordinates, exactly planar facets, simple loops,
closed and consistently oriented boundaries, volume by the divergence theorem equal to the
intended value, hole points inside their holes, cospherical points on their sphere, no
T-junctions between facets. Each property check is also fed a broken PLC to show it fails.
"""

from __future__ import annotations

import copy
from collections import Counter
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from harness.checks import exact
from harness.generators import families3d as f3
from harness.generators import perturb, strategies
from harness.plc import PLC

CATALOGUE = {c.name: c for c in f3.catalogue()}

try:  # another engineer's exact PLC validator, used as a second opinion when present
    from harness.validate import validate
except ImportError:  # pragma: no cover
    validate = None
SOLIDS = [n for n, c in CATALOGUE.items() if not n.startswith("cube_grid")]
PLANAR = [n for n, c in CATALOGUE.items() if c.expected == "mesh"]

# --------------------------------------------------------------------------- exact helpers

Vec = tuple[Fraction, ...]


def pts(plc: PLC) -> list[Vec]:
    return [exact.to_exact(tuple(float(c) for c in v)) for v in plc.vertices]


def loops(plc: PLC, fi: int) -> list[list[int]]:
    return [[int(i) for i in p] for p in plc.facets[fi].polygons]


def dyadic_problems(plc: PLC, max_bits: int = 40, max_abs: int = 2**20) -> list[str]:
    out = []
    for i, v in enumerate(plc.vertices):
        for c in v:
            q = Fraction(float(c))
            d = q.denominator
            if d & (d - 1) or d.bit_length() - 1 > max_bits or abs(q) > max_abs:
                out.append(f"vertex {i} coordinate {c!r}")
    return out


def normal(P: list[Vec], ids: list[int]) -> Vec | None:
    """A nonzero normal of the points ``ids`` (None if all collinear)."""
    a = P[ids[0]]
    for j in ids[1:]:
        for k in ids[1:]:
            n = exact.cross(exact.sub(P[j], a), exact.sub(P[k], a))
            if n != (0, 0, 0):
                return n
    return None


def planarity_problems(plc: PLC) -> list[str]:
    P = pts(plc)
    out = []
    for fi, f in enumerate(plc.facets):
        ids = [i for lp in loops(plc, fi) for i in lp]
        n = normal(P, ids)
        if n is None:
            out.append(f"facet {fi}: all vertices collinear")
            continue
        a = P[ids[0]]
        for i in ids:
            if exact.dot(n, exact.sub(P[i], a)) != 0:
                out.append(f"facet {fi}: vertex {i} off the plane")
        for h in f.holes:
            if exact.dot(n, exact.sub(exact.to_exact(tuple(h)), a)) != 0:
                out.append(f"facet {fi}: hole point {tuple(h)} off the plane")
    return out


def drop_axis(n: Vec) -> int:
    return max(range(3), key=lambda k: abs(n[k]))


def _seg_meet(a: Vec, b: Vec, c: Vec, d: Vec) -> bool:
    """Exact: the closed 2D segments ab and cd intersect."""
    def o(p: Vec, q: Vec, r: Vec) -> int:
        return exact.sign((q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]))

    def on(p: Vec, q: Vec, r: Vec) -> bool:  # r on closed pq, given collinear
        return min(p[0], q[0]) <= r[0] <= max(p[0], q[0]) and min(p[1], q[1]) <= r[1] <= max(p[1], q[1])

    o1, o2, o3, o4 = o(a, b, c), o(a, b, d), o(c, d, a), o(c, d, b)
    if o1 * o2 < 0 and o3 * o4 < 0:
        return True
    return ((o1 == 0 and on(a, b, c)) or (o2 == 0 and on(a, b, d))
            or (o3 == 0 and on(c, d, a)) or (o4 == 0 and on(c, d, b)))


def loop_problems(plc: PLC) -> list[str]:
    """Loops of a facet are simple and meet each other at most in shared vertices."""
    P = pts(plc)
    out = []
    for fi in range(len(plc.facets)):
        lps = loops(plc, fi)
        ids = [i for lp in lps for i in lp]
        n = normal(P, ids)
        if n is None:
            out.append(f"facet {fi}: degenerate")
            continue
        ax = drop_axis(n)
        Q = {i: exact.project(P[i], ax) for i in ids}
        edges = []
        for li, lp in enumerate(lps):
            if len(set(lp)) != len(lp):
                out.append(f"facet {fi} loop {li}: repeated vertex")
            edges += [(lp[k], lp[(k + 1) % len(lp)]) for k in range(len(lp))]
        for x in range(len(edges)):
            for y in range(x + 1, len(edges)):
                (a, b), (c, d) = edges[x], edges[y]
                shared = {a, b} & {c, d}
                if len(shared) == 2:
                    out.append(f"facet {fi}: edge {a}-{b} twice")
                elif len(shared) == 1:
                    s = shared.pop()
                    u = b if a == s else a
                    w = d if c == s else c
                    # sharing one end: only that end may be common
                    if _seg_meet(Q[s], Q[u], Q[w], Q[w]) or _seg_meet(Q[s], Q[w], Q[u], Q[u]):
                        out.append(f"facet {fi}: edges {a}-{b} and {c}-{d} overlap")
                elif _seg_meet(Q[a], Q[b], Q[c], Q[d]):
                    out.append(f"facet {fi}: edges {a}-{b} and {c}-{d} cross")
    return out


def directed_edges(plc: PLC, facets: list[int] | None = None) -> Counter:
    cnt: Counter = Counter()
    for fi in facets if facets is not None else range(len(plc.facets)):
        for lp in loops(plc, fi):
            for k in range(len(lp)):
                cnt[(lp[k], lp[(k + 1) % len(lp)])] += 1
    return cnt


def closed_problems(plc: PLC, facets: list[int] | None = None) -> list[str]:
    """Every directed facet edge appears once, and its reverse once (closed, oriented)."""
    cnt = directed_edges(plc, facets)
    return [f"edge {e}: {c} times, reverse {cnt.get((e[1], e[0]), 0)} times"
            for e, c in sorted(cnt.items()) if c != 1 or cnt.get((e[1], e[0]), 0) != 1]


def divergence_volume(plc: PLC, facets: list[int] | None = None, flip: set[int] = frozenset()
                      ) -> Fraction:
    """Volume enclosed by the oriented facets: sum of det(p0, p_i, p_i+1) / 6 over loops."""
    P = pts(plc)
    vol = Fraction(0)
    for fi in facets if facets is not None else range(len(plc.facets)):
        s = -1 if fi in flip else 1
        for lp in loops(plc, fi):
            for k in range(1, len(lp) - 1):
                vol += s * exact.det3(P[lp[0]], P[lp[k]], P[lp[k + 1]])
    return vol / 6


def t_junction_problems(plc: PLC) -> list[str]:
    """No vertex lies in the relative interior of a facet edge."""
    P = pts(plc)
    out = []
    V = plc.vertices
    for a, b in plc.facet_edges():
        A, B = P[a], P[b]
        d = exact.sub(B, A)
        # candidates: vertices in the edge's bounding box (comparisons of doubles are exact)
        lo, hi = np.minimum(V[a], V[b]), np.maximum(V[a], V[b])
        for w in np.flatnonzero(((V >= lo) & (V <= hi)).all(axis=1)):
            W = P[w]
            if w in (a, b):
                continue
            e = exact.sub(W, A)
            if exact.cross(d, e) == (0, 0, 0) and 0 < exact.dot(d, e) < exact.dot(d, d):
                out.append(f"vertex {w} inside edge {a}-{b}")
    return out


def point_in_loop(p: Vec, loop: list[Vec]) -> bool:
    """Exact even-odd test, p strictly inside (p not on the loop)."""
    inside = False
    for k in range(len(loop)):
        a, b = loop[k], loop[(k + 1) % len(loop)]
        if (a[1] > p[1]) != (b[1] > p[1]):
            x = a[0] + (p[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1])
            if p[0] < x:
                inside = not inside
    return inside


def hole_problems(plc: PLC) -> list[str]:
    """Facets with several loops: one hole point per inner loop, inside it, and inside the
    outer loop."""
    P = pts(plc)
    out = []
    for fi, f in enumerate(plc.facets):
        lps = loops(plc, fi)
        if len(lps) < 2 and len(f.holes) == 0:
            continue
        ax = drop_axis(normal(P, [i for lp in lps for i in lp]))
        proj = [[exact.project(P[i], ax) for i in lp] for lp in lps]
        holes = [exact.project(exact.to_exact(tuple(h)), ax) for h in f.holes]
        if len(holes) != len(lps) - 1:
            out.append(f"facet {fi}: {len(lps) - 1} inner loops, {len(holes)} hole points")
        for h in holes:
            if not point_in_loop(h, proj[0]):
                out.append(f"facet {fi}: hole point outside the outer loop")
            if sum(point_in_loop(h, lp) for lp in proj[1:]) != 1:
                out.append(f"facet {fi}: hole point not inside exactly one inner loop")
    return out


# --------------------------------------------------------------------------- catalogue


@pytest.mark.parametrize("name", sorted(CATALOGUE))
def test_family_coordinates_are_dyadic_and_distinct(name: str) -> None:
    plc = CATALOGUE[name].build()
    assert plc.dim == 3
    # one-ulp moves need the full mantissa; every other family stays on a 2**-40 grid
    assert dyadic_problems(plc, max_bits=64 if "nudged" in name else 40) == []
    assert len({tuple(v) for v in plc.vertices}) == plc.n_vertices


@pytest.mark.parametrize("name", PLANAR)
def test_family_facets_exactly_planar(name: str) -> None:
    assert planarity_problems(CATALOGUE[name].build()) == []


@pytest.mark.parametrize("name", sorted(CATALOGUE))
def test_family_loops_simple(name: str) -> None:
    assert loop_problems(CATALOGUE[name].build()) == []


@pytest.mark.parametrize("name", SOLIDS)
def test_family_boundary_closed_and_oriented(name: str) -> None:
    assert closed_problems(CATALOGUE[name].build()) == []


@pytest.mark.parametrize("name", [n for n in SOLIDS if CATALOGUE[n].measure is not None])
def test_family_volume_by_divergence_theorem(name: str) -> None:
    case = CATALOGUE[name]
    assert divergence_volume(case.build()) == case.measure


@pytest.mark.parametrize("name", sorted(CATALOGUE))
def test_family_no_t_junctions(name: str) -> None:
    assert t_junction_problems(CATALOGUE[name].build()) == []


@pytest.mark.parametrize("name", sorted(CATALOGUE))
def test_family_hole_points_in_holes(name: str) -> None:
    assert hole_problems(CATALOGUE[name].build()) == []


def test_figure8_top_facet_is_a_square_annulus() -> None:
    plc = f3.cube_minus_pyramid()
    multi = [f for f in plc.facets if len(f.polygons) > 1]
    assert len(multi) == 1 and len(multi[0].polygons) == 2 and len(multi[0].holes) == 1
    top = multi[0]
    assert all(plc.vertices[i, 2] == 1.0 for p in top.polygons for i in p)
    assert len(plc.facets) == 10  # 5 cube faces, the annulus, 4 pit walls


def test_annulus_slab_inner_square_is_its_own_facet() -> None:
    plc = f3.annulus_slab()
    annulus = [f for f in plc.facets if len(f.polygons) == 2]
    assert len(annulus) == 1
    inner = {int(i) for i in annulus[0].polygons[1]}
    assert any({int(i) for i in f.polygons[0]} == inner for f in plc.facets if len(f.polygons) == 1)


def test_frame_facets_have_holes() -> None:
    plc = f3.orthogonal_polyhedron(f3.frame_cells(3), name="frame")
    assert sum(len(f.polygons) == 2 for f in plc.facets) == 2  # top and bottom annuli
    assert closed_problems(plc) == [] and divergence_volume(plc) == 8


@pytest.mark.parametrize("r2", [3, 9, 11, 27])
def test_cospherical_points_exactly_on_sphere(r2: int) -> None:
    plc = f3.cospherical_points(r2)
    used = {int(i) for f in plc.facets for p in f.polygons for i in p}
    free = [i for i in range(plc.n_vertices) if i not in used]
    assert len(free) == len(f3.pythagorean_quadruples(r2)) >= 8
    P = pts(plc)
    radii = {exact.dot(P[i], P[i]) for i in free}
    assert radii == {Fraction(r2, 256)}
    # with the exact oracle: every other free point is on the sphere of the first four
    # that are not coplanar
    quad = next(q for q in _quadruples(P, free) if exact.orient3d(*q) != 0)
    assert all(exact.insphere(*quad, P[i]) == 0 for i in free)
    half = f3.cospherical_half_side(r2)
    assert all(abs(x) < half for i in free for x in P[i])


def _quadruples(P: list[Vec], ids: list[int]):  # type: ignore[no-untyped-def]
    for i in range(len(ids)):
        for j in range(i + 1, len(ids)):
            for k in range(j + 1, len(ids)):
                for m in range(k + 1, len(ids)):
                    yield (P[ids[i]], P[ids[j]], P[ids[k]], P[ids[m]])


@pytest.mark.parametrize("k", [1, 2, 3, 4])
def test_cube_grid_shares_internal_facets(k: int) -> None:
    plc = f3.cube_grid(k, size=k if k == 3 else 1)
    assert len(plc.facets) == 3 * k * k * (k + 1)
    keys = [frozenset(int(i) for i in f.polygons[0]) for f in plc.facets]
    assert len(set(keys)) == len(keys)  # each square once: shared, not duplicated
    # every unit edge: in 2 facets on the box's edges, 3 on its faces, 4 inside
    incid: Counter = Counter()
    for f in plc.facets:
        lp = [int(i) for i in f.polygons[0]]
        for j in range(4):
            incid[tuple(sorted((lp[j], lp[(j + 1) % 4])))] += 1
    assert len(incid) == 3 * k * (k + 1) ** 2
    assert Counter(incid.values())[2] == 12 * k
    assert set(incid.values()) <= {2, 3, 4}
    # the boundary squares (marker 1), those on the low sides flipped to point outward,
    # enclose the volume of the whole box
    boundary = [i for i, f in enumerate(plc.facets) if f.marker == 1]
    assert len(boundary) == 6 * k * k
    P = pts(plc)
    low = set()
    for i in boundary:
        vs = [P[int(v)] for v in plc.facets[i].polygons[0]]
        axis = next(a for a in range(3) if len({p[a] for p in vs}) == 1)
        if vs[0][axis] == 0:
            low.add(i)
    assert closed_problems(_flipped(plc, low), boundary) == []
    assert divergence_volume(plc, boundary, flip=low) == (k**3 if k == 3 else 1)
    centres = {tuple(r.point) for r in plc.regions}
    assert len(centres) == k**3 and len({r.attribute for r in plc.regions}) == k**3


def _flipped(plc: PLC, which: set[int]) -> PLC:
    out = copy.deepcopy(plc)
    for i in which:
        out.facets[i].polygons = [p[::-1] for p in out.facets[i].polygons]
    return out


def test_prism_rounded_hole_is_planar_because_z_equal() -> None:
    plc = f3.plate_with_hole(n=32, radius=0.3, bits=12)
    caps = [f for f in plc.facets if len(f.polygons) == 2]
    assert len(caps) == 2
    for f in caps:
        zs = {float(plc.vertices[int(i), 2]) for p in f.polygons for i in p}
        assert len(zs) == 1
    # the rounded points are not on the circle: rounding really happened
    hole = [plc.vertices[int(i)] for i in caps[0].polygons[1]]
    r2 = {Fraction(float(x) - 0.5) ** 2 + Fraction(float(y) - 0.5) ** 2 for x, y, _ in hole}
    assert len(r2) > 1
    assert closed_problems(plc) == [] and planarity_problems(plc) == []
    assert divergence_volume(plc) == f3.plate_with_hole_volume(n=32, radius=0.3, bits=12)


@pytest.mark.parametrize("angle", [1.0, 5.0, 10.0])
def test_thin_wedge_angle(angle: float) -> None:
    import math

    plc = f3.thin_wedge(angle)
    P = pts(plc)
    # the three bottom vertices: the input angle at the origin is within 0.01 degree
    o, a, b = (P[i] for i in plc.facets[0].polygons[0][::-1])
    u, v = exact.sub(a, o), exact.sub(b, o)
    cosang = float(exact.dot(u, v)) / math.sqrt(float(exact.dot(u, u) * exact.dot(v, v)))
    assert abs(math.degrees(math.acos(cosang)) - angle) < 1e-2


def test_sliver_is_nearly_flat_and_positive() -> None:
    plc = f3.sliver(Fraction(1, 2**20))
    P = pts(plc)
    assert exact.orient3d(*P) != 0
    assert divergence_volume(plc) == Fraction(2, 3 * 2**20)


# --------------------------------------------------------------------------- perturbations


def test_nudge_moves_exactly_one_ulp() -> None:
    plc = f3.octahedron()
    apex = perturb.vertex_at(plc, (0, 0, 1))
    moved = perturb.nudge(plc, apex, 2, 1)
    diff = np.argwhere(moved.vertices != plc.vertices)
    assert diff.tolist() == [[apex, 2]]
    assert moved.vertices[apex, 2] == np.nextafter(1.0, 2.0)
    assert perturb.nudge(moved, apex, 2, -1).vertices.tolist() == plc.vertices.tolist()
    # the octahedron's vertices were cospherical; the nudged apex is just outside
    P = pts(moved)
    others = [P[i] for i in range(6) if i != apex and P[i][2] <= 0][:4]
    assert exact.orient3d(*others) != 0
    assert exact.insphere(*others, P[apex]) == -1
    assert planarity_problems(moved) == []  # triangles stay planar


def test_nudged_cube_really_is_non_planar() -> None:
    assert CATALOGUE["cube_nudged"].expected.startswith("error:")
    # moving x of corner (1,1,1) leaves it in the planes y = 1 and z = 1: one bad facet
    assert len(planarity_problems(CATALOGUE["cube_nudged"].build())) == 1


def test_jitter_is_deterministic() -> None:
    a = perturb.jitter(f3.unit_cube(), seed=7, n_moves=3, max_ulps=2)
    b = perturb.jitter(f3.unit_cube(), seed=7, n_moves=3, max_ulps=2)
    assert a.vertices.tobytes() == b.vertices.tobytes()
    assert (a.vertices != f3.unit_cube().vertices).any()


# --------------------------------------------------------------------------- the checks fail


def test_checks_detect_broken_plcs() -> None:
    cube = f3.unit_cube()
    open_cube = copy.deepcopy(cube)
    open_cube.facets.pop()
    assert closed_problems(open_cube) != []
    top = next(i for i, f in enumerate(cube.facets)
               if all(cube.vertices[int(v), 2] == 1 for v in f.polygons[0]))
    flipped = _flipped(cube, {top})
    assert closed_problems(flipped) != [] and divergence_volume(flipped) != 1
    assert planarity_problems(perturb.nudge(cube, 0, 2, 1)) != []
    bow = copy.deepcopy(cube)
    p = bow.facets[0].polygons[0]
    bow.facets[0].polygons[0] = np.array([p[0], p[2], p[1], p[3]])  # bow-tie quad
    assert loop_problems(bow) != []
    tj = copy.deepcopy(cube)
    tj.vertices = np.vstack([tj.vertices, [[0.5, 0.0, 0.0]]])
    assert t_junction_problems(tj) != []
    slab = f3.annulus_slab()
    for f in slab.facets:
        f.holes = np.zeros((0, 3))
    assert hole_problems(slab) != []
    assert dyadic_problems(PLC(dim=3, vertices=[[0.1, 0, 0]]), max_bits=40) != []


# --------------------------------------------------------------------------- strategies


@settings(max_examples=30)
@given(strategies.orthogonal_cells())
def test_random_orthogonal_polyhedra_are_closed_with_exact_volume(cells: set) -> None:
    assert f3.critical_configurations(cells) == []
    plc = f3.orthogonal_polyhedron(sorted(cells), spacing=Fraction(3, 8), require_manifold=True)
    assert closed_problems(plc) == []
    assert divergence_volume(plc) == len(cells) * Fraction(3, 8) ** 3
    assert planarity_problems(plc) == []
    assert loop_problems(plc) == []
    assert t_junction_problems(plc) == []
    assert hole_problems(plc) == []
    assert dyadic_problems(plc) == []
    if validate is not None:  # the independent validator agrees, closed volume included
        validate(plc, volume=True)


def test_orthogonal_polyhedron_rejects_edge_contact_when_manifold_required() -> None:
    with pytest.raises(f3.PinchError, match="edge"):
        f3.orthogonal_polyhedron([(0, 0, 0), (1, 1, 0)], require_manifold=True)
    assert strategies.well_composed({(0, 0, 0), (1, 1, 0)}) >= {(0, 0, 0), (1, 1, 0)}
    assert f3.critical_configurations(strategies.well_composed({(0, 0, 0), (1, 1, 1)})) == []


@given(strategies.point_sets(dim=3))
def test_point_sets_3d_distinct_dyadic_spanning(plc: PLC) -> None:
    assert len({tuple(v) for v in plc.vertices}) == plc.n_vertices
    # a one-ulp move of 0 is the subnormal 2**-1074: still exactly a double
    assert dyadic_problems(plc, max_bits=1074) == []
    P = pts(plc)
    assert any(exact.orient3d(*q) != 0 for q in _quadruples(P, list(range(len(P)))))


@given(strategies.coplanar_point_sets())
def test_coplanar_point_sets_are_exactly_coplanar(plc: PLC) -> None:
    P = pts(plc)
    assert len(set(P)) == len(P)
    n = normal(P, list(range(len(P))))
    assert n is not None  # not all collinear
    assert all(exact.dot(n, exact.sub(p, P[0])) == 0 for p in P)


@settings(max_examples=30)
@given(strategies.holed_polygons(), st.sampled_from([Fraction(1, 8), Fraction(3)]))
def test_random_prisms_closed_with_exact_volume(poly: tuple, height: Fraction) -> None:
    from harness.generators.families2d import shoelace

    outer, holes, points = poly
    plc = f3.prism(outer, holes, points, 0, height)
    assert closed_problems(plc) == [] and planarity_problems(plc) == []
    assert loop_problems(plc) == [] and hole_problems(plc) == []
    area = shoelace(outer) + sum((shoelace(h) for h in holes), Fraction(0))
    assert divergence_volume(plc) == height * area
    if validate is not None:
        validate(plc, volume=True)
