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
"""

from __future__ import annotations

from collections import Counter
from fractions import Fraction
from typing import Any

from ._context import CheckContext, MeshFormatError, get_context
from ._domain import DomainError
from .result import CheckResult, not_applicable

NAME = "conformity"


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
    for k, (i, j, chain, why) in covers.items():
        if why:
            bad_edges.append({"input_edge": k, "input_vertices": [i, j], "reason": why,
                              "covered_chain": chain})
    metrics: dict[str, Any] = {
        "input_edges": len(covers),
        "input_edges_not_covered": len(bad_edges),
        "subsegments": sum(max(len(c) - 1, 0) for _, _, c, _ in covers.values()),
    }
    if bad_edges:
        problems.append(f"{len(bad_edges)} input edges are not unions of mesh edges")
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
                    "covered_fraction": ratio, "free_edges_inside_facet": free[:10],
                })
        metrics["facets"] = len(ft)
        metrics["facet_triangles"] = total
        metrics["facets_not_covered"] = len(bad_facets)
        if bad_facets:
            problems.append(f"{len(bad_facets)} input facets are not unions of mesh triangles")
            witness["facets"] = bad_facets[:max_witnesses]
    if problems:
        return CheckResult(NAME, False, message="; ".join(problems), witness=witness, metrics=metrics)
    msg = f"{len(covers)} input edges covered by {metrics['subsegments']} mesh edges"
    if "facets" in metrics:
        msg += f"; {metrics['facets']} facets covered by {metrics['facet_triangles']} triangles"
    return CheckResult(NAME, True, message=msg, metrics=metrics)
