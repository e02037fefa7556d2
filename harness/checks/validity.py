"""Validity: is the mesh a simplicial complex filling exactly the domain?

Owns: :func:`check_validity`. Exact tests (integer numerators, see :mod:`harness.checks.bulk`):

- every cell has distinct vertices and is positively oriented (orient2d/orient3d > 0);
- no two cells have the same vertex set;
- every facet (edge in 2D, triangle in 3D) of a cell is shared by at most two cells, and two
  cells sharing a facet induce opposite orientations on it (they lie on opposite sides; the
  same side means the cells overlap);
- the boundary (facets of exactly one cell) is closed (its oriented ridges cancel) and, with
  ``strict_manifold=True`` (default), manifold: every boundary ridge (a vertex in 2D, an edge
  in 3D) lies on exactly two boundary facets, except, given a PLC, where the input itself is
  pinched (the ridge lies on an input edge in 3D / at an input vertex in 2D);
- (2D) the star of every interior vertex winds exactly once around it (catches a fan that
  wraps twice, which passes every local test);
- with a PLC: the exact total area/volume equals the exact area/volume of the PLC's domain
  (:mod:`harness.checks._domain`); both values are reported.
"""

from __future__ import annotations

import math
from collections import defaultdict
from fractions import Fraction
from typing import Any

import numpy as np

from ._context import CheckContext, MeshFormatError, _unique_rows, get_context
from ._domain import DomainError
from .result import CheckResult

NAME = "validity"


def _cell_witness(ctx: CheckContext, c: int) -> dict[str, Any]:
    vs = ctx.cells[c].tolist()
    return {"cell": int(c), "vertices": vs, "points": [ctx.approx[v].tolist() for v in vs]}


def _interior_winding(ctx: CheckContext, boundary_edges: np.ndarray) -> np.ndarray:
    """Winding number of each interior vertex's star around it (2D, positive cells); 1 for
    vertices on the boundary or in no cell (not tested)."""
    P, c = ctx.M.ints, ctx.cells
    wind = np.zeros(ctx.n, dtype=np.int64)
    for i in range(3):
        v, a, b = c[:, i], c[:, (i + 1) % 3], c[:, (i + 2) % 3]
        vy, ay, by = P[v, 1], P[a, 1], P[b, 1]
        cross = np.asarray((ay <= vy) & (by > vy), dtype=bool)
        np.add.at(wind, v, cross.astype(np.int64))
    skip = np.ones(ctx.n, dtype=bool)
    skip[c.ravel()] = False
    skip[np.asarray(boundary_edges, dtype=np.int64).ravel()] = True
    wind[skip] = 1  # boundary and unused vertices are not tested
    return wind


def _measure_mismatch(what: str, total: Fraction, dom: Fraction) -> str:
    """The message for a mesh measure that is not exactly the domain's. When the two agree to
    double precision (the difference comes from output vertices rounded off the input's
    segments or facets), say so and by how much, instead of printing two equal-looking
    numbers."""
    diff = total - dom
    rel = float(abs(diff / dom)) if dom else math.inf
    if float(total) == float(dom) or rel < 2.0**-40:
        return (f"mesh {what} differs from the domain {what} {float(dom):.17g} by "
                f"{float(diff):.3g} (relative {rel:.2g}): a rounding-size difference, as from "
                f"output vertices rounded off the input's features")  # fmt: skip
    return (f"mesh {what} {float(total):.17g} != domain {what} {float(dom):.17g} (difference "
            f"{float(diff):.3g}, relative {rel:.2g})")  # fmt: skip


def check_validity(
    mesh: Any, plc: Any = None, *, strict_manifold: bool = True, ctx: CheckContext | None = None,
    **_: Any,
) -> CheckResult:
    try:
        ctx = get_context(mesh, plc, ctx)
    except MeshFormatError as exc:
        return CheckResult(NAME, False, message=f"malformed mesh: {exc}")
    d = ctx.dim
    cells = ctx.cells
    m = len(cells)
    problems: list[str] = []
    witness: dict[str, Any] = {}
    metrics: dict[str, Any] = {"cells": m, "vertices": ctx.n}
    if m == 0:
        return CheckResult(NAME, False, message="the mesh has no cells", metrics=metrics)
    # distinct vertices per cell
    srt = np.sort(cells, axis=1)
    rep = np.nonzero((srt[:, 1:] == srt[:, :-1]).any(axis=1))[0]
    metrics["cells_with_repeated_vertex"] = len(rep)
    if len(rep):
        problems.append(f"{len(rep)} cells repeat a vertex")
        witness["repeated_vertex"] = _cell_witness(ctx, int(rep[0]))
    # orientation
    o = ctx.orientation
    neg = np.nonzero(o < 0)[0]
    flat = np.nonzero(o == 0)[0]
    metrics["negative_cells"] = len(neg)
    metrics["degenerate_cells"] = len(flat)
    if len(neg):
        problems.append(f"{len(neg)} cells negatively oriented")
        witness["negative"] = _cell_witness(ctx, int(neg[0]))
    if len(flat):
        problems.append(f"{len(flat)} cells degenerate (zero {'area' if d == 2 else 'volume'})")
        witness["degenerate"] = _cell_witness(ctx, int(flat[0]))
    # duplicates
    _, inv, cnt = _unique_rows(srt, ctx.n)
    dup = np.nonzero(cnt[inv] > 1)[0]
    metrics["duplicated_cells"] = len(dup)
    if len(dup):
        problems.append(f"{len(dup)} cells share their vertex set with another cell")
        witness["duplicate"] = [_cell_witness(ctx, int(c)) for c in dup[:2]]
    # facet sharing
    topo = ctx.topology
    over = np.nonzero(topo.facet_count > 2)[0]
    metrics["facets"] = len(topo.facets)
    metrics["facets_on_more_than_two_cells"] = len(over)
    if len(over):
        problems.append(f"{len(over)} facets lie on more than two cells")
        f = int(over[0])
        on = np.nonzero((topo.cell_facet == f).any(axis=1))[0]
        witness["nonmanifold_facet"] = {"facet": topo.facets[f].tolist(), "cells": on.tolist()}
    signed = topo.facet_sign * o[:, None]
    two = np.nonzero(topo.facet_count == 2)[0]
    c0, c1 = topo.facet_cells[two, 0], topo.facet_cells[two, 1]

    def sign_in(c: np.ndarray, f: np.ndarray) -> np.ndarray:
        loc = np.argmax(topo.cell_facet[c] == f[:, None], axis=1)
        return signed[c, loc]

    same = np.nonzero(sign_in(c0, two) * sign_in(c1, two) > 0)[0]
    metrics["facets_with_cells_on_one_side"] = len(same)
    if len(same):
        k = int(same[0])
        problems.append(f"{len(same)} facets have both their cells on the same side (overlap)")
        witness["overlap"] = {
            "facet": topo.facets[two[k]].tolist(),
            "cells": [_cell_witness(ctx, int(c0[k])), _cell_witness(ctx, int(c1[k]))],
        }
    # boundary: closed and manifold
    bnd = np.nonzero(topo.facet_count == 1)[0]
    metrics["boundary_facets"] = len(bnd)
    ridge_count: dict[tuple[int, ...], int] = defaultdict(int)
    ridge_sum: dict[tuple[int, ...], int] = defaultdict(int)
    bcells = topo.facet_cells[bnd, 0]
    loc = np.argmax(topo.cell_facet[bcells] == bnd[:, None], axis=1)
    bsign = signed[bcells, loc]
    for f, s in zip(topo.facets[bnd].tolist(), bsign.tolist()):
        # oriented boundary of the sorted facet (f0..f_{d-1}) times s
        for i in range(len(f)):
            r = tuple(f[:i] + f[i + 1 :])
            ridge_count[r] += 1
            ridge_sum[r] += s * (1 if i % 2 == 0 else -1)
    open_r = [r for r, v in ridge_sum.items() if v != 0]
    nonman = [r for r, v in ridge_count.items() if v != 2]
    metrics["open_boundary_ridges"] = len(open_r)
    if open_r and not len(neg) and not len(flat):
        problems.append(f"the boundary is not closed at {len(open_r)} ridges")
        witness["open_ridge"] = list(open_r[0])
    explained: list[tuple[int, ...]] = []
    if nonman and plc is not None:
        # a pinch the input itself has (two boxes sharing only an edge or a vertex) is not a
        # defect of the mesh: accept non-manifold ridges lying on input edges (3D) / at input
        # vertices (2D); the exact domain measure still catches missing cells around them
        if d == 2:
            at_input = {int(v) for v in ctx.plc_to_mesh if v >= 0}
            explained = [r for r in nonman if r[0] in at_input]
        else:
            cons = ctx.constraint_edges()
            explained = [r for r in nonman if r in cons]
        nonman = [r for r in nonman if r not in set(explained)]
    metrics["nonmanifold_boundary_ridges_on_input_features"] = len(explained)
    metrics["nonmanifold_boundary_ridges"] = len(nonman)
    if nonman and strict_manifold:
        problems.append(
            f"the boundary is not a manifold at {len(nonman)} ridges "
            "(strict_manifold=False accepts pinched domains)"
        )
        witness["nonmanifold_ridge"] = {"ridge": list(nonman[0]), "boundary_facets": ridge_count[nonman[0]]}
    if d == 2 and not len(neg) and not len(flat) and not len(over):
        # 2D: the star of every interior vertex must wind exactly once around it (a star
        # wrapping twice passes every local test above): with positive cells (v, a, b), the
        # ray from v towards +x crosses edge ab iff a_y <= v_y < b_y (half-open rule), exactly
        wind = _interior_winding(ctx, topo.facets[bnd])
        wrong = np.nonzero(wind != 1)[0]
        metrics["interior_vertices_not_winding_once"] = len(wrong)
        if len(wrong):
            v = int(wrong[0])
            problems.append(f"{len(wrong)} interior vertices whose star of cells does not wind "
                            "exactly once around them (overlapping cells)")
            witness["winding"] = {"vertex": v, "winding": int(wind[v]),
                                  "point": ctx.approx[v].tolist()}
    used = np.zeros(ctx.n, dtype=bool)
    used[cells.ravel()] = True
    metrics["unused_vertices"] = int((~used).sum())
    # measure
    total = ctx.total_measure()
    what = "area" if d == 2 else "volume"
    metrics[f"mesh_{what}"] = total
    if plc is not None:
        if d == 2:
            try:
                dom, why = ctx.geom.area(), ""
                if not ctx.geom.region2d.positive:
                    dom, why = None, "the PLC's segments enclose no area"
            except DomainError as exc:
                dom, why = None, f"the PLC's domain is ill-defined: {exc}"
        else:
            dom, why = ctx.geom.volume()
        metrics[f"domain_{what}"] = dom
        if dom is None:
            metrics[f"domain_{what}_undefined"] = why
        elif dom != total:
            problems.append(_measure_mismatch(what, total, dom))
            witness["measure"] = {"mesh": total, "domain": dom, "difference": total - dom}
    if problems:
        return CheckResult(NAME, False, message="; ".join(problems), witness=witness, metrics=metrics)
    msg = f"{m} cells positively oriented, manifold, {what} {float(total):.17g}"
    if plc is not None and metrics.get(f"domain_{what}") is not None:
        msg += " = domain's"
    return CheckResult(NAME, True, message=msg, metrics=metrics)
