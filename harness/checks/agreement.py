"""2D/3D agreement (Lemma 4.7 of the paper): each facet's mesh is the 3D mesh's, and Delaunay.

Owns: :func:`check_agreement`, two parts, per input facet:

(a) **own face mesh = 3D mesh.** The mesher's own 2D face mesh of each facet (the "in"
    triangles it reports: ``mesh.info["facet_triangles"]`` ((k, 3) output vertex ids) with
    ``mesh.info["facet_triangle_facet"]`` ((k,) input facet ids), or
    ``mesh.facet_triangulations`` {facet id: (k, 3)}) equals, as a set of vertex triples, the
    set of the 3D mesh's triangles lying on that facet: with a PLC, the cell faces whose
    vertices are exactly in the facet's closed region and whose centroid is too
    (:meth:`CheckContext.facet_triangles`, from the exact positions); without one, the
    engine's ``mesh.faces`` marked with that facet id. The witness lists the triangles on one
    side only. Not applicable when the engine reports no face meshes.
(b) **the 3D mesh's triangles on a facet form a Delaunay triangulation of the vertices lying
    on it**, in the facet's plane, decided exactly, independently of (a) and of any engine
    label (so it applies to TetGen and CGAL too): with T the triangles found geometrically
    and V the mesh vertices (of cells) lying exactly in the facet's closed region,
    - *covering exactly*: oriented counterclockwise in the facet's projection, the sum of the
      triangles' boundaries equals the facet region's boundary chain subdivided at the
      vertices of V on it (so the triangles tile the region once: the winding number of
      their sum is the region's indicator, and all are positive);
    - *using every vertex*: each vertex of V is a corner of a triangle of T;
    - *empty circles*: no vertex of V is strictly inside the circumcircle of a triangle of T
      (open circles: cocircular ties are accepted whichever way they were resolved). The
      circle is the intersection of the plane with the sphere through the triangle and an
      apex a + n off the plane (n the triangle's integer normal), so the test is an exact
      insphere sign; candidates come from a box around the exact circumcentre (the proven
      filters of :mod:`harness.checks._filters`).
"""

from __future__ import annotations

from collections import defaultdict
from fractions import Fraction
from typing import Any

import numpy as np

from ._context import CheckContext, MeshFormatError, get_context
from ._domain import DomainError, FacetGeom
from ._filters import TINY, BoxIndex, U
from .bulk import insphere_signs
from .result import CheckResult, not_applicable

NAME = "agreement"


def _as_set(tris: np.ndarray) -> set[tuple[int, ...]]:
    t = np.sort(np.asarray(tris, dtype=np.int64).reshape(-1, 3), axis=1)
    return {tuple(int(x) for x in r) for r in t}


def own_face_meshes(mesh: Any) -> dict[int, np.ndarray] | None:
    """The mesher's own face meshes: facet id -> (k, 3) output vertex ids, or None."""
    info = mesh.info or {}
    ft, ff = info.get("facet_triangles"), info.get("facet_triangle_facet")
    if ft is not None and ff is not None:
        t = np.asarray(ft, dtype=np.int64).reshape(-1, 3)
        f = np.asarray(ff, dtype=np.int64).ravel()
        if len(f) != len(t):
            raise MeshFormatError(f"info['facet_triangles'] has {len(t)} rows but "
                                  f"info['facet_triangle_facet'] {len(f)}")
        return {int(k): t[f == k] for k in np.unique(f)}
    if mesh.facet_triangulations:
        return {int(k): np.asarray(v, dtype=np.int64).reshape(-1, 3)
                for k, v in mesh.facet_triangulations.items()}
    return None


def _part_a(ctx: CheckContext, own: dict[int, np.ndarray], on: dict[int, Any] | None,
            max_witnesses: int) -> tuple[list[dict[str, Any]], int]:
    mesh, topo = ctx.mesh, ctx.topology
    bad = []
    compared = 0
    nfacets = len(ctx.plc.facets) if ctx.plc is not None else None
    if on is not None:  # a facet the engine meshed as empty must still be compared
        own = {**{fi: np.zeros((0, 3), np.int64) for fi in on}, **own}
    exterior = ctx.exterior_facets if on is not None else frozenset()
    for fid in sorted(own):
        if fid in exterior:
            continue  # outside the domain: no 3D triangles to agree with (conformity: none)
        mine = _as_set(own[fid])
        if (own[fid] >= ctx.n).any() or (own[fid] < 0).any():
            bad.append({"facet": int(fid), "reason": "face mesh refers to a vertex out of range"})
            continue
        if on is not None:
            if fid not in on:
                bad.append({"facet": int(fid), "reason": f"no such input facet (the input has "
                            f"{nfacets})"})
                continue
            mesh_set = _as_set(topo.facets[on[fid]["triangles"]])
        else:
            sel = np.asarray(mesh.face_markers) == fid
            mesh_set = _as_set(np.asarray(mesh.faces)[sel])
        compared += 1
        if mine != mesh_set:
            bad.append({
                "facet": int(fid), "facet_triangles": len(mine), "mesh_triangles": len(mesh_set),
                "only_in_facet_mesh": sorted(mine - mesh_set)[:max_witnesses],
                "only_in_3d_mesh": sorted(mesh_set - mine)[:max_witnesses],
            })
    return bad, compared


def _boundary_chain(ctx: CheckContext, f: FacetGeom, members: np.ndarray,
                    ) -> tuple[dict[tuple[int, int], int], str]:
    """The facet region's boundary chain in mesh edges: each boundary piece (a, b) of the
    region, coefficient c, becomes the mesh vertices of ``members`` exactly on the segment ab,
    in order, each consecutive pair with coefficient c (direction a -> b)."""
    P = ctx.M.ints
    pm = ctx.plc_to_mesh
    out: dict[tuple[int, int], int] = defaultdict(int)
    F = ctx.floats
    index = BoxIndex(F[members])
    for (a, b), c in f.chain3d().items():
        ma, mb = int(pm[a]), int(pm[b])
        if ma < 0 or mb < 0:
            return {}, f"input vertex {a if ma < 0 else b} is not a mesh vertex"
        A = [int(x) for x in P[ma]]
        d = [int(x) - y for x, y in zip(P[mb], A)]
        L = sum(x * x for x in d)
        on = []
        # a point of the segment is in its box: no margin (monotone rounding, _filters)
        box = index.query(np.minimum(F[ma], F[mb]), np.maximum(F[ma], F[mb]))
        for v in members[box].tolist():
            w = [int(x) - y for x, y in zip(P[v], A)]
            if any(d[s] * w[t] != d[t] * w[s] for s in range(3) for t in range(s + 1, 3)):
                continue
            t = sum(x * y for x, y in zip(w, d))
            if 0 <= t <= L:
                on.append((t, v))
        chain = [v for _, v in sorted(on)]
        for u, v in zip(chain[:-1], chain[1:]):
            if u < v:
                out[(u, v)] += c
            else:
                out[(v, u)] -= c
    return {k: c for k, c in out.items() if c}, ""


def _part_b_facet(ctx: CheckContext, f: FacetGeom, tri_ids: np.ndarray, used: np.ndarray,
                  max_witnesses: int) -> dict[str, Any] | None:
    """Problems of facet f for part (b), or None."""
    P = ctx.M.ints
    topo = ctx.topology
    members = ctx.facet_members(f.index)
    members = members[used[members]]
    tris = topo.facets[tri_ids].copy() if len(tri_ids) else np.zeros((0, 3), np.int64)
    problems: dict[str, Any] = {}
    k0, k1 = f.keep
    # orient each triangle counterclockwise in the facet's projection
    if len(tris):
        a, b, c = P[tris[:, 0]], P[tris[:, 1]], P[tris[:, 2]]
        o = (b[:, k0] - a[:, k0]) * (c[:, k1] - a[:, k1]) - (b[:, k1] - a[:, k1]) * (c[:, k0] - a[:, k0])
        flip = np.asarray(o < 0, dtype=bool)
        tris[flip] = tris[flip][:, [0, 2, 1]]
        flat = np.nonzero(np.asarray(o == 0, dtype=bool))[0]
        if len(flat):
            problems["degenerate_triangles"] = tris[flat][:max_witnesses].tolist()
    # covering exactly: sum of triangle boundaries = the region's boundary chain
    want, why = _boundary_chain(ctx, f, members)
    if why:
        problems["boundary"] = why
    else:
        got: dict[tuple[int, int], int] = defaultdict(int)
        for t in tris.tolist():
            for u, v in ((t[0], t[1]), (t[1], t[2]), (t[2], t[0])):
                if u < v:
                    got[(u, v)] += 1
                else:
                    got[(v, u)] -= 1
        got = {k: c for k, c in got.items() if c}
        diff = sorted(set(got) ^ set(want) | {k for k in set(got) & set(want) if got[k] != want[k]})
        if diff:
            problems["boundary_mismatch"] = [
                {"edge": list(e), "triangles": got.get(e, 0), "facet_boundary": want.get(e, 0)}
                for e in diff[:max_witnesses]]
    # every vertex on the facet is a corner
    corners = set(np.unique(tris).tolist()) if len(tris) else set()
    unused = [int(v) for v in members if int(v) not in corners]
    if unused:
        problems["vertices_not_in_a_triangle"] = unused[:max_witnesses]
    # empty open circumcircles, in the facet's plane
    viol = _circle_violations(ctx, tris, members, max_witnesses)
    if viol:
        problems["delaunay"] = viol
    if not problems:
        return None
    return {"facet": int(f.index), "triangles": len(tris), "vertices": len(members), **problems}


def _circle_violations(ctx: CheckContext, tris: np.ndarray, members: np.ndarray,
                       max_witnesses: int) -> list[dict[str, Any]]:
    """(triangle, vertex) pairs with the vertex of ``members`` strictly inside the triangle's
    circumcircle, exactly. Candidates: the exact circumcentre c and radius R of each triangle,
    their correct roundings C, r (r = sqrt(fl(R^2)) (1 + 4u) >= R), and the box
    C -+ (r + 4u (|C| + r)) + TINY, which holds c -+ R (|C - c| <= u |C|) whatever the
    rounding of its own computation; a member whose correctly rounded position is outside
    the box is outside the circle (monotone rounding, :mod:`harness.checks._filters`)."""
    if len(tris) == 0 or len(members) == 0:
        return []
    P, D = ctx.M.ints, ctx.D
    floats = ctx.floats
    index = BoxIndex(floats[members])
    out: list[dict[str, Any]] = []
    apex_rows: list[list[int]] = []
    pair_t: list[int] = []
    pair_q: list[int] = []
    pair_a: list[int] = []
    for ti, (a, b, c) in enumerate(tris.tolist()):
        A = [int(x) for x in P[a]]
        e1 = [int(x) - y for x, y in zip(P[b], A)]
        e2 = [int(x) - y for x, y in zip(P[c], A)]
        n = [e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
             e1[0] * e2[1] - e1[1] * e2[0]]
        nn = sum(x * x for x in n)
        if nn == 0:
            continue  # reported as degenerate
        l1, l2 = sum(x * x for x in e1), sum(x * x for x in e2)
        # circumcentre offset: (|e1|^2 (e2 x n) + |e2|^2 (n x e1)) / (2 |n|^2)
        e2n = [e2[1] * n[2] - e2[2] * n[1], e2[2] * n[0] - e2[0] * n[2], e2[0] * n[1] - e2[1] * n[0]]
        ne1 = [n[1] * e1[2] - n[2] * e1[1], n[2] * e1[0] - n[0] * e1[2], n[0] * e1[1] - n[1] * e1[0]]
        num = [l1 * x + l2 * y for x, y in zip(e2n, ne1)]
        den = 2 * nn
        C = np.asarray([float(Fraction(A[i] * den + num[i], den * D)) for i in range(3)])
        R2 = Fraction(sum(x * x for x in num), den * den * D * D)
        r = float(R2) ** 0.5 * (1 + 4 * U)
        w = r + 4 * U * (np.abs(C) + r) + TINY
        cand = members[index.query(C - w, C + w)]
        cand = cand[(cand != a) & (cand != b) & (cand != c)]
        if len(cand):
            pair_a += [ctx.n + len(apex_rows)] * len(cand)  # the apex a + n, appended below
            apex_rows.append([x + y for x, y in zip(A, n)])
            pair_t += [ti] * len(cand)
            pair_q += [int(v) for v in cand]
    if not pair_q:
        return out
    pts = np.concatenate([P, np.asarray(apex_rows, dtype=object).reshape(-1, 3)])
    tt = np.asarray(pair_t, dtype=np.int64)
    q = np.asarray(pair_q, dtype=np.int64)
    ap = np.asarray(pair_a, dtype=np.int64)
    s = insphere_signs(pts, tris[tt, 0], tris[tt, 1], tris[tt, 2], ap, q)
    for k in np.nonzero(s > 0)[0][:max_witnesses]:
        out.append({"triangle": tris[tt[k]].tolist(), "vertex": int(q[k])})
    return out


def check_agreement(
    mesh: Any, plc: Any = None, *, ctx: CheckContext | None = None, max_witnesses: int = 5,
    **_: Any,
) -> CheckResult:
    if mesh.dim != 3:
        return not_applicable(NAME, "2D mesh: no facet meshes to compare")
    try:
        own = own_face_meshes(mesh)
        ctx = get_context(mesh, plc, ctx)
        on = ctx.facet_triangles() if plc is not None else None
    except (MeshFormatError, DomainError) as exc:
        return CheckResult(NAME, False, message=str(exc))
    has_b = plc is not None and bool(plc.facets)
    if own is None and not has_b:
        return not_applicable(NAME, "the mesh reports no face meshes and no input is given")
    problems: list[str] = []
    witness: dict[str, Any] = {}
    metrics: dict[str, Any] = {}
    if own is not None:
        if on is None and (mesh.faces is None or mesh.face_markers is None):
            metrics["a_not_run"] = "no input and no marked mesh.faces to compare against"
        else:
            bad, compared = _part_a(ctx, own, on, max_witnesses)
            metrics.update({"facets_compared": compared, "facets_disagreeing": len(bad),
                            "exterior_facets": len(ctx.exterior_facets) if on is not None else 0,
                            "against": "plc" if on is not None else "mesh.faces"})
            if bad:
                problems.append(f"{len(bad)} facets' own meshes differ from the 3D mesh")
                witness["facets"] = bad[:max_witnesses]
    else:
        metrics["a_not_run"] = "the mesh reports no face meshes"
    if has_b:
        assert on is not None
        used = np.zeros(ctx.n, dtype=bool)
        used[ctx.cells.ravel()] = True
        bad_b = []
        for f in ctx.geom.facets:
            if f.index in ctx.exterior_facets:
                continue  # no triangle of the mesh on it (the conformity check's)
            p = _part_b_facet(ctx, f, on[f.index]["triangles"], used, max_witnesses)
            if p is not None:
                bad_b.append(p)
        metrics.update({"facets_delaunay_checked": len(ctx.geom.facets)
                        - len(ctx.exterior_facets),
                        "facets_not_delaunay_triangulations": len(bad_b)})
        if bad_b:
            problems.append(f"{len(bad_b)} facets' triangles in the 3D mesh are not a Delaunay "
                            "triangulation of the vertices on the facet")
            witness["not_delaunay_triangulation"] = bad_b[:max_witnesses]
    if problems:
        return CheckResult(NAME, False, message="; ".join(problems), witness=witness,
                           metrics=metrics)
    parts = []
    if "facets_compared" in metrics:
        parts.append(f"{metrics['facets_compared']} facet meshes equal the 3D mesh's")
    if has_b:
        parts.append(f"{metrics['facets_delaunay_checked']} facets exactly Delaunay-triangulated")
    return CheckResult(NAME, True, message="; ".join(parts), metrics=metrics)
