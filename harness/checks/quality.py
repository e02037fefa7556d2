"""Quality: radius-edge ratios, angles (2D), dihedral angles (3D), histograms, bounds.

Owns: :func:`check_quality` and :class:`Bounds` (the requested maximum radius-edge ratio,
minimum angle, maximum cell area/volume).

Measures are floats (numpy), computed from the exact edge vectors rounded once. Bounds:
- ``max_radius_edge``: decided exactly. Each cell's float ratio comes with an error interval
  (the circumradius error bound of :func:`harness.checks.delaunay.circumballs`, a few ulps on
  the shortest edge); cells whose interval straddles the bound are decided with exact
  rationals (R^2 <= rho^2 l^2, :mod:`harness.checks.exact`).
- ``max_size``: decided exactly (cell determinant against the bound, integers).
- ``min_angle``: the minimum angle (2D) / minimum dihedral angle (3D) in degrees, compared in
  floating point (cos of a degree value is irrational; this is a measure, not a predicate).
Cells the mesher reports as justified by small input angles (``mesh.info`` key
``"unimproved_cells"``, ``"exempt_cells"`` or ``"small_angle_cells"``: cell indices) are
counted separately and do not fail the shape bounds (radius-edge, angle); no cell is ever
excused from ``max_size``.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from fractions import Fraction
from typing import Any

import numpy as np

from . import exact
from ._context import CheckContext, MeshFormatError, get_context
from .bulk import to_float
from .delaunay import circumballs
from .result import CheckResult, not_applicable

NAME = "quality"
U = 2.0**-53
EXEMPT_KEYS = ("unimproved_cells", "exempt_cells", "small_angle_cells")
RATIO_BINS = np.concatenate([np.linspace(0.0, 5.0, 51), [np.inf]])
ANGLE_BINS = np.linspace(0.0, 180.0, 37)


@dataclass
class Bounds:
    max_radius_edge: float | None = None  # circumradius / shortest edge, per cell
    min_angle: float | None = None  # degrees: triangle angle (2D), dihedral angle (3D)
    max_size: float | None = None  # area (2D) / volume (3D) per cell

    @classmethod
    def coerce(cls, b: Any) -> Bounds:
        """A :class:`Bounds` from None, a Bounds, a dict, or any object with the fields.

        Also accepted, as :class:`harness.compare.base.Bounds` names them: ``radius_edge``
        (= ``max_radius_edge``) and ``min_angle_deg``, which is dropped when it is just the
        angle implied by ``radius_edge`` (asin(1 / (2 rho))): the radius-edge bound is then
        already decided exactly, and re-deciding it with float angles could only add
        rounding noise at the boundary.
        """
        if b is None:
            return cls()
        if isinstance(b, Bounds):
            return b
        if not isinstance(b, dict):
            b = {k: getattr(b, k) for k in ("max_radius_edge", "radius_edge", "min_angle",
                                            "min_angle_deg", "max_size") if hasattr(b, k)}
        d = dict(b)
        if "radius_edge" in d:
            d.setdefault("max_radius_edge", d.pop("radius_edge"))
        if "min_angle_deg" in d:
            ang = d.pop("min_angle_deg")
            rho = d.get("max_radius_edge")
            implied = (rho is not None and ang is not None
                       and math.isclose(ang, math.degrees(math.asin(min(1.0, 1 / (2 * rho))))))
            if ang is not None and not implied:
                d.setdefault("min_angle", ang)
        unknown = set(d) - set(asdict(cls()))
        if unknown:
            raise ValueError(f"unknown quality bound(s) {sorted(unknown)}; "
                             f"known: {sorted(asdict(cls()))}")
        return cls(**d)


def _angles2d(e: list[np.ndarray]) -> np.ndarray:
    """(m, 3) interior angles in degrees of triangles with edge vectors b-a, c-a."""
    u, v = e
    w = v - u  # c - b
    out = []
    for p, q in ((u, v), (-u, w), (-v, -w)):
        cr = np.abs(p[:, 0] * q[:, 1] - p[:, 1] * q[:, 0])
        out.append(np.degrees(np.arctan2(cr, (p * q).sum(1))))
    return np.stack(out, axis=1)


def _dihedral3d(e: list[np.ndarray]) -> np.ndarray:
    """(m, 6) dihedral angles in degrees of tetrahedra (a, a+u, a+v, a+w)."""
    z = np.zeros_like(e[0])
    p = [z, e[0], e[1], e[2]]
    # outward-independent: angle between faces k, l along edge (i, j) = pi - angle(n_k, n_l)
    # where n_k is the normal of the face opposite vertex k pointing away from vertex k.
    normals = []
    for k in range(4):
        i, j, l = [x for x in range(4) if x != k]
        n = np.cross(p[j] - p[i], p[l] - p[i])
        s = np.sign(((p[k] - p[i]) * n).sum(1))
        normals.append(-n * s[:, None])
    out = []
    for i in range(4):
        for j in range(i + 1, 4):
            k, l = [x for x in range(4) if x not in (i, j)]
            a, b = normals[k], normals[l]
            cosang = (a * b).sum(1) / (np.linalg.norm(a, axis=1) * np.linalg.norm(b, axis=1))
            out.append(180.0 - np.degrees(np.arccos(np.clip(cosang, -1, 1))))
    return np.stack(out, axis=1)


def _hist(x: np.ndarray, bins: np.ndarray) -> dict[str, list]:
    c, _ = np.histogram(x[np.isfinite(x)] if bins[-1] != np.inf else x, bins=bins)
    return {"counts": c.tolist(), "edges": bins.tolist()}


def _exact_ratio_ok(ctx: CheckContext, k: int, rho: float) -> bool:
    pts = [ctx.M.fraction(int(i)) for i in ctx.cells[k]]
    cc = exact.circumcenter2d(*pts) if ctx.dim == 2 else exact.circumcenter3d(*pts)
    if cc is None:
        return False
    r2 = exact.squared_distance(cc, pts[0])
    l2 = min(exact.squared_distance(pts[i], pts[j])
             for i in range(len(pts)) for j in range(i + 1, len(pts)))
    return r2 <= Fraction(rho) ** 2 * l2


def check_quality(
    mesh: Any, plc: Any = None, *, bounds: Bounds | dict | None = None,
    ctx: CheckContext | None = None, max_witnesses: int = 5, **_: Any,
) -> CheckResult:
    b = Bounds.coerce(bounds)
    try:
        ctx = get_context(mesh, plc, ctx)
    except MeshFormatError as exc:
        return CheckResult(NAME, False, message=f"malformed mesh: {exc}")
    m, d = len(ctx.cells), ctx.dim
    if m == 0:
        return not_applicable(NAME, "the mesh has no cells")
    P, c = ctx.M.ints, ctx.cells
    e = [to_float(P[c[:, i]] - P[c[:, 0]], ctx.D) for i in range(1, d + 1)]
    vecs = [e[i] for i in range(d)] + [e[j] - e[i] for i in range(d) for j in range(i + 1, d)]
    lengths = np.stack([np.linalg.norm(x, axis=1) for x in vecs], axis=1)
    lmin, lmax = lengths.min(1), lengths.max(1)
    _, radius, rerr, flat = circumballs(ctx)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(flat | (lmin == 0), np.inf, radius / lmin)
    angles = _angles2d(e) if d == 2 else _dihedral3d(e)
    amin, amax = angles.min(1), angles.max(1)
    size = to_float(ctx.dets, ctx.D**d) / math.factorial(d)
    exempt = np.zeros(m, dtype=bool)
    for key in EXEMPT_KEYS:
        if key in mesh.info and mesh.info[key] is not None:
            ids = np.asarray(mesh.info[key], dtype=np.int64).ravel()
            ids = ids[(ids >= 0) & (ids < m)]
            exempt[ids] = True
    aname = "angle" if d == 2 else "dihedral"
    metrics: dict[str, Any] = {
        "cells": m,
        "radius_edge": {"min": float(ratio.min()), "max": float(ratio.max()),
                        "mean": float(ratio[np.isfinite(ratio)].mean()) if np.isfinite(ratio).any() else None,
                        "worst_cell": int(np.argmax(ratio)), "histogram": _hist(ratio, RATIO_BINS)},
        f"min_{aname}": float(amin.min()), f"max_{aname}": float(amax.max()),
        f"{aname}_histogram": _hist(angles.ravel(), ANGLE_BINS),
        "size": {"min": float(size.min()), "max": float(size.max()), "total": float(size.sum())},
        "edge_length": {"min": float(lmin.min()), "max": float(lmax.max())},
        "exempt_cells": int(exempt.sum()),
    }
    if exempt.any():
        metrics["exempt_radius_edge_max"] = float(ratio[exempt].max())
    problems: list[str] = []
    witness: dict[str, Any] = {}
    if b.max_radius_edge is not None:
        rho = float(b.max_radius_edge)
        with np.errstate(divide="ignore", invalid="ignore"):
            lo = (radius - rerr) / (lmin * (1 + 8 * U)) * (1 - 1e-12)
            hi = (radius + rerr) / (lmin * (1 - 8 * U)) * (1 + 1e-12)
        sure_bad = (lo > rho) | flat | (lmin == 0)
        unsure = ~sure_bad & ~(hi <= rho)
        bad = sure_bad.copy()
        und = np.nonzero(unsure)[0]
        for k in und:
            bad[k] = not _exact_ratio_ok(ctx, int(k), rho)
        metrics["radius_edge_exact_decisions"] = len(und)
        viol = np.nonzero(bad & ~exempt)[0]
        metrics["radius_edge_violations"] = len(viol)
        metrics["radius_edge_violations_exempt"] = int((bad & exempt).sum())
        if len(viol):
            worst = viol[np.argsort(-ratio[viol])][:max_witnesses]
            problems.append(f"{len(viol)} cells exceed radius-edge ratio {rho}")
            witness["radius_edge"] = [{"cell": int(k), "vertices": c[k].tolist(),
                                       "ratio": float(ratio[k])} for k in worst]
    if b.max_size is not None:
        S = Fraction(float(b.max_size))
        lim = S.numerator * math.factorial(d) * ctx.D**d
        big = np.asarray(ctx.dets * S.denominator > lim, dtype=bool)
        viol = np.nonzero(big)[0]  # a small input angle excuses a cell's shape, never its size
        metrics["size_violations"] = len(viol)
        if len(viol):
            worst = viol[np.argsort(-size[viol])][:max_witnesses]
            problems.append(f"{len(viol)} cells exceed size {b.max_size}")
            witness["size"] = [{"cell": int(k), "vertices": c[k].tolist(), "size": float(size[k])}
                               for k in worst]
    if b.min_angle is not None:
        viol = np.nonzero((amin < float(b.min_angle)) & ~exempt)[0]
        metrics[f"min_{aname}_violations"] = len(viol)
        if len(viol):
            worst = viol[np.argsort(amin[viol])][:max_witnesses]
            problems.append(f"{len(viol)} cells have a {aname} angle below {b.min_angle} degrees")
            witness[f"min_{aname}"] = [{"cell": int(k), "vertices": c[k].tolist(),
                                        f"min_{aname}": float(amin[k])} for k in worst]
    metrics["bounds"] = asdict(b)
    if problems:
        return CheckResult(NAME, False, message="; ".join(problems), witness=witness, metrics=metrics)
    kind = "angles" if d == 2 else "dihedral angles"
    msg = (f"radius-edge max {float(ratio.max()):.4g}, {kind} in "
           f"[{float(amin.min()):.3g}, {float(amax.max()):.3g}] degrees")
    if any(v is not None for v in asdict(b).values()):
        msg += "; within the requested bounds"
    return CheckResult(NAME, True, message=msg, metrics=metrics)
