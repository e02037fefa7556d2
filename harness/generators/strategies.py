"""Hypothesis strategies over the input families: point sets, PSLGs, orthogonal polyhedra.

Owns: the strategies that ``harness fuzz`` and the property tests draw from. Everything is
dyadic and degenerate on purpose (small integer grids scaled by a power of two are full of
collinear, cocircular, coplanar and cospherical subsets) and shrinks towards small inputs:

* :func:`point_sets` (2D or 3D): distinct grid points, cospherical/cocircular subsets, and
  their one-ulp perturbations; never all collinear (2D) or coplanar (3D), so a Delaunay
  triangulation exists;
* :func:`pslgs`: random planar straight-line graphs whose segments are edges of a triangulated
  grid (so no two cross improperly and none passes through a vertex), optionally closed by
  the grid's bounding box, with collinear chains merged into longer segments and free vertices;
* :func:`orthogonal_cells` / :func:`orthogonal_polyhedra`: unions of grid cubes, repaired to
  be well-composed (manifold boundary), as PLCs from :func:`families3d.orthogonal_polyhedron`;
* :func:`family_plcs`: the deterministic catalogue members that are expected to mesh;
* 3D PLCs for the 3D mesher (:func:`plc3_inputs` draws from all of them): cospherical and
  coplanar free-vertex sets in a box (:func:`cospherical_plcs`, :func:`coplanar_plcs`), grids
  of cubes with internal facets (:func:`cube_grids`), slanted facets as exact affine images
  of family solids (:func:`slanted_polyhedra`), one-ulp perturbations that keep the input
  valid (:func:`ulp_perturbed_plcs`), thin slabs (:func:`thin_slabs`) and small dihedral
  angles with exactly dyadic tangents (:func:`small_dihedral_wedges`).
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np
from hypothesis import assume
from hypothesis import strategies as st

from harness.generators import families2d, families3d, perturb
from harness.generators.families3d import (
    Cell,
    block_layers,
    critical_configurations,
    orthogonal_polyhedron,
)
from harness.plc import PLC

SCALES = [Fraction(1), Fraction(1, 2), Fraction(1, 4), Fraction(1, 1024), Fraction(3, 8)]


def _affinely_independent(pts: list[tuple[int, ...]]) -> bool:
    """Exact: not all collinear (2D) / coplanar (3D). Integer arithmetic."""
    dim = len(pts[0])
    if len(pts) < dim + 1:
        return False
    o = pts[0]
    vecs = [tuple(p[i] - o[i] for i in range(dim)) for p in pts[1:]]
    if dim == 2:
        return any(vecs[0][0] * v[1] - vecs[0][1] * v[0] != 0 for v in vecs) or any(
            a[0] * b[1] - a[1] * b[0] != 0 for a in vecs for b in vecs)
    for i in range(len(vecs)):
        for j in range(i + 1, len(vecs)):
            a, b = vecs[i], vecs[j]
            c = (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])
            if c == (0, 0, 0):
                continue
            if any(c[0] * v[0] + c[1] * v[1] + c[2] * v[2] != 0 for v in vecs):
                return True
    return False


@st.composite
def integer_point_sets(draw: st.DrawFn, dim: int, min_size: int | None = None,
                       max_size: int = 24, grid: int = 4) -> list[tuple[int, ...]]:
    """Distinct integer points, affinely spanning R^dim: grid points in [0, grid]^dim and,
    with some probability, the integer points of a sphere/circle (a Pythagorean family)."""
    lo = dim + 1 if min_size is None else min_size
    coord = st.integers(0, grid)
    pts: list[tuple[int, ...]] = []
    if draw(st.booleans()):
        if dim == 3:
            r2 = draw(st.sampled_from([3, 9, 11, 17]))
            sphere = [tuple(c + grid for c in p) for p in families3d.pythagorean_quadruples(r2)]
        else:
            r2 = draw(st.sampled_from([5, 25, 65]))
            sphere = [tuple(c + grid for c in p) for p in families2d.pythagorean_pairs(r2)]
        pts = draw(st.lists(st.sampled_from(sphere), min_size=1, max_size=max_size, unique=True))
    extra = draw(st.lists(st.tuples(*[coord] * dim), max_size=max_size, unique=True))
    for p in extra:
        if p not in pts and len(pts) < max_size:
            pts.append(p)
    if len(pts) < lo or not _affinely_independent(pts):
        # complete with the corners of a simplex: keeps the set non-degenerate
        for p in [tuple(0 for _ in range(dim))] + [tuple(grid if i == k else 0 for i in range(dim))
                                                  for k in range(dim)]:
            if p not in pts:
                pts.append(p)
    return pts


@st.composite
def point_sets(draw: st.DrawFn, dim: int = 3, max_size: int = 24, grid: int = 4,
               perturbed: bool = True) -> PLC:
    """A vertex-only PLC: distinct dyadic points (integer points times a power-of-two
    scale), degenerate on purpose; sometimes one coordinate moved by one ulp."""
    ipts = draw(integer_point_sets(dim, max_size=max_size, grid=grid))
    scale = draw(st.sampled_from(SCALES))
    verts = np.array([[float(Fraction(c) * scale) for c in p] for p in ipts], dtype=np.float64)
    plc = PLC(dim=dim, vertices=verts, name=f"points{dim}d")
    if perturbed and draw(st.booleans()):
        v = draw(st.integers(0, plc.n_vertices - 1))
        axis = draw(st.integers(0, dim - 1))
        ulps = draw(st.sampled_from([1, -1, 2]))
        moved = perturb.nudge(plc, v, axis, ulps)
        if len({tuple(r) for r in moved.vertices}) == moved.n_vertices:
            plc = moved
    return plc


# --------------------------------------------------------------------------- PSLGs


@st.composite
def pslgs(draw: st.DrawFn, max_cells: int = 4, boxed: bool | None = None) -> PLC:
    """A random PSLG on an (nx+1) x (ny+1) grid of spacing 2**-k: each cell is split by one
    diagonal, a random subset of the resulting triangulation's edges becomes segments
    (edges of one triangulation never cross and contain no other grid point), straight
    chains through degree-2 vertices are merged into single segments (the middle vertex is
    dropped), and some unused grid points are added as free vertices. With ``boxed`` the
    grid's boundary edges are all segments, so the domain is the whole box."""
    nx = draw(st.integers(1, max_cells))
    ny = draw(st.integers(1, max_cells))
    k = draw(st.integers(0, 3))
    h = Fraction(1, 1 << k)
    box = draw(st.booleans()) if boxed is None else boxed
    edges: set[tuple[tuple[int, int], tuple[int, int]]] = set()

    def edge(p: tuple[int, int], q: tuple[int, int]) -> tuple[tuple[int, int], tuple[int, int]]:
        return (p, q) if p < q else (q, p)

    candidates = []
    for i in range(nx + 1):
        for j in range(ny + 1):
            if i < nx:
                candidates.append(edge((i, j), (i + 1, j)))
            if j < ny:
                candidates.append(edge((i, j), (i, j + 1)))
            if i < nx and j < ny:
                if draw(st.booleans()):
                    candidates.append(edge((i, j), (i + 1, j + 1)))
                else:
                    candidates.append(edge((i + 1, j), (i, j + 1)))
    boundary = {e for e in candidates
                if (e[0][0] == e[1][0] and e[0][0] in (0, nx))
                or (e[0][1] == e[1][1] and e[0][1] in (0, ny))}
    inner = sorted(set(candidates) - boundary)
    chosen = draw(st.lists(st.sampled_from(inner), unique=True, max_size=len(inner))) if inner else []
    edges = set(chosen) | (boundary if box else set())
    if not edges:
        edges = {candidates[0]}
    if draw(st.booleans()):
        edges = _merge_chains(edges)
    used = {p for e in edges for p in e}
    grid_pts = [(i, j) for i in range(nx + 1) for j in range(ny + 1)]
    free_pool = [p for p in grid_pts if p not in used and not _on_any(p, edges)]
    free = draw(st.lists(st.sampled_from(free_pool), unique=True, max_size=4)) if free_pool else []
    verts = sorted(used) + sorted(free)
    index = {p: i for i, p in enumerate(verts)}
    segs = sorted((index[a], index[b]) for a, b in edges)
    V = np.array([[float(p[0] * h), float(p[1] * h)] for p in verts], dtype=np.float64)
    return PLC(dim=2, vertices=V, segments=np.array(segs, dtype=np.int64).reshape(-1, 2),
               name="pslg_boxed" if box else "pslg")


def _on_any(p: tuple[int, int], edges: set[tuple[tuple[int, int], tuple[int, int]]]) -> bool:
    """Exact: p lies on the closed segment of one of ``edges``."""
    for a, b in edges:
        cr = (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])
        if cr == 0 and min(a[0], b[0]) <= p[0] <= max(a[0], b[0]) \
                and min(a[1], b[1]) <= p[1] <= max(a[1], b[1]):
            return True
    return False


def _merge_chains(edges: set[tuple[tuple[int, int], tuple[int, int]]]
                  ) -> set[tuple[tuple[int, int], tuple[int, int]]]:
    """Replace a-b, b-c (collinear, b of degree 2) by a-c, repeatedly."""
    es = set(edges)
    changed = True
    while changed:
        changed = False
        deg: dict[tuple[int, int], list[tuple[tuple[int, int], tuple[int, int]]]] = {}
        for e in sorted(es):
            for p in e:
                deg.setdefault(p, []).append(e)
        for b, inc in sorted(deg.items()):
            if len(inc) != 2:
                continue
            a = inc[0][0] if inc[0][1] == b else inc[0][1]
            c = inc[1][0] if inc[1][1] == b else inc[1][1]
            cr = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
            if cr == 0:
                es -= set(inc)
                es.add((a, c) if a < c else (c, a))
                changed = True
                break
    return es


# --------------------------------------------------------------------------- orthogonal


def well_composed(cells: set[Cell]) -> set[Cell]:
    """Add cubes until the union has no critical configuration (manifold boundary).

    An edge configuration (two cubes sharing only an edge) is filled in its 2x2 layer; a
    vertex configuration is filled in its 2x2x2 block. Both stay inside the bounding box of
    the cubes involved, so the loop ends (at worst with the full box)."""
    cs = set(cells)
    while True:
        bad = critical_configurations(cs)
        if not bad:
            return cs
        kind, (x, y, z) = bad[0]
        block = [(x + dx, y + dy, z + dz) for dx in (0, 1) for dy in (0, 1) for dz in (0, 1)]
        if kind == "vertex":
            cs.update(block)
            continue
        # an edge configuration: find the 2x2 layer that is critical and fill it
        for quad in block_layers((x, y, z)):
            occ = [c in cs for c in quad]
            if occ[0] == occ[2] and occ[1] == occ[3] and occ[0] != occ[1]:
                cs.update(quad)
                break


@st.composite
def orthogonal_cells(draw: st.DrawFn, n: int = 3, max_cells: int = 10) -> set[Cell]:
    """A non-empty well-composed set of cubes inside [0, n)^3."""
    c = st.integers(0, n - 1)
    raw = draw(st.sets(st.tuples(c, c, c), min_size=1, max_size=max_cells))
    return well_composed(raw)


@st.composite
def orthogonal_polyhedra(draw: st.DrawFn, n: int = 3, max_cells: int = 10) -> PLC:
    """An orthogonal polyhedron (union of well-composed grid cubes) with a dyadic spacing."""
    cells = draw(orthogonal_cells(n, max_cells))
    spacing = draw(st.sampled_from([Fraction(1), Fraction(1, 2), Fraction(3, 8)]))
    return orthogonal_polyhedron(sorted(cells), spacing=spacing, name="orthogonal")


# --------------------------------------------------------------------------- catalogue


def family_plcs(dim: int) -> st.SearchStrategy[PLC]:
    """Catalogue members of dimension ``dim`` that are expected to mesh (not those tagged
    slow, whose meshes are too large for a fuzzing budget)."""
    cat = families3d.catalogue() if dim == 3 else families2d.catalogue()
    ok = [c for c in cat if c.expected == "mesh" and "slow" not in c.options.split()]
    return st.sampled_from(ok).map(lambda c: c.build())


# --------------------------------------------------------------------------- coplanar sets

# Pairs of orthogonal integer vectors of equal length: o + x u + y v maps the integer points
# of a circle x^2 + y^2 = r2 to exactly cocircular points of a slanted plane in 3D.
ORTHOGONAL_FRAMES = [
    ((1, 0, 0), (0, 1, 0)),
    ((1, 2, 2), (2, 1, -2)),
    ((2, 3, 6), (3, -6, 2)),
    ((1, 1, 0), (0, 0, 1)),  # not of equal length: a slanted plane, circles become ellipses
]


@st.composite
def coplanar_point_sets(draw: st.DrawFn, max_size: int = 20) -> PLC:
    """Distinct, exactly coplanar, not all collinear 3D points: ``o + x u + y v`` for integer
    (x, y) (grid points, and with some probability the integer points of a circle), with an
    integer frame (u, v) from :data:`ORTHOGONAL_FRAMES` scaled by a power of two."""
    u, v = draw(st.sampled_from(ORTHOGONAL_FRAMES))
    ipts = draw(integer_point_sets(2, max_size=max_size, grid=4))
    scale = draw(st.sampled_from(SCALES[:4]))
    o = draw(st.tuples(*[st.integers(-4, 4)] * 3))
    verts = np.array([[float((o[k] + x * u[k] + y * v[k]) * scale) for k in range(3)]
                      for x, y in ipts], dtype=np.float64)
    return PLC(dim=3, vertices=verts, name="coplanar3d")


# --------------------------------------------------------------------------- holes, prisms


@st.composite
def holed_polygons(draw: st.DrawFn) -> tuple[list, list[list], list]:
    """(outer loop, hole loops, hole points): a rectangle with 0-2 holes that are
    axis-parallel rectangles or rounded n-gons, strictly inside and disjoint (each hole lives
    in its own half of the rectangle). Outer counterclockwise, holes clockwise."""
    k = draw(st.integers(0, 3))
    h = Fraction(1, 1 << k)
    w = draw(st.integers(2, 6)) * h
    ht = draw(st.integers(1, 3)) * h
    outer = families2d.rectangle_loop(0, 0, w, ht)
    n_holes = draw(st.integers(0, 2))
    holes, points = [], []
    for i in range(n_holes):
        # hole i lives in the slot [i w/n, (i+1) w/n] x [0, ht], with a margin
        x0, x1 = i * w / n_holes, (i + 1) * w / n_holes
        cx, cy = (x0 + x1) / 2, ht / 2
        room = min((x1 - x0) / 2, ht / 2)
        if draw(st.booleans()):
            fx = draw(st.sampled_from([Fraction(1, 4), Fraction(1, 2), Fraction(3, 4)]))
            fy = draw(st.sampled_from([Fraction(1, 4), Fraction(1, 2), Fraction(3, 4)]))
            hx, hy = room * fx, room * fy
            loop = families2d.rectangle_loop(cx - hx, cy - hy, cx + hx, cy + hy)
        else:
            n = draw(st.integers(3, 12))
            r = float(room) * draw(st.sampled_from([0.25, 0.5, 0.75]))
            loop = families2d.ngon(n, (cx, cy), r, bits=16,
                                   phase=draw(st.sampled_from([0.0, 0.1, 0.5])))
        holes.append(loop[::-1])
        points.append((cx, cy))
    return outer, holes, points


@st.composite
def holed_pslgs(draw: st.DrawFn) -> PLC:
    """A 2D domain with polygonal holes (hole points given), from :func:`holed_polygons`."""
    outer, holes, points = draw(holed_polygons())
    b = families2d.PSLGBuilder()
    b.loop(outer)
    for lp in holes:
        b.loop(lp)
    for p in points:
        b.hole(p)
    return b.build("holed_pslg")


@st.composite
def prisms(draw: st.DrawFn) -> PLC:
    """The extrusion of :func:`holed_polygons` between z = 0 and a dyadic height."""
    outer, holes, points = draw(holed_polygons())
    height = draw(st.sampled_from([Fraction(1, 8), Fraction(1, 2), Fraction(1), Fraction(3)]))
    return families3d.prism(outer, holes, points, 0, height, name="prism")


# --------------------------------------------------------------------------- 3D PLCs for mesh3d
#
# Each strategy below draws a *valid* closed 3D PLC (harness.validate accepts it with
# volume=True; multi-region grids with multi_region=True) with dyadic coordinates, and records
# what it promises in ``plc.info``: ``volume`` (the exact enclosed volume, as a string of a
# Fraction) and, where the strategy is about one property, the exact witness of it
# (``sphere`` centre and squared radius; ``plane`` point and normal; ``tan_dihedral``; the
# ``nudge`` applied). tests/test_strategies3d.py checks each promise exactly.


def _with_info(plc: PLC, **info: object) -> PLC:
    plc.info.update({k: (str(v) if isinstance(v, Fraction) else v) for k, v in info.items()})
    return plc


@st.composite
def cospherical_plcs(draw: st.DrawFn) -> PLC:
    """A box strictly containing 4..24 exactly cospherical free vertices (integer points of a
    sphere, Pythagorean quadruples, scaled by 2**-shift and moved by an integer offset)."""
    r2 = draw(st.sampled_from([9, 11, 17, 27]))
    shift = draw(st.integers(2, 6))
    sphere = families3d.pythagorean_quadruples(r2)
    pts = draw(st.lists(st.sampled_from(sphere), min_size=4, max_size=24, unique=True))
    off = draw(st.tuples(*[st.integers(-3, 3)] * 3))
    s = Fraction(1, 1 << shift)
    half = families3d.cospherical_half_side(r2, shift)
    c = tuple(Fraction(o) * s for o in off)
    b = families3d.PLCBuilder()
    families3d._box_facets(b, tuple(ci - half for ci in c), tuple(ci + half for ci in c))
    for p in pts:
        b.vertex(tuple(c[i] + p[i] * s for i in range(3)))
    plc = b.build(f"cospherical_{r2}_{len(pts)}")
    return _with_info(plc, volume=(2 * half) ** 3, sphere_centre=[str(x) for x in c],
                      sphere_r2=str(r2 * s * s), free_vertices=len(pts))


@st.composite
def coplanar_plcs(draw: st.DrawFn) -> PLC:
    """A box strictly containing 4..20 exactly coplanar free vertices ``o + x u + y v`` (grid
    and cocircular integer (x, y), an integer frame of :data:`ORTHOGONAL_FRAMES`), not all
    collinear."""
    u, v = draw(st.sampled_from(ORTHOGONAL_FRAMES))
    ipts = draw(integer_point_sets(2, max_size=20, grid=4))
    o = draw(st.tuples(*[st.integers(-4, 4)] * 3))
    shift = draw(st.integers(0, 6))
    pts = [tuple(o[k] + x * u[k] + y * v[k] for k in range(3)) for x, y in ipts]
    big = max(abs(c) for p in pts for c in p) + 1
    half = 1 << big.bit_length()  # a power of two strictly above every |coordinate|
    s = Fraction(1, 1 << shift)
    b = families3d.PLCBuilder()
    families3d._box_facets(b, (-half * s,) * 3, (half * s,) * 3)
    for p in pts:
        b.vertex(tuple(c * s for c in p))
    n = (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])
    plc = b.build("coplanar_points")
    return _with_info(plc, volume=(2 * half * s) ** 3, plane_point=[str(c * s) for c in o],
                      plane_normal=list(n), free_vertices=len(pts))


@st.composite
def cube_grids(draw: st.DrawFn) -> PLC:
    """A k x k x k grid of cubes (k = 1..3) with its internal facets and one region per cube,
    of side ``size`` (dyadic, a multiple of 3 for k = 3 so the spacing stays dyadic)."""
    k = draw(st.integers(1, 3))
    j = draw(st.integers(0, 4))
    size = Fraction(3 if k == 3 else 1, 1 << j)
    plc = families3d.cube_grid(k, size)
    return _with_info(plc, volume=size ** 3, multi_region=k > 1)


def _slanted_bases() -> list[tuple[str, PLC, Fraction]]:
    f3 = families3d
    return [
        ("box", f3.unit_cube(), Fraction(1)),
        ("tetrahedron", f3.tetrahedron(), Fraction(1, 6)),
        ("octahedron", f3.octahedron(), Fraction(4, 3)),
        ("ramp", f3.ramp(), Fraction(3, 4)),
        ("cube_minus_pyramid", f3.cube_minus_pyramid(), Fraction(23, 24)),
        ("annulus_slab", f3.annulus_slab(), Fraction(1, 4)),
        ("l_shape", f3.orthogonal_polyhedron(f3.l_shape_cells(), name="l_shape"), Fraction(6)),
    ]


@st.composite
def affine_matrices(draw: st.DrawFn, max_entry: int = 2) -> tuple[tuple[int, ...], ...]:
    """Integer 3x3 matrices with entries in [-max_entry, max_entry] and positive determinant
    (drawn as the identity plus a perturbation, so small shears are common)."""
    e = st.integers(-max_entry, max_entry)
    while True:
        m = [[(1 if i == j else 0) + draw(e) for j in range(3)] for i in range(3)]
        if families3d.det3_int(m) > 0:
            return tuple(tuple(r) for r in m)


@st.composite
def slanted_polyhedra(draw: st.DrawFn) -> PLC:
    """A family solid (box, tetrahedron, octahedron, ramp, Figure 8's pit, annulus slab,
    L-shape) under an exact affine map x -> 2**-j M x + t with an integer matrix M of
    positive determinant: every facet slanted in general, still exactly planar, dyadic."""
    name, base, vol = draw(st.sampled_from(_slanted_bases()))
    m = draw(affine_matrices())
    j = draw(st.integers(0, 4))
    t = draw(st.tuples(*[st.integers(-4, 4)] * 3))
    s = Fraction(1, 1 << j)
    plc = families3d.affine_image(base, m, s, [Fraction(c, 8) for c in t],
                                  name=f"slanted_{name}")
    return _with_info(plc, volume=vol * families3d.det3_int(m) * s ** 3, matrix=list(m))


@st.composite
def thin_slabs(draw: st.DrawFn) -> PLC:
    """A slab of thickness 2**-j (j = 2..5) over a dyadic rectangle, or the annulus slab of that
    thickness (top facet with a square hole filled by a second facet)."""
    j = draw(st.integers(2, 5))
    t = Fraction(1, 1 << j)
    if draw(st.booleans()):
        a = draw(st.sampled_from([Fraction(1, 2), Fraction(1), Fraction(3, 2)]))
        b = draw(st.sampled_from([Fraction(1, 2), Fraction(1)]))
        plc = families3d.box(a, b, t, name=f"slab_{j}")
        return _with_info(plc, volume=a * b * t, thickness=t)
    plc = families3d.annulus_slab(1, Fraction(1, 2), t)
    plc.name = f"annulus_slab_{j}"
    return _with_info(plc, volume=t, thickness=t)


# Cyclic permutations of the axes (determinant +1): the wedge's sharp edge along z, x or y.
AXIS_CYCLES = (((1, 0, 0), (0, 1, 0), (0, 0, 1)), ((0, 0, 1), (1, 0, 0), (0, 1, 0)),
               ((0, 1, 0), (0, 0, 1), (1, 0, 0)))


@st.composite
def small_dihedral_wedges(draw: st.DrawFn) -> PLC:
    """A prism over the triangle (0,0), (L,0), (L, L t), t = 2**-j (j = 1..6): its two facets
    through the sharp edge meet at the dihedral angle atan(t) (26.6 down to 0.9 degrees),
    exactly dyadic without rounding; the edge along z, x or y."""
    j = draw(st.integers(1, 6))
    t = Fraction(1, 1 << j)
    L = draw(st.sampled_from([Fraction(1), Fraction(1, 2), Fraction(2)]))
    h = draw(st.sampled_from([Fraction(1, 4), Fraction(1), Fraction(2)]))
    tri = [(Fraction(0), Fraction(0)), (L, Fraction(0)), (L, L * t)]
    base = families3d.prism(tri, z0=0, z1=h, name=f"wedge_{j}")
    perm = draw(st.sampled_from(AXIS_CYCLES))
    plc = families3d.affine_image(base, perm, 1, (0, 0, 0), name=f"wedge_{j}")
    return _with_info(plc, volume=h * L * L * t / 2, tan_dihedral=t, edge_axis=list(perm))


def _triangle_facet_vertices(plc: PLC) -> list[int]:
    """Vertices all of whose facets are triangles (moving one keeps every facet planar)."""
    bad = {int(v) for f in plc.facets for p in f.polygons if len(p) > 3 for v in p}
    return [v for v in range(plc.n_vertices) if v not in bad]


def _free_vertices(plc: PLC) -> list[int]:
    used = {int(v) for f in plc.facets for p in f.polygons for v in p}
    return [v for v in range(plc.n_vertices) if v not in used]


@st.composite
def ulp_perturbed_plcs(draw: st.DrawFn) -> PLC:
    """A valid PLC one to two ulps away from a degenerate one: a free vertex of a cospherical
    or coplanar set moved off its sphere or plane; a vertex of a triangles-only solid moved
    (octahedron: its six vertices leave their common sphere); or, for boxes, orthogonal
    polyhedra and wedges, every vertex on one axis-parallel plane moved together (facets stay
    planar; the box's cospherical corners become near-cospherical). Records ``nudge``."""
    from harness.validate import validate

    kind = draw(st.sampled_from(["free", "triangles", "plane"]))
    if kind == "free":
        plc = draw(st.one_of(cospherical_plcs(), coplanar_plcs()))
        pool = _free_vertices(plc)
    elif kind == "triangles":
        plc = draw(st.sampled_from([families3d.octahedron, families3d.tetrahedron]))()
        pool = _triangle_facet_vertices(plc)
    else:
        plc = draw(st.one_of(orthogonal_polyhedra(max_cells=6), thin_slabs(),
                             small_dihedral_wedges(), cube_grids()))
        pool = []
    ulps = draw(st.sampled_from([1, -1, 2, -2]))
    axis = draw(st.integers(0, 2))
    if pool:
        v = draw(st.sampled_from(pool))
        out = perturb.nudge(plc, v, axis, ulps)
        moved = [v]
    else:
        level = draw(st.sampled_from(sorted({float(c) for c in plc.vertices[:, axis]})))
        moved = [int(i) for i in np.flatnonzero(plc.vertices[:, axis] == level)]
        out = plc
        for i in moved:
            out = perturb.nudge(out, i, axis, ulps)
        out.name = f"{plc.name}_plane{'xyz'[axis]}{ulps:+d}ulp"
    out.info = dict(plc.info)
    out.info.pop("volume", None)  # no longer the exact volume
    out.info["nudge"] = {"vertices": moved, "axis": axis, "ulps": ulps, "kind": kind}
    rep = validate(out, volume=True, multi_region=bool(plc.info.get("multi_region")),
                   raise_errors=False, angles=False)
    assume(rep.ok)
    return out


def plc3_inputs() -> st.SearchStrategy[PLC]:
    """Every 3D PLC strategy of this module, for ``harness fuzz --target mesh3d``."""
    return st.one_of(orthogonal_polyhedra(), prisms(), family_plcs(3), cospherical_plcs(),
                     coplanar_plcs(), cube_grids(), slanted_polyhedra(), thin_slabs(),
                     small_dihedral_wedges(), ulp_perturbed_plcs())
