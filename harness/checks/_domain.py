"""The exact geometry of a PLC's domain: 2D area, facet regions, 3D enclosed volume.

Owns: :class:`PLCGeometry` (built once per PLC in a common exact frame with the mesh) and
:class:`FacetGeom` (one facet: its plane, projection axis and exact planar region).

Semantics (Triangle's and TetGen's): in 2D the segments cut the plane into faces, the domain
is every bounded face not containing a hole point. A 3D facet is the same construction in
its plane (its polygons' edges and its hole points). The 3D domain is computed with the
divergence theorem: facet regions are oriented so that their boundary chains cancel along
every edge (which requires each edge to lie on exactly two facet boundaries: a closed,
orientable surface without internal facets; otherwise the volume is reported as undefined);
each connected surface encloses the volume of its cone sums; surfaces nest, and a hole point
removes the part of the innermost surface containing it. Point-in-surface uses exact ray
casting along fixed integer directions, retried when the ray meets an edge or lies in a plane.

Dangling facets (a facet with an edge on no other facet's boundary, found repeatedly: removing
one may leave another dangling) bound no volume: they are set aside before the divergence
theorem, and each is then classified by a point of its open region: inside the domain (an
internal facet, which a conforming mesh must contain) or outside it (the exterior or a volume
hole on both sides: TetGen and incremesh remove it with the cells around it),
:attr:`PLCGeometry.exterior_facets`.
"""

from __future__ import annotations

from collections import defaultdict
from fractions import Fraction

import numpy as np

from ._filters import BoxIndex, plane_candidates
from ._planar import DomainError, PlanarRegion, edge_chains
from .bulk import ExactPoints

__all__ = ["DomainError", "FacetGeom", "PLCGeometry"]

# Fixed ray directions for exact point-in-surface tests (odd, unrelated integers so that a
# ray rarely meets an edge; a degenerate ray is detected exactly and the next one is used).
_RAYS = [
    (1000003, 7919, 104729),
    (-99991, 1000033, 15485863),
    (7727, -1299709, 1000037),
    (104723, 611953, -1000039),
    (-1000081, -32452843, 7933),
    (49979687, 1000099, -86028121),
]


def _cross(a: list[int], b: list[int]) -> list[int]:
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def _dot(a: list[int], b: list[int]) -> int:
    return sum(x * y for x, y in zip(a, b))


class FacetGeom:
    """One 3D facet: plane through vertex ``origin`` with integer normal ``normal``; projected
    by dropping coordinate ``axis``; ``region`` is the exact planar region (local vertex ids,
    ``verts[local] = global``). ``sigma`` = +1 if a counterclockwise projected cycle turns
    positively about ``normal``."""

    def __init__(self, index: int, pts: np.ndarray, polygons: list[np.ndarray],
                 chains: dict[tuple[int, int], list[int]], holes: np.ndarray) -> None:
        self.index = index
        loops = [np.asarray(p, dtype=np.int64).ravel() for p in polygons]
        ids = sorted({int(v) for p in loops for v in p})
        if len(ids) < 3:
            raise DomainError(f"facet {index} has fewer than 3 vertices")
        edges: list[tuple[int, int]] = []
        for p in loops:
            if len(p) == 2:
                edges.append((int(p[0]), int(p[1])))
            elif len(p) >= 3:
                edges += [(int(p[i]), int(p[(i + 1) % len(p)])) for i in range(len(p))]
        pieces: list[tuple[int, int]] = []
        for u, v in edges:
            ch = chains.get((min(u, v), max(u, v)), [min(u, v), max(u, v)])
            pieces += list(zip(ch[:-1], ch[1:]))
        ids = sorted(set(ids) | {w for e in pieces for w in e})
        a = [int(x) for x in pts[ids[0]]]
        normal = None
        for j in ids[1:]:
            b = [int(x) - y for x, y in zip(pts[j], a)]
            for k in ids[2:]:
                c = [int(x) - y for x, y in zip(pts[k], a)]
                nrm = _cross(b, c)
                if any(nrm):
                    normal = nrm
                    break
            if normal is not None:
                break
        if normal is None:
            raise DomainError(f"facet {index}: all vertices are collinear")
        for j in ids:
            if _dot(normal, [int(x) - y for x, y in zip(pts[j], a)]) != 0:
                raise DomainError(f"facet {index}: vertex {j} is not in the facet's plane")
        self.origin = ids[0]
        self.origin_pt = a
        self.normal = normal
        self.axis = int(np.argmax([abs(x) for x in normal]))
        s_axis = (1, -1, 1)[self.axis]
        self.sigma = s_axis * (1 if normal[self.axis] > 0 else -1)
        self.keep = [k for k in range(3) if k != self.axis]
        self.verts = np.asarray(ids, dtype=np.int64)
        local = {g: i for i, g in enumerate(ids)}
        p2 = pts[self.verts][:, self.keep]
        le = np.asarray([(local[u], local[v]) for u, v in pieces], dtype=np.int64).reshape(-1, 2)
        h2 = None
        if holes is not None and len(holes):
            # A hole point names the polygon it falls in along the facet's axis (its projection,
            # as TetGen and incremesh read it): a rounded point beside a slanted plane is fine.
            h2 = holes[:, self.keep]
        self.region = PlanarRegion(p2, le, h2)
        self.edges_global = self.verts[self.region.edges] if len(self.region.edges) else le

    def area2_projected(self) -> int:
        """Twice the projected area (frame units squared)."""
        return int(self.region.area2)

    def area_sq_factor(self) -> Fraction:
        """true area = projected area * |normal| / |normal[axis]|; returns (|n|/|n_axis|)^2."""
        n = self.normal
        return Fraction(_dot(n, n), n[self.axis] ** 2)

    def on_plane(self, x: np.ndarray, s: object = 1) -> np.ndarray:
        """Mask: points x/s (object ints (k, 3)) lie exactly in the facet's plane."""
        x = np.asarray(x, dtype=object).reshape(-1, 3)
        n, a = self.normal, self.origin_pt
        val = (x[:, 0] - a[0] * s) * n[0] + (x[:, 1] - a[1] * s) * n[1] + (x[:, 2] - a[2] * s) * n[2]
        return np.asarray(val == 0, dtype=bool)

    def members(self, ints: np.ndarray, floats: np.ndarray, index: BoxIndex,
                plc_floats: np.ndarray) -> np.ndarray:
        """Sorted ids of the points lying exactly in the closed facet region.

        ``ints`` (k, 3) are exact numerators in the facet's frame, ``floats`` their correctly
        rounded values, ``index`` a :class:`BoxIndex` over ``floats`` and ``plc_floats`` the
        correctly rounded PLC vertices. Candidates: the box of the facet's vertices (the
        closed region lies in their convex hull; no margin, by the monotonicity of rounding),
        then the proven plane filter; both are in :mod:`harness.checks._filters`. The exact
        plane and region tests decide."""
        fv = plc_floats[self.verts]
        cand = index.query(fv.min(axis=0), fv.max(axis=0))
        if len(cand):
            cand = cand[plane_candidates(floats[cand], plc_floats[self.origin], self.normal)]
        if len(cand):
            cand = cand[self.contains(ints[cand], 1, closed=True)]
        return cand

    def contains(self, x: np.ndarray, s: object = 1, closed: bool = True) -> np.ndarray:
        """Mask: points x/s are in the (closed or open) facet region."""
        x = np.asarray(x, dtype=object).reshape(-1, 3)
        res = np.zeros(len(x), dtype=bool)
        onp = np.nonzero(self.on_plane(x, s))[0]
        if len(onp):
            res[onp] = self.region.contains(x[onp][:, self.keep], s, closed=closed)
        return res

    def chain3d(self) -> dict[tuple[int, int], int]:
        """Boundary chain of the region in global ids, oriented counterclockwise in projection."""
        out = {}
        for (u, v), c in self.region.boundary_chain().items():
            gu, gv = int(self.verts[u]), int(self.verts[v])
            if gu < gv:
                out[(gu, gv)] = c
            else:
                out[(gv, gu)] = -c
        return out


class PLCGeometry:
    """Exact geometry of ``plc`` whose vertices are ``pts`` (frame numerators, denominator D).

    ``holes`` (h, dim) and ``facet_holes`` (list of (h_f, 3)) are in the same frame.
    """

    def __init__(self, plc: object, pts: ExactPoints, holes: np.ndarray,
                 facet_holes: list[np.ndarray] | None = None) -> None:
        self.plc = plc
        self.dim = int(plc.dim)  # type: ignore[attr-defined]
        self.pts = pts
        self.D = pts.denom
        self.approx = np.asarray(plc.vertices, dtype=np.float64)  # type: ignore[attr-defined]
        self.holes = holes
        self.edges = plc.all_edges()  # type: ignore[attr-defined]
        self.chains = edge_chains(pts.ints, self.approx, self.edges)
        self._region2d: PlanarRegion | None = None
        self._facets: list[FacetGeom] | None = None
        self._facet_holes = facet_holes or []
        self._volume: tuple[Fraction | None, str] | None = None

    # ----------------------------------------------------------------- 2D

    @property
    def region2d(self) -> PlanarRegion:
        if self._region2d is None:
            pieces = [
                (min(u, v), max(u, v))
                for ch in self.chains.values()
                for u, v in zip(ch[:-1], ch[1:])
            ]
            e = np.asarray(pieces, dtype=np.int64).reshape(-1, 2)
            self._region2d = PlanarRegion(self.pts.ints, e, self.holes)
        return self._region2d

    def area(self) -> Fraction:
        """Exact area of the 2D domain."""
        return Fraction(self.region2d.area2, 2 * self.D * self.D)

    # ----------------------------------------------------------------- 3D

    @property
    def facets(self) -> list[FacetGeom]:
        if self._facets is None:
            out = []
            for fi, f in enumerate(self.plc.facets):  # type: ignore[attr-defined]
                hs = self._facet_holes[fi] if fi < len(self._facet_holes) else None
                out.append(FacetGeom(fi, self.pts.ints, f.polygons, self.chains, hs))
            self._facets = out
        return self._facets

    def facet_area(self, fi: int) -> tuple[Fraction, Fraction]:
        """(projected area, squared ratio true/projected) of facet ``fi``, exact."""
        f = self.facets[fi]
        return Fraction(f.area2_projected(), 2 * self.D * self.D), f.area_sq_factor()

    def _cone6(self, f: FacetGeom, chain: dict[tuple[int, int], int]) -> int:
        """6 x (signed volume of the cone from the origin over the facet region), D^3 units."""
        o = f.origin_pt
        tot = 0
        for (u, v), c in chain.items():
            pu = [int(x) for x in self.pts.ints[u]]
            pv = [int(x) for x in self.pts.ints[v]]
            tot += c * _dot(o, _cross(pu, pv))
        return tot

    def volume(self) -> tuple[Fraction | None, str]:
        """Exact volume of the 3D domain, or (None, reason) when it is not defined."""
        if self._volume is None:
            try:
                self._volume = self._compute_volume()
            except DomainError as exc:
                self._volume = (None, str(exc))
        return self._volume

    def _compute_volume(self) -> tuple[Fraction | None, str]:
        facets = self.facets
        if not facets:
            return None, "the PLC has no facets"
        chains = [f.chain3d() for f in facets]
        dangling = self._dangling(chains)
        by_edge: dict[tuple[int, int], list[tuple[int, int]]] = defaultdict(list)
        for fi, ch in enumerate(chains):
            if fi in dangling:
                continue
            for e, c in ch.items():
                by_edge[e].append((fi, c))
        if dangling and not by_edge:
            count: dict[tuple[int, int], int] = defaultdict(int)
            for ch in chains:
                for e in ch:
                    count[e] += 1
            e = min(e for e, c in count.items() if c == 1)
            return None, (f"edge {e} lies on 1 facet boundary (an open surface): set aside "
                          "with the facets it leaves dangling, no facet is left to enclose a "
                          "volume")
        for e, lst in by_edge.items():
            if len(lst) != 2 or any(abs(c) != 1 for _, c in lst):
                return None, (
                    f"edge {e} lies on {len(lst)} facet boundaries (open surface or internal "
                    "facets): the enclosed volume is not defined by the divergence theorem"
                )
        orient = [0] * len(facets)
        comp = [-1] * len(facets)
        comps: list[list[int]] = []
        for start in range(len(facets)):
            if orient[start] or not chains[start] or start in dangling:
                continue
            orient[start] = 1
            comp[start] = len(comps)
            members = [start]
            stack = [start]
            while stack:
                fi = stack.pop()
                for e, c in chains[fi].items():
                    for gj, cg in by_edge[e]:
                        if gj == fi:
                            continue
                        want = -orient[fi] * c * cg  # orient[g] * cg = -orient[f] * c
                        if orient[gj] == 0:
                            orient[gj] = want
                            comp[gj] = comp[start]
                            members.append(gj)
                            stack.append(gj)
                        elif orient[gj] != want:
                            return None, f"facets {fi} and {gj}: the surface is not orientable"
            comps.append(members)
        vol6 = []
        for k, members in enumerate(comps):
            v = sum(orient[fi] * self._cone6(facets[fi], chains[fi]) for fi in members)
            if v == 0:
                return None, f"surface {k} (facets {members[:5]}...) encloses zero volume"
            if v < 0:
                for fi in members:
                    orient[fi] = -orient[fi]
                v = -v
            vol6.append(v)
        self.orient = orient
        self.components = comps
        self.component_vol6 = vol6
        # nesting: parent of each component = innermost other component containing it
        parent = []
        for k, members in enumerate(comps):
            verts = sorted({w for fi in members for e in chains[fi] for w in e})
            par = -1
            found = False
            for v in verts:
                try:
                    p = np.asarray([self.pts.ints[v]], dtype=object)
                    par = self._innermost_component(p, 1, exclude=k)
                    found = True
                    break
                except _OnSurface:
                    continue
            if not found:
                return None, f"surface {k} touches another surface at all its vertices"
            parent.append(par)
        holed = set()
        for hi, h in enumerate(self.holes):
            try:
                c = self._innermost_component(np.asarray([h], dtype=object), 1, exclude=-1)
            except _OnSurface:
                raise DomainError(f"hole point {hi} lies on a facet") from None
            if c >= 0:
                holed.add(c)
        self.parent = parent
        self.holed = holed
        exterior = set()
        for fi in sorted(dangling):
            p, sc = self._open_point(facets[fi])
            try:
                c = self._innermost_component(p, sc, exclude=-1)
            except _OnSurface:
                raise DomainError(f"dangling facet {fi} meets another facet inside its "
                                  "region") from None
            if c < 0 or c in holed:
                exterior.add(fi)
        self.dangling = dangling
        self.exterior = exterior
        total6 = 0
        for k in range(len(comps)):
            if k in holed:
                continue
            total6 += vol6[k] - sum(vol6[j] for j in range(len(comps)) if parent[j] == k)
        return Fraction(total6, 6 * self.D**3), ""

    @property
    def exterior_facets(self) -> frozenset[int]:
        """The facets the exact domain proves outside it (dangling facets with the exterior or
        a volume hole on both sides); empty when the volume is not defined (nothing proven)."""
        if self.dim != 3 or self.volume()[0] is None:
            return frozenset()
        return frozenset(self.exterior)

    @staticmethod
    def _dangling(chains: list[dict[tuple[int, int], int]]) -> set[int]:
        """Facets with a boundary edge on no other remaining facet's boundary, repeatedly."""
        users: dict[tuple[int, int], set[int]] = defaultdict(set)
        for fi, ch in enumerate(chains):
            for e in ch:
                users[e].add(fi)
        out: set[int] = set()
        todo = [fi for fi, ch in enumerate(chains) if any(len(users[e]) == 1 for e in ch)]
        while todo:
            fi = todo.pop()
            if fi in out:
                continue
            out.add(fi)
            for e in chains[fi]:
                users[e].discard(fi)
                if len(users[e]) == 1:
                    (gj,) = users[e]
                    if gj not in out:
                        todo.append(gj)
        return out

    def _open_point(self, f: FacetGeom) -> tuple[np.ndarray, int]:
        """A point p/s (exact integers, (1, 3) object array) of the facet's open region: from
        the midpoint of a boundary edge towards a vertex on the region's side, halving the step
        until the exact region test says it is inside (near the midpoint of a boundary edge the
        region is a half-disc: no other edge passes through it in a valid PLC)."""
        P = self.pts.ints
        keep = list(f.keep)
        for (u, v), c in sorted(f.chain3d().items()):
            if c == 0:
                continue
            a, b = (u, v) if c > 0 else (v, u)  # the region lies to the left of a -> b
            pa, pb = [int(x) for x in P[a]], [int(x) for x in P[b]]
            m2 = [x + y for x, y in zip(pa, pb)]  # 2 * midpoint
            for w in sorted({int(x) for x in f.verts}):
                pw = [int(x) for x in P[w]]
                # w strictly left of a -> b in the projection (the chain is counterclockwise)
                ax, ay = pa[keep[0]], pa[keep[1]]
                cr = ((pb[keep[0]] - ax) * (pw[keep[1]] - ay)
                      - (pb[keep[1]] - ay) * (pw[keep[0]] - ax))
                if cr <= 0:
                    continue
                for k in range(1, 200):
                    # p = m + 2^-k (w - m), as numerators over s = 2^(k+1)
                    s = 1 << (k + 1)
                    x = [mi * ((1 << k) - 1) + 2 * wi for mi, wi in zip(m2, pw)]
                    q = np.asarray([x], dtype=object)
                    if f.contains(q, s, closed=False)[0]:
                        return q, s
                break
        raise DomainError(f"facet {f.index}: no point of its open region found")

    def _innermost_component(self, p: np.ndarray, s: int, exclude: int) -> int:
        best, best_v = -1, None
        for k, members in enumerate(self.components):
            if k == exclude:
                continue
            smaller = best_v is None or self.component_vol6[k] < best_v
            if smaller and self._winding(p, s, members) != 0:
                best, best_v = k, self.component_vol6[k]
        return best

    def _winding(self, p: np.ndarray, s: int, members: list[int]) -> int:
        """Winding number of the point p/s about the oriented surface made of ``members``."""
        P = [int(x) for x in p[0]]
        for r in _RAYS:
            total = 0
            degenerate = False
            for fi in members:
                f = self.facets[fi]
                n = f.normal
                o = [x * s for x in f.origin_pt]
                nr = _dot(n, list(r))
                off = _dot(n, [oi - pi for oi, pi in zip(o, P)])  # n.(o - p), scale s
                if nr == 0:
                    if off == 0:
                        if f.contains(np.asarray([P], dtype=object), s)[0]:
                            raise _OnSurface
                        degenerate = True  # ray lies in the plane: retry
                        break
                    continue
                if off == 0:
                    if f.contains(np.asarray([P], dtype=object), s)[0]:
                        raise _OnSurface
                    continue
                tn, td = off, nr
                if (tn > 0) != (td > 0):
                    continue  # t < 0: behind the point
                if td < 0:
                    tn, td = -tn, -td
                x = [pi * td + tn * ri for pi, ri in zip(P, r)]  # exact point, scale s*td
                sc = s * td
                q = np.asarray([[x[k] for k in f.keep]], dtype=object)
                if f.region.on_edges(q, sc)[0]:
                    degenerate = True
                    break
                if f.region.contains(q, sc, closed=False)[0]:
                    sgn = 1 if nr * f.sigma * self.orient[fi] > 0 else -1
                    total += sgn
            if not degenerate:
                return total
        raise DomainError("point-in-surface test degenerate along every fixed ray")


class _OnSurface(Exception):
    pass
