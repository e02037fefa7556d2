"""Local feature size (Definition 5.1) against the output's lfs_0 (Corollary 5.3).

Owns: :func:`check_lfs`, :func:`plc_features` and :func:`lfs_at`.

Definition 5.1: ``lfs(x)`` is the radius of the smallest closed ball centred at ``x`` that
meets two *disjoint* features of the input, i.e. ``min over disjoint pairs (F, G) of
max(d(x, F), d(x, G))``. Features are the PLC's vertices, its edges (2D: segments; 3D:
segments and facet polygon edges, split at the input vertices lying on them) and (3D) its
facets (closed planar regions, holes removed). Whether two features intersect is decided
exactly: for a PLC (closed under intersection, Definition 2.1) two features meet iff they
share an input vertex, where a feature's vertices are all input vertices lying exactly on it
(found with exact tests, so a vertex lying inside a facet without being listed counts).
Validating that the PLC is closed under intersection is :mod:`harness.validate`'s job.

Distances are floats (this is a measure, not a decision). Sorting the features by distance
from ``x``, ``lfs(x)`` is the distance of the first feature disjoint from a nearer one. Only
features within the distance to the second nearest input vertex can matter (two distinct
vertices are disjoint), which a kd-tree over feature bounding spheres exploits.

Reported: ``lfs(p) / lfs_0(p)`` for every output vertex ``p`` (``lfs_0(p)``: distance to the
nearest other mesh vertex), its maximum (the empirical ``1 + C_1`` of Corollary 5.3), and a
Monte Carlo estimate of ``I = integral over the domain of lfs^-d`` (points drawn uniformly
in the mesh's cells, ``numpy.random.default_rng(seed)``, default seed 0 and 4096 samples)
with its standard error and the ratio (mesh vertices) / I.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.spatial import cKDTree

from ._context import CheckContext, MeshFormatError, get_context
from ._domain import DomainError
from ._filters import BoxIndex
from .bulk import to_float, unit_vector
from .result import CheckResult, not_applicable

NAME = "lfs"

__all__ = ["Features", "check_lfs", "lfs_at", "plc_features"]


@dataclass
class Features:
    kind: np.ndarray  # (F,) 0 vertex, 1 edge, 2 facet
    ref: np.ndarray  # (F,) vertex id / edge row / facet index
    verts: list[frozenset[int]]  # input vertices lying on each feature (exact)
    centre: np.ndarray  # (F, d) bounding sphere
    radius: np.ndarray  # (F,)
    edges: np.ndarray  # (k, 2) edge pieces (refs of kind 1)
    vertices: np.ndarray  # (n, d) input vertex coordinates
    facet_data: list[dict[str, Any]]
    facet_normals: np.ndarray  # (f, 3) unit normals (floats; distances only)
    facet_origins: np.ndarray  # (f, 3) a vertex of each facet


def plc_features(ctx: CheckContext) -> Features:
    """The features of ``ctx.plc`` with their exact vertex sets (cached on ``ctx``)."""
    if "lfs_features" in ctx.cache:
        return ctx.cache["lfs_features"]
    geom = ctx.geom
    V = geom.approx
    n = len(V)
    pieces = sorted({(min(u, v), max(u, v)) for ch in geom.chains.values()
                     for u, v in zip(ch[:-1], ch[1:])})
    E = np.asarray(pieces, dtype=np.int64).reshape(-1, 2)
    kind = [0] * n + [1] * len(E)
    ref = list(range(n)) + list(range(len(E)))
    verts: list[frozenset[int]] = [frozenset([i]) for i in range(n)]
    verts += [frozenset((int(u), int(v))) for u, v in E]
    centre = [V[i] for i in range(n)] + [(V[u] + V[v]) / 2 for u, v in E]
    radius = [0.0] * n + [float(np.linalg.norm(V[u] - V[v])) / 2 for u, v in E]
    facet_data: list[dict[str, Any]] = []
    if ctx.dim == 3:
        index = BoxIndex(V)  # PLC vertices are exact floats: their own correct rounding
        for f in geom.facets:
            fv = V[f.verts]
            nrm = unit_vector(f.normal)
            o = V[f.origin]
            on = {int(v) for v in f.verts}
            on |= {int(v) for v in f.members(geom.pts.ints, V, index, V)}
            c = (fv.min(0) + fv.max(0)) / 2
            kind.append(2)
            ref.append(f.index)
            verts.append(frozenset(on))
            centre.append(c)
            radius.append(float(np.linalg.norm(fv - c, axis=1).max()))
            reg = f.region
            p2 = fv[:, f.keep]
            cyc = []
            for ci in reg.positive:
                hs = np.asarray(reg.cycles[ci], dtype=np.int64)
                cyc.append((p2[reg.src[hs]], p2[reg.dst[hs]], reg.cycle_area2[ci] / geom.D**2,
                            bool(reg.face_in[ci])))
            ev = f.verts[reg.edges] if len(reg.edges) else np.zeros((0, 2), np.int64)
            facet_data.append({"normal": nrm, "origin": o, "keep": f.keep, "cycles": cyc,
                               "edges": ev})
    normals = np.asarray([fd["normal"] for fd in facet_data], float).reshape(-1, 3)
    origins = np.asarray([fd["origin"] for fd in facet_data], float).reshape(-1, 3)
    feats = Features(np.asarray(kind), np.asarray(ref), verts,
                     np.asarray(centre, float).reshape(-1, ctx.dim), np.asarray(radius, float),
                     E, V, facet_data, normals, origins)
    ctx.cache["lfs_features"] = feats
    return feats


def _seg_dist(x: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    ab = b - a
    L = (ab * ab).sum(1)
    with np.errstate(invalid="ignore", divide="ignore"):
        t = np.clip(((x - a) * ab).sum(1) / L, 0.0, 1.0)
    t = np.where(L > 0, t, 0.0)
    return np.linalg.norm(x - (a + t[:, None] * ab), axis=1)


def _in_region_float(q: np.ndarray, cycles: list) -> np.ndarray:
    best = np.full(len(q), np.inf)
    inside = np.zeros(len(q), dtype=bool)
    for a, b, area, face_in in cycles:
        qx, qy = q[:, 0:1], q[:, 1:2]
        ax, ay, bx, by = a[None, :, 0], a[None, :, 1], b[None, :, 0], b[None, :, 1]
        o = (bx - ax) * (qy - ay) - (by - ay) * (qx - ax)
        w = (((ay <= qy) & (by > qy) & (o > 0)).astype(int)
             - ((by <= qy) & (ay > qy) & (o < 0)).astype(int)).sum(1)
        hit = (w != 0) & (area < best)
        best[hit] = area
        inside[hit] = face_in
    return inside


def _facet_dist(x: np.ndarray, F: Features, fi: int) -> np.ndarray:
    fd = F.facet_data[fi]
    nrm, o = fd["normal"], fd["origin"]
    h = (x - o) @ nrm
    proj = x - h[:, None] * nrm[None, :]
    inside = _in_region_float(proj[:, fd["keep"]], fd["cycles"])
    out = np.abs(h)
    rest = np.nonzero(~inside)[0]
    if len(rest) and len(fd["edges"]):
        e = fd["edges"]
        a, b = F.vertices[e[:, 0]], F.vertices[e[:, 1]]  # (m, d)
        xr = x[rest][:, None, :]  # (k, 1, d)
        ab = (b - a)[None]
        L = (ab * ab).sum(-1)
        with np.errstate(invalid="ignore", divide="ignore"):
            t = np.clip(((xr - a[None]) * ab).sum(-1) / L, 0.0, 1.0)
        t = np.where(L > 0, t, 0.0)
        out[rest] = np.linalg.norm(xr - (a[None] + t[..., None] * ab), axis=-1).min(axis=1)
    return out


def _candidates(F: Features, x: np.ndarray, rad: np.ndarray) -> tuple[np.ndarray, ...]:
    """(point index, feature, distance) of every feature within ``rad[i]`` of ``x[i]``,
    sorted by point then distance. Bounding spheres (bucketed by radius) select candidates:
    d(x, F) >= |x - c_F| - r_F."""
    k = len(x)
    pairs_p: list[np.ndarray] = []
    pairs_f: list[np.ndarray] = []
    r = F.radius
    bucket = np.where(r > 0, np.floor(np.log2(np.maximum(r, 1e-300))), -2000).astype(np.int64)
    for bkt in np.unique(bucket):
        ids = np.nonzero(bucket == bkt)[0]
        tree = cKDTree(F.centre[ids])
        lists = tree.query_ball_point(x, rad * (1 + 1e-9) + r[ids].max() + 1e-300,
                                      return_sorted=False)
        lens = np.fromiter((len(t) for t in lists), dtype=np.int64, count=k)
        pairs_p.append(np.repeat(np.arange(k), lens))
        pairs_f.append(ids[np.fromiter(itertools.chain.from_iterable(lists), dtype=np.int64,
                                       count=int(lens.sum()))])
    pp = np.concatenate(pairs_p)
    pf = np.concatenate(pairs_f)
    # cheaper lower bounds drop most far candidates: the distance to a facet's plane, to an
    # edge's line
    kinds = F.kind[pf]
    lb = np.zeros(len(pp))
    sel = np.nonzero(kinds == 2)[0]
    if len(sel):
        nrm = F.facet_normals[F.ref[pf[sel]]]
        org = F.facet_origins[F.ref[pf[sel]]]
        lb[sel] = np.abs(((x[pp[sel]] - org) * nrm).sum(1))
    sel = np.nonzero(kinds == 1)[0]
    if len(sel):
        e = F.edges[F.ref[pf[sel]]]
        a, b = F.vertices[e[:, 0]], F.vertices[e[:, 1]]
        u = b - a
        u /= np.maximum(np.linalg.norm(u, axis=1), 1e-300)[:, None]
        w = x[pp[sel]] - a
        lb[sel] = np.linalg.norm(w - (w * u).sum(1)[:, None] * u, axis=1)
    keep = lb <= rad[pp] * (1 + 1e-6) + 1e-300
    pp, pf, kinds = pp[keep], pf[keep], kinds[keep]
    dist = np.full(len(pp), np.inf)
    sel = kinds == 0
    dist[sel] = np.linalg.norm(x[pp[sel]] - F.vertices[F.ref[pf[sel]]], axis=1)
    sel = np.nonzero(kinds == 1)[0]
    if len(sel):
        e = F.edges[F.ref[pf[sel]]]
        dist[sel] = _seg_dist(x[pp[sel]], F.vertices[e[:, 0]], F.vertices[e[:, 1]])
    sel = np.nonzero(kinds == 2)[0]
    if len(sel):
        fis = F.ref[pf[sel]]
        order = np.argsort(fis, kind="stable")
        bounds = np.searchsorted(fis[order], np.unique(fis))
        for fi, b0, b1 in zip(np.unique(fis), bounds, list(bounds[1:]) + [len(order)]):
            s = sel[order[b0:b1]]
            dist[s] = _facet_dist(x[pp[s]], F, int(fi))
    keep = dist <= rad[pp] * (1 + 1e-9)
    pp, pf, dist = pp[keep], pf[keep], dist[keep]
    order = np.lexsort((dist, pp))
    return pp[order], pf[order], dist[order]


def lfs_at(ctx: CheckContext, x: np.ndarray, guess: np.ndarray | None = None) -> np.ndarray:
    """lfs of the PLC at each point of ``x`` ((k, d) floats), per Definition 5.1.

    Iterative deepening keeps the candidate sets small: with the features within radius r of
    a point, the first feature (by distance) disjoint from a nearer one gives lfs if it is
    found at all (every feature nearer than it is among the candidates); otherwise lfs > r
    and r grows fourfold, up to the distance to the second nearest input vertex, an upper
    bound (two distinct vertices are disjoint features). ``guess`` (optional, per point) is
    the first radius tried; it changes the work, never the result."""
    F = plc_features(ctx)
    x = np.asarray(x, dtype=np.float64).reshape(-1, ctx.dim)
    k = len(x)
    dd, _ = cKDTree(F.vertices).query(x, k=2)
    d2 = dd[:, 1]
    out = d2.copy()
    r = d2 / 256 if guess is None else np.minimum(np.maximum(np.asarray(guess, float), 0), d2)
    r = np.where(r > 0, r, d2 / 256)
    todo = np.arange(k)
    verts = F.verts
    while len(todo):
        rr = np.minimum(r[todo], d2[todo])
        pp, pf, dist = _candidates(F, x[todo], rr)
        starts = np.searchsorted(pp, np.arange(len(todo) + 1))
        done = np.zeros(len(todo), dtype=bool)
        for i in range(len(todo)):
            seen: list[frozenset[int]] = []
            for j in range(starts[i], starts[i + 1]):
                vs = verts[pf[j]]
                if any(vs.isdisjoint(s) for s in seen):
                    out[todo[i]] = dist[j]
                    done[i] = True
                    break
                seen.append(vs)
        done |= rr >= d2[todo]  # at the upper bound: lfs = d2 (already set)
        todo = todo[~done]
        r[todo] *= 4
    return out


def _sample_cells(ctx: CheckContext, count: int, seed: int) -> tuple[np.ndarray, float]:
    V = ctx.approx
    c = ctx.cells
    vol = np.abs(to_float(ctx.dets, ctx.D**ctx.dim)) / (2 if ctx.dim == 2 else 6)
    total = float(vol.sum())
    rng = np.random.default_rng(seed)
    pick = rng.choice(len(c), size=count, p=vol / total)
    bary = rng.dirichlet(np.ones(ctx.dim + 1), size=count)
    pts = np.einsum("kj,kjd->kd", bary, V[c[pick]])
    return pts, total


def ratio_histogram(values: np.ndarray, bins: int = 20) -> tuple[np.ndarray, np.ndarray]:
    """numpy's histogram, falling back to one bin when the values span too few ulps for
    ``bins`` finite-sized bins (numpy raises ValueError then)."""
    try:
        return np.histogram(values, bins=bins)
    except ValueError:
        return np.histogram(values, bins=1)


def check_lfs(
    mesh: Any, plc: Any = None, *, ctx: CheckContext | None = None, samples: int = 4096,
    seed: int = 0, max_lfs_ratio: float | None = None, **_: Any,
) -> CheckResult:
    if plc is None:
        return not_applicable(NAME, "no PLC given (lfs is the input's)")
    try:
        ctx = get_context(mesh, plc, ctx)
        if len(plc.vertices) < 2 or ctx.n < 2:
            return not_applicable(NAME, "fewer than two input or output vertices")
        dd, _ = cKDTree(ctx.approx).query(ctx.approx, k=2)
        lfs0 = dd[:, 1]
        lfs = lfs_at(ctx, ctx.approx, guess=32 * lfs0)  # a first radius: work, not result
    except (MeshFormatError, DomainError) as exc:
        return CheckResult(NAME, False, message=str(exc))
    used = np.zeros(ctx.n, dtype=bool)
    used[ctx.cells.ravel()] = True
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(lfs0 > 0, lfs / lfs0, np.inf)
    ratio_u = ratio[used] if used.any() else ratio
    worst = int(np.nonzero(used)[0][np.argmax(ratio_u)]) if used.any() else int(np.argmax(ratio))
    hc, he = ratio_histogram(ratio_u[np.isfinite(ratio_u)])
    metrics: dict[str, Any] = {
        "vertices": int(ctx.n),
        "lfs_ratio_max": float(ratio_u.max()),
        "lfs_ratio_worst_vertex": worst,
        "lfs_ratio_percentiles": {str(q): float(np.percentile(ratio_u, q)) for q in (50, 90, 99)},
        "lfs_ratio_histogram": {"counts": hc.tolist(), "edges": he.tolist()},
        "lfs_min": float(lfs.min()), "lfs0_min": float(lfs0.min()),
    }
    if len(ctx.cells):
        pts, total = _sample_cells(ctx, samples, seed)
        f = lfs_at(ctx, pts) ** (-float(ctx.dim))
        integral = total * float(f.mean())
        stderr = total * float(f.std(ddof=1)) / float(np.sqrt(samples))
        metrics["lfs_integral"] = {
            "estimate": integral, "stderr": stderr, "method": "Monte Carlo, uniform in the cells",
            "samples": samples, "seed": seed,
            "vertices_per_integral": ctx.n / integral if integral > 0 else None,
            "cells_per_integral": len(ctx.cells) / integral if integral > 0 else None,
        }
    msg = f"max lfs/lfs_0 = {metrics['lfs_ratio_max']:.4g} at vertex {worst}"
    if max_lfs_ratio is not None and metrics["lfs_ratio_max"] > max_lfs_ratio:
        return CheckResult(NAME, False, message=msg + f" > {max_lfs_ratio}",
                           witness={"vertex": worst, "point": ctx.approx[worst].tolist(),
                                    "lfs": float(lfs[worst]), "lfs0": float(lfs0[worst])},
                           metrics=metrics)
    return CheckResult(NAME, True, message=msg, metrics=metrics)
