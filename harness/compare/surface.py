"""Boundary surfaces: the input's (a PLC's facets as triangles) and an output's (a tet mesh's
boundary triangles), and the Hausdorff distance between them (pymeshlab).

Owns: :func:`plc_surface` (used to feed engines that take only triangle surfaces, CGAL Mesh_3
and the ``tetgen`` package, and as the reference surface of the distance measure),
:func:`boundary_triangles` and :func:`hausdorff`.

Facets are triangulated without new vertices: a single polygon by ear clipping whose ear
tests are exact (``fractions.Fraction`` orientations from :mod:`harness.checks.exact`, in the
coordinate plane most parallel to the facet); a facet with several polygons or holes through
the ``triangle`` package (itself exact) on that projection. How far an engine's boundary lies
from this surface is how approximating engines (CGAL Mesh_3) are judged; it is a measure, not
a decision, so pymeshlab's floating-point sampling is appropriate there.
"""

from __future__ import annotations

from fractions import Fraction
from typing import Any

import numpy as np

from harness.compare.base import EngineUnavailable
from harness.mesh import Mesh
from harness.plc import PLC


def _drop_axis(points: np.ndarray) -> int:
    """The coordinate to drop when projecting a planar polygon: its normal's largest component."""
    n = np.zeros(3)
    for i in range(len(points)):  # Newell's normal: only used to pick a projection plane
        a, b = points[i], points[(i + 1) % len(points)]
        n += np.cross(a, b)
    return int(np.argmax(np.abs(n)))


def _orient(
    a: tuple[Fraction, Fraction], b: tuple[Fraction, Fraction], c: tuple[Fraction, Fraction]
) -> int:
    d = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
    return (d > 0) - (d < 0)


def ear_clip(
    loop: list[int], pts2: dict[int, tuple[Fraction, Fraction]]
) -> list[tuple[int, int, int]]:
    """Triangulate a simple polygon (vertex ids, either orientation) by exact ear clipping.

    Raises ValueError naming the polygon's first vertex if no ear exists (self-intersecting
    or degenerate polygon).
    """
    ring = list(loop)
    area2 = sum(
        pts2[ring[i]][0] * pts2[ring[(i + 1) % len(ring)]][1]
        - pts2[ring[(i + 1) % len(ring)]][0] * pts2[ring[i]][1]
        for i in range(len(ring))
    )
    if area2 == 0:
        raise ValueError(f"polygon starting at vertex {loop[0]} has zero area")
    if area2 < 0:
        ring.reverse()
    tris: list[tuple[int, int, int]] = []
    while len(ring) > 3:
        for i in range(len(ring)):
            a, b, c = ring[i - 1], ring[i], ring[(i + 1) % len(ring)]
            if _orient(pts2[a], pts2[b], pts2[c]) <= 0:
                continue  # reflex or flat corner: not an ear
            blocked = False
            for q in ring:
                if q in (a, b, c):
                    continue
                p = pts2[q]
                if (
                    _orient(pts2[a], pts2[b], p) >= 0
                    and _orient(pts2[b], pts2[c], p) >= 0
                    and _orient(pts2[c], pts2[a], p) >= 0
                ):
                    blocked = True
                    break
            if not blocked:
                tris.append((a, b, c))
                del ring[i]
                break
        else:
            raise ValueError(f"polygon starting at vertex {loop[0]} has no ear (not simple?)")
    tris.append((ring[0], ring[1], ring[2]))
    return tris


def _triangle_facet(
    facet_polys: list[np.ndarray], holes: np.ndarray, v2: np.ndarray, ids: list[int]
) -> list[tuple[int, int, int]]:
    try:
        import triangle
    except ImportError as exc:
        raise EngineUnavailable(
            f"facet with holes/several polygons needs 'triangle': {exc}"
        ) from exc
    local = {g: i for i, g in enumerate(ids)}
    segs = []
    for poly in facet_polys:
        poly = [int(x) for x in poly]
        if len(poly) == 2:
            segs.append((local[poly[0]], local[poly[1]]))
        elif len(poly) >= 3:
            segs += [(local[poly[i]], local[poly[(i + 1) % len(poly)]]) for i in range(len(poly))]
    data: dict[str, Any] = {"vertices": v2, "segments": np.asarray(segs, dtype=np.int32)}
    if len(holes):
        data["holes"] = holes
    out = triangle.triangulate(data, "pQ")
    if len(out["vertices"]) != len(ids):
        raise ValueError("facet polygons intersect (triangle added vertices)")
    return [tuple(ids[int(k)] for k in t) for t in out["triangles"]]  # type: ignore[misc]


def orient_outward(V: np.ndarray, F: np.ndarray) -> np.ndarray:
    """Orient a closed triangle surface coherently, each component with outward normals.

    Coherence is combinatorial (a breadth-first walk over edge-adjacent triangles, each shared
    edge traversed in opposite directions); outward is decided by the exact sign of each
    component's signed volume (Fractions). Raises ValueError naming an edge shared by more
    than two triangles, or a component that cannot be oriented (non-orientable).
    """
    F = F.copy()
    adj: dict[tuple[int, int], list[int]] = {}
    for t, tri in enumerate(F):
        for k in range(3):
            a, b = int(tri[k]), int(tri[(k + 1) % 3])
            adj.setdefault((min(a, b), max(a, b)), []).append(t)
    for e, ts in adj.items():
        if len(ts) > 2:
            raise ValueError(f"edge {e} is shared by {len(ts)} triangles (non-manifold surface)")
    seen = np.zeros(len(F), dtype=bool)
    for start in range(len(F)):
        if seen[start]:
            continue
        comp = [start]
        seen[start] = True
        queue = [start]
        while queue:
            t = queue.pop()
            tri = F[t]
            for k in range(3):
                a, b = int(tri[k]), int(tri[(k + 1) % 3])
                for u in adj[(min(a, b), max(a, b))]:
                    if u == t:
                        continue
                    ut = [int(x) for x in F[u]]
                    same = any(ut[j] == a and ut[(j + 1) % 3] == b for j in range(3))
                    if seen[u]:
                        if same:
                            raise ValueError(f"surface not orientable at edge {(a, b)}")
                        continue
                    if same:
                        F[u] = F[u][[0, 2, 1]]
                    seen[u] = True
                    comp.append(u)
                    queue.append(u)
        vol = Fraction(0)
        for t in comp:
            a, b, c = (tuple(Fraction(float(x)) for x in V[int(i)]) for i in F[t])
            vol += (
                a[0] * (b[1] * c[2] - b[2] * c[1])
                - a[1] * (b[0] * c[2] - b[2] * c[0])
                + a[2] * (b[0] * c[1] - b[1] * c[0])
            )
        if vol < 0:
            F[comp] = F[comp][:, [0, 2, 1]]
    return F


def plc_surface(plc: PLC, *, oriented: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """The PLC's facets as a triangle surface (vertices, (k, 3) triangles), no new vertices.

    Triangles keep the input's vertex indices; unreferenced vertices are kept too. With
    ``oriented=True`` the triangles are made coherent and outward (:func:`orient_outward`).
    """
    if plc.dim != 3:
        raise ValueError("plc_surface is for 3D PLCs")
    V = plc.vertices
    tris: list[tuple[int, int, int]] = []
    for fi, facet in enumerate(plc.facets):
        loops = [np.asarray(p, dtype=np.int64) for p in facet.polygons]
        ids = sorted({int(x) for p in loops for x in p})
        if len(ids) < 3:
            continue
        axis = _drop_axis(
            V[np.asarray([int(x) for x in loops[0]])] if len(loops[0]) >= 3 else V[ids]
        )
        keep = [k for k in range(3) if k != axis]
        holes = np.asarray(facet.holes, dtype=np.float64).reshape(-1, 3)
        try:
            if len(loops) == 1 and len(loops[0]) >= 3 and len(holes) == 0:
                pts2 = {
                    i: (Fraction(float(V[i, keep[0]])), Fraction(float(V[i, keep[1]]))) for i in ids
                }
                tris += ear_clip([int(x) for x in loops[0]], pts2)
            else:
                v2 = V[ids][:, keep]
                tris += _triangle_facet(loops, holes[:, keep], v2, ids)
        except ValueError as exc:
            raise ValueError(f"facet {fi}: {exc}") from exc
    F = np.asarray(tris, dtype=np.int64).reshape(-1, 3)
    if oriented:
        F = orient_outward(V, F)
    return V.copy(), F


def boundary_triangles(mesh: Mesh) -> np.ndarray:
    """Triangles of a tet mesh that belong to exactly one tet (its boundary), as (k, 3)."""
    if mesh.dim != 3 or len(mesh.cells) == 0:
        return np.zeros((0, 3), dtype=np.int64)
    c = mesh.cells
    faces = np.concatenate([c[:, [1, 2, 3]], c[:, [0, 3, 2]], c[:, [0, 1, 3]], c[:, [0, 2, 1]]])
    key = np.sort(faces, axis=1)
    _, inv, counts = np.unique(key, axis=0, return_inverse=True, return_counts=True)
    return faces[counts[inv.ravel()] == 1]


def _compact(V: np.ndarray, F: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    used, inv = np.unique(F.ravel(), return_inverse=True)
    return V[used], inv.reshape(F.shape)


def hausdorff(mesh: Mesh, plc: PLC, samples: int = 20000) -> dict[str, float]:
    """Symmetric Hausdorff distance between ``mesh``'s boundary and ``plc``'s surface.

    Returns ``max`` (the symmetric maximum), ``mean_out_to_in``, ``out_to_in``, ``in_to_out``
    and ``relative`` (``max`` over the input's bounding-box diagonal). Raises
    :class:`EngineUnavailable` when pymeshlab is missing.
    """
    try:
        import pymeshlab
    except ImportError as exc:
        raise EngineUnavailable(f"pymeshlab not installed: {exc}") from exc
    if plc.dim != 3:
        raise EngineUnavailable("Hausdorff distance is measured on 3D surfaces only")
    iv, it = plc_surface(plc)
    ot = boundary_triangles(mesh)
    if len(ot) == 0 or len(it) == 0:
        raise ValueError("empty surface")
    ms = pymeshlab.MeshSet()
    # Only the surfaces' own vertices: pymeshlab samples every vertex it is given, and an
    # interior vertex of the volume mesh is not on its boundary.
    for verts, tris in (_compact(mesh.vertices, ot), _compact(iv, it)):
        ms.add_mesh(
            pymeshlab.Mesh(np.ascontiguousarray(verts), np.ascontiguousarray(tris.astype(np.int32)))
        )
    kw = {"samplevert": True, "sampleedge": True, "sampleface": True, "samplenum": samples}
    a = ms.get_hausdorff_distance(sampledmesh=0, targetmesh=1, **kw)
    b = ms.get_hausdorff_distance(sampledmesh=1, targetmesh=0, **kw)
    diag = float(np.linalg.norm(plc.vertices.max(axis=0) - plc.vertices.min(axis=0)))
    hmax = max(float(a["max"]), float(b["max"]))
    return {
        "max": hmax,
        "out_to_in": float(a["max"]),
        "in_to_out": float(b["max"]),
        "mean_out_to_in": float(a["mean"]),
        "relative": hmax / diag if diag > 0 else float("nan"),
        "samples": int(a["n_samples"]) + int(b["n_samples"]),
    }
