"""Child-process entry point of :func:`harness.compare.base.run_child`.

Usage (internal): ``python -m harness.compare._worker IN.pkl OUT.pkl``. Reads a task dict,
runs it, writes ``{"result": ...}`` or ``{"error": "ExceptionName: message"}``. A crash of the
engine kills only this process; the parent sees no OUT file and records a ``crash``.

Task kinds:

* ``mesh``:  ``engine`` (name), ``plc``, ``bounds``, ``budget`` -> ``{"mesh": Mesh}``
  (or ``{"unavailable": reason}`` when an optional dependency is missing at run time);
* ``check``: ``mesh``, ``plc``, ``bounds`` -> ``{"checks": [CheckResult.to_json(), ...]}``;
* ``hausdorff``: ``mesh``, ``plc`` -> ``{"hausdorff": {...}}`` (pymeshlab stays out of the
  caller's process);
* ``probe``: ``action`` among ``return`` / ``raise`` / ``sleep`` / ``abort``, to test that
  the isolation turns each behaviour of a child into the right status.
"""

from __future__ import annotations

import pickle
import sys
from typing import Any


def _run(task: dict[str, Any]) -> dict[str, Any]:
    kind = task["kind"]
    if kind == "mesh":
        from harness.compare import get_engine
        from harness.compare.base import EngineUnavailable

        engine = get_engine(task["engine"])
        try:
            mesh = engine.mesh(task["plc"], task["bounds"], task["budget"])
        except EngineUnavailable as exc:
            return {"unavailable": str(exc)}
        return {"mesh": mesh}
    if kind == "check":
        from harness.report.checking import run_checks_inprocess

        res = run_checks_inprocess(
            task["mesh"],
            task["plc"],
            task["bounds"],
            recheck_without_plc=bool(task.get("recheck_without_plc")),
        )
        return {"checks": res}
    if kind == "hausdorff":
        from harness.compare.surface import hausdorff

        return {"hausdorff": hausdorff(task["mesh"], task["plc"])}
    if kind == "probe":
        action = task["action"]
        if action == "raise":
            raise ArithmeticError("probe asked to raise")
        if action == "sleep":
            import time

            time.sleep(float(task.get("seconds", 60)))
        if action == "abort":
            import os

            os.abort()  # SIGABRT, as a failed assertion in a C++ extension would
        return {"echo": task.get("value")}
    raise ValueError(f"unknown task kind {kind!r}")


def main(argv: list[str]) -> int:
    src, dst = argv[1], argv[2]
    with open(src, "rb") as fh:
        task = pickle.load(fh)
    try:
        payload: dict[str, Any] = {"result": _run(task)}
    except Exception as exc:  # noqa: BLE001 - every engine error becomes a recorded status
        payload = {"error": f"{type(exc).__name__}: {exc}"}
    with open(dst, "wb") as fh:
        pickle.dump(payload, fh)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
