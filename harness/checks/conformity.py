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
        for fi, info in ft.items():
            want = geom.facets[fi].area2_projected()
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
        metrics["facet_triangles"] = total
        metrics["facets_not_covered"] = len(bad_facets)
        if bad_facets:
            rounding = sum(1 for b in bad_facets if b["vertices_off_plane_by_rounding"])
            problems.append(f"{len(bad_facets)} input facets are not unions of mesh triangles"
                            + (f" ({rounding} with vertices off the plane by rounding)"
                               if rounding else ""))
            witness["facets"] = bad_facets[:max_witnesses]
    if problems:
        return CheckResult(NAME, False, message="; ".join(problems), witness=witness, metrics=metrics)
    msg = f"{len(covers)} input edges covered by {metrics['subsegments']} mesh edges"
    if "facets" in metrics:
        msg += f"; {metrics['facets']} facets covered by {metrics['facet_triangles']} triangles"
    return CheckResult(NAME, True, message=msg, metrics=metrics)
