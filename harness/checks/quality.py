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

The rule this check enforces for exemptions (the one our meshers follow). Cells the engine
claims exempt are not taken on trust; each excuse is verified from the input and the mesh
alone (:mod:`harness.checks.excuses`), and an unjustified one is a violation with the cell
and the reason as witness:

* **small input angle.** A cell (triangle in 2D, tetrahedron in 3D) over the radius-edge
  bound is excused "by a small input angle" only when two of its vertices u, w lie exactly
  on input features A and B with u in A but not in B, w in B but not in A, A and B not
  disjoint, and A and B meeting at an angle below the threshold theta (default 60 degrees:
  the engine's ``small_angle`` option, read from ``mesh.info["small_angle"]`` when the
  adapter records it). Features and their meeting angles:

  - two input edges (2D: the segments; 3D: the segments and the facets' polygon edges, split
    at the input vertices lying on them) sharing an input vertex z: the angle at z between
    them;
  - (3D) an input edge and a facet sharing an input vertex z, the edge not in the facet's
    plane: the angle between the edge and the facet's plane;
  - (3D) two facets sharing an input edge: the dihedral angle between the two facets along
    it (a facet on both sides of the edge counts each side).

  A vertex lies on a feature when its exact position does (input vertices on every edge and
  facet through them, segment points on their edge and on every facet containing that edge,
  facet points on their facet): collinearity, coplanarity and region membership are decided
  exactly (:mod:`harness.checks._domain`); angles are compared with theta exactly
  (:mod:`harness.checks._angles`).

  A cell failing that test is still excused by the **terminator** (Shewchuk's rule for small
  angles, the one the engine's ``queue_rejection`` applies) when inserting its circumcentre c
  would reach a *protected piece* X that is short against the cell. X is a subsegment (a
  mesh edge between consecutive mesh vertices of an input edge piece that meets another
  feature below theta) or, in 3D, a facet triangle (a mesh triangle on a facet that meets
  another feature below theta). "Reach": c lies in X's closed diametral ball, or strictly
  inside the circumball of every mesh cell having X as an edge or face (c's Delaunay cavity
  would then hold every cell around X that the mesh has). "Short", with s the cell's shortest
  edge: a subsegment of length l with 3 l / 4 < s (a split in its middle half could only
  leave pieces shorter than s); a facet triangle of circumradius R with R < s. Everything
  is decided exactly; a float filter with a proven margin only picks the pieces to decide.
* **precision.** The engine could not represent the cell's refinement point in doubles.
  Verified as: in every coordinate the cell's vertices span at most ``PRECISION_ULPS`` (16) units
  in the last place of the largest coordinate magnitude among them (so the doubles around
  the cell are too few to place a new point apart from its vertices), decided exactly.
* **budget.** The run stopped on its budget. Accepted only when the engine says
  ``complete=False``; the check is then *incomplete*, not passed.
* Size bounds (maximum area / volume) are never excused, whatever the reason. Any other
  reason, or a small-angle claim without an input to verify it against, is unjustified.

Cells are claimed exempt through ``mesh.info``: ``unrefined`` with ``unrefined_reason``
(reason names ``small_input_angle``, ``precision``, ``budget``), ``small_angle_cells`` (small
input angle), ``unimproved_cells`` / ``exempt_cells`` (no reason given: verified as a small
input angle). A justified small-angle or precision excuse exempts the cell from the
radius-edge bound and the angle bound; cells left by a budget make the result *incomplete*
(``passed=False``, ``incomplete=True``), never passed.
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
from .excuses import BUDGET, exemption_claims, verify_exemptions
from .result import CheckResult, not_applicable

NAME = "quality"
U = 2.0**-53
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
            # a face flat in doubles has no normal: its angles are NaN (statistics only; the
            # histograms drop them), not a warning
            with np.errstate(invalid="ignore", divide="ignore"):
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
    ctx: CheckContext | None = None, max_witnesses: int = 5, small_angle: float | None = None,
    **_: Any,
) -> CheckResult:
    """Quality against ``bounds``; exemptions the engine claims are verified (see
    :mod:`harness.checks.excuses` for the rule). ``small_angle``: the threshold of the
    small-angle excuse in degrees (default ``mesh.info["small_angle"]``, else 60)."""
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
    claims = exemption_claims(mesh.info or {}, m)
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
        "exempt_cells": len(claims),
    }
    # which cells are over which bound (exactly for radius-edge and size)
    bad_ratio = np.zeros(m, dtype=bool)
    if b.max_radius_edge is not None:
        rho = float(b.max_radius_edge)
        with np.errstate(divide="ignore", invalid="ignore"):
            # R* is within rerr of radius (circumballs); the shortest edge, the float norm of
            # correctly rounded edge vectors, is within 4 u of the exact one (rounding of the
            # coordinates, d <= 3 squares, d - 1 additions, a square root); the quotient and
            # the two bounds add a few roundings more, covered by the factors 1 -+ 8 u.
            lo = (radius - rerr) / (lmin * (1 + 8 * U)) * (1 - 8 * U)
            hi = (radius + rerr) / (lmin * (1 - 8 * U)) * (1 + 8 * U)
        sure_bad = (lo > rho) | flat | (lmin == 0)
        unsure = ~sure_bad & ~(hi <= rho)
        bad_ratio = sure_bad.copy()
        und = np.nonzero(unsure)[0]
        for k in und:
            bad_ratio[k] = not _exact_ratio_ok(ctx, int(k), rho)
        metrics["radius_edge_exact_decisions"] = len(und)
    bad_size = np.zeros(m, dtype=bool)
    if b.max_size is not None:
        S = Fraction(float(b.max_size))
        lim = S.numerator * math.factorial(d) * ctx.D**d
        bad_size = np.asarray(ctx.dets * S.denominator > lim, dtype=bool)
    bad_angle = np.zeros(m, dtype=bool)
    if b.min_angle is not None:
        bad_angle = amin < float(b.min_angle)
    # the engine's exemptions, verified (harness.checks.excuses): justified ones excuse the
    # radius-edge and angle bounds, never the size bound
    verdicts = verify_exemptions(ctx, claims, bad_ratio | bad_angle, bad_size, small_angle)
    excused = np.zeros(m, dtype=bool)
    budget = np.zeros(m, dtype=bool)
    for v in verdicts:
        if v.justified:
            excused[v.cell] = True
            budget[v.cell] = v.reason == BUDGET
    unjustified = [v for v in verdicts if not v.justified]
    by_reason: dict[str, dict[str, int]] = {}
    for v in verdicts:
        r = by_reason.setdefault(v.reason, {"justified": 0, "unjustified": 0})
        r["justified" if v.justified else "unjustified"] += 1
    metrics["exemptions"] = {"claimed": len(claims), "needed": len(verdicts),
                             "justified": len(verdicts) - len(unjustified),
                             "unjustified": len(unjustified), "by_reason": by_reason,
                             "left_by_budget": int(budget.sum())}
    if excused.any():
        metrics["exempt_radius_edge_max"] = float(ratio[excused].max())
    problems: list[str] = []
    witness: dict[str, Any] = {}
    if b.max_radius_edge is not None:
        viol = np.nonzero(bad_ratio & ~excused)[0]
        metrics["radius_edge_violations"] = len(viol)
        metrics["radius_edge_violations_exempt"] = int((bad_ratio & excused).sum())
        if len(viol):
            worst = viol[np.argsort(-ratio[viol])][:max_witnesses]
            problems.append(f"{len(viol)} cells exceed radius-edge ratio {b.max_radius_edge}")
            witness["radius_edge"] = [{"cell": int(k), "vertices": c[k].tolist(),
                                       "ratio": float(ratio[k])} for k in worst]
    if b.max_size is not None:
        viol = np.nonzero(bad_size)[0]
        metrics["size_violations"] = len(viol)
        if len(viol):
            worst = viol[np.argsort(-size[viol])][:max_witnesses]
            problems.append(f"{len(viol)} cells exceed size {b.max_size}")
            witness["size"] = [{"cell": int(k), "vertices": c[k].tolist(), "size": float(size[k])}
                               for k in worst]
    if b.min_angle is not None:
        viol = np.nonzero(bad_angle & ~excused)[0]
        metrics[f"min_{aname}_violations"] = len(viol)
        if len(viol):
            worst = viol[np.argsort(amin[viol])][:max_witnesses]
            problems.append(f"{len(viol)} cells have a {aname} angle below {b.min_angle} degrees")
            witness[f"min_{aname}"] = [{"cell": int(k), "vertices": c[k].tolist(),
                                        f"min_{aname}": float(amin[k])} for k in worst]
    if unjustified:
        problems.append(f"{len(unjustified)} exemptions claimed by the engine are not justified")
        witness["unjustified_exemptions"] = [v.to_witness() for v in unjustified[:max_witnesses]]
    metrics["bounds"] = asdict(b)
    if problems:
        return CheckResult(NAME, False, message="; ".join(problems), witness=witness, metrics=metrics)
    msg = (f"radius-edge max {float(ratio.max()):.4g}, {'angles' if d == 2 else 'dihedral angles'} in "
           f"[{float(amin.min()):.3g}, {float(amax.max()):.3g}] degrees")
    if any(v is not None for v in asdict(b).values()):
        msg += "; within the requested bounds"
    n_exc = int(excused.sum())
    if n_exc:
        msg += f" except {n_exc} cells with a verified excuse"
    if budget.any():
        metrics["incomplete"] = True
        return CheckResult(NAME, False, message=f"incomplete: {int(budget.sum())} cells left "
                           f"over a bound when the run stopped on its budget; {msg}",
                           witness={"left_by_budget": np.nonzero(budget)[0][:max_witnesses].tolist()},
                           metrics=metrics, incomplete=True)
    return CheckResult(NAME, True, message=msg, metrics=metrics)
