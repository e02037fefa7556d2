"""Exact planar arrangements: the region a set of segments and hole points bounds in a plane.

Owns: :class:`PlanarRegion`, used for the 2D domain of a PSLG and for each facet of a 3D PLC
(projected to a coordinate plane). Semantics are Triangle's and TetGen's: the segments cut
the plane into faces; the unbounded face is not part of the domain, nor is any face that
contains a hole point; every other face is. Everything is exact integer arithmetic on frame
numerators (see :mod:`harness.checks.bulk`), no float decides anything; floats only choose
candidate vertices for edge splitting and (point, edge) pairs for point location, with the
proven bounds of :mod:`harness.checks._filters`.

Construction: split every edge at the input vertices lying exactly on it; sort the edges
around each vertex by exact angle; trace faces with the face on the left (bounded faces come
out counterclockwise with positive area; the outer boundary of each connected component comes
out clockwise, area <= 0); place each component in the innermost bounded face that strictly
contains one of its vertices. A face's area is its outer cycle's area minus the areas enclosed
by the components placed in it.
"""

from __future__ import annotations

from collections import defaultdict
from functools import cmp_to_key

import numpy as np

from ._filters import BoxIndex, cross2_bound
from .bulk import signs, to_float

__all__ = ["DomainError", "PlanarRegion", "edge_chains", "split_edges_at_points"]


class DomainError(ValueError):
    """The domain a PLC describes is ill-defined (e.g. a hole point on a segment)."""


def edge_chains(
    pts: np.ndarray, approx: np.ndarray, edges: np.ndarray
) -> dict[tuple[int, int], list[int]]:
    """For each edge (i, j), the chain i, ..., j of the points lying exactly on it, in order.

    ``pts`` are exact numerators (object ints, (n, d)); ``approx`` must be the correctly
    rounded values of the points (any common positive scale), and is used only to find
    candidates: a point of the closed edge lies in the edge's bounding box, so its rounded
    coordinates lie in the box of the rounded end points (rounding is monotone,
    :mod:`harness.checks._filters`), with no margin. Keys are the edges as given (i, j).
    """
    chains: dict[tuple[int, int], list[int]] = {}
    if len(edges) == 0:
        return chains
    index = BoxIndex(np.asarray(approx, dtype=np.float64).reshape(len(pts), -1))
    dim = pts.shape[1]
    for i, j in np.asarray(edges, dtype=np.int64).reshape(-1, 2):
        i, j = int(i), int(j)
        lo = np.minimum(index.floats[i], index.floats[j])
        hi = np.maximum(index.floats[i], index.floats[j])
        a, b = pts[i], pts[j]
        d = [int(x) for x in (b - a)]
        t_den = sum(x * x for x in d)
        on: list[tuple[int, int]] = []
        for k in index.query(lo, hi):
            k = int(k)
            if k in (i, j):
                continue
            w = [int(x) for x in (pts[k] - a)]
            if any(d[s] * w[t] != d[t] * w[s] for s in range(dim) for t in range(s + 1, dim)):
                continue  # not collinear
            t_num = sum(x * y for x, y in zip(w, d))
            if 0 < t_num < t_den:
                on.append((t_num, k))
        chains[(i, j)] = [i] + [k for _, k in sorted(on)] + [j]
    return chains


def split_edges_at_points(pts: np.ndarray, approx: np.ndarray, edges: np.ndarray) -> np.ndarray:
    """Split each edge at every point lying exactly in its open interior; returns the sorted,
    de-duplicated (k', 2) pieces (see :func:`edge_chains`)."""
    out: list[tuple[int, int]] = []
    for chain in edge_chains(pts, approx, edges).values():
        for u, v in zip(chain[:-1], chain[1:]):
            out.append((min(u, v), max(u, v)))
    return np.unique(np.asarray(out, dtype=np.int64).reshape(-1, 2), axis=0)


def _half(dx: int, dy: int) -> int:
    return 0 if (dy > 0 or (dy == 0 and dx > 0)) else 1


class PlanarRegion:
    """The exact region bounded by ``edges`` over the 2D exact points ``pts``, minus holes.

    Parameters: ``pts`` (n, 2) object array of Python ints (frame numerators); ``edges``
    (k, 2) vertex ids (already split at vertices lying on them, see
    :func:`split_edges_at_points`); ``holes`` (h, 2) object ints in the same frame.
    Raises :class:`DomainError` if a hole point lies on an edge or two edges coincide.
    """

    def __init__(self, pts: np.ndarray, edges: np.ndarray, holes: np.ndarray | None = None) -> None:
        self.pts = pts
        e = np.unique(np.sort(np.asarray(edges, dtype=np.int64).reshape(-1, 2), axis=1), axis=0)
        e = e[e[:, 0] != e[:, 1]]
        self.edges = e
        n_he = 2 * len(e)
        src = np.empty(n_he, dtype=np.int64)
        dst = np.empty(n_he, dtype=np.int64)
        src[0::2], dst[0::2] = e[:, 0], e[:, 1]
        src[1::2], dst[1::2] = e[:, 1], e[:, 0]
        self.src, self.dst = src, dst
        # outgoing half-edges of each vertex sorted counterclockwise by exact angle
        out: dict[int, list[int]] = defaultdict(list)
        for h in range(n_he):
            out[int(src[h])].append(h)

        def vec(h: int) -> tuple[int, int]:
            a, b = pts[src[h]], pts[dst[h]]
            return int(b[0] - a[0]), int(b[1] - a[1])

        def cmp(h1: int, h2: int) -> int:
            (x1, y1), (x2, y2) = vec(h1), vec(h2)
            q1, q2 = _half(x1, y1), _half(x2, y2)
            if q1 != q2:
                return q1 - q2
            c = x1 * y2 - y1 * x2
            if c == 0:
                raise DomainError(
                    f"edges {tuple(int(v) for v in e[h1 // 2])} and "
                    f"{tuple(int(v) for v in e[h2 // 2])} overlap"
                )
            return -1 if c > 0 else 1

        pos = np.empty(n_he, dtype=np.int64)
        ring: dict[int, list[int]] = {}
        for v, hs in out.items():
            hs.sort(key=cmp_to_key(cmp))
            ring[v] = hs
            for k, h in enumerate(hs):
                pos[h] = k
        # trace faces with the face on the left: next(u->v) = clockwise neighbour of v->u
        nxt = np.empty(n_he, dtype=np.int64)
        for h in range(n_he):
            tw = h ^ 1
            hs = ring[int(src[tw])]
            nxt[h] = hs[(pos[tw] - 1) % len(hs)]
        cycle_of = np.full(n_he, -1, dtype=np.int64)
        cycles: list[list[int]] = []
        for h in range(n_he):
            if cycle_of[h] >= 0:
                continue
            c: list[int] = []
            g = h
            while cycle_of[g] < 0:
                cycle_of[g] = len(cycles)
                c.append(g)
                g = int(nxt[g])
            cycles.append(c)
        self.cycles = cycles  # lists of half-edge ids
        self.cycle_of = cycle_of
        area2 = []
        for c in cycles:
            s = 0
            for h in c:
                a, b = pts[src[h]], pts[dst[h]]
                s += int(a[0]) * int(b[1]) - int(a[1]) * int(b[0])
            area2.append(s)
        self.cycle_area2 = area2
        # connected components (union-find over edges)
        parent = list(range(len(pts)))

        def find(x: int) -> int:
            while parent[x] != x:
                parent[x] = parent[parent[x]]
                x = parent[x]
            return x

        for a, b in e:
            ra, rb = find(int(a)), find(int(b))
            if ra != rb:
                parent[ra] = rb
        comp_outer: dict[int, int] = {}
        for ci, c in enumerate(cycles):
            if area2[ci] <= 0:
                comp_outer[find(int(src[c[0]]))] = ci
        self.positive = [ci for ci in range(len(cycles)) if area2[ci] > 0]
        self._prepare_positive()
        # place each component's outer cycle in the innermost positive cycle containing it
        self.cycle_face = np.full(len(cycles), -1, dtype=np.int64)
        for ci in self.positive:
            self.cycle_face[ci] = ci
        for root, ci in comp_outer.items():
            v = int(src[cycles[ci][0]])
            own = {k for k in self.positive if find(int(src[cycles[k][0]])) == root}
            self.cycle_face[ci] = self._innermost(pts[v : v + 1], 1, exclude=own)[0]
        # hole points remove the face containing them
        self.face_in = {ci: True for ci in self.positive}
        self.hole_faces: list[int] = []
        if holes is not None and len(holes):
            for hi, hp in enumerate(holes):
                q = hp.reshape(1, 2)
                if self.on_edges(q, 1)[0]:
                    raise DomainError(f"hole point {hi} lies on a segment")
                f = int(self._innermost(q, 1)[0])
                self.hole_faces.append(f)
                if f >= 0:
                    self.face_in[f] = False
        area = 0
        for ci in range(len(cycles)):
            f = int(self.cycle_face[ci])
            if f >= 0 and self.face_in[f]:
                area += area2[ci]
        self.area2 = area  # twice the region's area, in frame units (numerators squared)

    # ----------------------------------------------------------------- point location

    # Point location is exact; a float prefilter only selects the (point, edge) pairs that
    # can matter. The floats are the correctly rounded values of the exact numerators over one
    # power-of-two scale (points and query points alike), so by the monotonicity of rounding
    # (:mod:`harness.checks._filters`, R1) an edge whose rounded y-range misses the rounded y
    # of a point misses it exactly, and a point outside an edge's rounded box is outside its
    # exact box: these comparisons need no margin. A point provably off an edge's line is
    # recognised by the float cross product exceeding its rounding bound (``cross2_bound``).

    def _prepare_positive(self) -> None:
        mag = max((abs(int(x)) for x in self.pts.ravel()), default=1)
        shift = max(mag.bit_length() - 60, 0)
        self._fscale = 1 << shift
        self._fpts = to_float(self.pts, self._fscale) if len(self.pts) else np.zeros((0, 2))
        self._pos_edges = []
        for ci in self.positive:
            hs = np.asarray(self.cycles[ci], dtype=np.int64)
            self._pos_edges.append((self.src[hs], self.dst[hs]))

    def _qfloats(self, q: np.ndarray, s: object) -> np.ndarray:
        """Correctly rounded floats of the points q/s on the scale of ``_fpts``."""
        return to_float(q, int(s) * self._fscale)

    def _winding(self, q: np.ndarray, s: object, qf: np.ndarray,
                 ia: np.ndarray, ib: np.ndarray) -> np.ndarray:
        """Winding numbers of points q/s (object ints (k, 2), common scale s > 0) about the
        closed chain of directed edges ia->ib (vertex ids); crossing rule, half-open."""
        fa, fb = self._fpts[ia], self._fpts[ib]
        lo = np.minimum(fa[:, 1], fb[:, 1])
        hi = np.maximum(fa[:, 1], fb[:, 1])
        pj, pe = np.nonzero((qf[:, 1:2] >= lo[None, :]) & (qf[:, 1:2] <= hi[None, :]))
        w = np.zeros(len(q), dtype=np.int64)
        if len(pj) == 0:
            return w
        qq = q[pj]
        a = self.pts[ia[pe]] * s
        b = self.pts[ib[pe]] * s
        qx, qy = qq[:, 0], qq[:, 1]
        ax, ay, bx, by = a[:, 0], a[:, 1], b[:, 0], b[:, 1]
        orient = signs((bx - ax) * (qy - ay) - (by - ay) * (qx - ax))
        up = np.asarray((ay <= qy) & (by > qy), dtype=bool)
        down = np.asarray((by <= qy) & (ay > qy), dtype=bool)
        contrib = (up & (orient > 0)).astype(np.int64) - (down & (orient < 0)).astype(np.int64)
        np.add.at(w, pj, contrib)
        return w

    def _innermost(self, q: np.ndarray, s: object, exclude: set[int] | None = None) -> np.ndarray:
        """For each point (not on an edge), the innermost positive cycle containing it, or -1."""
        best = np.full(len(q), -1, dtype=np.int64)
        best_area: list[int | None] = [None] * len(q)
        if len(q) == 0:
            return best
        qf = self._qfloats(q, s)
        for k, ci in enumerate(self.positive):
            if exclude and ci in exclude:
                continue
            ia, ib = self._pos_edges[k]
            w = self._winding(q, s, qf, ia, ib)
            for j in np.nonzero(w != 0)[0]:
                ar = self.cycle_area2[ci]
                if best_area[j] is None or ar < best_area[j]:
                    best_area[j] = ar
                    best[j] = ci
        return best

    def on_edges(self, q: np.ndarray, s: object) -> np.ndarray:
        """Mask of points q/s lying on some edge (closed)."""
        return self.edge_hits(q, s).any(axis=1) if len(self.edges) else np.zeros(len(q), bool)

    def edge_hits(self, q: np.ndarray, s: object) -> np.ndarray:
        """(k, e) mask: point j lies on closed edge i (exact; floats only skip far pairs)."""
        out = np.zeros((len(q), len(self.edges)), dtype=bool)
        if len(q) == 0 or len(self.edges) == 0:
            return out
        qf = self._qfloats(q, s)
        fa, fb = self._fpts[self.edges[:, 0]], self._fpts[self.edges[:, 1]]
        lo = np.minimum(fa, fb)
        hi = np.maximum(fa, fb)
        inbox = ((qf[:, None, 0] >= lo[None, :, 0]) & (qf[:, None, 0] <= hi[None, :, 0])
                 & (qf[:, None, 1] >= lo[None, :, 1]) & (qf[:, None, 1] <= hi[None, :, 1]))
        ax, ay = fa[None, :, 0], fa[None, :, 1]
        bx, by = fb[None, :, 0], fb[None, :, 1]
        qx, qy = qf[:, None, 0], qf[:, None, 1]
        with np.errstate(over="ignore", invalid="ignore"):
            cross = (bx - ax) * (qy - ay) - (by - ay) * (qx - ax)
            bound = cross2_bound(ax, ay, bx, by, qx, qy)
            # an overflowing float proves nothing: such pairs are decided exactly
            near = inbox & ~(np.abs(cross) > bound)
        pj, pe = np.nonzero(near)
        if len(pj) == 0:
            return out
        qq = q[pj]
        a = self.pts[self.edges[pe, 0]] * s
        b = self.pts[self.edges[pe, 1]] * s
        qx, qy = qq[:, 0], qq[:, 1]
        ax, ay, bx, by = a[:, 0], a[:, 1], b[:, 0], b[:, 1]
        col = ((bx - ax) * (qy - ay) - (by - ay) * (qx - ax)) == 0
        inx = ((qx - ax) * (qx - bx) <= 0) & ((qy - ay) * (qy - by) <= 0)
        out[pj, pe] = np.asarray(col & inx, dtype=bool)
        return out

    def contains(self, q: np.ndarray, s: object = 1, closed: bool = True) -> np.ndarray:
        """Mask: point q/s is in the region (closed: boundary points count)."""
        q = np.asarray(q, dtype=object).reshape(-1, 2)
        res = np.zeros(len(q), dtype=bool)
        if len(q) == 0:
            return res
        hits = self.edge_hits(q, s) if len(self.edges) else np.zeros((len(q), 0), bool)
        on = hits.any(axis=1)
        for j in np.nonzero(on)[0]:
            if not closed:
                continue
            for ei in np.nonzero(hits[j])[0]:
                for h in (2 * ei, 2 * ei + 1):
                    f = int(self.cycle_face[self.cycle_of[h]])
                    if f >= 0 and self.face_in[f]:
                        res[j] = True
        off = np.nonzero(~on)[0]
        if len(off):
            faces = self._innermost(q[off], s)
            for j, f in zip(off, faces):
                res[j] = bool(f >= 0 and self.face_in[int(f)])
        return res

    def boundary_chain(self) -> dict[tuple[int, int], int]:
        """The region's oriented boundary as a 1-chain: (u, v) with u < v -> coefficient
        (+1 if traversed u->v with the region on the left). Edges inside the region cancel."""
        chain: dict[tuple[int, int], int] = defaultdict(int)
        for ci, c in enumerate(self.cycles):
            f = int(self.cycle_face[ci])
            if f < 0 or not self.face_in[f]:
                continue
            for h in c:
                u, v = int(self.src[h]), int(self.dst[h])
                if u < v:
                    chain[(u, v)] += 1
                else:
                    chain[(v, u)] -= 1
        return {k: c for k, c in chain.items() if c != 0}
