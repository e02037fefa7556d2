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
* :func:`family_plcs`: the deterministic catalogue members that are expected to mesh.
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np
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
    """Catalogue members of dimension ``dim`` that are expected to mesh."""
    cat = families3d.catalogue() if dim == 3 else families2d.catalogue()
    ok = [c for c in cat if c.expected == "mesh"]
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
