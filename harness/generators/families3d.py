"""Deterministic 3D input families (PLCs) with dyadic coordinates.

Owns: boxes and the unit cube; k x k x k grids of cubes (internal facets shared, one region
per cube); the cube with a pyramid removed (the paper's Figure 8: its top face is a square
annulus); a slab whose top facet is a square annulus; cospherical point sets (Pythagorean
quadruples) inside a box; orthogonal polyhedra from unions of grid cubes (boundary facets
computed exactly: coplanar adjacent squares merged into polygons, possibly with holes), with
the L-shape, stairs and square frame as members; prisms over 2D polygons with holes (a square
plate with an n-gon hole approximating a circle: a mechanical part); exactly planar slanted
facets (tetrahedron, octahedron, sheared box, ramp); small input angles and thin slivers
(thin wedge prism, spike, sliver tetrahedron); and the families with a feature of size eps = 2**-k
(a narrow gap between two boxes, a thin slot, a short edge, a small step, a corner notch, a
vertex near a facet, a needle: ``EPS_FAMILIES``, for ``harness certify``); exact affine images
(``affine_image``: slanted copies of any family); and ``catalogue()``, the list written out
to ``corpus/families/`` by :mod:`harness.generators.writeout`.

Conventions (tested in ``tests/test_generators3d.py``): every coordinate is a dyadic rational
that is a double exactly; a facet of a solid lists its outer loop counterclockwise seen from
outside the solid (right-hand normal pointing out) and its hole loops clockwise, with one
hole point per hole loop, so that the divergence theorem computes the volume exactly. Points
that are not dyadic by nature (on a circle) are rounded to the ``2**-bits`` grid first; a
facet made of such points is still exactly planar because it is a cap of a prism (all its
z-coordinates are equal) or a vertical wall over one edge of the rounded polygon.
"""

from __future__ import annotations

import copy
import functools
import itertools
import math
from collections import defaultdict
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from harness.generators.families2d import (
    DEFAULT_BITS,
    FamilyCase,
    Number,
    Point2,
    exact_float,
    ngon,
    rectangle_loop,
    shoelace,
    thin_wedge_loop,
)
from harness.plc import PLC, Facet, Region

Point3 = tuple[Fraction, Fraction, Fraction]
Cell = tuple[int, int, int]


class PinchError(ValueError):
    """A union of grid cubes whose boundary is not a 2-manifold (cubes meeting at an edge
    or a vertex only), where a manifold boundary was required."""


# --------------------------------------------------------------------------- builder


class PLCBuilder:
    """Accumulates 3D vertices (deduplicated by exact coordinates), facets and regions."""

    def __init__(self) -> None:
        self._index: dict[tuple[float, float, float], int] = {}
        self.vertices: list[tuple[float, float, float]] = []
        self.facets: list[Facet] = []
        self.holes: list[tuple[float, float, float]] = []
        self.regions: list[Region] = []

    def vertex(self, p: Sequence[Number]) -> int:
        key = (exact_float(p[0], "x"), exact_float(p[1], "y"), exact_float(p[2], "z"))
        if key not in self._index:
            self._index[key] = len(self.vertices)
            self.vertices.append(key)
        return self._index[key]

    def facet(self, loops: Sequence[Sequence[Sequence[Number]]],
              holes: Sequence[Sequence[Number]] = (), marker: int = 0) -> None:
        """Add a facet made of ``loops`` (lists of 3D points) and facet hole points."""
        polys = [np.array([self.vertex(p) for p in loop], dtype=np.int64) for loop in loops]
        hp = np.array([[exact_float(c, "facet hole") for c in h] for h in holes],
                      dtype=np.float64).reshape(-1, 3)
        self.facets.append(Facet(polygons=polys, holes=hp, marker=marker))

    def hole(self, p: Sequence[Number]) -> None:
        self.holes.append(tuple(exact_float(c, "volume hole") for c in p))  # type: ignore[arg-type]

    def region(self, p: Sequence[Number], attribute: float = 0.0,
               max_size: float | None = None) -> None:
        pt = np.array([exact_float(c, "region point") for c in p])
        self.regions.append(Region(point=pt, attribute=attribute, max_size=max_size))

    def build(self, name: str) -> PLC:
        return PLC(
            dim=3,
            vertices=np.array(self.vertices, dtype=np.float64).reshape(-1, 3),
            facets=list(self.facets),
            holes=np.array(self.holes, dtype=np.float64).reshape(-1, 3),
            regions=list(self.regions),
            name=name,
        )


def _f3(x: Number, y: Number, z: Number) -> Point3:
    return (Fraction(x), Fraction(y), Fraction(z))


def _box_facets(b: PLCBuilder, lo: Point3, hi: Point3, marker: int = 0) -> None:
    """The six outward-oriented square facets of the box [lo, hi]."""
    x0, y0, z0 = lo
    x1, y1, z1 = hi
    c = [_f3(x, y, z) for z in (z0, z1) for y in (y0, y1) for x in (x0, x1)]
    # corner index = x + 2y + 4z (0/1 each)
    for quad in ((0, 2, 3, 1), (4, 5, 7, 6),  # bottom (-z), top (+z)
                 (0, 1, 5, 4), (2, 6, 7, 3),  # front (-y), back (+y)
                 (0, 4, 6, 2), (1, 3, 7, 5)):  # left (-x), right (+x)
        b.facet([[c[i] for i in quad]], marker=marker)


# --------------------------------------------------------------------------- boxes, grids


def box(lx: Number = 1, ly: Number = 1, lz: Number = 1,
        origin: tuple[Number, Number, Number] = (0, 0, 0), name: str = "") -> PLC:
    """The box [ox, ox+lx] x [oy, oy+ly] x [oz, oz+lz]: 8 vertices, 6 square facets."""
    lo = _f3(*origin)
    hi = _f3(lo[0] + Fraction(lx), lo[1] + Fraction(ly), lo[2] + Fraction(lz))
    b = PLCBuilder()
    _box_facets(b, lo, hi)
    return b.build(name or f"box_{lx}x{ly}x{lz}".replace("/", "_"))


def unit_cube() -> PLC:
    return box(1, 1, 1, name="cube")


def cube_grid(k: int = 2, size: Number = 1) -> PLC:
    """A k x k x k grid of cubes of side size/k (size / k dyadic). Every unit square of the
    grid is a facet (internal ones shared by two cubes; oriented with normal +axis, marker 1
    on the outer boundary, 2 inside); each cube is a region whose attribute is its index."""
    h = Fraction(size) / max(k, 1)
    if k < 1 or h.denominator & (h.denominator - 1):
        raise ValueError(f"cube_grid: spacing size / k = {h} is not dyadic (k = {k})")
    b = PLCBuilder()
    for axis in range(3):
        u, v = (axis + 1) % 3, (axis + 2) % 3
        for layer in range(k + 1):
            marker = 1 if layer in (0, k) else 2
            for i in range(k):
                for j in range(k):
                    loop = []
                    for du, dv in ((0, 0), (1, 0), (1, 1), (0, 1)):
                        p = [Fraction(0)] * 3
                        p[axis] = layer * h
                        p[u] = (i + du) * h
                        p[v] = (j + dv) * h
                        loop.append(tuple(p))
                    b.facet([loop], marker=marker)
    half = Fraction(1, 2)
    for i in range(k):
        for j in range(k):
            for m in range(k):
                b.region(((i + half) * h, (j + half) * h, (m + half) * h),
                         float((i * k + j) * k + m))
    return b.build(f"cube_grid_{k}")


def cube_minus_pyramid(base: Number = Fraction(1, 2), depth: Number = Fraction(1, 2)) -> PLC:
    """The unit cube with a square pyramid removed (the paper's Figure 8): the pyramid's base is
    the centred square of side ``base`` in the top face, its apex ``depth`` below the top face
    centre. The top facet is a square annulus (outer loop, inner loop, hole point); four
    triangular facets line the pit. Volume 1 - base^2 depth / 3."""
    s, d = Fraction(base), Fraction(depth)
    if not (0 < s < 1 and 0 < d < 1):
        raise ValueError(f"cube_minus_pyramid: need 0 < base, depth < 1, got {base}, {depth}")
    one, c = Fraction(1), Fraction(1, 2)
    lo, hi = c - s / 2, c + s / 2
    b = PLCBuilder()
    C = [_f3(x, y, z) for z in (0, one) for y in (0, one) for x in (0, one)]
    for quad in ((0, 2, 3, 1), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)):
        b.facet([[C[i] for i in quad]])
    inner = [_f3(lo, lo, one), _f3(hi, lo, one), _f3(hi, hi, one), _f3(lo, hi, one)]
    b.facet([[C[4], C[5], C[7], C[6]], inner[::-1]], holes=[_f3(c, c, one)])
    apex = _f3(c, c, one - d)
    for i in range(4):  # pit walls, normals pointing into the pit (out of the solid)
        b.facet([[inner[i], inner[(i + 1) % 4], apex]])
    return b.build("cube_minus_pyramid")


def annulus_slab(outer: Number = 1, inner: Number = Fraction(1, 2),
                 thickness: Number = Fraction(1, 4)) -> PLC:
    """The slab [0, outer]^2 x [0, thickness] whose top face is split into a square annulus
    facet (outer loop, inner loop, hole point) and the inner square facet (marker 1)."""
    o, i, t = Fraction(outer), Fraction(inner), Fraction(thickness)
    c = o / 2
    b = PLCBuilder()
    C = [_f3(x, y, z) for z in (0, t) for y in (0, o) for x in (0, o)]
    for quad in ((0, 2, 3, 1), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)):
        b.facet([[C[k] for k in quad]])
    sq = [_f3(x, y, t) for x, y in rectangle_loop(c - i / 2, c - i / 2, c + i / 2, c + i / 2)]
    b.facet([[C[4], C[5], C[7], C[6]], sq[::-1]], holes=[_f3(c, c, t)])
    b.facet([sq], marker=1)
    return b.build("annulus_slab")


# --------------------------------------------------------------------------- point sets


def pythagorean_quadruples(r2: int) -> list[tuple[int, int, int]]:
    """All integer (x, y, z) with x^2 + y^2 + z^2 = r2, in a fixed order."""
    out = []
    r = math.isqrt(r2)
    for x in range(-r, r + 1):
        for y in range(-r, r + 1):
            z2 = r2 - x * x - y * y
            if z2 < 0:
                continue
            z = math.isqrt(z2)
            if z * z == z2:
                out.extend([(x, y, 0)] if z == 0 else [(x, y, -z), (x, y, z)])
    return out


def cospherical_half_side(r2: int, shift: int = 4) -> Fraction:
    """Half the side of the box :func:`cospherical_points` puts around its sphere."""
    return Fraction(math.isqrt(r2) + 1, 1 << shift) * Fraction(5, 4)


def cospherical_points(r2: int = 9, shift: int = 4) -> PLC:
    """The integer points of the sphere x^2 + y^2 + z^2 = r2 scaled by 2**-shift, as free
    vertices (used by no facet) inside a box strictly containing the sphere.

    r2 = 9 gives 30 points (signed permutations of (3,0,0) and (2,2,1)); r2 = 27 gives 32
    ((+-3,+-3,+-3) and the signed permutations of (5,1,1))."""
    half = cospherical_half_side(r2, shift)
    b = PLCBuilder()
    _box_facets(b, _f3(-half, -half, -half), _f3(half, half, half))
    s = Fraction(1, 1 << shift)
    for x, y, z in pythagorean_quadruples(r2):
        b.vertex((x * s, y * s, z * s))
    return b.build(f"cospherical_{r2}")


# --------------------------------------------------------------------------- orthogonal


def _trace_loops(squares: set[tuple[int, int]]) -> list[list[tuple[int, int]]]:
    """Boundary loops of a union of unit squares (cells (u, v) = [u,u+1] x [v,v+1]).

    Each square contributes its counterclockwise edges; an edge whose reverse is also present
    is interior. The remaining directed edges have the region on their left and form loops:
    the outer boundary counterclockwise, holes clockwise. At a pinch vertex (two squares
    meeting at a corner only) a loop turns right, so that each loop bounds exactly one
    component of the complement and visits each vertex once.
    """
    directed: set[tuple[tuple[int, int], tuple[int, int]]] = set()
    for u, v in squares:
        c = [(u, v), (u + 1, v), (u + 1, v + 1), (u, v + 1)]
        for i in range(4):
            e = (c[i], c[(i + 1) % 4])
            if (e[1], e[0]) in directed:
                directed.discard((e[1], e[0]))
            else:
                directed.add(e)
    out_edges: dict[tuple[int, int], list[tuple[int, int]]] = defaultdict(list)
    for a, b in directed:
        out_edges[a].append(b)
    used: set[tuple[tuple[int, int], tuple[int, int]]] = set()
    loops = []
    for start in sorted(directed):
        if start in used:
            continue
        loop = [start[0]]
        e = start
        while e not in used:
            used.add(e)
            a, b = e
            loop.append(b)
            cands = [c for c in out_edges[b] if (b, c) not in used]
            if not cands:
                break
            din = (b[0] - a[0], b[1] - a[1])
            # right-most turn: the smallest cross(din, dout) (right < straight < left)
            cands.sort(key=lambda c: din[0] * (c[1] - b[1]) - din[1] * (c[0] - b[0]))
            e = (b, cands[0])
        loops.append(loop[:-1])
    return loops


def _components(squares: set[tuple[int, int]]) -> list[set[tuple[int, int]]]:
    """Edge-connected components of a set of unit squares, in a deterministic order."""
    left = set(squares)
    comps = []
    while left:
        seed = min(left)
        comp, stack = {seed}, [seed]
        left.discard(seed)
        while stack:
            u, v = stack.pop()
            for n in ((u + 1, v), (u - 1, v), (u, v + 1), (u, v - 1)):
                if n in left:
                    left.discard(n)
                    comp.add(n)
                    stack.append(n)
        comps.append(comp)
    return comps


def block_layers(corner: Cell) -> list[list[Cell]]:
    """The six 2x2 layers (two per axis) of the 2x2x2 block of cubes at ``corner``, each
    listed in cyclic order around the grid edge at its centre."""
    out = []
    for axis in range(3):
        for layer in (0, 1):
            quad = []
            for du, dv in ((0, 0), (1, 0), (1, 1), (0, 1)):
                d = [0, 0, 0]
                d[axis] = layer
                d[(axis + 1) % 3] = du
                d[(axis + 2) % 3] = dv
                quad.append((corner[0] + d[0], corner[1] + d[1], corner[2] + d[2]))
            out.append(quad)
    return out


def critical_configurations(cells: Iterable[Cell]) -> list[tuple[str, Cell]]:
    """Where a union of unit cubes fails to have a 2-manifold boundary.

    Returns (kind, corner) pairs: "edge" if the four cubes around a grid edge are occupied
    diagonally (two cubes sharing only that edge), "vertex" if in a 2x2x2 block exactly two
    antipodal cubes are occupied or exactly two antipodal ones are empty (Latecki's critical
    configurations; their absence makes the set well-composed and its boundary a manifold).
    """
    cs = set(cells)
    if not cs:
        return []
    lo = [min(c[a] for c in cs) - 1 for a in range(3)]
    hi = [max(c[a] for c in cs) + 1 for a in range(3)]
    bad: list[tuple[str, Cell]] = []
    for x in range(lo[0], hi[0]):
        for y in range(lo[1], hi[1]):
            for z in range(lo[2], hi[2]):
                for quad in block_layers((x, y, z)):
                    q = [c in cs for c in quad]
                    if q[0] == q[2] and q[1] == q[3] and q[0] != q[1]:
                        bad.append(("edge", (x, y, z)))
                blk = {(dx, dy, dz): (x + dx, y + dy, z + dz) in cs
                       for dx in (0, 1) for dy in (0, 1) for dz in (0, 1)}
                n_in = sum(blk.values())
                for odd in (True, False):
                    want = 2 if odd else 6
                    if n_in != want:
                        continue
                    for d, val in blk.items():
                        anti = (1 - d[0], 1 - d[1], 1 - d[2])
                        if val == odd and blk[anti] == odd:
                            bad.append(("vertex", (x, y, z)))
                            break
    return sorted(set(bad))


def orthogonal_polyhedron(cells: Iterable[Cell], spacing: Number = 1,
                          origin: tuple[Number, Number, Number] = (0, 0, 0),
                          name: str = "orthogonal", require_manifold: bool = False,
                          grid: Sequence[Sequence[Number]] | None = None) -> PLC:
    """The union of the grid cubes ``cells`` (cube (i,j,k) = origin + spacing [i,i+1]x...) as a
    PLC whose facets are the maximal edge-connected sets of coplanar boundary squares with
    the same outward normal, each a polygon with holes.

    ``grid`` (three increasing lists of coordinates, one per axis) makes the grid rectilinear
    instead: cell (i, j, k) is [grid[0][i], grid[0][i+1]] x [grid[1][j], grid[1][j+1]] x ...,
    which is how the families with a feature of size eps next to features of size 1 are
    built; ``spacing`` and ``origin`` are then ignored.

    Loop vertices that are a corner of no loop (interior points of a straight run) are
    dropped, except where another facet has a corner: so two facets meeting along a line
    share exactly the same edges (no T-junctions). ``require_manifold`` raises
    :class:`PinchError` if cubes meet at an edge or vertex only.
    """
    cs = set(cells)
    if not cs:
        raise ValueError("orthogonal_polyhedron: no cells")
    if require_manifold:
        bad = critical_configurations(cs)
        if bad:
            raise PinchError(f"orthogonal_polyhedron {name}: non-manifold {bad[0][0]} "
                             f"in the 2x2x2 block at {bad[0][1]} ({len(bad)} in all)")
    axes = _grid_axes(cs, spacing, origin, grid, name)
    planes: dict[tuple[int, int, int], set[tuple[int, int]]] = defaultdict(set)
    for c in cs:
        for axis in range(3):
            for s in (-1, 1):
                n = list(c)
                n[axis] += s
                if tuple(n) in cs:
                    continue
                u, v = (axis + 1) % 3, (axis + 2) % 3
                planes[(axis, c[axis] + (1 if s > 0 else 0), s)].add((c[u], c[v]))

    def lift(axis: int, level: int, uv: tuple[Fraction, Fraction]) -> Point3:
        p = [Fraction(0)] * 3
        p[axis] = Fraction(level)
        p[(axis + 1) % 3] = uv[0]
        p[(axis + 2) % 3] = uv[1]
        return (axes[0](p[0]), axes[1](p[1]), axes[2](p[2]))

    raw: list[tuple[list[list[Point3]], list[Point3]]] = []  # (loops, hole points)
    for key in sorted(planes):
        axis, level, s = key
        for comp in _components(planes[key]):
            loops, holes = [], []
            for loop in _trace_loops(comp):
                area = shoelace(loop)
                if area < 0:  # a hole: the cell right of its first edge is in the hole
                    (a0, a1), (b0, b1) = loop[0], loop[1]
                    du, dv = b0 - a0, b1 - a1
                    half = Fraction(1, 2)
                    cell = (half * (a0 + b0) + half * dv, half * (a1 + b1) - half * du)
                    holes.append(lift(axis, level, cell))
                pts = [lift(axis, level, (Fraction(p[0]), Fraction(p[1]))) for p in loop]
                loops.append(pts if s > 0 else pts[::-1])
            loops.sort(key=lambda lp: 0 if _is_outer(lp, axis, s) else 1)
            raw.append((loops, holes))

    # drop straight-run vertices that are a corner of no loop anywhere
    corners: set[Point3] = set()
    for loops, _ in raw:
        for lp in loops:
            m = len(lp)
            for i in range(m):
                p0, p1, p2 = lp[i - 1], lp[i], lp[(i + 1) % m]
                d1 = tuple(p1[k] - p0[k] for k in range(3))
                d2 = tuple(p2[k] - p1[k] for k in range(3))
                if _cross_nonzero(d1, d2):
                    corners.add(p1)
    builder = PLCBuilder()
    for loops, holes in raw:
        builder.facet([[p for p in lp if p in corners] for lp in loops], holes=holes)
    return builder.build(name)


def _grid_axes(cells: set[Cell], spacing: Number, origin: tuple[Number, Number, Number],
               grid: Sequence[Sequence[Number]] | None, name: str
               ) -> list[Callable[[Fraction], Fraction]]:
    """Per axis, the map from a grid index (an integer, or a half-integer for a hole point in
    the middle of a cell) to its coordinate: uniform (origin + spacing * t) or rectilinear."""
    if grid is None:
        h = Fraction(spacing)
        org = _f3(*origin)
        return [lambda t, o=org[a]: o + h * t for a in range(3)]
    if len(grid) != 3:
        raise ValueError(f"orthogonal_polyhedron {name}: grid needs 3 coordinate lists")
    out = []
    for a in range(3):
        g = [Fraction(x) for x in grid[a]]
        if any(g[i] >= g[i + 1] for i in range(len(g) - 1)):
            raise ValueError(f"orthogonal_polyhedron {name}: grid[{a}] is not increasing")
        lo, hi = min(c[a] for c in cells), max(c[a] for c in cells)
        if lo < 0 or hi + 1 >= len(g):
            raise ValueError(f"orthogonal_polyhedron {name}: cells span index {lo}..{hi + 1} "
                             f"on axis {a}, grid[{a}] has {len(g)} coordinates")

        def coord(t: Fraction, g: list[Fraction] = g) -> Fraction:
            i = math.floor(t)
            return g[i] if t == i else (g[i] + g[i + 1]) / 2
        out.append(coord)
    return out


def rectilinear_volume(cells: Iterable[Cell], grid: Sequence[Sequence[Number]]) -> Fraction:
    """The exact volume of the union of rectilinear grid cells (see ``orthogonal_polyhedron``)."""
    g = [[Fraction(x) for x in ax] for ax in grid]
    return sum(((g[0][i + 1] - g[0][i]) * (g[1][j + 1] - g[1][j]) * (g[2][k + 1] - g[2][k])
                for i, j, k in set(cells)), Fraction(0))


def _cross_nonzero(a: Sequence[Fraction], b: Sequence[Fraction]) -> bool:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0]) != (0, 0, 0)


def _is_outer(loop: Sequence[Point3], axis: int, s: int) -> bool:
    """True if the loop turns counterclockwise about the outward normal s * e_axis."""
    u, v = (axis + 1) % 3, (axis + 2) % 3
    return shoelace([(p[u], p[v]) for p in loop]) * s > 0


def l_shape_cells() -> list[Cell]:
    """Three unit cubes in an L, two layers high: (0,0), (1,0), (0,1) in the xy-plane."""
    return [(x, y, z) for x, y in ((0, 0), (1, 0), (0, 1)) for z in (0, 1)]


def stairs_cells(n: int = 3) -> list[Cell]:
    """A staircase of n steps, two cubes deep: the column at x = i is i + 1 cubes high."""
    return [(i, j, k) for i in range(n) for j in range(2) for k in range(i + 1)]


def frame_cells(n: int = 3, height: int = 1) -> list[Cell]:
    """An n x n square of cubes minus the centre ones (a square frame with a through-hole)."""
    return [(i, j, k) for i in range(n) for j in range(n) for k in range(height)
            if i in (0, n - 1) or j in (0, n - 1)]


def cross_cells() -> list[Cell]:
    """A 3D cross: the centre cube and its six face neighbours (seven cubes)."""
    return [(0, 0, 0), (1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)]


# --------------------------------------------------------------------------- prisms


def prism(outer: Sequence[Sequence[Number]], holes: Sequence[Sequence[Sequence[Number]]] = (),
          hole_points: Sequence[Sequence[Number]] = (), z0: Number = 0, z1: Number = 1,
          name: str = "prism") -> PLC:
    """The extrusion of a 2D polygon (outer loop counterclockwise, holes clockwise, one point
    inside each hole) between z0 and z1: two caps (polygons with holes, exactly planar since
    their z-coordinates are equal) and one vertical quad per polygon edge."""
    a, c = Fraction(z0), Fraction(z1)
    if not a < c:
        raise ValueError(f"prism {name}: need z0 < z1, got {z0}, {z1}")
    loops = [list(outer)] + [list(h) for h in holes]

    def at(z: Fraction, loop: Sequence[Sequence[Number]]) -> list[Point3]:
        return [_f3(p[0], p[1], z) for p in loop]

    b = PLCBuilder()
    b.facet([at(a, lp)[::-1] for lp in loops], holes=[_f3(p[0], p[1], a) for p in hole_points])
    b.facet([at(c, lp) for lp in loops], holes=[_f3(p[0], p[1], c) for p in hole_points])
    for lp in loops:
        for i in range(len(lp)):
            p, q = lp[i], lp[(i + 1) % len(lp)]
            b.facet([[_f3(p[0], p[1], a), _f3(q[0], q[1], a), _f3(q[0], q[1], c),
                      _f3(p[0], p[1], c)]])
    return b.build(name)


def plate_with_hole(n: int = 16, radius: float = 0.25, side: Number = 1,
                    thickness: Number = Fraction(1, 4), bits: int = DEFAULT_BITS) -> PLC:
    """A square plate [0, side]^2 x [0, thickness] with a through-hole: an n-gon of
    circumradius ``radius`` at the centre, vertices rounded to the 2**-bits grid."""
    c = Fraction(side) / 2
    hole = ngon(n, (c, c), radius, bits=bits)[::-1]
    return prism(rectangle_loop(0, 0, side, side), [hole], [(c, c)], 0, thickness,
                 name=f"plate_hole_{n}")


def plate_with_hole_volume(n: int = 16, radius: float = 0.25, side: Number = 1,
                           thickness: Number = Fraction(1, 4),
                           bits: int = DEFAULT_BITS) -> Fraction:
    c = Fraction(side) / 2
    return Fraction(thickness) * (Fraction(side) ** 2 - shoelace(ngon(n, (c, c), radius, bits=bits)))


def flange(n: int = 12, bolts: int = 4, bits: int = DEFAULT_BITS) -> PLC:
    """A square flange [0,2]^2 x [0,1/4] with a central n-gon bore of radius 1/2 and ``bolts``
    small 8-gon bolt holes (radius 1/16) on the corners' diagonals."""
    holes, pts = [ngon(n, (1, 1), 0.5, bits=bits)[::-1]], [(Fraction(1), Fraction(1))]
    corners = [(Fraction(1, 4), Fraction(1, 4)), (Fraction(7, 4), Fraction(1, 4)),
               (Fraction(7, 4), Fraction(7, 4)), (Fraction(1, 4), Fraction(7, 4))]
    for c in corners[:bolts]:
        holes.append(ngon(8, c, 1 / 16, bits=bits)[::-1])
        pts.append(c)
    return prism(rectangle_loop(0, 0, 2, 2), holes, pts, 0, Fraction(1, 4), name=f"flange_{n}")


def flange_volume(n: int = 12, bolts: int = 4, bits: int = DEFAULT_BITS) -> Fraction:
    corners = [(Fraction(1, 4), Fraction(1, 4)), (Fraction(7, 4), Fraction(1, 4)),
               (Fraction(7, 4), Fraction(7, 4)), (Fraction(1, 4), Fraction(7, 4))]
    area = Fraction(4) - shoelace(ngon(n, (1, 1), 0.5, bits=bits))
    for c in corners[:bolts]:
        area -= shoelace(ngon(8, c, 1 / 16, bits=bits))
    return area / 4


def thin_wedge(angle_deg: float = 5.0, height: Number = Fraction(1, 4),
               bits: int = DEFAULT_BITS) -> PLC:
    """A prism over a thin triangle: input angle of about ``angle_deg`` along the z-axis edge
    (two vertical facets meeting at a small dihedral angle)."""
    return prism(thin_wedge_loop(angle_deg, 1, bits), z1=height,
                 name=f"thin_wedge_{angle_deg:g}")


# --------------------------------------------------------------------------- slanted


def _polyhedron(name: str, pts: Sequence[Point3], faces: Sequence[Sequence[int]]) -> PLC:
    b = PLCBuilder()
    for f in faces:
        b.facet([[pts[i] for i in f]])
    return b.build(name)


def tetrahedron(scale: Number = 1) -> PLC:
    """The corner tetrahedron 0, s e_x, s e_y, s e_z: one facet on the slanted plane
    x + y + z = s. Volume s^3 / 6."""
    s = Fraction(scale)
    p = [_f3(0, 0, 0), _f3(s, 0, 0), _f3(0, s, 0), _f3(0, 0, s)]
    return _polyhedron("tetrahedron", p, [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)])


def octahedron(scale: Number = 1) -> PLC:
    """|x| + |y| + |z| <= s: eight triangles on slanted planes; its six vertices are
    cospherical. Volume 4 s^3 / 3."""
    s = Fraction(scale)
    p = [_f3(s, 0, 0), _f3(-s, 0, 0), _f3(0, s, 0), _f3(0, -s, 0), _f3(0, 0, s), _f3(0, 0, -s)]
    faces = []
    for xi in (0, 1):
        for yi in (2, 3):
            for zi in (4, 5):
                tri = [xi, yi, zi]
                # orient outward: the sign of the octant's (x y z) product
                sgn = (1 if xi == 0 else -1) * (1 if yi == 2 else -1) * (1 if zi == 4 else -1)
                faces.append(tri if sgn > 0 else tri[::-1])
    return _polyhedron("octahedron", p, faces)


def sheared_box(shear_xz: Number = Fraction(1, 2), shear_yz: Number = Fraction(1, 4)) -> PLC:
    """The unit cube under the shear (x, y, z) -> (x + a z, y + b z, z): a parallelepiped
    with four slanted quadrilateral facets, exactly planar (an affine image). Volume 1."""
    a, bb = Fraction(shear_xz), Fraction(shear_yz)
    cube = unit_cube()
    pts = [_f3(Fraction(x) + a * Fraction(z), Fraction(y) + bb * Fraction(z), z)
           for x, y, z in cube.vertices]
    return _polyhedron("sheared_box", pts, [list(f.polygons[0]) for f in cube.facets])


def ramp() -> PLC:
    """A wedge [0,1]^2 x [0, 1 - x/2]: a slanted quadrilateral top facet on x + 2z = 2
    (exactly planar, dyadic vertices), two trapezoids and three rectangles. Volume 3/4."""
    h = Fraction(1, 2)
    p = [_f3(0, 0, 0), _f3(1, 0, 0), _f3(1, 1, 0), _f3(0, 1, 0),
         _f3(0, 0, 1), _f3(1, 0, h), _f3(1, 1, h), _f3(0, 1, 1)]
    faces = [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (2, 3, 7, 6), (0, 4, 7, 3), (1, 2, 6, 5)]
    return _polyhedron("ramp", p, faces)


def spike(base: Number = Fraction(1, 64), length: Number = 1) -> PLC:
    """A needle: a tetrahedron with a tiny base triangle of legs ``base`` and an apex at
    distance ``length`` (small solid angle and small face angles at the apex)."""
    s, L = Fraction(base), Fraction(length)
    p = [_f3(0, 0, 0), _f3(s, 0, 0), _f3(0, s, 0), _f3(0, 0, L)]
    return _polyhedron("spike", p, [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)])


def sliver(height: Number = Fraction(1, 1024)) -> PLC:
    """A sliver tetrahedron: (+-1, 0, 0) and (0, +-1, h), four nearly cospherical, nearly
    coplanar vertices with two dihedral angles near 180 degrees. Volume 2h/3."""
    t = Fraction(height)
    p = [_f3(1, 0, 0), _f3(-1, 0, 0), _f3(0, 1, t), _f3(0, -1, t)]
    faces = [(0, 1, 2), (1, 0, 3), (0, 2, 3), (1, 3, 2)]
    return _polyhedron("sliver", p, faces)


def torus(n_major: int = 224, n_minor: int = 224, major: float = 2.0, minor: float = 1.0,
          bits: int = DEFAULT_BITS) -> PLC:
    """A closed triangulated torus around the z axis: an n_major x n_minor grid of quads on
    the surface, each split into two triangles (2 n_major n_minor facets; the default is
    100,352), every vertex rounded to the 2**-bits grid. A large valid surface for timing the
    validators (not in the catalogue: nothing about it is degenerate)."""
    q = float(2**bits)
    pts = []
    for i in range(n_major):
        u = 2 * math.pi * i / n_major
        for j in range(n_minor):
            v = 2 * math.pi * j / n_minor
            rr = major + minor * math.cos(v)
            pts.append([round(c * q) / q for c in (rr * math.cos(u), rr * math.sin(u),
                                                     minor * math.sin(v))])
    facets = []
    for i in range(n_major):
        for j in range(n_minor):
            a = i * n_minor + j
            b = ((i + 1) % n_major) * n_minor + j
            c = ((i + 1) % n_major) * n_minor + (j + 1) % n_minor
            d = i * n_minor + (j + 1) % n_minor
            facets.append(Facet(polygons=[np.array([a, b, c], dtype=np.int64)]))
            facets.append(Facet(polygons=[np.array([a, c, d], dtype=np.int64)]))
    return PLC(dim=3, vertices=np.array(pts, dtype=np.float64), facets=facets,
               name=f"torus_{n_major}x{n_minor}")

# --------------------------------------------------------------------------- affine images


def det3_int(m: Sequence[Sequence[int]]) -> int:
    """The determinant of an integer 3x3 matrix, exactly."""
    return (m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]))


def affine_image(plc: PLC, matrix: Sequence[Sequence[int]], scale: Number = 1,
                 shift: Sequence[Number] = (0, 0, 0), name: str | None = None) -> PLC:
    """The image of ``plc`` under x -> scale * matrix x + shift, computed exactly.

    ``matrix`` is an integer matrix with positive determinant, so facets stay exactly planar
    (an affine image of a plane is a plane), incidences are kept and outward orientations stay
    outward; volumes are multiplied by ``det(matrix) * scale**3``. Every image coordinate must
    be a double exactly (:class:`NotDyadicError` otherwise), which holds for dyadic inputs,
    integer matrices and dyadic ``scale`` and ``shift`` of moderate size."""
    m = [[int(v) for v in row] for row in matrix]
    if det3_int(m) <= 0:
        raise ValueError(f"affine_image: det {det3_int(m)} of {m} is not positive")
    sc = Fraction(scale)
    sh = [Fraction(v) for v in shift]

    def image(p: Sequence[float], what: str) -> tuple[float, float, float]:
        q = [Fraction(float(c)) for c in p]
        return tuple(exact_float(sc * sum(m[i][j] * q[j] for j in range(3)) + sh[i], what)
                     for i in range(3))  # type: ignore[return-value]

    out = copy.deepcopy(plc)
    out.vertices = np.array([image(v, "vertex") for v in plc.vertices],
                            dtype=np.float64).reshape(-1, 3)
    for f in out.facets:
        f.holes = np.array([image(h, "facet hole") for h in np.asarray(f.holes).reshape(-1, 3)],
                           dtype=np.float64).reshape(-1, 3)
    if plc.holes is not None:
        out.holes = np.array([image(h, "volume hole") for h in np.asarray(plc.holes).reshape(-1, 3)],
                             dtype=np.float64).reshape(-1, 3)
    for r in out.regions:
        r.point = np.array(image(r.point, "region point"), dtype=np.float64)
    out.name = name or f"{plc.name}_affine"
    return out


# --------------------------------------------------------------------------- features of size eps

# The families with one feature of size eps = 2**-k next to features of size 1, for the
# certification of Theorem 5.2 / Corollary 5.3 (``harness certify``): the measured constant
# max lfs / lfs_0 should stay bounded as eps shrinks for a pointwise optimal mesher. Each
# small feature is *local*: it meets the rest of the input along a segment or at a point, never
# over an area, so a mesh graded to lfs has O(1/eps) vertices (along a segment) or
# O(log 1/eps) (at a point) and k = 10 stays meshable; two parallel facets eps apart over an
# area would need ~eps^-2 vertices.

EPS_KS = tuple(range(1, 11))


def eps_of(k: int) -> Fraction:
    """eps = 2**-k, exactly."""
    if not 0 <= k <= 40:
        raise ValueError(f"eps family: k = {k} outside 0..40")
    return Fraction(1, 1 << k)


def gap_boxes(k: int = 4) -> PLC:
    """Two unit cubes A = [0,1]^3 and B = [1+eps, 2+eps] x [1,2] x [0,1], eps = 2**-k: a
    narrow gap of width eps between the parallel edges {x = 1, y = 1} of A and
    {x = 1 + eps, y = 1} of B (the distance between the boxes is exactly eps, attained along
    that segment only); the faces y = 1, z = 0 and z = 1 of A and B are coplanar."""
    e = eps_of(k)
    b = PLCBuilder()
    _box_facets(b, _f3(0, 0, 0), _f3(1, 1, 1))
    _box_facets(b, _f3(1 + e, 1, 0), _f3(2 + e, 2, 1))
    return b.build(f"gap_boxes_{k}")


def thin_slot_depth(k: int) -> Fraction:
    return min(Fraction(1, 2), 4 * eps_of(k))


def thin_slot_grid(k: int) -> tuple[list[Fraction], list[Fraction], list[Fraction]]:
    e, d, h = eps_of(k), thin_slot_depth(k), Fraction(1, 2)
    return ([Fraction(0), h - e / 2, h + e / 2, Fraction(1)],
            [Fraction(0), Fraction(1, 4), Fraction(3, 4), Fraction(1)],
            [Fraction(0), 1 - d, Fraction(1)])


def thin_slot(k: int = 4) -> PLC:
    """The unit cube with a slot of width eps = 2**-k, length 1/2 and depth min(1/2, 4 eps)
    cut into its top face: the box [1/2 - eps/2, 1/2 + eps/2] x [1/4, 3/4] x [1 - d, 1]
    removed (two walls eps apart, six reflex edges)."""
    cells = [c for c in itertools.product(range(3), range(3), range(2)) if c != (1, 1, 1)]
    return orthogonal_polyhedron(cells, grid=thin_slot_grid(k), name=f"thin_slot_{k}")


def short_edge_loop(k: int) -> list[Point2]:
    e = eps_of(k)
    one, zero = Fraction(1), Fraction(0)
    return [(zero, zero), (one, zero), (one, one - e), (one - e, one), (zero, one)]


def short_edge(k: int = 4) -> PLC:
    """The unit cube with its vertical edge at x = y = 1 chamfered: the prism over the
    pentagon (0,0), (1,0), (1,1-eps), (1-eps,1), (0,1), eps = 2**-k. Its short edges
    (1, 1-eps, z)-(1-eps, 1, z) have length eps sqrt 2; the chamfer facet is a rectangle
    eps sqrt 2 by 1. Angles 90 and 135 degrees (inside Theorem 5.2)."""
    return prism(short_edge_loop(k), name=f"short_edge_{k}")


def small_step_grid(k: int) -> tuple[list[Fraction], list[Fraction], list[Fraction]]:
    return ([Fraction(0), Fraction(1, 2), Fraction(1)], [Fraction(0), Fraction(1)],
            [Fraction(0), Fraction(1), 1 + eps_of(k)])


SMALL_STEP_CELLS: tuple[Cell, ...] = ((0, 0, 0), (1, 0, 0), (1, 0, 1))


def small_step(k: int = 4) -> PLC:
    """The unit cube with the half x >= 1/2 of its top face raised by eps = 2**-k: a step of
    height eps (a facet eps by 1 at x = 1/2) across the top, one reflex edge beside it."""
    return orthogonal_polyhedron(SMALL_STEP_CELLS, grid=small_step_grid(k),
                                 name=f"small_step_{k}")


def corner_notch_grid(k: int) -> tuple[list[Fraction], list[Fraction], list[Fraction]]:
    g = [Fraction(0), 1 - eps_of(k), Fraction(1)]
    return (g, list(g), list(g))


def corner_notch(k: int = 4) -> PLC:
    """The unit cube minus the cube [1-eps, 1]^3, eps = 2**-k: nine edges of length eps and a
    reflex vertex at a corner (a small feature meeting the rest at a point)."""
    cells = [c for c in itertools.product(range(2), repeat=3) if c != (1, 1, 1)]
    return orthogonal_polyhedron(cells, grid=corner_notch_grid(k), name=f"corner_notch_{k}")


def vertex_near_facet(k: int = 4) -> PLC:
    """The unit cube with a free input vertex at (1/2, 1/2, 1 - eps), eps = 2**-k, below the
    centre of its top facet: lfs at that vertex is exactly eps."""
    b = PLCBuilder()
    _box_facets(b, _f3(0, 0, 0), _f3(1, 1, 1))
    b.vertex(_f3(Fraction(1, 2), Fraction(1, 2), 1 - eps_of(k)))
    return b.build(f"vertex_near_facet_{k}")


def needle(k: int = 4) -> PLC:
    """:func:`spike` with a base of legs eps = 2**-k and length 1: face angles of about eps
    radians at the apex, so the family lies *outside* Theorem 5.2's hypotheses (a contrast
    to the others, which all satisfy them)."""
    plc = spike(eps_of(k), 1)
    plc.name = f"needle_{k}"
    return plc


@dataclass(frozen=True)
class EpsFamily:
    """A family with a feature of size eps = 2**-k: ``build(k)``, the exact volume
    ``volume(k)``, what the small feature is, and whether every member satisfies Theorem
    5.2's angle hypotheses (``theorem_5_2``; :func:`harness.validate.validate` decides it,
    and the tests check that it agrees for k = 1..10)."""

    name: str
    build: Callable[[int], PLC]
    volume: Callable[[int], Fraction]
    feature: str
    contact: str  # how the small feature meets the rest: "segment" or "point"
    theorem_5_2: bool = True


EPS_FAMILIES: dict[str, EpsFamily] = {f.name: f for f in (
    EpsFamily("gap_boxes", gap_boxes, lambda k: Fraction(2),
              "gap of width eps between two boxes (parallel edges eps apart)", "segment"),
    EpsFamily("thin_slot", thin_slot,
              lambda k: 1 - eps_of(k) * Fraction(1, 2) * thin_slot_depth(k),
              "slot of width eps, length 1/2, depth min(1/2, 4 eps)", "segment"),
    EpsFamily("short_edge", short_edge, lambda k: 1 - eps_of(k) ** 2 / 2,
              "chamfer: short edges of length eps sqrt 2, a facet eps sqrt 2 wide", "segment"),
    EpsFamily("small_step", small_step, lambda k: 1 + eps_of(k) / 2,
              "step of height eps across the top facet", "segment"),
    EpsFamily("corner_notch", corner_notch, lambda k: 1 - eps_of(k) ** 3,
              "corner notch: edges of length eps around a reflex vertex", "point"),
    EpsFamily("vertex_near_facet", vertex_near_facet, lambda k: Fraction(1),
              "free input vertex at distance eps below a facet", "point"),
    EpsFamily("needle", needle, lambda k: eps_of(k) ** 2 / 6,
              "needle tetrahedron, base legs eps (small angles: outside Theorem 5.2)", "segment",
              theorem_5_2=False),
)}


def eps_cases(ks: Iterable[int] = EPS_KS, slow_ks: Iterable[int] = ()) -> list[FamilyCase]:
    """The members (family, k) of the eps families as catalogue records; members with k in
    ``slow_ks`` are tagged ``slow`` (``harness run`` leaves them out unless ``--slow``)."""
    out = []
    slow = set(slow_ks)
    for fam in EPS_FAMILIES.values():
        for k in ks:
            out.append(FamilyCase(f"{fam.name}_{k}", 3, functools.partial(fam.build, k),
                                  fam.volume(k), options="-pq2.0" + (" slow" if k in slow else ""),
                                  reason=f"{fam.feature}, eps = 2^-{k}"))
    return out


# --------------------------------------------------------------------------- catalogue


def catalogue() -> list[FamilyCase]:
    """Every deterministic 3D family member written to ``corpus/families/``."""
    from harness.generators import perturb

    q = "-pq2.0"
    F = Fraction
    cases = [
        FamilyCase("cube", 3, unit_cube, F(1), options=q, reason="unit cube: 8 cospherical corners"),
        FamilyCase("box_4x1x1_4", 3, lambda: box(4, 1, F(1, 4), name="box_4x1x1_4"), F(1),
                   options=q, reason="flat elongated box"),
        FamilyCase("cube_minus_pyramid", 3, cube_minus_pyramid, F(23, 24), options=q,
                   reason="paper Figure 8: top facet is a square annulus"),
        FamilyCase("annulus_slab", 3, annulus_slab, F(1, 4), options=q,
                   reason="top facet with a square hole, filled by a second facet"),
        FamilyCase("cospherical_9", 3, cospherical_points,
                   (2 * cospherical_half_side(9)) ** 3, options=q,
                   reason=f"{len(pythagorean_quadruples(9))} exactly cospherical free vertices"),
        FamilyCase("cospherical_27", 3, lambda: cospherical_points(27),
                   (2 * cospherical_half_side(27)) ** 3, options=q,
                   reason=f"{len(pythagorean_quadruples(27))} exactly cospherical free vertices"),
        FamilyCase("l_shape", 3, lambda: orthogonal_polyhedron(l_shape_cells(), name="l_shape"),
                   F(6), options=q, reason="reflex edge (dihedral 270 degrees)"),
        FamilyCase("stairs_3", 3, lambda: orthogonal_polyhedron(stairs_cells(3), name="stairs_3"),
                   F(12), options=q, reason="staircase: many reflex edges"),
        FamilyCase("frame_3", 3, lambda: orthogonal_polyhedron(frame_cells(3), name="frame_3"),
                   F(8), options=q, reason="square frame: annulus facets, genus 1"),
        FamilyCase("cross", 3, lambda: orthogonal_polyhedron(cross_cells(), name="cross"),
                   F(7), options=q, reason="3D cross: reflex edges and vertices"),
        FamilyCase("plate_hole_16", 3, plate_with_hole, plate_with_hole_volume(), options=q,
                   reason="mechanical part: plate with a rounded 16-gon through-hole"),
        FamilyCase("flange_12", 3, flange, flange_volume(), options=q,
                   reason="mechanical part: bore and four bolt holes"),
        FamilyCase("tetrahedron", 3, tetrahedron, F(1, 6), options=q,
                   reason="slanted facet on x + y + z = 1"),
        FamilyCase("octahedron", 3, octahedron, F(4, 3), options=q,
                   reason="eight slanted facets, cospherical vertices"),
        FamilyCase("sheared_box", 3, sheared_box, F(1), options=q,
                   reason="slanted planar quadrilateral facets"),
        FamilyCase("ramp", 3, ramp, F(3, 4), options=q, reason="slanted quad on x + 2z = 2"),
        FamilyCase("thin_wedge_5", 3, thin_wedge,
                   F(1, 4) * abs(shoelace(thin_wedge_loop(5.0))), options=q,
                   reason="dihedral angle of about 5 degrees (outside Theorem 5.2)"),
        FamilyCase("thin_wedge_10", 3, lambda: thin_wedge(10.0),
                   F(1, 4) * abs(shoelace(thin_wedge_loop(10.0))), options=q,
                   reason="dihedral angle of about 10 degrees (outside Theorem 5.2)"),
        FamilyCase("thin_wedge_1", 3, lambda: thin_wedge(1.0),
                   F(1, 4) * abs(shoelace(thin_wedge_loop(1.0))), options=q,
                   reason="dihedral angle of about 1 degree (outside Theorem 5.2)"),
        FamilyCase("spike", 3, spike, F(1, 64) ** 2 / 6, options=q,
                   reason="needle tetrahedron: tiny face angles at the apex"),
        FamilyCase("sliver", 3, sliver, F(2, 3 * 1024), options=q,
                   reason="sliver tetrahedron of height 2^-10"),
        FamilyCase("octahedron_nudged", 3, lambda: perturb.nudge_at(octahedron(), (0, 0, 1), 2, 1),
                   None, options=q,
                   reason="octahedron apex moved up one ulp: near-cospherical, still valid"),
        FamilyCase("cospherical_9_nudged", 3,
                   lambda: perturb.nudge_at(cospherical_points(9), (0.125, 0.125, 0.0625), 0, 1),
                   None, options=q,
                   reason="one of 30 cospherical points moved one ulp off the sphere"),
        FamilyCase("cube_nudged", 3, lambda: perturb.nudge_at(unit_cube(), (1, 1, 1), 0, 1),
                   None, expected="error:NonPlanarFacetError", options="-p",
                   reason="corner (1,1,1) moved one ulp in x: the facet x = 1 is not planar"),
    ]
    for k in (2, 4):
        cases.append(FamilyCase(f"cube_grid_{k}", 3, functools.partial(cube_grid, k), F(1),
                                options=q,
                                reason=f"{k}^3 cubes sharing internal facets, one region each"))
    cases.append(FamilyCase("cube_grid_3", 3, functools.partial(cube_grid, 3, 3), F(27),
                            options=q, reason="3^3 unit cubes sharing internal facets"))
    # two members of each eps family (all ten are in harness certify): k = 3, and k = 10,
    # whose graded meshes are large enough to be tagged slow
    cases += eps_cases((3, 10), slow_ks=(10,))
    return cases
