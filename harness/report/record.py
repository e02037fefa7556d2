"""One record of a run: one case meshed by one engine, checked, measured and pictured.

Owns :func:`make_record`, the unit of work the runner maps over its workers (a Dask task, or
a plain call with ``--workers 0``). The engine runs isolated with the meshing budget; the
checks run isolated with their own budget; metrics, the Hausdorff distance (3D) and the
picture are computed here. Every failure along the way is a field of the record, never an
exception out of the task.
"""

from __future__ import annotations

import os
import re
from typing import Any

from harness.compare import get_engine, run_isolated
from harness.compare.base import run_child
from harness.report.cases import Case
from harness.report.checking import checks_verdict, judge, lfs_ratio
from harness.report.metrics import LFS_RATIO_BINS, histogram, mesh_metrics, rebin
from harness.report.verdicts import is_named_error


def _slug(s: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", s)


def _verdict(status: str, checks: dict[str, Any]) -> str:
    """The record's verdict: the engine's status, then the checks' (:func:`checks_verdict`)."""
    if status == "skipped":
        return "skipped"
    if status != "ok":
        return "error"
    return checks_verdict(checks["status"], checks["summary"])


def _as_expected(case: Case, engine: str, status: str, verdict: str, message: str) -> bool | None:
    """Whether this record's outcome is the one the case's manifest expects (None: no claim).

    ``meshes``/``mesh``/``valid``/``ok``: the engine returned a mesh. ``passes``: and it passed
    every promised check. ``error:Name``: the input must be refused with that named error
    (named in the message, or the raised class is that error by
    :func:`~harness.report.verdicts.is_named_error`) --
    a claim about our library only (third-party engines may accept what we reject), so other
    engines get None. ``incomplete``: our library must stop on its own budget and return its
    (valid, honestly flagged incomplete) mesh instead of being killed: verdict ``incomplete``
    (or ``pass``), never ``fail``; a claim about our library only. ``TBD`` or anything else: None.
    """
    exp = case.expected.strip().lower()
    if status == "skipped":
        return None
    if exp == "incomplete":
        if not engine.startswith("incremesh"):
            return None
        return status == "ok" and verdict in ("incomplete", "pass")
    if exp in ("meshes", "mesh", "valid", "ok"):
        return status == "ok"
    if exp == "passes":
        return verdict == "pass"
    if exp.startswith("error"):
        if not engine.startswith("incremesh"):
            return None
        if status != "error":
            return False
        name = case.expected.split(":", 1)[-1].strip()
        if name.lower() in message.lower():
            return True
        # the message opens with the raised class's name (harness.compare's isolated run)
        leaf = re.match(r"\s*([A-Za-z_][A-Za-z0-9_]*)\s*:", message)
        return leaf is not None and is_named_error(leaf.group(1), name)
    return None


def make_record(case: Case, engine_name: str, budget: float, check_budget: float) -> dict[str, Any]:
    """Mesh ``case`` with the engine, check and measure the output; a JSON-ready record.

    The picture comes back as PNG bytes under ``_picture_png`` (the worker may be on another
    machine); :func:`save_picture` writes it beside the report and removes the field.
    """
    engine = get_engine(engine_name)
    rec: dict[str, Any] = {
        "case": case.name,
        "engine": engine_name,
        "dim": case.dim,
        "status": "skipped",
        "message": "",
        "wall_s": 0.0,
        "time_s": None,
        "switches": None,
        "promise": engine.promises,
        "counts": None,
        "quality": None,
        "histograms": None,
        "measure": None,
        "checks": {"status": "not-run", "message": "", "results": [], "summary": {}},
        "lfs_ratio": None,
        "hausdorff": {"status": "not-run"},
        "picture": None,
        "info": {},
        "budget_s": budget,
        "check_budget_s": check_budget,
    }
    if case.plc is None:
        rec["status"] = "skipped" if case.load_status != "error" else "error"
        rec["message"] = f"input not loaded: {case.load_error}"
    else:
        run = run_isolated(engine, case.plc, case.bounds, budget)
        rec["status"], rec["message"], rec["wall_s"] = run.status, run.message, run.wall_s
        mesh = run.mesh
        if mesh is not None:
            rec["time_s"] = float(mesh.info.get("time_s", run.wall_s))
            rec["switches"] = mesh.info.get("switches")
            rec["info"] = {
                k: v
                for k, v in mesh.info.items()
                if k not in ("time_s", "switches") and _jsonable(v)
            }
            try:
                rec.update(mesh_metrics(mesh))
            except Exception as exc:  # noqa: BLE001 - a malformed mesh is the checks' verdict
                rec["metrics_error"] = f"{type(exc).__name__}: {exc}"
                rec["counts"] = {"vertices": len(mesh.vertices), "cells": len(mesh.cells)}
            j = judge(
                mesh,
                case.plc,
                case.bounds,
                promised=engine.promised,
                approximates_boundary=engine.approximates_boundary,
                budget=check_budget,
            )
            results = j.results
            rec["checks"] = j.to_json()
            lr = lfs_ratio(results)
            if lr is not None:
                hist = None
                if lr.get("values"):
                    hist = histogram(lr["values"], LFS_RATIO_BINS)
                elif lr.get("source_histogram"):
                    sh = lr["source_histogram"]
                    hist = rebin(sh["counts"], sh["edges"], LFS_RATIO_BINS)
                rec["lfs_ratio"] = {
                    "max": lr.get("max"),
                    "check": lr["check"],
                    "percentiles": lr.get("percentiles"),
                    "histogram": hist,
                    "size_constant": lr.get("size_constant"),
                }
            if case.dim == 3:
                rec["hausdorff"] = _hausdorff(mesh, case, check_budget)
            else:
                rec["hausdorff"] = {
                    "status": "n/a",
                    "reason": "measured on 3D boundary surfaces only",
                }
            if len(mesh.cells):
                try:
                    from harness.report.pictures import png_bytes

                    rec["_picture_png"] = png_bytes(mesh, case.plc, f"{case.name} / {engine_name}")
                    rec["picture"] = f"img/{_slug(case.name)}__{_slug(engine_name)}.png"
                except Exception as exc:  # noqa: BLE001 - a picture failure is not a run failure
                    rec["picture_error"] = f"{type(exc).__name__}: {exc}"
    rec["verdict"] = _verdict(rec["status"], rec["checks"])
    rec["as_expected"] = _as_expected(
        case, engine_name, rec["status"], rec["verdict"], rec["message"]
    )
    rec["expected"] = case.expected
    return rec


def save_picture(rec: dict[str, Any], out_dir: str) -> None:
    """Write the record's PNG bytes to ``out_dir/<picture>`` and drop them from the record."""
    data = rec.pop("_picture_png", None)
    if data is None or not rec.get("picture"):
        return
    path = os.path.join(out_dir, rec["picture"])
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb") as fh:
        fh.write(data)


def _hausdorff(mesh: Any, case: Case, budget: float) -> dict[str, Any]:
    """The Hausdorff measure, isolated in a child process (pymeshlab brings its own libraries)."""
    import importlib.util

    if importlib.util.find_spec("pymeshlab") is None:
        return {"status": "unavailable", "reason": "pymeshlab not installed"}
    status, result, message, _ = run_child(
        {"kind": "hausdorff", "mesh": mesh, "plc": case.plc}, budget
    )
    if status != "ok":
        return {"status": "error" if status == "error" else status, "reason": message}
    return {"status": "ok", **result["hausdorff"]}


def _jsonable(v: Any) -> bool:
    import json

    try:
        json.dumps(v)
    except (TypeError, ValueError):
        return False
    return True
