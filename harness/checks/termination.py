"""Termination: did the run finish within its budget, and does the input meet Theorem 5.2?

Owns: :func:`check_termination`. Reads what the engine reported in ``mesh.info``:
``complete`` (bool), ``stop_reason`` (str), ``budget`` (any: e.g. {"seconds": s,
"steiner_points": k}) and, when present, elapsed time / Steiner counts to compare with it.
Passes iff ``complete`` is true (and the reported usage does not exceed a reported budget);
not applicable when the engine says nothing about completion.

With a PLC it also reports whether the input satisfies Theorem 5.2's hypotheses (input
angles from :func:`harness.validate.validate`: segment-segment > 60 degrees, segment-facet
and facet-facet rays > arccos(1/(2 sqrt 2)), dihedral >= 90 degrees), and whether the
requested radius-edge bound meets the theorem's (rho_2 > sqrt 2 in 2D, rho_3 > 2 sqrt 2 in
3D). These are facts about the input, reported in the metrics; they do not fail the check:
a run outside the hypotheses must still terminate (DESIGN.md section 4).
"""

from __future__ import annotations

import math
from typing import Any

from .result import CheckResult

NAME = "termination"
USAGE_KEYS = {"seconds": ("elapsed", "time", "seconds", "time_seconds"),
              "steiner_points": ("steiner_points", "n_steiner")}


def theorem_5_2(plc: Any) -> dict[str, Any]:
    """Input angles of Theorem 5.2 and whether the hypotheses hold (via harness.validate)."""
    try:
        from harness.validate import validate
    except ImportError as exc:  # pragma: no cover - validate is part of the harness
        return {"computed": False, "reason": f"harness.validate unavailable: {exc}"}
    try:
        rep = validate(plc, raise_errors=False, angles=True)
    except Exception as exc:  # noqa: BLE001 - a bad input is reported, never a crash
        return {"computed": False, "reason": f"{type(exc).__name__}: {exc}"}
    if not rep.ok:
        return {"computed": False, "reason": "invalid PLC: " + "; ".join(str(e) for e in rep.errors[:3])}
    a = rep.angles
    if a is None:
        return {"computed": False, "reason": "no angles computed"}
    return {
        "computed": True,
        "satisfied": bool(a.satisfies_theorem_5_2),
        "min_segment_segment_deg": a.min_segment_segment,
        "min_segment_facet_deg": a.min_segment_facet,
        "min_facet_facet_ray_deg": a.min_facet_facet_ray,
        "min_dihedral_deg": a.min_dihedral,
        "thresholds_deg": dict(a.thresholds),
        "violations": list(a.violations),
    }


def check_termination(mesh: Any, plc: Any = None, *, bounds: Any = None, **_: Any) -> CheckResult:
    info = mesh.info or {}
    metrics: dict[str, Any] = {k: info[k] for k in ("complete", "stop_reason", "budget") if k in info}
    if plc is not None:
        metrics["theorem_5_2"] = theorem_5_2(plc)
    from .quality import Bounds

    rho = Bounds.coerce(bounds).max_radius_edge
    if rho is not None:
        need = math.sqrt(2) if mesh.dim == 2 else 2 * math.sqrt(2)
        metrics["radius_edge_bound_meets_theorem"] = bool(rho > need)
        metrics["radius_edge_bound_theorem_threshold"] = need
    if "complete" not in info:
        return CheckResult(NAME, True, applicable=False,
                           message="the engine does not report whether it completed",
                           metrics=metrics)
    problems = []
    if info.get("complete") is not True:
        problems.append(f"the run did not complete (stop_reason: {info.get('stop_reason')!r})")
    budget = info.get("budget")
    if isinstance(budget, dict):
        for what, keys in USAGE_KEYS.items():
            lim = budget.get(what)
            used = next((info[k] for k in keys if isinstance(info.get(k), (int, float))), None)
            if isinstance(lim, (int, float)) and used is not None:
                metrics[f"{what}_used"] = used
                if used > lim:
                    problems.append(f"{what} used {used} exceeds the budget {lim}")
    if problems:
        return CheckResult(NAME, False, message="; ".join(problems), witness=metrics.get("stop_reason"),
                           metrics=metrics)
    return CheckResult(NAME, True, message="completed within budget", metrics=metrics)
