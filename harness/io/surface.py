"""Surface meshes (OFF, STL, OBJ, PLY, Medit) to 3D PLCs: welding and exact coplanar merging.

A surface reader returns :class:`SurfaceData` (vertices plus polygonal faces); :func:`to_plc`
makes a 3D :class:`harness.plc.PLC` with one facet per polygon, optionally

- ``merge_duplicates=True``: weld vertices with exactly equal coordinates (no tolerance); the
  map old index -> new index is ``plc.info["vertex_map"]``;
- ``merge_coplanar=True``: merge edge-adjacent triangles that are *exactly* coplanar (decided
  on the vertices scaled to integers by one power of two, ``harness.validate._to_ints``: the
  signs of Fractions, in integer arithmetic) and lie on opposite sides of their
  shared edge into one polygonal facet. A merged facet's polygons are its boundary loops (the
  outer loop first, then inner loops, each of which gets a hole point inside it, found by exact
  ear search) and its interior vertices as one-vertex polygons, so no input vertex is lost.
  An edge used by more than two triangles is never merged across. A component whose boundary
  touches itself at a vertex (a vertex of boundary degree > 2) is left as separate triangles,
  since its loops are not unique. ``plc.info["facet_faces"][f]`` lists the input faces of
  facet ``f``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction

import numpy as np

from harness.plc import PLC, Facet

MAX_ABS = 2.0**100


@dataclass
class SurfaceData:
    vertices: np.ndarray  # (n, 3) float64
    faces: list[np.ndarray]  # polygons, 1-D int64 arrays of vertex ids
    markers: np.ndarray | None = None  # (len(faces),) int facet markers (solid/group/ref)
    path: str = ""
    fmt: str = ""
    face_lines: list[int] | None = None  # 1-based source line of each face, when known
    segments: np.ndarray = field(default_factory=lambda: np.zeros((0, 2), dtype=np.int64))


def weld_exact(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unique rows (bit-exact equality, -0.0 == 0.0) in first-occurrence order, and the map."""
    pts = np.asarray(points, dtype=np.float64)
    pts = pts.reshape(-1, pts.shape[-1] if pts.ndim == 2 else 3)
    if len(pts) == 0:
        return pts.copy(), np.zeros(0, dtype=np.int64)
    key = pts + 0.0  # turns -0.0 into +0.0 so equal coordinates weld
    _, first, inverse = np.unique(key, axis=0, return_index=True, return_inverse=True)
    inverse = inverse.reshape(-1)
    order = np.argsort(first, kind="stable")  # unique rows by first occurrence
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    return pts[first[order]], rank[inverse].astype(np.int64)


def to_plc(surf: SurfaceData, *, merge_duplicates: bool = False,
           merge_coplanar: bool = False) -> PLC:
    verts = np.asarray(surf.vertices, dtype=np.float64).reshape(-1, 3)
    faces = [np.asarray(f, dtype=np.int64) for f in surf.faces]
    segs = np.asarray(surf.segments, dtype=np.int64).reshape(-1, 2)
    markers = (np.zeros(len(faces), dtype=np.int64) if surf.markers is None
               else np.asarray(surf.markers, dtype=np.int64))
    info: dict = {"path": surf.path, "format": surf.fmt}
    if surf.face_lines is not None:
        info["face_lines"] = list(surf.face_lines)
    if merge_duplicates:
        verts, vmap = weld_exact(verts)
        faces = [vmap[f] for f in faces]
        segs = vmap[segs] if len(segs) else segs
        info["vertex_map"] = vmap
    groups: list[list[int]] = [[i] for i in range(len(faces))]
    facets = [Facet(polygons=[f], marker=int(markers[i])) for i, f in enumerate(faces)]
    finite = bool(np.all(np.isfinite(verts)) and np.all(np.abs(verts) <= MAX_ABS))
    if merge_coplanar and finite and faces:
        facets, groups = _merge_coplanar(verts, faces, markers)
    info["facet_faces"] = groups
    name = surf.path.rsplit("/", 1)[-1].rsplit(".", 1)[0] if surf.path else ""
    return PLC(dim=3, vertices=verts, segments=segs, facets=facets, name=name, info=info)


# ----------------------------------------------------------------------------- merging


class _DSU:
    def __init__(self, n: int) -> None:
        self.p = list(range(n))

    def find(self, x: int) -> int:
        while self.p[x] != x:
            self.p[x] = self.p[self.p[x]]
            x = self.p[x]
        return x

    def union(self, a: int, b: int) -> None:
        ra, rb = self.find(a), self.find(b)
        if ra != rb:
            self.p[max(ra, rb)] = min(ra, rb)


def _axes(v: np.ndarray, iv: list, faces: list[np.ndarray], tri: list[int]) -> dict[int, int | None]:
    """For each triangle of ``tri``, an axis along which it projects non-degenerately, or None.

    Axes are tried by decreasing |normal component| in doubles (all normals at once); the exact
    test is on the integer-scaled vertices ``iv`` (the same signs as on the doubles: one
    positive scale).
    """
    if not tri:
        return {}
    t = np.asarray([faces[i] for i in tri], dtype=np.int64).reshape(-1, 3)
    a, b, c = v[t[:, 0]], v[t[:, 1]], v[t[:, 2]]
    order = np.argsort(-np.abs(np.cross(b - a, c - a)), axis=1, kind="stable")
    out: dict[int, int | None] = {}
    for row, i in enumerate(tri):
        out[i] = None
        corners = t[row].tolist()
        for ax in order[row].tolist():
            if _o2(*(_proj(iv, x, ax) for x in corners)) != 0:
                out[i] = ax
                break
    return out


def _orient3d_int(iv: list, a: int, b: int, c: int, d: int) -> int:
    """Sign of det[b-a; c-a; d-a] on the integer-scaled vertices (exact)."""
    pa, pb, pc, pd = iv[a], iv[b], iv[c], iv[d]
    ux, uy, uz = pb[0] - pa[0], pb[1] - pa[1], pb[2] - pa[2]
    vx, vy, vz = pc[0] - pa[0], pc[1] - pa[1], pc[2] - pa[2]
    wx, wy, wz = pd[0] - pa[0], pd[1] - pa[1], pd[2] - pa[2]
    det = ux * (vy * wz - vz * wy) - uy * (vx * wz - vz * wx) + uz * (vx * wy - vy * wx)
    return (det > 0) - (det < 0)


def _merge_coplanar(v: np.ndarray, faces: list[np.ndarray],
                    markers: np.ndarray) -> tuple[list[Facet], list[list[int]]]:
    from harness.validate import _to_ints  # integers = Fractions with a common denominator

    iv = _to_ints(v)[0]
    n = len(faces)
    tri = [i for i, f in enumerate(faces) if len(f) == 3 and len(set(f.tolist())) == 3]
    axis = _axes(v, iv, faces, tri)
    # Every edge (a, b) of a triangle with an axis, its triangle and the triangle's third vertex;
    # the edges used by exactly two such triangles with one marker are the merge candidates.
    valid = np.asarray([i for i in tri if axis[i] is not None], dtype=np.int64)
    T = np.asarray([faces[i] for i in valid.tolist()], dtype=np.int64).reshape(-1, 3)
    ea, eb, ec = T.reshape(-1), np.roll(T, -1, axis=1).reshape(-1), np.roll(T, -2, axis=1).reshape(-1)
    ef = np.repeat(valid, 3)
    lo, hi = np.minimum(ea, eb), np.maximum(ea, eb)
    order = np.lexsort((hi, lo))  # stable: a shared edge's entries stay in triangle order
    lo, hi, ec, ef = lo[order], hi[order], ec[order], ef[order]
    start = np.flatnonzero(np.r_[True, (lo[1:] != lo[:-1]) | (hi[1:] != hi[:-1])])
    size = np.diff(np.r_[start, len(lo)])
    two = start[size == 2]
    two = two[markers[ef[two]] == markers[ef[two + 1]]]
    dsu = _DSU(n)
    for a, b, t0, t1, c, d in zip(lo[two].tolist(), hi[two].tolist(), ef[two].tolist(),
                                  ef[two + 1].tolist(), ec[two].tolist(), ec[two + 1].tolist()):
        if _orient3d_int(iv, a, b, c, d) != 0:
            continue
        ax = axis[t0]
        assert ax is not None
        pa, pb = _proj(iv, a, ax), _proj(iv, b, ax)
        s1 = _o2(pa, pb, _proj(iv, c, ax))
        s2 = _o2(pa, pb, _proj(iv, d, ax))
        if s1 * s2 < 0:  # opposite sides of the shared edge: a flat fold-free pair
            dsu.union(t0, t1)
    comps: dict[int, list[int]] = {}
    for i in range(n):
        comps.setdefault(dsu.find(i), []).append(i)
    facets: list[Facet] = []
    groups: list[list[int]] = []
    for root in sorted(comps):
        members = comps[root]
        merged = _component_facet(v, iv, faces, members, axis.get(members[0]))
        if merged is None:
            for i in members:
                facets.append(Facet(polygons=[faces[i]], marker=int(markers[i])))
                groups.append([i])
        else:
            merged.marker = int(markers[members[0]])
            facets.append(merged)
            groups.append(members)
    return facets, groups


def _component_facet(v: np.ndarray, iv: list, faces: list[np.ndarray], members: list[int],
                     ax: int | None) -> Facet | None:
    if len(members) == 1:
        return Facet(polygons=[faces[members[0]]])
    assert ax is not None
    count: dict[tuple[int, int], int] = {}
    used: set[int] = set()
    for i in members:
        f = faces[i].tolist()
        used.update(f)
        for k in range(3):
            a, b = f[k], f[(k + 1) % 3]
            e = (min(a, b), max(a, b))
            count[e] = count.get(e, 0) + 1
    bnd = [e for e, c in count.items() if c == 1]
    adj: dict[int, list[int]] = {}
    for a, b in bnd:
        adj.setdefault(a, []).append(b)
        adj.setdefault(b, []).append(a)
    if any(len(nb) != 2 for nb in adj.values()):
        return None  # boundary pinched at a vertex: loops not unique, keep the triangles
    loops: list[list[int]] = []
    seen: set[int] = set()
    for start in sorted(adj):
        if start in seen:
            continue
        loop = [start]
        seen.add(start)
        prev, cur = start, min(adj[start])
        while cur != start:
            loop.append(cur)
            seen.add(cur)
            a, b = adj[cur]
            prev, cur = cur, (b if a == prev else a)
        loops.append(loop)
    areas = [abs(_area2(iv, lp, ax)) for lp in loops]
    outer = max(range(len(loops)), key=lambda k: (areas[k], -k))
    ordered = [loops[outer]] + [lp for k, lp in enumerate(loops) if k != outer]
    holes = []
    for lp in ordered[1:]:
        hp = _point_inside(v, iv, lp, ax)
        if hp is None:
            return None
        holes.append(hp)
    interior = sorted(used - set(adj))
    polys = [np.asarray(lp, dtype=np.int64) for lp in ordered]
    polys += [np.asarray([x], dtype=np.int64) for x in interior]
    return Facet(polygons=polys, holes=np.asarray(holes, dtype=np.float64).reshape(-1, 3))


def _proj(iv: list, i: int, ax: int) -> tuple[int, int]:
    """Vertex i of the integer-scaled vertices, coordinate ``ax`` dropped."""
    x, y, z = iv[i]
    return (y, z) if ax == 0 else (x, z) if ax == 1 else (x, y)


def _area2(iv: list, loop: list[int], ax: int) -> int:
    pts = [_proj(iv, i, ax) for i in loop]
    s = 0
    for k in range(len(pts)):
        (x0, y0), (x1, y1) = pts[k], pts[(k + 1) % len(pts)]
        s += x0 * y1 - x1 * y0
    return s


def _o2(a: tuple[int, int], b: tuple[int, int], c: tuple[int, int]) -> int:
    d = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
    return (d > 0) - (d < 0)


def _point_inside(v: np.ndarray, iv: list, loop: list[int], ax: int) -> list[float] | None:
    """A point strictly inside the simple polygon ``loop``: the centroid of an exact ear.

    An ear is a corner turning with the loop's orientation whose triangle contains no other
    loop vertex (closed test, exact); among ears the one of largest area is used, so the
    rounded centroid stays well inside, and it is kept only if it is (exact test). None if no
    ear exists (a non-simple loop) or the rounded centroid left its ear.
    """
    pts = [_proj(iv, i, ax) for i in loop]
    orient = 1 if _area2(iv, loop, ax) > 0 else -1
    m = len(pts)
    best: tuple[int, int] | None = None
    for k in range(m):
        a, b, c = pts[k - 1], pts[k], pts[(k + 1) % m]
        if _o2(a, b, c) != orient:
            continue
        ok = True
        for j in range(m):
            if j in (k - 1 if k else m - 1, k, (k + 1) % m):
                continue
            p = pts[j]
            if _o2(a, b, p) * orient >= 0 and _o2(b, c, p) * orient >= 0 \
                    and _o2(c, a, p) * orient >= 0:
                ok = False
                break
        if ok:
            ar = abs((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))
            if best is None or ar > best[0]:
                best = (ar, k)
    if best is None:
        return None
    k = best[1]
    i0, i1, i2 = loop[k - 1], loop[k], loop[(k + 1) % m]
    h = [float(x) for x in (v[i0] + v[i1] + v[i2]) / 3.0]
    # The centroid is rounded: keep it only if it is still strictly inside the ear (exact, on
    # rationals, in the same projection); otherwise the loop gets no hole point (None).
    q = [tuple(Fraction(float(x)) for k2, x in enumerate(p) if k2 != ax)
         for p in (v[i0], v[i1], v[i2], h)]
    if any(_o2(q[s], q[(s + 1) % 3], q[3]) != orient for s in range(3)):
        return None
    return h


def weld_plc(plc: PLC) -> PLC:
    """A copy of ``plc`` with exactly coincident vertices welded (first occurrence kept).

    Segments, facet polygons, markers and attributes follow the map; the map old -> new is
    ``info["vertex_map"]``. Elements that become degenerate are kept, for validation to report.
    """
    verts, vmap = weld_exact(plc.vertices)
    keep = np.zeros(len(verts), dtype=np.int64)
    keep[vmap[::-1]] = np.arange(len(vmap))[::-1]  # first original index of each new vertex
    segs = vmap[plc.segments] if len(plc.segments) else plc.segments
    facets = [Facet(polygons=[vmap[np.asarray(p, dtype=np.int64)] for p in f.polygons],
                    holes=f.holes, marker=f.marker) for f in plc.facets]
    vm = None if plc.vertex_markers is None else np.asarray(plc.vertex_markers)[keep]
    va = None if plc.vertex_attributes is None else np.asarray(plc.vertex_attributes)[keep]
    info = dict(plc.info)
    info["vertex_map"] = vmap
    return PLC(dim=plc.dim, vertices=verts, segments=segs, facets=facets, holes=plc.holes,
               regions=plc.regions, vertex_markers=vm, segment_markers=plc.segment_markers,
               name=plc.name, vertex_attributes=va, info=info)
