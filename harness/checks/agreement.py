"""2D/3D agreement: each facet's own triangulation equals the 3D mesh's triangles on it.

Owns: :func:`check_agreement`. For every input facet id in ``mesh.facet_triangulations``
(the facet's 2D mesh, as reported by the mesher), its set of triangles (as vertex sets) must
equal the set of triangles of the 3D mesh lying on that facet: with a PLC, the cell faces
whose vertices are exactly in the facet's plane and whose centroid is exactly in its closed
region (:meth:`CheckContext.facet_triangles`); without one, ``mesh.faces`` marked with that
facet id. The witness lists triangles present on one side only.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ._context import CheckContext, MeshFormatError, get_context
from ._domain import DomainError
from .result import CheckResult, not_applicable

NAME = "agreement"


def _as_set(tris: np.ndarray) -> set[tuple[int, ...]]:
    t = np.sort(np.asarray(tris, dtype=np.int64).reshape(-1, 3), axis=1)
    return {tuple(int(x) for x in r) for r in t}


def check_agreement(
    mesh: Any, plc: Any = None, *, ctx: CheckContext | None = None, max_witnesses: int = 5,
    **_: Any,
) -> CheckResult:
    if mesh.dim != 3:
        return not_applicable(NAME, "2D mesh: no facet triangulations to compare")
    ft = mesh.facet_triangulations
    if not ft:
        return not_applicable(NAME, "the mesh reports no per-facet triangulations")
    try:
        ctx = get_context(mesh, plc, ctx)
        on = ctx.facet_triangles() if plc is not None else None
    except (MeshFormatError, DomainError) as exc:
        return CheckResult(NAME, False, message=str(exc))
    topo = ctx.topology
    if on is None and (mesh.faces is None or mesh.face_markers is None):
        return not_applicable(NAME, "no PLC and no marked mesh.faces to compare against")
    bad = []
    compared = 0
    for fid in sorted(ft):
        own = _as_set(ft[fid])
        if on is not None:
            if fid not in on:
                bad.append({"facet": int(fid), "reason": "no such input facet"})
                continue
            mesh_set = _as_set(topo.facets[on[fid]["triangles"]])
        else:
            sel = np.asarray(mesh.face_markers) == fid
            mesh_set = _as_set(np.asarray(mesh.faces)[sel])
        compared += 1
        if own != mesh_set:
            bad.append({
                "facet": int(fid), "facet_triangles": len(own), "mesh_triangles": len(mesh_set),
                "only_in_facet_mesh": sorted(own - mesh_set)[:max_witnesses],
                "only_in_3d_mesh": sorted(mesh_set - own)[:max_witnesses],
            })
    metrics = {"facets_compared": compared, "facets_disagreeing": len(bad),
               "against": "plc" if on is not None else "mesh.faces"}
    if bad:
        return CheckResult(NAME, False, message=f"{len(bad)} facets' own triangulations differ "
                           "from the 3D mesh", witness={"facets": bad[:max_witnesses]},
                           metrics=metrics)
    return CheckResult(NAME, True, message=f"{compared} facet triangulations equal the 3D mesh's",
                       metrics=metrics)
