"""Measurements behind ``harness certify``: Corollary 5.3's ratio and the size integral.

Owns: :func:`measure_run` (one engine's output for one input: counts, float quality, the exact
validity check, and ``max over output vertices of lfs(p) / lfs_0(p)``, the empirical
``1 + C_1`` of Corollary 5.3, from :func:`harness.checks.lfs.check_lfs`) and
:func:`lfs_integral` (``I = integral over the domain of lfs^-3``, the quantity the mesh size is
compared with). Both run in the certification's isolated worker (a spawned process with a
time budget, :class:`harness.fuzz.IsolatedCaller`), so a slow or crashing measurement is a
recorded status, not the end of a run. Nothing here decides geometry exactly except the
validity check, which is :mod:`harness.checks`' own; lfs values are float measurements.

Why not the Monte Carlo estimate of :func:`~harness.checks.lfs.check_lfs`? Points drawn
uniformly in the domain almost never land near a feature of size eps = 2^-10: the shell of
radius ~r around it contributes ~r^3 * r^-3 = O(1) to ``I`` for every dyadic r down to eps,
but is hit with probability ~r^3. :func:`lfs_integral` instead subdivides a tetrahedralization
of the domain adaptively: a tetrahedron T with centroid c and "radius" h (the largest
distance from c to a corner) is bisected at its longest edge (two children of volume
vol(T) / 2 exactly) while ``h > lfs(c) / TOLERANCE``; a leaf contributes ``vol(T) lfs(c)^-3``
(the midpoint rule). Since lfs is 1-Lipschitz, ``lfs`` varies on a leaf within
``lfs(c) (1 +- 1/TOLERANCE)``, so the leaves are graded like a mesh for lfs and the number of
evaluations is O(I). Reported with the estimate: the same sum with each leaf valued at its
parent's centroid (``coarse``), whose relative difference from the estimate
(``relative_change``) indicates the quadrature error of the last level, and whether the
evaluation budget sufficed (``complete``).
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from harness.mesh import Mesh
from harness.plc import PLC

TOLERANCE = 1.5  # split a tetrahedron while its radius exceeds lfs(centroid) / TOLERANCE
MAX_EVALUATIONS = 1_000_000  # lfs evaluations per integral (a budget, reported if reached)
LFS_SAMPLES = 16  # check_lfs's own Monte Carlo integral is not used (see the module doc)

_EDGES = np.array([(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)], dtype=np.int64)


def bisect(tets: np.ndarray) -> np.ndarray:
    """(m, 4, 3) tetrahedra -> (2m, 4, 3): each cut at the midpoint of its longest edge into
    two tetrahedra of exactly half its volume (the two corners of that edge each replaced by
    the midpoint). Longest-edge bisection shrinks a sliver along its long direction first,
    so a thin root cell costs O(length / width) children, not a power of it."""
    m = len(tets)
    d = np.linalg.norm(tets[:, _EDGES[:, 0]] - tets[:, _EDGES[:, 1]], axis=2)  # (m, 6)
    e = _EDGES[np.argmax(d, axis=1)]  # (m, 2)
    rows = np.arange(m)
    mid = (tets[rows, e[:, 0]] + tets[rows, e[:, 1]]) / 2.0
    a = tets.copy()
    b = tets.copy()
    a[rows, e[:, 0]] = mid
    b[rows, e[:, 1]] = mid
    return np.stack([a, b], axis=1).reshape(-1, 4, 3)


def _volumes(tets: np.ndarray) -> np.ndarray:
    a = tets[:, 1] - tets[:, 0]
    b = tets[:, 2] - tets[:, 0]
    c = tets[:, 3] - tets[:, 0]
    return np.abs(np.einsum("ij,ij->i", a, np.cross(b, c))) / 6.0


def lfs_integral(plc: PLC, domain: Mesh, *, tolerance: float = TOLERANCE,
                 max_evaluations: int = MAX_EVALUATIONS, time_limit: float | None = None
                 ) -> dict[str, Any]:
    """``integral over the domain of lfs^-3`` by adaptive midpoint subdivision of the cells of
    ``domain`` (a tetrahedralization of the input's domain); see the module docstring."""
    from harness.checks._context import get_context
    from harness.checks.lfs import lfs_at

    t0 = time.perf_counter()
    ctx = get_context(domain, plc)
    tets = np.asarray(domain.vertices, dtype=np.float64)[np.asarray(domain.cells, dtype=np.int64)]
    vol = _volumes(tets)
    keep = vol > 0
    tets, vol = tets[keep], vol[keep]
    guess: np.ndarray | None = None
    parent_f = None  # lfs^-3 at each tet's parent centroid
    est = coarse = 0.0
    evaluations = levels = leaves = 0
    complete = True
    min_lfs = float("inf")
    while len(tets):
        cen = tets.mean(axis=1)
        h = np.linalg.norm(tets - cen[:, None, :], axis=2).max(axis=1)
        lfs = lfs_at(ctx, cen, guess=guess)
        evaluations += len(cen)
        min_lfs = min(min_lfs, float(lfs.min()))
        f = lfs ** -3.0
        pf = f if parent_f is None else parent_f
        split = h > lfs / tolerance
        over = evaluations + 2 * int(split.sum()) > max_evaluations
        late = time_limit is not None and time.perf_counter() - t0 > time_limit
        if over or late:
            complete = complete and not split.any()
            split[:] = False
        leaf = ~split
        est += float((vol[leaf] * f[leaf]).sum())
        coarse += float((vol[leaf] * pf[leaf]).sum())
        leaves += int(leaf.sum())
        levels += 1
        if not split.any():
            break
        tets = bisect(tets[split])
        vol = np.repeat(vol[split] / 2.0, 2)
        guess = np.repeat(lfs[split], 2)
        parent_f = np.repeat(f[split], 2)
    return {
        "estimate": est,
        "coarse": coarse,
        "relative_change": abs(est - coarse) / est if est > 0 else None,
        "method": f"adaptive midpoint subdivision while radius > lfs(centroid) / {tolerance:g}",
        "tolerance": tolerance,
        "evaluations": evaluations,
        "leaves": leaves,
        "levels": levels,
        "min_lfs": min_lfs,
        "domain_cells": len(domain.cells),
        "complete": complete,
        "seconds": time.perf_counter() - t0,
    }


def measure_run(mesh: Mesh, plc: PLC, against_input: bool = True) -> dict[str, Any]:
    """What the certification records about one output: counts and float quality
    (:func:`harness.report.metrics.mesh_metrics`), the exact validity check (against the
    input's domain, or, for an engine that only approximates the boundary, of the mesh
    alone: ``against_input`` False), and the ratio lfs / lfs_0 over the output vertices
    (:func:`harness.checks.lfs.check_lfs`)."""
    from harness.checks.lfs import check_lfs
    from harness.checks.validity import check_validity
    from harness.report.metrics import mesh_metrics

    t0 = time.perf_counter()
    m = mesh_metrics(mesh)
    out: dict[str, Any] = {"counts": m["counts"],
                           "radius_edge": m["quality"].get("radius_edge"),
                           "min_dihedral_deg": m["quality"].get("min_dihedral_deg"),
                           "measure": m["measure"]}
    v = check_validity(mesh, plc if against_input else None)
    out["validity"] = {"passed": bool(v.passed), "applicable": bool(v.applicable),
                       "message": v.message, "against_input": bool(against_input)}
    r = check_lfs(mesh, plc, samples=LFS_SAMPLES)
    mt = r.metrics or {}
    out["lfs"] = {
        "applicable": bool(r.applicable),
        "message": r.message,
        "ratio_max": mt.get("lfs_ratio_max"),
        "worst_vertex": mt.get("lfs_ratio_worst_vertex"),
        "worst_point": (np.asarray(mesh.vertices)[mt["lfs_ratio_worst_vertex"]].tolist()
                        if mt.get("lfs_ratio_worst_vertex") is not None else None),
        "percentiles": mt.get("lfs_ratio_percentiles"),
        "lfs_min": mt.get("lfs_min"),
        "lfs0_min": mt.get("lfs0_min"),
    }
    out["seconds"] = time.perf_counter() - t0
    return out


def integral_task(plc: PLC, domain: Mesh) -> dict[str, Any]:
    """Worker entry point: :func:`lfs_integral` with the default tolerance and evaluation
    budget and no time limit, so that the result does not depend on the machine's load (the
    worker's own time budget still bounds the call)."""
    return lfs_integral(plc, domain)
