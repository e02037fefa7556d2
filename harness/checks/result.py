"""The structured result every check returns.

Owns: :class:`CheckResult` (name, verdict, applicability, message, witness, metrics) and its
JSON form. The witness is the offending element (cell ids and vertices, a segment, a facet),
kept small and JSON-friendly; metrics are measured numbers (counts, areas, histograms).
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

import numpy as np


def _jsonable(x: Any) -> Any:
    """Turn numpy arrays/scalars, Fractions, tuples, sets and dicts into plain JSON values.

    A Fraction becomes ``{"fraction": "p/q", "float": x}`` so that exact values survive.
    Non-finite floats become the strings "inf", "-inf", "nan" (JSON has no such numbers).
    """
    if isinstance(x, Fraction):
        return {"fraction": f"{x.numerator}/{x.denominator}", "float": float(x)}
    if isinstance(x, (bool, np.bool_)):
        return bool(x)
    if isinstance(x, (int, np.integer)):
        return int(x)
    if isinstance(x, (float, np.floating)):
        v = float(x)
        if math.isfinite(v):
            return v
        return "nan" if math.isnan(v) else ("inf" if v > 0 else "-inf")
    if isinstance(x, np.ndarray):
        return [_jsonable(v) for v in x.tolist()] if x.dtype == object else _jsonable(x.tolist())
    if isinstance(x, dict):
        return {str(k): _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, (set, frozenset)):
        return [_jsonable(v) for v in sorted(x, key=repr)]
    if x is None or isinstance(x, str):
        return x
    return repr(x)


@dataclass
class CheckResult:
    """Outcome of one check.

    ``passed`` is meaningful only when ``applicable``; a check that cannot run on this input
    (e.g. no PLC given) returns ``applicable=False, passed=True`` with the reason in ``message``.
    ``incomplete`` marks a check that found nothing wrong but could not pass because the
    engine stopped on its budget (e.g. cells left by the budget of a run that says
    ``complete=False``): it is then not passed either (``passed=False``), and ``status`` is
    ``"incomplete"`` (also in ``metrics["incomplete"]``).
    """

    name: str
    passed: bool
    applicable: bool = True
    message: str = ""
    witness: object = None
    metrics: dict = field(default_factory=dict)
    incomplete: bool = False

    @property
    def status(self) -> str:
        """One of "pass", "fail", "incomplete", "n/a"."""
        if not self.applicable:
            return "n/a"
        if self.passed:
            return "pass"
        return "incomplete" if self.incomplete else "fail"

    def to_json(self) -> dict[str, Any]:
        """A JSON-serialisable dict (``json.dumps(r.to_json())`` always works)."""
        return {
            "name": self.name,
            "passed": bool(self.passed),
            "applicable": bool(self.applicable),
            "status": self.status,
            "message": self.message,
            "witness": _jsonable(self.witness),
            "metrics": _jsonable(self.metrics),
        }

    def to_json_str(self) -> str:
        return json.dumps(self.to_json(), sort_keys=True)

    @property
    def failed(self) -> bool:
        """True iff the check applied and did not pass (incomplete ones included)."""
        return self.applicable and not self.passed


def not_applicable(name: str, reason: str, **metrics: Any) -> CheckResult:
    return CheckResult(name=name, passed=True, applicable=False, message=reason, metrics=metrics)
