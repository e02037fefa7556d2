"""Hand-made ``summary.json`` documents for the tests of JUnit output and diffs.

Each record is built field by field as ``harness run`` writes it (schema
``incremesh-report/1``), so that the documents validate; the tests then change one field at a
time and look at what the JUnit writer or the diff makes of it.
"""

from __future__ import annotations

import copy
from typing import Any

from harness.compare.base import Bounds
from harness.report.checking import classify, summarize
from harness.report.schema import SCHEMA_ID

PROMISED = frozenset({"validity", "conformity", "delaunay", "constrained_delaunay", "quality"})


def check(name: str, status: str = "pass", message: str = "", witness: Any = None,
          metrics: dict[str, Any] | None = None) -> dict[str, Any]:  # fmt: skip
    """One raw check result as :func:`harness.report.checking._to_json` returns it."""
    return {
        "name": name,
        "passed": status in ("pass", "n/a"),
        "applicable": status != "n/a",
        "status": status,
        "message": message,
        "witness": witness,
        "metrics": metrics or {},
    }


def record(
    case: str,
    engine: str,
    *,
    dim: int = 2,
    status: str = "ok",
    checks: list[dict[str, Any]] | None = None,
    check_status: str | None = None,
    check_message: str = "",
    expected: str = "meshes",
    as_expected: bool | None = None,
    vertices: int = 100,
    time_s: float | None = 0.5,
    lfs_max: float | None = None,
    message: str = "",
) -> dict[str, Any]:
    """A record; its verdict is derived by the harness's own rules from ``status`` and
    ``checks`` (so a test cannot give it a verdict the harness would not)."""
    from harness.report.record import _verdict

    ok = status == "ok"
    if check_status is None:
        check_status = "ok" if ok else "not-run"
    raw = checks if checks is not None else [check("validity"), check("quality")]
    results = classify(raw, PROMISED) if check_status == "ok" else []
    chk = {"status": check_status, "message": check_message, "wall_s": 0.25,
           "results": results, "summary": summarize(results)}  # fmt: skip
    rec = {
        "case": case, "engine": engine, "dim": dim, "status": status, "message": message,
        "wall_s": 1.0, "time_s": time_s if ok else None, "switches": "pq" if ok else None,
        "promise": "test", "counts": {"vertices": vertices, "cells": 2 * vertices} if ok else None,
        "quality": {} if ok else None, "histograms": None, "measure": None, "checks": chk,
        "lfs_ratio": {"max": lfs_max, "check": "lfs"} if lfs_max is not None else None,
        "hausdorff": {"status": "n/a"}, "picture": None, "info": {}, "expected": expected,
        "budget_s": 60.0, "check_budget_s": 240.0,
    }  # fmt: skip
    rec["verdict"] = _verdict(status, chk)
    rec["as_expected"] = as_expected
    return rec


def summary(records: list[dict[str, Any]], *, bounds: dict[str, Any] | None = None,
            created: str = "2026-12-14T10:00:00+00:00") -> dict[str, Any]:  # fmt: skip
    """A summary holding ``records`` (and one case per case name they use)."""
    names = list(dict.fromkeys(r["case"] for r in records))
    dims = {r["case"]: r["dim"] for r in records}
    exp = {r["case"]: r.get("expected", "meshes") for r in records}
    cases = [{"name": n, "dim": dims[n], "source": f"corpus/{n}.poly",
              "bounds": dict(bounds or Bounds().to_json()), "expected": exp[n]}
             for n in names]  # fmt: skip
    engines = list(dict.fromkeys(r["engine"] for r in records))
    return {
        "schema": SCHEMA_ID,
        "created": created,
        "run": {"budget_s": 60.0, "engines": [_engine(e) for e in engines]},
        "cases": cases,
        "records": records,
        "totals": {},
    }


def _engine(name: str) -> dict[str, Any]:
    return {"name": name, "dims": [2, 3], "promises": f"{name} promises",
            "promised": sorted(PROMISED), "available": True, "detail": "test"}  # fmt: skip


def clone(doc: dict[str, Any]) -> dict[str, Any]:
    return copy.deepcopy(doc)
