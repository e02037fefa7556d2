"""Running the independent checks (:mod:`harness.checks`) on one mesh, for reports and commands.

Owns: the call into ``harness.checks.run_all`` (in this process, or isolated in a child
process with a time budget so that an exact check on a large mesh cannot stall a run), the
classification of each check against what the engine promises, :func:`judge` -- the one code
path from (mesh, input, bounds) to a verdict, shared by ``harness run`` and ``harness check``
-- and the extraction of the local-feature-size ratio from the checks' metrics. Nothing here
decides geometry: the checks do. When ``harness.checks.run_all`` is not importable the result
is *unavailable* with the import error as the reason, never a made-up pass.
"""

from __future__ import annotations

import inspect
from dataclasses import dataclass, field
from typing import Any

from harness.compare.base import Bounds, run_child
from harness.mesh import Mesh
from harness.plc import PLC
from harness.report.schema import CHECK_OUTCOMES


class ChecksUnavailable(RuntimeError):
    """``harness.checks.run_all`` cannot be imported; the message says why."""


def _run_all() -> Any:
    try:
        from harness.checks import run_all
    except ImportError as exc:
        raise ChecksUnavailable(f"harness.checks.run_all unavailable ({exc})") from exc
    return run_all


def checks_available() -> tuple[bool, str]:
    try:
        _run_all()
    except ChecksUnavailable as exc:
        return False, str(exc)
    return True, "harness.checks.run_all"


CHECK_STATUSES = ("pass", "fail", "incomplete", "n/a")


def _status(d: dict[str, Any]) -> str:
    """The check's own status (pass | fail | incomplete | n/a), or derived from its flags when
    it reports none: not applicable is n/a, passed is pass, anything else fail."""
    s = d.get("status")
    if s in CHECK_STATUSES:
        return str(s)
    if not d.get("applicable", True):
        return "n/a"
    if d.get("passed"):
        return "pass"
    return "incomplete" if d.get("incomplete") else "fail"


def _to_json(r: Any) -> dict[str, Any]:
    d = r.to_json() if hasattr(r, "to_json") else dict(r)
    return {
        "name": str(d.get("name")),
        "passed": bool(d.get("passed")),
        "applicable": bool(d.get("applicable", True)),
        "status": _status(d),
        "message": str(d.get("message", "")),
        "witness": d.get("witness"),
        "metrics": d.get("metrics") or {},
    }


def run_checks_inprocess(
    mesh: Mesh, plc: PLC | None, bounds: Bounds | None, *, recheck_without_plc: bool = False
) -> list[dict[str, Any]]:
    """Every check of ``harness.checks.run_all`` on ``mesh``, as JSON dicts.

    With ``recheck_without_plc`` (engines that approximate the boundary), the checks that
    failed against the input are run again without it, and each result gets
    ``passes_without_plc`` (True/False; None when it did not fail): a failure that vanishes
    without the input (e.g. "volume != domain volume") is about the boundary approximation,
    one that persists (an inverted tet) is not.
    """
    run_all = _run_all()
    kw: dict[str, Any] = {}
    if bounds is not None and "bounds" in inspect.signature(run_all).parameters:
        kw["bounds"] = bounds.to_json()
    results = _run_all_guarded(run_all, mesh, plc, kw)
    failed = {
        r["name"] for r in results if r["applicable"] and not r["passed"] and not r.get("error")
    }
    if recheck_without_plc and plc is not None and failed:
        alone = {r["name"]: r for r in _run_all_guarded(run_all, mesh, None, kw)}
        for r in results:
            if r["name"] in failed:
                a = alone.get(r["name"])
                r["passes_without_plc"] = bool(a and a["applicable"] and a["passed"])
    return results


def _run_all_guarded(
    run_all: Any, mesh: Mesh, plc: PLC | None, kw: dict[str, Any]
) -> list[dict[str, Any]]:
    """``run_all``; if it raises, each check alone, so one check's bug costs only that check.

    A check that raises becomes a result with ``error`` set (outcome ``error`` in reports):
    neither a pass nor a failure of the mesh, and it keeps the record from a ``pass`` verdict.
    """
    try:
        return [_to_json(r) for r in run_all(mesh, plc, **kw)]
    except Exception as first:  # noqa: BLE001 - isolate the check that raised
        try:
            from harness.checks import CHECKS
        except ImportError:
            raise first from None
    names = list(CHECKS)
    out: list[dict[str, Any]] = []
    for name in names:
        try:
            out += [
                _to_json(r) for r in run_all(mesh, plc, skip=[n for n in names if n != name], **kw)
            ]
        except Exception as exc:  # noqa: BLE001
            out.append(
                {
                    "name": name,
                    "passed": False,
                    "applicable": True,
                    "status": "error",
                    "message": f"the check raised {type(exc).__name__}: {exc}",
                    "witness": None,
                    "metrics": {},
                    "error": True,
                }
            )
    return out


@dataclass
class CheckRun:
    status: str  # ok | unavailable | error | crash | timeout
    message: str = ""
    results: list[dict[str, Any]] = field(default_factory=list)
    wall_s: float = 0.0


def run_checks_isolated(
    mesh: Mesh,
    plc: PLC | None,
    bounds: Bounds | None,
    budget: float,
    *,
    recheck_without_plc: bool = False,
) -> CheckRun:
    ok, why = checks_available()
    if not ok:
        return CheckRun("unavailable", why)
    task = {"kind": "check", "mesh": mesh, "plc": plc, "bounds": bounds}
    task["recheck_without_plc"] = recheck_without_plc
    status, result, message, wall = run_child(task, budget)
    if status != "ok":
        return CheckRun(status, message, wall_s=wall)
    return CheckRun("ok", "", result["checks"], wall_s=wall)


# Which property a check certifies, from its name (checks are named by the checks module).
_PROPERTY_WORDS: tuple[tuple[str, str], ...] = (
    ("constrained", "constrained_delaunay"),
    ("delaunay", "delaunay"),
    ("conform", "conformity"),
    ("agreement", "conformity"),
    ("coverage", "conformity"),
    ("quality", "quality"),
    ("radius", "quality"),
    ("angle", "quality"),
    ("valid", "validity"),
    ("orient", "validity"),
    ("manifold", "validity"),
    ("volume", "validity"),
    ("area", "validity"),
)


def check_property(name: str) -> str | None:
    """The promised property a check of this name certifies, or None (informational checks)."""
    low = name.lower()
    for word, prop in _PROPERTY_WORDS:
        if word in low:
            return prop
    return None


def run_stopped_on_budget(r: dict[str, Any]) -> bool:
    """Whether ``r`` is the termination check saying only that the run stopped on its budget.

    The termination check fails on a run that reports ``complete=False``; from its own metrics,
    such a failure with no reported usage above a reported budget is that fact alone (the
    engine stopped itself, honestly). A usage beyond the budget stays a failure.
    """
    if r["name"] != "termination" or r.get("passed") or not r.get("applicable", True):
        return False
    m = r.get("metrics") or {}
    if m.get("complete") is not False:
        return False
    budget = m.get("budget") if isinstance(m.get("budget"), dict) else {}
    for key, used in m.items():
        if key.endswith("_used") and isinstance(used, (int, float)):
            lim = budget.get(key[: -len("_used")])
            if isinstance(lim, (int, float)) and used > lim:
                return False
    return True


def stopped_on_budget(r: dict[str, Any], run_stopped: bool = False) -> bool:
    """Whether a failed result says only that the engine stopped on its budget (incomplete).

    That is: the check reports status ``incomplete`` itself; or it is the termination check
    saying the run stopped on its budget (:func:`run_stopped_on_budget`); or it is a check of
    the *quality* property (radius-edge, angle and size bounds: what more refinement would
    have fixed) and ``run_stopped`` -- the same mesh's termination check says the run stopped
    on its budget. Validity, conformity and Delaunay failures are never excused: a mesh
    stopped early must still be a correct mesh. Believing an engine that says it did *not*
    finish cannot make a record pass: an incomplete record is not a pass.
    """
    if r.get("status") == "incomplete" or run_stopped_on_budget(r):
        return True
    return run_stopped and check_property(r["name"]) == "quality"


def classify(
    results: list[dict[str, Any]],
    promised: frozenset[str] | set[str],
    *,
    approximates_boundary: bool = False,
) -> list[dict[str, Any]]:
    """Add ``outcome`` to each check: pass | fail | incomplete | not-promised | n/a | error.

    A failed check of a property the engine does not promise (e.g. conformity for CGAL Mesh_3,
    which approximates the boundary; conforming Delaunay for TetGen, which is constrained
    Delaunay) is *not-promised*: reported, but not counted as a defect of the engine. So is,
    for an engine that approximates the boundary, a failure that disappears when the check
    is run without the input (``passes_without_plc``). A check that could not pass because the
    engine stopped on its budget (:func:`stopped_on_budget`) is *incomplete*: not a pass, and
    not a wrong mesh either.
    """
    run_stopped = any(run_stopped_on_budget(r) for r in results)
    out = []
    for r in results:
        prop = check_property(r["name"])
        if r.get("error"):
            outcome = "error"  # the check itself raised: a checker problem, not a verdict
        elif not r["applicable"]:
            outcome = "n/a"
        elif r["passed"]:
            outcome = "pass"
        elif stopped_on_budget(r, run_stopped):
            outcome = "incomplete"
        elif prop is not None and prop not in promised:
            outcome = "not-promised"
        elif approximates_boundary and r.get("passes_without_plc"):
            outcome = "not-promised"  # fails only against the input's exact domain
        else:
            outcome = "fail"
        out.append({**r, "property": prop, "outcome": outcome})
    return out


ALL_PROPERTIES = frozenset(
    {"validity", "conformity", "delaunay", "constrained_delaunay", "quality"}
)  # what a mesh of unknown provenance is judged against: every check counts

OUTCOMES = CHECK_OUTCOMES  # pass | fail | incomplete | not-promised | n/a | error


def summarize(results: list[dict[str, Any]]) -> dict[str, int]:
    """Counts of classified results: ``pass``, ``fail``, ``incomplete``, ``not_promised``,
    ``na``, ``error`` (a check that raised is counted as raised: neither passed nor failed)."""
    c = {o: sum(1 for r in results if r["outcome"] == o) for o in OUTCOMES}
    return {"pass": c["pass"], "fail": c["fail"], "incomplete": c["incomplete"],
            "not_promised": c["not-promised"], "na": c["n/a"], "error": c["error"]}  # fmt: skip


def checks_verdict(status: str, summary: dict[str, int]) -> str:
    """The verdict of one mesh's checks, in this order: ``unchecked`` if the checks did not run
    (``status`` not ``ok``); ``fail`` if a promised check failed; ``incomplete`` if a check
    could not pass because the engine stopped on its budget (an incomplete run is not a
    pass); ``unchecked`` if a check raised or none applied; else ``pass``."""
    if status != "ok":
        return "unchecked"
    if summary.get("fail"):
        return "fail"
    if summary.get("incomplete"):
        return "incomplete"
    if summary.get("error") or not (summary.get("pass") or summary.get("not_promised")):
        return "unchecked"
    return "pass"


@dataclass
class Judgement:
    """The checks of one mesh against its input and bounds, classified, with the verdict."""

    status: str  # ok | unavailable | error | crash | timeout (whether the checks ran)
    message: str
    results: list[dict[str, Any]]  # each with ``property`` and ``outcome`` (see classify)
    summary: dict[str, int]
    verdict: str  # pass | fail | incomplete | unchecked
    wall_s: float = 0.0

    def to_json(self) -> dict[str, Any]:
        """The ``checks`` field of a summary.json record (harness/report/SCHEMA.md)."""
        return {"status": self.status, "message": self.message, "wall_s": self.wall_s,
                "results": self.results, "summary": dict(self.summary)}  # fmt: skip


def judge(
    mesh: Mesh,
    plc: PLC | None,
    bounds: Bounds | None,
    *,
    promised: frozenset[str] | set[str] = ALL_PROPERTIES,
    approximates_boundary: bool = False,
    budget: float | None = None,
) -> Judgement:
    """Check ``mesh`` against ``plc`` and ``bounds`` and give the verdict.

    The one code path from a mesh to a verdict: ``harness run`` calls it for every record
    (``promised`` being what the engine promises, ``budget`` the check budget: the checks
    then run in a child process), ``harness check`` for a mesh file (every property counts,
    in this process). The same mesh, input and bounds get the same verdict either way.
    """
    if budget is None:
        try:
            raw = run_checks_inprocess(
                mesh, plc, bounds, recheck_without_plc=approximates_boundary
            )
        except ChecksUnavailable as exc:
            raw, status, message, wall = [], "unavailable", str(exc), 0.0
        else:
            status, message, wall = "ok", "", 0.0
    else:
        cr = run_checks_isolated(
            mesh, plc, bounds, budget, recheck_without_plc=approximates_boundary
        )
        raw, status, message, wall = cr.results, cr.status, cr.message, cr.wall_s
    results = classify(raw, promised, approximates_boundary=approximates_boundary)
    summary = summarize(results)
    return Judgement(status, message, results, summary, checks_verdict(status, summary), wall)


def lfs_ratio(results: list[dict[str, Any]]) -> dict[str, Any] | None:
    """The lfs/lfs_0 ratio reported by the local-feature-size check, if any.

    Looks for a check whose name mentions ``lfs`` and takes from its metrics the maximum ratio
    (a number under a key containing ``max`` and ``ratio``), the percentiles (a dict under a
    key containing ``percentile``), and for the distribution plot either the per-vertex ratios
    (a list of numbers under a key containing ``ratio``) or the check's own histogram (a dict
    with ``counts`` and ``edges`` under a key containing ``histogram``), and the size constant
    (``vertices_per_integral`` of a dict under a key containing ``integral``: output vertices
    over the integral of lfs^-d on the domain, the constant of the paper's size bound).
    """
    for r in results:
        if "lfs" not in r["name"].lower() and "feature" not in r["name"].lower():
            continue
        m = r.get("metrics") or {}
        out: dict[str, Any] = {"check": r["name"]}
        for k, v in m.items():
            kl = k.lower()
            if "ratio" in kl and isinstance(v, (int, float)) and "max" in kl:
                out["max"] = float(v)
            elif "ratio" in kl and isinstance(v, list) and v and isinstance(v[0], (int, float)):
                out["values"] = [float(x) for x in v]
            elif "percentile" in kl and isinstance(v, dict):
                out["percentiles"] = {
                    str(p): float(x) for p, x in v.items() if isinstance(x, (int, float))
                }
            elif "histogram" in kl and isinstance(v, dict) and "counts" in v and "edges" in v:
                out["source_histogram"] = {"counts": list(v["counts"]), "edges": list(v["edges"])}
            elif "integral" in kl and isinstance(v, dict):
                c = v.get("vertices_per_integral")
                if isinstance(c, (int, float)) and not isinstance(c, bool):
                    out["size_constant"] = float(c)
        if "max" in out or "values" in out:
            if "max" not in out and out.get("values"):
                out["max"] = max(out["values"])
            return out
    return None
