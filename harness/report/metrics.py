"""Bulk measures of one output mesh, computed the same way for every engine (numpy).

Owns: element counts, per-cell quality (radius-edge ratio; minimum angle of triangles;
minimum and maximum dihedral angle of tetrahedra), total measure (area / volume), and the
fixed-bin histograms the report plots, so that engines are compared on identical bins.

These are measurements, not geometric decisions: floating point is appropriate here (the
decisions, e.g. "is every cell within its bound", are made by :mod:`harness.checks`).
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import Any, TypeVar

import numpy as np

from harness.mesh import Mesh

T = TypeVar("T")

# Fixed histogram bins (identical across engines and runs, so plots are comparable).
RADIUS_EDGE_BINS = np.round(np.arange(0.5, 4.0001, 0.05), 6).tolist()  # beyond 4: last bin
ANGLE_BINS = list(range(0, 181, 2))  # degrees
# lfs/lfs_0 spans orders of magnitude (large where the output is much finer than the input
# requires): log-spaced bins, 2^(k/4) from 1/4 to 256.
LFS_RATIO_BINS = [2.0 ** (k / 4.0) for k in range(-8, 33)]


def _quiet(f: Callable[..., T]) -> Callable[..., T]:
    """Run ``f`` with numpy's floating-point warnings off. Degenerate cells (a zero edge, a
    flat cell) and huge coordinates give inf or nan measures, which are reported as such
    (radius-edge inf, nan angles left out of the histograms): the divide, overflow and invalid
    warnings on the way are expected, not news for the person watching a run."""

    @functools.wraps(f)
    def quiet(*args: Any, **kw: Any) -> T:
        with np.errstate(all="ignore"):
            return f(*args, **kw)

    return quiet


def _circumradius_2d(p: np.ndarray) -> np.ndarray:
    a = np.linalg.norm(p[:, 1] - p[:, 2], axis=1)
    b = np.linalg.norm(p[:, 0] - p[:, 2], axis=1)
    c = np.linalg.norm(p[:, 0] - p[:, 1], axis=1)
    cross = (p[:, 1, 0] - p[:, 0, 0]) * (p[:, 2, 1] - p[:, 0, 1]) - (p[:, 1, 1] - p[:, 0, 1]) * (
        p[:, 2, 0] - p[:, 0, 0]
    )
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        return a * b * c / (2.0 * np.abs(cross))


def _circumradius_3d(p: np.ndarray) -> np.ndarray:
    a = p[:, 1] - p[:, 0]
    b = p[:, 2] - p[:, 0]
    c = p[:, 3] - p[:, 0]
    num = (
        np.einsum("ij,ij->i", a, a)[:, None] * np.cross(b, c)
        + np.einsum("ij,ij->i", b, b)[:, None] * np.cross(c, a)
        + np.einsum("ij,ij->i", c, c)[:, None] * np.cross(a, b)
    )
    det = np.einsum("ij,ij->i", a, np.cross(b, c))
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        return np.linalg.norm(num, axis=1) / (2.0 * np.abs(det))


def _edges_of(cells: np.ndarray) -> list[tuple[int, int]]:
    k = cells.shape[1]
    return [(i, j) for i in range(k) for j in range(i + 1, k)]


@_quiet
def radius_edge(mesh: Mesh) -> np.ndarray:
    """Circumradius over shortest edge, per cell (inf for degenerate cells)."""
    if len(mesh.cells) == 0:
        return np.zeros(0)
    p = mesh.vertices[mesh.cells]
    short = np.min(
        np.stack([np.linalg.norm(p[:, i] - p[:, j], axis=1) for i, j in _edges_of(mesh.cells)]),
        axis=0,
    )
    r = _circumradius_2d(p) if mesh.dim == 2 else _circumradius_3d(p)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        q = r / short
    return np.where(np.isfinite(q), q, np.inf)


@_quiet
def triangle_angles(mesh: Mesh) -> np.ndarray:
    """(m, 3) interior angles of each triangle, degrees (nan at a zero-length edge)."""
    p = mesh.vertices[mesh.cells]
    out = []
    for i in range(3):
        u = p[:, (i + 1) % 3] - p[:, i]
        v = p[:, (i + 2) % 3] - p[:, i]
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            nu, nv = np.linalg.norm(u, axis=1), np.linalg.norm(v, axis=1)
            cosv = np.einsum("ij,ij->i", u, v) / (nu * nv)
        out.append(np.degrees(np.arccos(np.clip(cosv, -1.0, 1.0))))
    return np.stack(out, axis=1)


@_quiet
def dihedral_angles(mesh: Mesh) -> np.ndarray:
    """(m, 6) dihedral angles of each tetrahedron at its six edges, degrees."""
    p = mesh.vertices[mesh.cells]
    out = []
    for i, j in _edges_of(mesh.cells):
        k, l = (x for x in range(4) if x not in (i, j))
        e = p[:, j] - p[:, i]
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            n1 = np.cross(e, p[:, k] - p[:, i])
            n2 = np.cross(e, p[:, l] - p[:, i])
            cosv = np.einsum("ij,ij->i", n1, n2) / (
                np.linalg.norm(n1, axis=1) * np.linalg.norm(n2, axis=1)
            )
        out.append(np.degrees(np.arccos(np.clip(cosv, -1.0, 1.0))))
    return np.stack(out, axis=1)


@_quiet
def measure(mesh: Mesh) -> float:
    """Total area (2D) or volume (3D) of the cells, unsigned sum."""
    if len(mesh.cells) == 0:
        return 0.0
    p = mesh.vertices[mesh.cells]
    if mesh.dim == 2:
        u, v = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
        return float(np.sum(np.abs(u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0])) / 2.0)
    a, b, c = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0], p[:, 3] - p[:, 0]
    return float(np.sum(np.abs(np.einsum("ij,ij->i", a, np.cross(b, c)))) / 6.0)


def histogram(values: np.ndarray, bins: list[float]) -> dict[str, Any]:
    """Counts of ``values`` in ``bins`` (values beyond the last edge go to the last bin)."""
    v = np.asarray(values, dtype=np.float64)
    v = v[~np.isnan(v)]
    clipped = np.clip(v, bins[0], bins[-1])
    counts, _ = np.histogram(clipped, bins=np.asarray(bins))
    return {"bins": list(bins), "counts": counts.astype(int).tolist(), "n": len(v)}


def _summ(x: np.ndarray) -> dict[str, float | None]:
    x = np.asarray(x, dtype=np.float64)
    if len(x) == 0:
        return {"min": None, "p50": None, "p99": None, "max": None}
    f = x[np.isfinite(x)]
    return {
        "min": float(np.min(x)),
        "p50": float(np.median(f)) if len(f) else None,
        "p99": float(np.percentile(f, 99)) if len(f) else None,
        "max": float(np.max(x)) if np.all(np.isfinite(x)) else float("inf"),
    }


@_quiet
def mesh_metrics(mesh: Mesh) -> dict[str, Any]:
    """Counts, quality summaries and histograms of ``mesh`` (JSON-ready; see SCHEMA.md)."""
    from harness.compare.surface import boundary_triangles

    counts: dict[str, int] = {"vertices": len(mesh.vertices), "cells": len(mesh.cells)}
    if mesh.dim == 3:
        counts["boundary_triangles"] = len(boundary_triangles(mesh))
    used = np.unique(mesh.cells.ravel()) if len(mesh.cells) else np.zeros(0)
    counts["unused_vertices"] = int(len(mesh.vertices) - len(used))
    re = radius_edge(mesh)
    q: dict[str, Any] = {"radius_edge": _summ(re)}
    hist: dict[str, Any] = {"radius_edge": histogram(re, RADIUS_EDGE_BINS)}
    if len(mesh.cells):
        if mesh.dim == 2:
            ang = triangle_angles(mesh)
            q["min_angle_deg"] = _summ(ang.min(axis=1))
            q["max_angle_deg"] = _summ(ang.max(axis=1))
            hist["min_angle_deg"] = histogram(ang.min(axis=1), ANGLE_BINS)
        else:
            dih = dihedral_angles(mesh)
            q["min_dihedral_deg"] = _summ(dih.min(axis=1))
            q["max_dihedral_deg"] = _summ(dih.max(axis=1))
            hist["min_dihedral_deg"] = histogram(dih.min(axis=1), ANGLE_BINS)
    return {"counts": counts, "quality": q, "histograms": hist, "measure": measure(mesh)}


def rebin(counts: list[float], edges: list[float], bins: list[float]) -> dict[str, Any]:
    """Another histogram's counts moved onto ``bins`` (each count placed at its bin's centre).

    For display only: a bin straddling two of ``bins`` goes whole to the one holding its
    centre. Values beyond the range go to the first/last bin, as in :func:`histogram`.
    """
    e = np.asarray(edges, dtype=np.float64)
    centres = (e[:-1] + e[1:]) / 2.0
    c = np.asarray(counts, dtype=np.float64)
    b = np.asarray(bins, dtype=np.float64)
    out, _ = np.histogram(np.clip(centres, b[0], b[-1]), bins=b, weights=c)
    return {"bins": list(bins), "counts": out.astype(int).tolist(), "n": int(c.sum())}
