"""Conformity: every input edge is a union of mesh edges, every input facet of mesh triangles.

Owns: :func:`check_conformity`. All decisions exact (integer numerators):

- each input edge (2D: the segments; 3D: the segments and the facets' polygon edges) has a
  mesh vertex exactly at each end, and a walk along mesh edges from one end reaches the other
  through vertices that are exactly collinear with it and strictly advancing (so the mesh
  vertices on it cover it end to end with consecutive mesh edges);
- (3D) the mesh triangles lying on each input facet (all three vertices exactly in its plane,
  centroid exactly in its closed region, holes respected) cover its exact area. Given a valid
  mesh (see ``validity``) and covered edges, triangles cannot overlap or leave the facet, so
  equal exact areas mean the facet is exactly a union of mesh triangles.

Which mesh vertices lie on which input edge or facet is derived from the exact positions,
never from the engine's labels. The labels an engine reports are verified as hints, and a
wrong one is a failure: each reported subsegment (``mesh.edges`` with ``edge_markers``, the
input segment id) must be a mesh edge lying exactly on that input segment; each reported
boundary triangle (``mesh.faces`` with ``face_markers``, the input facet id) must be one of
the mesh triangles found on that facet; per-vertex labels in ``mesh.info``
(``vertex_segment``: input segment id or -1; ``vertex_facet``: input facet id or -1) must
name a feature the vertex lies on exactly. Mesh edges on input segments that the engine did
not report are counted (``subsegments_not_reported``), not failed; so are labels beyond the
input's segments on boundary edges (hull segments an engine adds for a point set).

A diagnostic (floats, never a decision) tells rounded Steiner points from missing edges:
a failed edge whose walk can be completed through vertices within 1e-9 |ab| of the line is
reported as ``covered_up_to_rounding`` with its largest relative deviation; a failed facet
reports how many mesh vertices lie within 2^-38 of the coordinates' magnitude of its plane
without being exactly on it (``vertices_off_plane_by_rounding``).
"""

from __future__ import annotations

from collections import Counter
from fractions import Fraction
from typing import Any

import numpy as np

from ._context import CheckContext, MeshFormatError, get_context
from ._domain import DomainError
from .result import CheckResult, not_applicable

NAME = "conformity"
NEAR_MISS_REL = 1e-9  # diagnostic only: "covered up to rounding" when deviations are this small


def _float_walk(ctx: CheckContext, a: int, b: int, start: int) -> float | None:
    """Diagnostic (floats, no decision): continue a failed walk from ``start`` to ``b``,
    always taking the advancing neighbour nearest to the line ab; the largest perpendicular
    deviation met, relative to |ab|, if b is reached with all of them below NEAR_MISS_REL,
    else None. Tells rounded Steiner points (an engine's float output) from missing edges."""
    V = ctx.approx
    A, B = V[a], V[b]
    d = B - A
    L = float(np.linalg.norm(d))
    if L == 0:
        return None
    u = d / L
    cur, worst = start, 0.0
    for _ in range(ctx.n):
        if cur == b:
            return worst
        nb = ctx.topology.neighbours(cur)
        w = V[nb] - A
        t = w @ u
        perp = np.linalg.norm(w - t[:, None] * u[None, :], axis=1) / L
        ok = (t > float((V[cur] - A) @ u)) & (t <= L * (1 + NEAR_MISS_REL)) & (perp <= NEAR_MISS_REL)
        if not ok.any():
            return None
        k = int(np.argmin(np.where(ok, perp, np.inf)))
        worst = max(worst, float(perp[k]))
        cur = int(nb[k])
    return None


def _on_segment(P: np.ndarray, G: np.ndarray, seg: tuple[int, int], v: int) -> bool:
    """Mesh vertex v (numerators P) exactly on the closed input segment seg (numerators G)."""
    A = [int(x) for x in G[seg[0]]]
    d = [int(x) - y for x, y in zip(G[seg[1]], A)]
    w = [int(x) - y for x, y in zip(P[v], A)]
    k = len(d)
    if any(d[s] * w[t] != d[t] * w[s] for s in range(k) for t in range(s + 1, k)):
        return False
    t = sum(x * y for x, y in zip(w, d))
    return 0 <= t <= sum(x * x for x in d)


def _wrong_labels(ctx: CheckContext, metrics: dict[str, Any],
                  max_witnesses: int) -> dict[str, list[dict[str, Any]]]:
    """Verify the engine's labels against the exact geometry (see the module docstring)."""
    mesh, plc = ctx.mesh, ctx.plc
    P, G = ctx.M.ints, ctx.geom.pts.ints
    # 2D: labels name input segments; 3D: input edges, in the order of plc.all_edges()
    # (segments and facet polygon edges, sorted and de-duplicated), see harness/mesh.py.
    segs = np.asarray(plc.all_edges() if ctx.dim == 3 else plc.segments,
                      dtype=np.int64).reshape(-1, 2)
    nseg, nfac = len(segs), len(plc.facets) if ctx.dim == 3 else 0
    wrong: dict[str, list[dict[str, Any]]] = {}
    checked = 0
    edge_set = {(int(a), int(b)) for a, b in ctx.topology.edges.tolist()}
    if mesh.edges is not None and mesh.edge_markers is not None and len(mesh.edges):
        E = np.asarray(mesh.edges, dtype=np.int64).reshape(-1, 2)
        K = np.asarray(mesh.edge_markers, dtype=np.int64).ravel()
        bad = []
        hull = 0
        boundary = set()
        if ctx.dim == 2:
            bf = ctx.topology.facets[ctx.topology.facet_count == 1]
            boundary = {(int(a), int(b)) for a, b in bf.tolist()}
        for (u, v), k in zip(E.tolist(), K.tolist()):
            checked += 1
            if k >= nseg and (min(u, v), max(u, v)) in boundary:
                hull += 1  # a hull segment the engine added (Triangle's -c): not an input one
            elif not (0 <= k < nseg):
                bad.append({"edge": [u, v], "segment": k, "why": "no such input segment"})
            elif not (0 <= u < ctx.n and 0 <= v < ctx.n) or (min(u, v), max(u, v)) not in edge_set:
                bad.append({"edge": [u, v], "segment": k, "why": "not a mesh edge"})
            elif not (_on_segment(P, G, tuple(segs[k]), u) and _on_segment(P, G, tuple(segs[k]), v)):
                bad.append({"edge": [u, v], "segment": k, "why": "not on the segment"})
        if bad:
            wrong["edges"] = bad
        metrics["labelled_added_hull_segments"] = hull
        if ctx.dim == 2:
            reported = {(min(u, v), max(u, v)) for u, v in E.tolist()}
            metrics["subsegments_not_reported"] = len(ctx.constraint_edges() - reported)
    if ctx.dim == 3 and mesh.faces is not None and mesh.face_markers is not None \
            and len(mesh.faces):
        F = np.sort(np.asarray(mesh.faces, dtype=np.int64).reshape(-1, 3), axis=1)
        K = np.asarray(mesh.face_markers, dtype=np.int64).ravel()
        ids = ctx.topology.facet_ids(F)
        on = {fi: set(info["triangles"].tolist()) for fi, info in ctx.facet_triangles().items()}
        bad = []
        for t, k, fid in zip(F.tolist(), K.tolist(), ids.tolist()):
            checked += 1
            if not (0 <= k < nfac):
                bad.append({"triangle": t, "facet": k, "why": "no such input facet"})
            elif fid < 0:
                bad.append({"triangle": t, "facet": k, "why": "not a mesh triangle"})
            elif fid not in on[k]:
                bad.append({"triangle": t, "facet": k, "why": "not on the facet"})
            if len(bad) > 10 * max_witnesses:
                break
        if bad:
            wrong["faces"] = bad
    info = mesh.info or {}
    for key, n_feat in (("vertex_segment", nseg), ("vertex_facet", nfac)):
        lab = info.get(key)
        if lab is None:
            continue
        lab = np.asarray(lab, dtype=np.int64).ravel()
        bad = []
        for v in np.nonzero(lab >= 0)[0].tolist():
            checked += 1
            k = int(lab[v])
            if v >= ctx.n or k >= n_feat:
                bad.append({"vertex": v, key[len("vertex_"):]: k, "why": "out of range"})
            elif key == "vertex_segment" and not _on_segment(P, G, tuple(segs[k]), v):
                bad.append({"vertex": v, "segment": k, "why": "not on the segment"})
            elif key == "vertex_facet" and v not in set(ctx.facet_members(k).tolist()):
                bad.append({"vertex": v, "facet": k, "why": "not on the facet"})
        if bad:
            wrong[key] = bad
    metrics["labels_checked"] = checked
    metrics["wrong_labels"] = sum(len(v) for v in wrong.values())
    return wrong


def check_conformity(
    mesh: Any, plc: Any = None, *, ctx: CheckContext | None = None, max_witnesses: int = 5,
    **_: Any,
) -> CheckResult:
    if plc is None:
        return not_applicable(NAME, "no PLC given")
    try:
        ctx = get_context(mesh, plc, ctx)
        geom = ctx.geom
        covers = ctx.segment_covers()
    except (MeshFormatError, DomainError) as exc:
        return CheckResult(NAME, False, message=str(exc))
    problems: list[str] = []
    witness: dict[str, Any] = {}
    bad_edges = []
    near_miss = 0
    for k, (i, j, chain, why) in covers.items():
        if why:
            w: dict[str, Any] = {"input_edge": k, "input_vertices": [i, j], "reason": why,
                                 "covered_chain": chain}
            if chain:
                dev = _float_walk(ctx, chain[0], int(ctx.plc_to_mesh[j]), chain[-1])
                if dev is not None:
                    near_miss += 1
                    w["covered_up_to_rounding"] = {"max_relative_deviation": dev}
            bad_edges.append(w)
    metrics: dict[str, Any] = {
        "input_edges": len(covers),
        "input_edges_not_covered": len(bad_edges),
        "input_edges_covered_only_up_to_rounding": near_miss,
        "subsegments": sum(max(len(c) - 1, 0) for _, _, c, _ in covers.values()),
    }
    if bad_edges:
        problems.append(f"{len(bad_edges)} input edges are not unions of mesh edges"
                        + (f" ({near_miss} only by rounding)" if near_miss else ""))
        witness["edges"] = bad_edges[:max_witnesses]
    if ctx.dim == 3 and plc.facets:
        try:
            ft = ctx.facet_triangles()
        except DomainError as exc:
            return CheckResult(NAME, False, message=str(exc), metrics=metrics)
        bad_facets = []
        total = 0
        topo = ctx.topology
        exterior = ctx.exterior_facets
        for fi, info in ft.items():
            # an exterior facet has the exterior on both sides: no triangle of the mesh on it
            want = 0 if fi in exterior else geom.facets[fi].area2_projected()
            got = info["area2"]
            total += len(info["triangles"])
            if got != want:
                # the triangles' free edges that are not on the facet's boundary show the gap
                cnt: Counter = Counter()
                for t in topo.facets[info["triangles"]].tolist():
                    for e in ((t[0], t[1]), (t[1], t[2]), (t[0], t[2])):
                        cnt[e] += 1
                cons = ctx.constraint_edges()
                free = [list(e) for e, c in cnt.items() if c == 1 and e not in cons]
                ratio = Fraction(got, want) if want else None
                bad_facets.append({
                    "facet": fi, "triangles_on_facet": len(info["triangles"]),
                    "vertices_off_plane_by_rounding": int(info["near_plane_vertices"]),
                    "covered_fraction": ratio, "free_edges_inside_facet": free[:10],
                })
        metrics["facets"] = len(ft)
        metrics["exterior_facets"] = len(exterior)
        metrics["exterior_edges"] = len(ctx.exterior_edges)
        metrics["facet_triangles"] = total
        metrics["facets_not_covered"] = len(bad_facets)
        if bad_facets:
            rounding = sum(1 for b in bad_facets if b["vertices_off_plane_by_rounding"])
            problems.append(f"{len(bad_facets)} input facets are not unions of mesh triangles"
                            + (f" ({rounding} with vertices off the plane by rounding)"
                               if rounding else ""))
            witness["facets"] = bad_facets[:max_witnesses]
    try:
        wrong = _wrong_labels(ctx, metrics, max_witnesses)
    except DomainError as exc:
        return CheckResult(NAME, False, message=str(exc), metrics=metrics)
    if wrong:
        problems.append(f"{metrics['wrong_labels']} engine labels are wrong (the labelled "
                        "element does not lie exactly on the named input feature)")
        witness["wrong_labels"] = {k: v[:max_witnesses] for k, v in wrong.items()}
    if problems:
        return CheckResult(NAME, False, message="; ".join(problems), witness=witness, metrics=metrics)
    msg = f"{len(covers)} input edges covered by {metrics['subsegments']} mesh edges"
    if "facets" in metrics:
        msg += f"; {metrics['facets']} facets covered by {metrics['facet_triangles']} triangles"
    return CheckResult(NAME, True, message=msg, metrics=metrics)
