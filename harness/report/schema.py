"""The versioned schema of ``summary.json`` (documented in SCHEMA.md beside this file).

Owns: the schema identifier, the allowed status values, and :func:`validate_summary`, a
small hand-written validator (no third-party dependency) that returns the list of problems
found, each naming the offending record and field.
"""

from __future__ import annotations

from typing import Any

SCHEMA_ID = "incremesh-report/1"

RECORD_STATUSES = ("ok", "error", "crash", "timeout", "skipped")
CHECK_STATUSES = ("ok", "unavailable", "error", "crash", "timeout", "not-run")
CHECK_OUTCOMES = ("pass", "fail", "incomplete", "not-promised", "n/a", "error")

_RECORD_FIELDS: dict[str, type | tuple[type, ...]] = {
    "case": str,
    "engine": str,
    "dim": int,
    "status": str,
    "message": str,
    "wall_s": (int, float),
    "time_s": (int, float, type(None)),
    "counts": (dict, type(None)),
    "quality": (dict, type(None)),
    "checks": dict,
    "lfs_ratio": (dict, type(None)),
    "hausdorff": dict,
    "picture": (str, type(None)),
    "verdict": str,
}

VERDICTS = ("pass", "fail", "incomplete", "error", "unchecked", "skipped")


def validate_summary(doc: Any) -> list[str]:
    """Problems with ``doc`` as a summary of schema :data:`SCHEMA_ID`; empty when valid."""
    errs: list[str] = []
    if not isinstance(doc, dict):
        return ["summary is not a JSON object"]
    if doc.get("schema") != SCHEMA_ID:
        errs.append(f"schema is {doc.get('schema')!r}, expected {SCHEMA_ID!r}")
    for key, typ in (("run", dict), ("cases", list), ("records", list), ("totals", dict)):
        if not isinstance(doc.get(key), typ):
            errs.append(f"missing or mistyped top-level field {key!r}")
    if errs:
        return errs
    names = set()
    for i, c in enumerate(doc["cases"]):
        for k in ("name", "dim", "source", "bounds", "expected"):
            if k not in c:
                errs.append(f"cases[{i}] lacks {k!r}")
        names.add(c.get("name"))
    for i, r in enumerate(doc["records"]):
        where = f"records[{i}] ({r.get('case')}/{r.get('engine')})"
        for k, typ in _RECORD_FIELDS.items():
            if k not in r:
                errs.append(f"{where} lacks {k!r}")
            elif not isinstance(r[k], typ) or (typ is int and isinstance(r[k], bool)):
                errs.append(f"{where}: {k!r} has type {type(r[k]).__name__}")
        if r.get("case") not in names:
            errs.append(f"{where}: case not listed in 'cases'")
        if r.get("status") not in RECORD_STATUSES:
            errs.append(f"{where}: status {r.get('status')!r} not in {RECORD_STATUSES}")
        if r.get("verdict") not in VERDICTS:
            errs.append(f"{where}: verdict {r.get('verdict')!r} not in {VERDICTS}")
        chk = r.get("checks")
        if isinstance(chk, dict):
            if chk.get("status") not in CHECK_STATUSES:
                errs.append(f"{where}: checks.status {chk.get('status')!r} not in {CHECK_STATUSES}")
            for j, c in enumerate(chk.get("results", [])):
                for k in ("name", "passed", "applicable", "message", "outcome"):
                    if k not in c:
                        errs.append(f"{where}: checks.results[{j}] lacks {k!r}")
                if c.get("outcome") not in CHECK_OUTCOMES:
                    errs.append(f"{where}: checks.results[{j}].outcome {c.get('outcome')!r}")
        if r.get("status") == "ok" and not isinstance(r.get("counts"), dict):
            errs.append(f"{where}: status ok without counts")
    return errs
