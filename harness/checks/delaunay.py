"""Delaunay: conforming (no vertex strictly inside any open circumball) and constrained.

Owns: :func:`check_delaunay` and :func:`check_constrained_delaunay`.

Conforming: for every cell, every mesh vertex other than its own is tested exactly (insphere /
incircle on integer numerators) if it can be strictly inside the cell's circumball. Which
vertices can be is decided by a cKDTree ball query around a float circumcentre whose radius
provably contains every vertex of the exact closed ball (the derivation is in
:func:`_circumballs` and :func:`_query_radius`); nearly flat cells, for which the float centre
carries no useful bound, get their centre exactly with :mod:`harness.checks.exact`. The bound
only widens the query, so a vertex outside it is provably outside the ball: floats skip work,
they never decide a sign.

Constrained (for engines that promise a constrained Delaunay mesh, e.g. TetGen): every
interior facet (edge in 2D, triangle in 3D) that is not on a constraint is locally Delaunay:
the vertex across it is not strictly inside the cell's circumball (exact). By the constrained
Delaunay lemma this is equivalent to the global constrained property. With a PLC, the
constraints are the mesh facets lying exactly on input segments (2D) / facets (3D), decided
from the exact positions; the engine's own constraint labels (``mesh.edges`` /
``mesh.faces``) are not trusted: a labelled facet that does not lie on the input feature is
reported (``labelled_constraints_not_on_input``) and must be locally Delaunay like any other.
Without a PLC the labels are all there is, and are used (``constraints_from`` says so).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from scipy.spatial import cKDTree

from . import exact
from ._context import CheckContext, MeshFormatError, get_context
from ._domain import DomainError
from ._filters import TINY
from .bulk import incircle_signs, insphere_signs, to_float
from .result import CheckResult, not_applicable

U = 2.0**-53
GAMMA = 32 * U

__all__ = ["check_constrained_delaunay", "check_delaunay", "circumballs"]


def _exact_floats(ctx: CheckContext, obj: np.ndarray) -> np.ndarray:
    """Correctly rounded value of numerators / D."""
    return to_float(obj, ctx.D)


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.stack([a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1],
                     a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2],
                     a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]], axis=1)


def _cross_abs(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    a, b = np.abs(a), np.abs(b)
    return np.stack([a[:, 1] * b[:, 2] + a[:, 2] * b[:, 1],
                     a[:, 2] * b[:, 0] + a[:, 0] * b[:, 2],
                     a[:, 0] * b[:, 1] + a[:, 1] * b[:, 0]], axis=1)


def circumballs(ctx: CheckContext) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(centre (m, d), radius (m,), error bound (m,), flat mask) of every cell.

    The bound ``rerr`` is proven (see :func:`_circumballs`): every point q of the exact closed
    circumball is within ``radius + rerr`` of the float ``centre``, and the exact circumradius
    is within ``rerr`` of ``radius``. Exactly flat cells have ``flat`` set and radius inf.
    Cached in ``ctx.cache`` (also the mask of cells whose centre was computed exactly).
    """
    if "circumballs" not in ctx.cache:
        *balls, exact_centre = _circumballs(ctx)
        ctx.cache["circumballs"] = tuple(balls)
        ctx.cache["circumballs_exact_centre"] = exact_centre
    return ctx.cache["circumballs"]


def _circumballs(
    ctx: CheckContext,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Float circumballs with a proven error bound.

    Inputs: the edge vectors e_i = p_i - p_0 of each cell, computed exactly and rounded once
    (relative error u = 2^-53 per coordinate), and A = fl(p_0). The centre is p_0 + o with
    o = N / (2 det): in 2D N = (v_y |u|^2 - u_y |v|^2, u_x |v|^2 - v_x |u|^2), det = u x v; in
    3D N = |u|^2 (v x w) + |v|^2 (w x u) + |w|^2 (u x v), det = u . (v x w).

    1. N and det are sums of monomials in the rounded inputs. Every monomial of N passes
       through at most 12 roundings (4 of its inputs, then in 3D a square, two additions for
       |u|^2, a product and a subtraction for the cross product, the product with |u|^2 and two
       additions), of det at most 8; so |N - N*| <= g_12 sum |monomials| and
       |det - det*| <= g_8 sum |monomials| (g_k = k u / (1 - k u)), where * marks the value at
       the exact inputs. ``Nabs`` and ``dabs`` evaluate those sums of absolute values in
       floats; GAMMA = 32 u exceeds g_12 times the underestimate of a float sum (R3 of
       :mod:`harness.checks._filters`), so eN = GAMMA Nabs and eD = GAMMA dabs are bounds.
    2. With |det| > eD: N/det - N*/det* = (N - N*)/det* + N (det* - det)/(det det*), so
       |o - o*| <= (eN + 2 |o| eD) / (2 (|det| - eD)) + 2 u |o| per coordinate (the last term
       for the rounding of the division): ``err``. Cells with |det| <= 4 eD (nearly flat)
       take the exact route below.
    3. centre = fl(A + o), radius = fl(|o|). |centre - c*| <= |err| + u (|A| + |centre|)
       (the roundings of p_0 and of the sum), and |radius - |o|| <= 3 u radius (d <= 3
       squares, d - 1 additions, a square root). A point q of the exact closed ball has
       |q - c*| <= R* = |o*| <= radius + |err| + 3 u radius, hence
       |q - centre| <= radius + rerr with rerr = 2 |err| + 3 u radius + u (|A| + |centre|),
       which also bounds |R* - radius|.

    Exact route: the centre c* in Fractions, ``centre`` = its correct rounding
    (|centre - c*| <= u |centre|), radius = sqrt(fl(R*^2)) within 2 u R*; then
    rerr = 4 u radius + 2 u |centre|. A ball too large for floats gets radius inf.
    """
    d, c, P = ctx.dim, ctx.cells, ctx.M.ints
    m = len(c)
    A = _exact_floats(ctx, P[c[:, 0]])
    e = [_exact_floats(ctx, P[c[:, i]] - P[c[:, 0]]) for i in range(1, d + 1)]
    if d == 2:
        u, v = e
        nu, nv = (u * u).sum(1), (v * v).sum(1)
        det = u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]
        dabs = np.abs(u[:, 0] * v[:, 1]) + np.abs(u[:, 1] * v[:, 0])
        N = np.stack([v[:, 1] * nu - u[:, 1] * nv, u[:, 0] * nv - v[:, 0] * nu], axis=1)
        Nabs = np.stack([np.abs(v[:, 1]) * nu + np.abs(u[:, 1]) * nv,
                         np.abs(u[:, 0]) * nv + np.abs(v[:, 0]) * nu], axis=1)
    else:
        u, v, w = e
        nu, nv, nw = (u * u).sum(1), (v * v).sum(1), (w * w).sum(1)
        cvw, cwu, cuv = _cross(v, w), _cross(w, u), _cross(u, v)
        det = (u * cvw).sum(1)
        dabs = (np.abs(u) * _cross_abs(v, w)).sum(1)
        N = nu[:, None] * cvw + nv[:, None] * cwu + nw[:, None] * cuv
        Nabs = (nu[:, None] * _cross_abs(v, w) + nv[:, None] * _cross_abs(w, u)
                + nw[:, None] * _cross_abs(u, v))
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        ok = np.abs(det) > 4 * GAMMA * dabs
        o = N / (2 * det[:, None])
        err = (GAMMA * Nabs + 2 * np.abs(o) * GAMMA * dabs[:, None]) / (
            2 * (np.abs(det) - GAMMA * dabs)[:, None]
        ) + 2 * U * np.abs(o)
        ok &= np.all(np.isfinite(o), axis=1) & np.all(np.isfinite(err), axis=1)
    centre = np.zeros((m, d))
    radius = np.full(m, np.inf)
    rerr = np.zeros(m)
    flat = np.zeros(m, dtype=bool)
    centre[ok] = A[ok] + o[ok]
    radius[ok] = np.linalg.norm(o[ok], axis=1)
    with np.errstate(over="ignore"):
        rerr[ok] = (2 * np.linalg.norm(err[ok], axis=1) + 3 * U * radius[ok]
                    + U * (np.linalg.norm(A[ok], axis=1) + np.linalg.norm(centre[ok], axis=1)))
    cc = exact.circumcenter2d if d == 2 else exact.circumcenter3d
    for k in np.nonzero(~ok)[0]:
        pts = [ctx.M.fraction(int(i)) for i in c[k]]
        x = cc(*pts)
        if x is None:
            flat[k] = True
            continue
        try:
            centre[k] = [float(t) for t in x]
            radius[k] = float(exact.squared_distance(x, pts[0])) ** 0.5
        except OverflowError:
            # A nearly flat cell whose exact ball is too large for floats: every vertex is a
            # candidate (an infinite query radius), each then decided exactly.
            centre[k] = [float(t) for t in pts[0]]
            radius[k] = np.inf
        rerr[k] = 4 * U * radius[k] + 2 * U * float(np.linalg.norm(centre[k]))
    return centre, radius, rerr, flat, ~ok & ~flat


def _query_radius(centre: np.ndarray, radius: np.ndarray, rerr: np.ndarray, approx: np.ndarray,
                  dim: int) -> np.ndarray:
    """A radius around each float centre that provably holds the rounded position of every
    vertex of the exact closed circumball.

    A vertex q of the ball is within ``radius + rerr`` of the centre (:func:`_circumballs`);
    its rounded position Q = fl(q) (``approx`` are the correct roundings) is within
    u |Q| <= u max |Q| of q. cKDTree compares float evaluations of the distance (differences,
    d <= 3 squares, d - 1 additions; the same for its node bounds) with the query radius,
    which err by a relative (d + 2) u at most; the factor 1 + 32 u covers them and the
    rounding of this very sum (R3 of :mod:`harness.checks._filters`)."""
    del dim  # the bound holds for d <= 3
    maxnorm = float(np.linalg.norm(approx, axis=1).max()) if len(approx) else 0.0
    with np.errstate(over="ignore", invalid="ignore"):
        return (radius + rerr + U * maxnorm) * (1 + 32 * U) + TINY


def _in_ball(ctx: CheckContext, cells: np.ndarray, q: np.ndarray) -> np.ndarray:
    P = ctx.M.ints
    cols = [cells[:, i] for i in range(ctx.dim + 1)]
    if ctx.dim == 2:
        return incircle_signs(P, *cols, q)
    return insphere_signs(P, *cols, q)


def _witness(ctx: CheckContext, cell: int, q: int) -> dict[str, Any]:
    vs = ctx.cells[cell].tolist()
    return {"cell": int(cell), "cell_vertices": vs, "vertex": int(q),
            "cell_points": [ctx.approx[v].tolist() for v in vs], "point": ctx.approx[q].tolist()}


def check_delaunay(
    mesh: Any, plc: Any = None, *, ctx: CheckContext | None = None, max_witnesses: int = 5,
    stop_after: int | None = None, chunk: int = 10000, **_: Any,
) -> CheckResult:
    """Conforming Delaunay. Counts the cells whose open circumball holds a vertex; the
    witness lists (cell, vertex) pairs. ``stop_after``: stop after that many such cells (the
    count is then a lower bound, flagged in the metrics); ``chunk``: cells per batch."""
    name = "delaunay"
    try:
        ctx = get_context(mesh, plc, ctx)
    except MeshFormatError as exc:
        return CheckResult(name, False, message=f"malformed mesh: {exc}")
    if len(ctx.cells) == 0:
        return not_applicable(name, "the mesh has no cells")
    centre, radius, rerr, flat = circumballs(ctx)
    approx = _exact_floats(ctx, ctx.M.ints)
    tree = cKDTree(approx)
    rq = _query_radius(centre, radius, rerr, approx, ctx.dim)
    live = np.nonzero(~flat)[0]
    n_tests = n_on = 0
    bad_cells: list[np.ndarray] = []
    bad_pairs: list[tuple[int, int]] = []
    n_bad = 0
    stopped = False
    kq = min(ctx.dim + 1 + 8, ctx.n)

    def test(cell_of: np.ndarray, q: np.ndarray) -> np.ndarray:
        """Exact tests of (cell, vertex) pairs (own vertices dropped); the violating cells."""
        nonlocal n_tests, n_on
        own = (ctx.cells[cell_of] == q[:, None]).any(axis=1)
        cell_of, q = cell_of[~own], q[~own]
        s = _in_ball(ctx, ctx.cells[cell_of], q) if len(q) else np.zeros(0, np.int8)
        n_tests += len(q)
        n_on += int((s == 0).sum())
        hit = np.nonzero(s > 0)[0]
        room = max(0, max_witnesses - len(bad_pairs))
        bad_pairs.extend((int(cell_of[k]), int(q[k])) for k in hit[:room])
        return np.unique(cell_of[hit])

    for lo in range(0, len(live), chunk):  # chunks bound the memory of the candidate pairs
        part = live[lo : lo + chunk]
        # 1. the vertices nearest to each centre first: a cell far from Delaunay (a sliver
        #    with a huge ball) is caught here without listing everything in its ball
        dist, idx = tree.query(centre[part], k=kq, distance_upper_bound=float(rq[part].max()))
        dist, idx = dist.reshape(len(part), -1), idx.reshape(len(part), -1)
        ok = (dist <= rq[part][:, None]) & (idx < ctx.n)
        rows, cols = np.nonzero(ok)
        found = test(part[rows], idx[rows, cols])
        # 2. the full ball of every cell not yet caught (all its candidates, exactly)
        rest = np.setdiff1d(part, found)
        lists = tree.query_ball_point(centre[rest], rq[rest], return_sorted=False)
        lens = np.fromiter((len(x) for x in lists), dtype=np.int64, count=len(lists))
        cell_of = np.repeat(rest, lens)
        q = np.fromiter((i for x in lists for i in x), dtype=np.int64, count=int(lens.sum()))
        found2 = test(cell_of, q)
        bad_cells += [found, found2]
        n_bad += len(found) + len(found2)
        if stop_after is not None and n_bad >= stop_after:
            stopped = lo + chunk < len(live)
            break
    metrics = {
        "cells": len(ctx.cells), "exact_tests": int(n_tests),
        "cospherical_vertices": int(n_on), "violating_cells": int(n_bad),
        "violations_is_lower_bound": bool(stopped),
        "flat_cells": int(flat.sum()),
        "cells_with_exact_centre": int(ctx.cache["circumballs_exact_centre"].sum()),
    }
    problems = []
    witness: dict[str, Any] = {}
    if n_bad:
        problems.append(f"{n_bad}{'+' if stopped else ''} cells have a vertex strictly inside "
                        "their circumball")
        witness["violations"] = [_witness(ctx, c, v) for c, v in bad_pairs]
    if flat.any():
        problems.append(f"{int(flat.sum())} flat cells have no circumball")
        witness["flat"] = [{"cell": int(k), "cell_vertices": ctx.cells[k].tolist()}
                           for k in np.nonzero(flat)[0][:max_witnesses]]
    if problems:
        return CheckResult(name, False, message="; ".join(problems), witness=witness, metrics=metrics)
    return CheckResult(name, True, message=f"{len(ctx.cells)} empty open circumballs "
                       f"({n_tests} exact tests)", metrics=metrics)


def _constraint_facets(ctx: CheckContext) -> tuple[np.ndarray, str, np.ndarray]:
    """Topology facet ids that lie on constraints, where the constraints came from, and the
    facets the engine labels as constraints (``mesh.edges`` / ``mesh.faces``) that are not.

    With a PLC: the mesh facets lying exactly on input segments (2D) / facets (3D), decided
    from the exact positions. The engine's labels are then only compared with them; a label
    on a facet that does not lie on the input (e.g. a subfacet whose Steiner vertices an
    engine rounded off the input's plane) is returned in the third array, not exempted.
    Without a PLC the labels are the only constraints known and are used as such.
    """
    topo = ctx.topology
    ids: list[int] = []
    sources = []
    given = ctx.mesh.edges if ctx.dim == 2 else ctx.mesh.faces
    labelled = np.zeros(0, dtype=np.int64)
    if given is not None and len(given):
        rows = np.sort(np.asarray(given, dtype=np.int64).reshape(-1, ctx.dim), axis=1)
        labelled = np.unique(topo.facet_ids(rows))
        labelled = labelled[labelled >= 0]
    if ctx.plc is not None:
        if ctx.dim == 2:
            e = np.asarray(sorted(ctx.constraint_edges()), dtype=np.int64).reshape(-1, 2)
            ids += [int(k) for k in topo.facet_ids(e) if k >= 0]
        else:
            ids += [int(t) for info in ctx.facet_triangles().values() for t in info["triangles"]]
        cons = np.asarray(sorted(set(ids)), dtype=np.int64)
        return cons, "plc", np.setdiff1d(labelled, cons)
    if len(labelled):
        sources.append("mesh.edges" if ctx.dim == 2 else "mesh.faces")
    return labelled, "+".join(sources) or "none", np.zeros(0, dtype=np.int64)


def check_constrained_delaunay(
    mesh: Any, plc: Any = None, *, ctx: CheckContext | None = None, max_witnesses: int = 5,
    **_: Any,
) -> CheckResult:
    name = "constrained_delaunay"
    try:
        ctx = get_context(mesh, plc, ctx)
        cons, source, off_input = _constraint_facets(ctx)
    except (MeshFormatError, DomainError) as exc:
        return CheckResult(name, False, message=str(exc))
    if len(ctx.cells) == 0:
        return not_applicable(name, "the mesh has no cells")
    topo = ctx.topology
    inner = np.nonzero(topo.facet_count == 2)[0]
    inner = np.setdiff1d(inner, cons)
    c0, c1 = topo.facet_cells[inner, 0], topo.facet_cells[inner, 1]
    loc1 = np.argmax(topo.cell_facet[c1] == inner[:, None], axis=1)
    opp = ctx.cells[c1, loc1]
    # skip (never decide) the pairs whose opposite vertex is provably outside the ball
    centre, radius, rerr, flatc = circumballs(ctx)
    approx = _exact_floats(ctx, ctx.M.ints)
    rq = _query_radius(centre, radius, rerr, approx, ctx.dim)
    with np.errstate(invalid="ignore"):
        dist = np.linalg.norm(approx[opp] - centre[c0], axis=1)
    need = ~(dist > rq[c0]) | flatc[c0]
    s = np.full(len(inner), -1, dtype=np.int8)
    if need.any():
        s[need] = _in_ball(ctx, ctx.cells[c0[need]], opp[need])
    flat = ctx.orientation[c0] == 0
    bad = np.nonzero((s > 0) & ~flat)[0]
    metrics = {"interior_facets_tested": len(inner), "constraint_facets": len(cons),
               "constraints_from": source, "violations": len(bad),
               "labelled_constraints_not_on_input": len(off_input),
               "cocircular_pairs": int(((s == 0) & ~flat).sum()), "exact_tests": int(need.sum())}
    if len(bad):
        wit = []
        for k in bad[:max_witnesses]:
            w = _witness(ctx, int(c0[k]), int(opp[k]))
            w["facet"] = topo.facets[inner[k]].tolist()
            w["other_cell"] = int(c1[k])
            if inner[k] in off_input:
                w["engine_labels_it_a_constraint"] = True  # but it is not on the input
            wit.append(w)
        return CheckResult(name, False, message=f"{len(bad)} interior non-constraint facets are "
                           "not locally Delaunay", witness={"violations": wit}, metrics=metrics)
    return CheckResult(name, True, message=f"{len(inner)} non-constraint interior facets locally "
                       f"Delaunay ({len(cons)} constraint facets from {source})", metrics=metrics)
