"""Shared, lazily computed facts about one (mesh, PLC) pair, so that run_all computes each once.

Owns: :class:`CheckContext` (the exact frame common to mesh and PLC; mesh topology: facets of
cells with their induced orientations, edges, vertex adjacency; exact cell orientation
determinants; the PLC's exact geometry; which mesh vertex is each PLC vertex; the chain of
mesh edges covering each input edge; the mesh triangles lying on each input facet) and
:class:`MeshFormatError` (a malformed mesh: wrong shapes, ids out of range).

Every geometric fact here is exact (integer numerators over one common denominator, see
:mod:`harness.checks.bulk`); floats only select candidates, with the proven bounds of
:mod:`harness.checks._filters`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

import numpy as np

from ._domain import PLCGeometry
from ._filters import BoxIndex
from .bulk import (
    ExactPoints,
    exact_frame,
    mesh_source,
    orient2d_dets,
    orient3d_dets,
    signs,
    to_float,
    unit_vector,
)

__all__ = ["CheckContext", "MeshFormatError", "get_context"]

U = 2.0**-53  # unit roundoff of float64


class MeshFormatError(ValueError):
    """The mesh is malformed (shape, dimension, vertex id out of range, non-finite vertex)."""


def _unique_rows(rows: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """np.unique(rows, axis=0, return_inverse, return_counts) for sorted int rows, fast."""
    k = rows.shape[1]
    bits = max(int(n).bit_length(), 1)
    if bits * k <= 63:
        key = np.zeros(len(rows), dtype=np.int64)
        for j in range(k):
            key = (key << bits) | rows[:, j]
        _, first, inv, cnt = np.unique(key, return_index=True, return_inverse=True, return_counts=True)
        return rows[first], inv.ravel(), cnt
    u, inv, cnt = np.unique(rows, axis=0, return_inverse=True, return_counts=True)
    return u, inv.ravel(), cnt


@dataclass
class Topology:
    facets: np.ndarray  # (F, d) sorted vertex ids of the cells' facets (edges in 2D, triangles in 3D)
    cell_facet: np.ndarray  # (m, d+1) facet id opposite each local vertex
    facet_sign: np.ndarray  # (m, d+1) induced orientation sign (+-1), before the cell's own sign
    facet_count: np.ndarray  # (F,) number of cells containing each facet
    edges: np.ndarray  # (E, 2) sorted unique edges of the cells
    adj_ptr: np.ndarray  # CSR vertex adjacency over ``edges``
    adj_idx: np.ndarray
    facet_cells: np.ndarray = field(default_factory=lambda: np.zeros((0, 2), np.int64))

    def facet_ids(self, rows: np.ndarray) -> np.ndarray:
        """Id of each sorted vertex row among ``facets`` (-1 where it is not a facet)."""
        rows = np.asarray(rows, dtype=np.int64).reshape(-1, self.facets.shape[1])
        if len(rows) == 0 or len(self.facets) == 0:
            return np.full(len(rows), -1, dtype=np.int64)
        f = np.ascontiguousarray(self.facets)
        r = np.ascontiguousarray(rows)
        vt = np.dtype((np.void, f.dtype.itemsize * f.shape[1]))
        fk = f.view(vt).ravel()
        rk = r.view(vt).ravel()
        order = np.argsort(fk)
        pos = np.searchsorted(fk[order], rk)
        pos = np.minimum(pos, len(fk) - 1)
        hit = fk[order][pos] == rk
        return np.where(hit, order[pos], -1)

    def neighbours(self, v: int) -> np.ndarray:
        return self.adj_idx[self.adj_ptr[v] : self.adj_ptr[v + 1]]


def _inversions(t: np.ndarray) -> np.ndarray:
    k = t.shape[1]
    inv = np.zeros(len(t), dtype=np.int64)
    for i in range(k):
        for j in range(i + 1, k):
            inv += t[:, i] > t[:, j]
    return inv


class CheckContext:
    """Everything the checks need about ``mesh`` (and optionally ``plc``), computed lazily."""

    def __init__(self, mesh: Any, plc: Any = None) -> None:
        self.mesh = mesh
        self.plc = plc
        d = int(mesh.dim)
        if d not in (2, 3):
            raise MeshFormatError(f"mesh dimension {d} is not 2 or 3")
        self.dim = d
        cells = np.asarray(mesh.cells, dtype=np.int64).reshape(-1, d + 1)
        n = int(np.asarray(mesh.vertices).shape[0])
        if np.asarray(mesh.vertices).shape[1:] != (d,):
            raise MeshFormatError(f"mesh.vertices has shape {np.asarray(mesh.vertices).shape}")
        if len(cells) and (cells.min() < 0 or cells.max() >= n):
            bad = int(np.nonzero((cells < 0).any(1) | (cells >= n).any(1))[0][0])
            raise MeshFormatError(
                f"cell {bad} = {cells[bad].tolist()} refers to a vertex outside 0..{n - 1}"
            )
        if not np.all(np.isfinite(mesh.vertices)):
            bad = int(np.nonzero(~np.isfinite(mesh.vertices).all(1))[0][0])
            raise MeshFormatError(f"mesh vertex {bad} has a non-finite coordinate")
        if plc is not None and int(plc.dim) != d:
            raise MeshFormatError(f"mesh is {d}D but the PLC is {plc.dim}D")
        self.cells = cells
        self.n = n
        sources: list[Any] = [mesh_source(mesh)]
        if plc is not None:
            sources += [plc.vertices, plc.holes]
            if d == 3:
                for f in plc.facets:
                    sources.append(np.asarray(f.holes, dtype=np.float64).reshape(-1, 3))
        frames = exact_frame(*sources, dim=d)
        self.M: ExactPoints = frames[0]
        self.D = self.M.denom
        self.approx = np.asarray(mesh.vertices, dtype=np.float64)
        self.maxabs = float(np.abs(self.approx).max()) if n else 0.0
        self._plc_frames = frames[1:]
        self._topo: Topology | None = None
        self._dets: np.ndarray | None = None
        self._geom: PLCGeometry | None = None
        self._plc_to_mesh: np.ndarray | None = None
        self._segment_cover: dict[int, Any] | None = None
        self._facet_tris: dict[int, Any] | None = None
        self.cache: dict[str, Any] = {}  # other checks' shared intermediate results

    # ----------------------------------------------------------------- topology

    @property
    def topology(self) -> Topology:
        if self._topo is None:
            self._topo = self._build_topology()
        return self._topo

    def _build_topology(self) -> Topology:
        d, cells, n = self.dim, self.cells, self.n
        m = len(cells)
        parts, sgn = [], []
        for i in range(d + 1):
            t = np.delete(cells, i, axis=1)
            parts.append(np.sort(t, axis=1))
            sgn.append(np.where((_inversions(t) + i) % 2 == 0, 1, -1))
        allf = np.concatenate(parts) if m else np.zeros((0, d), np.int64)
        facets, inv, cnt = _unique_rows(allf, n)
        cell_facet = inv.reshape(d + 1, m).T if m else np.zeros((0, d + 1), np.int64)
        facet_sign = np.stack(sgn, axis=1) if m else np.zeros((0, d + 1), np.int64)
        # the cells on each facet (first two; -1 if absent)
        fc = np.full((len(facets), 2), -1, dtype=np.int64)
        order = np.argsort(inv, kind="stable")
        cell_of = np.tile(np.arange(m), d + 1)[order]
        fid = inv[order]
        first = np.ones(len(fid), bool)
        first[1:] = fid[1:] != fid[:-1]
        fc[fid[first], 0] = cell_of[first]
        second = np.zeros(len(fid), bool)
        second[1:] = (~first[1:]) & first[:-1]
        fc[fid[second], 1] = cell_of[second]
        if d == 2:
            edges = facets
        else:
            pe = [np.sort(cells[:, [i, j]], axis=1) for i in range(4) for j in range(i + 1, 4)]
            edges = _unique_rows(np.concatenate(pe), n)[0] if m else np.zeros((0, 2), np.int64)
        both = np.concatenate([edges, edges[:, ::-1]]) if len(edges) else np.zeros((0, 2), np.int64)
        both = both[np.lexsort((both[:, 1], both[:, 0]))]
        ptr = np.zeros(n + 1, dtype=np.int64)
        np.add.at(ptr, both[:, 0] + 1, 1)
        ptr = np.cumsum(ptr)
        return Topology(facets, cell_facet, facet_sign, cnt, edges, ptr, both[:, 1].copy(), fc)

    @property
    def dets(self) -> np.ndarray:
        """Exact orientation determinant of each cell (object ints, times D^dim)."""
        if self._dets is None:
            P, c = self.M.ints, self.cells
            if len(c) == 0:
                self._dets = np.zeros(0, dtype=object)
            elif self.dim == 2:
                self._dets = orient2d_dets(P, c[:, 0], c[:, 1], c[:, 2])
            else:
                self._dets = orient3d_dets(P, c[:, 0], c[:, 1], c[:, 2], c[:, 3])
        return self._dets

    @property
    def orientation(self) -> np.ndarray:
        return signs(self.dets)

    def total_measure(self) -> Fraction:
        """Exact sum of the cells' signed areas/volumes."""
        fact = 2 if self.dim == 2 else 6
        return Fraction(int(sum(self.dets.tolist())), fact * self.D**self.dim)

    # ----------------------------------------------------------------- PLC

    @property
    def geom(self) -> PLCGeometry:
        if self.plc is None:
            raise ValueError("no PLC given")
        if self._geom is None:
            pv, ph = self._plc_frames[0], self._plc_frames[1]
            fh = [f.ints for f in self._plc_frames[2:]]
            self._geom = PLCGeometry(self.plc, pv, ph.ints, fh)
        return self._geom

    @property
    def plc_to_mesh(self) -> np.ndarray:
        """Mesh vertex id at exactly each PLC vertex's position, or -1."""
        if self._plc_to_mesh is None:
            P = self.M.ints
            keys = {tuple(int(x) for x in P[i]): i for i in range(self.n)}
            G = self._plc_frames[0]
            self._plc_to_mesh = np.asarray(
                [keys.get(G.key(i), -1) for i in range(G.n)], dtype=np.int64
            )
        return self._plc_to_mesh

    def cover_edge(self, a: int, b: int) -> tuple[list[int], str]:
        """Walk mesh edges from mesh vertex ``a`` to ``b`` along the segment ab, exactly.

        Returns (chain of mesh vertex ids from a, "") if the segment is a union of mesh edges,
        else (the part covered so far, reason)."""
        P = self.M.ints
        A = [int(x) for x in P[a]]
        B = [int(x) for x in P[b]]
        d = [y - x for x, y in zip(A, B)]
        L = sum(x * x for x in d)
        dim = self.dim
        topo = self.topology
        chain = [a]
        cur, tcur = a, 0
        while cur != b:
            best, tbest = -1, None
            for w in topo.neighbours(cur):
                w = int(w)
                q = [int(x) - y for x, y in zip(P[w], A)]
                if any(d[s] * q[t] != d[t] * q[s] for s in range(dim) for t in range(s + 1, dim)):
                    continue
                t = sum(x * y for x, y in zip(q, d))
                if tcur < t <= L and (tbest is None or t < tbest):
                    best, tbest = w, t
            if best < 0:
                return chain, (
                    f"no mesh edge continues the segment from mesh vertex {cur} "
                    f"(covered fraction {float(Fraction(tcur, L)):.6g})"
                )
            chain.append(best)
            cur, tcur = best, tbest
        return chain, ""

    @property
    def exterior_facets(self) -> frozenset[int]:
        """Input facets the exact domain proves outside it (``PLCGeometry.exterior_facets``):
        a conforming mesh has no triangle on them."""
        if self.plc is None or self.dim != 3:
            return frozenset()
        return self.geom.exterior_facets

    @property
    def exterior_edges(self) -> frozenset[int]:
        """Input edges (rows of ``plc.all_edges()``) outside the domain: polygon edges of
        exterior facets only, not input segments and not on any other facet."""
        if "exterior_edges" not in self.cache:
            out: frozenset[int] = frozenset()
            ext = self.exterior_facets
            if ext:
                needed = {(min(int(a), int(b)), max(int(a), int(b)))
                          for a, b in np.asarray(self.plc.segments).reshape(-1, 2).tolist()}
                for fi, f in enumerate(self.plc.facets):
                    if fi not in ext:
                        needed.update(f.edges())
                out = frozenset(k for k, (a, b) in enumerate(self.geom.edges.tolist())
                                if (min(a, b), max(a, b)) not in needed)
            self.cache["exterior_edges"] = out
        return self.cache["exterior_edges"]

    def segment_covers(self) -> dict[int, tuple[int, int, list[int], str]]:
        """For each input edge k of ``plc.all_edges()`` but the exterior ones
        (:attr:`exterior_edges`): (plc a, plc b, mesh chain, reason)."""
        if self._segment_cover is None:
            out: dict[int, tuple[int, int, list[int], str]] = {}
            pm = self.plc_to_mesh
            skip = self.exterior_edges
            for k, (i, j) in enumerate(self.geom.edges):
                if k in skip:
                    continue
                i, j = int(i), int(j)
                a, b = int(pm[i]), int(pm[j])
                if a < 0 or b < 0:
                    miss = i if a < 0 else j
                    out[k] = (i, j, [], f"input vertex {miss} is not a mesh vertex")
                    continue
                ch, why = self.cover_edge(a, b)
                out[k] = (i, j, ch, why)
            self._segment_cover = out
        return self._segment_cover

    def constraint_edges(self) -> set[tuple[int, int]]:
        """Mesh edges lying on input edges (from the exact covering walks; cached)."""
        if "constraint_edges" not in self.cache:
            out = set()
            for _, _, ch, _ in self.segment_covers().values():
                for u, v in zip(ch[:-1], ch[1:]):
                    out.add((min(u, v), max(u, v)))
            self.cache["constraint_edges"] = out
        return self.cache["constraint_edges"]

    @property
    def floats(self) -> np.ndarray:
        """The correctly rounded coordinates of the exact vertex positions (not the engine's
        own ``mesh.vertices``): what every proven float prefilter runs on."""
        if "floats" not in self.cache:
            self.cache["floats"] = to_float(self.M.ints, self.D) if self.n else \
                np.zeros((0, self.dim))
        return self.cache["floats"]

    @property
    def index(self) -> BoxIndex:
        """A :class:`BoxIndex` over :attr:`floats` (cached)."""
        if "box_index" not in self.cache:
            self.cache["box_index"] = BoxIndex(self.floats)
        return self.cache["box_index"]

    def facet_members(self, fi: int) -> np.ndarray:
        """Sorted ids of the mesh vertices lying exactly in input facet ``fi``'s closed region
        (decided exactly; candidates by the proven filters of :meth:`FacetGeom.members`)."""
        key = ("facet_members", fi)
        if key not in self.cache:
            f = self.geom.facets[fi]
            self.cache[key] = f.members(self.M.ints, self.floats, self.index, self.geom.approx)
        return self.cache[key]

    def facet_triangles(self) -> dict[int, dict[str, Any]]:
        """For each input facet: the mesh triangles (facet ids of the topology) lying on it.

        A triangle lies on facet f when its three vertices are exactly in f's closed region
        (:meth:`facet_members`) and its centroid is exactly in that region (a triangle with
        its corners in a non-convex region may still leave it). Also returns the exact
        projected doubled area covered (``area2``, frame units) for the coverage test, and
        (a diagnostic, floats) how many vertices lie within 2^-38 of the coordinates'
        magnitude of the facet's plane without being exactly on it.
        """
        if self._facet_tris is None:
            topo = self.topology
            tris = topo.facets
            P = self.M.ints
            out: dict[int, dict[str, Any]] = {}
            # vertex -> incident triangles (CSR)
            flat = tris.ravel()
            order = np.argsort(flat, kind="stable")
            tri_of = order // 3
            ptr = np.searchsorted(flat[order], np.arange(self.n + 1))
            slack = 2.0**-38 * max(self.maxabs, 1e-300)
            for f in self.geom.facets:
                cand = self.facet_members(f.index)
                sel = np.zeros(0, np.int64)
                if len(cand) and len(tris):
                    st, ln = ptr[cand], ptr[cand + 1] - ptr[cand]
                    pos = np.repeat(st - np.cumsum(ln) + ln, ln) + np.arange(int(ln.sum()))
                    inc = np.unique(tri_of[pos])
                    onp = np.zeros(self.n, dtype=bool)
                    onp[cand] = True
                    sel = inc[onp[tris[inc]].all(axis=1)]
                inside = np.zeros(len(sel), dtype=bool)
                if len(sel):
                    cen = P[tris[sel, 0]] + P[tris[sel, 1]] + P[tris[sel, 2]]
                    inside = f.contains(cen, 3, closed=True)
                sel = sel[inside]
                area2 = 0
                if len(sel):
                    k0, k1 = f.keep
                    t = tris[sel]
                    a = P[t[:, 0]]
                    u = P[t[:, 1]] - a
                    v = P[t[:, 2]] - a
                    ar = u[:, k0] * v[:, k1] - u[:, k1] * v[:, k0]
                    area2 = int(sum(abs(x) for x in ar.tolist()))
                # diagnostic only: vertices off the plane by about a rounding
                gv = self.geom.approx[f.verts]
                near = self.index.query(gv.min(0) - slack, gv.max(0) + slack)
                if len(near):
                    nrm = unit_vector(f.normal)
                    dist = np.abs((self.floats[near] - self.geom.approx[f.origin]) @ nrm)
                    near = near[dist <= 4 * slack]
                n_near = len(near) - int(np.isin(near, cand).sum())
                out[f.index] = {"triangles": sel, "area2": area2, "facet_vertices": cand,
                                "near_plane_vertices": n_near}
            self._facet_tris = out
        return self._facet_tris


def get_context(mesh: Any, plc: Any = None, ctx: CheckContext | None = None) -> CheckContext:
    if ctx is not None and ctx.mesh is mesh and ctx.plc is plc:
        return ctx
    return CheckContext(mesh, plc)
