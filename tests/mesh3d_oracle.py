"""The exact oracle of the 3D mesher's property tests (test_mesh3d_*.py).

:func:`mesh_problems` meshes a PLC through the harness adapter (``Ours3DEngine``: exact
vertex positions rebuilt from the reported provenance) and returns every way the result falls
short of what ``incremesh.mesh3d`` promises, as messages (empty = all properties hold):

- the run completed (``complete``, ``stop_reason == "complete"``);
- the harness's independent exact checks (``harness.checks``): validity (orientation,
  manifold boundary, exact volume when the divergence theorem defines it), conformity (input
  edges unions of mesh edges, facets unions of mesh triangles, exact areas), Delaunay (no
  vertex strictly inside an open circumball, on the exact positions), constrained Delaunay,
  agreement (each facet's own 2D mesh = the 3D mesh's triangles on it, compared on every
  facet), quality (radius-edge and volume bounds on every tetrahedron not excused by a small
  input angle);

and the checks written here, each tested on a broken mesh in test_mesh3d_oracle.py:

- :func:`volume_problems`: the exact total volume equals the domain's, given by the test
  (the validity check compares it too, where the divergence theorem defines it);
- :func:`vertex_problems`: every input vertex is the output vertex of the same id at exactly
  its input position (isolated vertices included);
- :func:`boundary_problems`: the reported boundary triangles (``mesh.faces`` with their facet)
  and subsegments (``mesh.edges`` with their input edge) are exactly the ones the checks find;
- :func:`region_problems`: each tetrahedron carries the attribute of the region containing it
  and respects that region's volume bound (exact).
"""

from __future__ import annotations

from collections.abc import Callable
from fractions import Fraction

import numpy as np

from harness.checks import CheckContext, run_all
from harness.compare.base import Bounds
from harness.compare.ours import Ours3DEngine
from harness.mesh import Mesh
from harness.plc import PLC

BUDGET = 300.0  # seconds per mesh (the adapter gives the mesher 60% of it as its time limit)
SKIP = ("lfs", "termination")  # a measure and a report; completion is checked directly


def mesh3d(plc: PLC, bounds: Bounds, budget: float = BUDGET) -> Mesh:
    return Ours3DEngine().mesh(plc, bounds, budget)


def volume_problems(ctx: CheckContext, volume: Fraction) -> list[str]:
    got = ctx.total_measure()
    return [] if got == volume else [f"mesh volume {got} != domain volume {volume}"]


def vertex_problems(mesh: Mesh, plc: PLC) -> list[str]:
    out = []
    for i, p in enumerate(plc.vertices):
        want = tuple(Fraction(float(x)) for x in p)
        if i >= len(mesh.vertices) or mesh.exact_point(i) != want:
            out.append(f"input vertex {i} is not output vertex {i} at {tuple(map(float, p))}")
    return out


def boundary_problems(mesh: Mesh, ctx: CheckContext) -> list[str]:
    topo = ctx.topology
    found = {
        (tuple(sorted(map(int, topo.facets[t]))), f)
        for f, info in ctx.facet_triangles().items()
        for t in info["triangles"]
    }
    faces = np.zeros((0, 3), np.int64) if mesh.faces is None else mesh.faces
    marks = np.zeros(0, np.int64) if mesh.face_markers is None else mesh.face_markers
    told = {(tuple(sorted(map(int, t))), int(f)) for t, f in zip(faces, marks)}
    out = []
    if len(told) != len(faces):
        out.append(f"{len(faces) - len(told)} reported boundary triangles are repeated")
    if found != told:
        out.append(
            f"reported boundary triangles differ from those on the facets: "
            f"{sorted(found - told)[:3]} not reported, {sorted(told - found)[:3]} not on them"
        )
    chains = {
        (min(u, v), max(u, v), k)
        for k, (_, _, ch, _) in ctx.segment_covers().items()
        for u, v in zip(ch[:-1], ch[1:])
    }
    edges = np.zeros((0, 2), np.int64) if mesh.edges is None else mesh.edges
    emarks = np.zeros(0, np.int64) if mesh.edge_markers is None else mesh.edge_markers
    got = {(int(min(a, b)), int(max(a, b)), int(k)) for (a, b), k in zip(edges, emarks)}
    if chains != got or len(got) != len(edges):
        out.append(
            f"reported subsegments differ from the input edges' chains: "
            f"{sorted(chains - got)[:3]} not reported, {sorted(got - chains)[:3]} not on them"
        )
    return out


RegionOf = Callable[[tuple[Fraction, Fraction, Fraction]], tuple[float, Fraction | None]]


def region_problems(mesh: Mesh, ctx: CheckContext, region_of: RegionOf) -> list[str]:
    """``region_of(centroid)`` -> (attribute, max volume or None) of the region holding it."""
    if mesh.cell_attributes is None:
        return ["the mesh reports no region attributes"]
    out = []
    for k, t in enumerate(mesh.cells):
        pts = [mesh.exact_point(int(i)) for i in t]
        c = tuple(sum(p[a] for p in pts) / 4 for a in range(3))
        attr, vmax = region_of(c)  # type: ignore[arg-type]
        if float(mesh.cell_attributes[k]) != attr:
            out.append(
                f"tetrahedron {k} has attribute {mesh.cell_attributes[k]}, its region {attr}"
            )
        if vmax is not None and Fraction(int(ctx.dets[k]), 6 * ctx.D**3) > vmax:
            out.append(f"tetrahedron {k} exceeds its region's volume bound {vmax}")
        if len(out) >= 5:
            break
    return out


def mesh_problems(
    plc: PLC,
    bounds: Bounds,
    volume: Fraction | None,
    *,
    region_of: RegionOf | None = None,
    mesh: Mesh | None = None,
) -> list[str]:
    """Every promised property of ``incremesh.mesh3d`` on ``plc`` (see the module docstring)."""
    m = mesh3d(plc, bounds) if mesh is None else mesh
    if m.info.get("complete") is not True or m.info.get("stop_reason") != "complete":
        return [
            (
                f"incomplete: complete={m.info.get('complete')}, stop_reason="
                f"{m.info.get('stop_reason')!r}, {len(m.vertices)} vertices"
            )
        ]
    results = run_all(m, plc, bounds=bounds, skip=SKIP)
    out = [f"{r.name}: {r.message}" for r in results if r.applicable and not r.passed]
    ag = next(r for r in results if r.name == "agreement")
    compared = ag.metrics.get("facets_compared", -1) + ag.metrics.get("exterior_facets", 0)
    if not ag.applicable or compared != len(plc.facets):
        out.append(f"agreement not checked on every facet: {ag.message}")
    ctx = CheckContext(m, plc)
    if volume is not None:  # else only where the validity check defines the domain's volume
        out += volume_problems(ctx, volume)
    out += vertex_problems(m, plc)
    out += boundary_problems(m, ctx)
    if region_of is not None:
        out += region_problems(m, ctx, region_of)
    return out
