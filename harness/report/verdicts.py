"""What a record's verdict means for CI: the run's exit status, JUnit results and diffs.

Owns the rules shared by ``harness run`` (its exit status), :mod:`harness.report.junit` (one
test result per record) and :mod:`harness.report.diff` (regressions between two runs), so the
three can never disagree about a record:

* :func:`is_fatal` -- does this record make ``harness run`` exit 1? Only records of our own
  engines count (third-party engines' findings are reported, not fatal): one that failed a
  promised check, one that is incomplete (stopped on its budget) on a case not expected to be,
  and one whose outcome is not the case's expected outcome.
* :func:`grade` -- a record's place on the scale ``pass < unchecked < incomplete < error <
  fail`` after the case's expectation is taken into account (an engine refusing an input the
  case expects to be refused, or ours stopping on its budget where the case expects that, is
  graded as a pass); ``None`` for a skipped record (not compared).
"""

from __future__ import annotations

from typing import Any

from harness.report.schema import VERDICTS

__all__ = [
    "GRADES",
    "LIBRARY_NAMES",
    "RANK",
    "VERDICTS",
    "grade",
    "is_fatal",
    "is_named_error",
    "is_ours",
    "refused_as_expected",
]

# Worse is higher. A wrong mesh (fail) ranks above an honest error (a named exception, a crash
# or a timeout), so that error -> fail is a regression too (fail -> error is one as well:
# "newly errors").
GRADES = ("pass", "unchecked", "incomplete", "error", "fail")
RANK = {g: i for i, g in enumerate(GRADES)}


def is_ours(engine: str) -> bool:
    """Whether ``engine`` names one of this project's own meshers."""
    return engine.startswith("incremesh")


# The manifests name the harness validator's errors (harness/errors.py); the library's classes
# for the same diagnosis, where the name differs (matched against the raised class's bases).
LIBRARY_NAMES = {
    "IntersectionError": ("ImproperIntersection",),
    "CoordinateError": ("NonFiniteError", "OutOfRangeError"),
    "InvalidIndexError": ("BadIndexError",),
    "OpenBoundaryError": ("EmptyDomain",),
}


def _library_class_names(leaf: str) -> set[str]:
    """The names of the library error class called ``leaf`` and of its bases ({leaf} if the
    library is not importable or has no class of that name)."""
    import importlib

    for mod in ("incremesh.errors", "incremesh.plc"):
        try:
            cls = getattr(importlib.import_module(mod), leaf, None)
        except ImportError:
            continue
        if isinstance(cls, type):
            return {c.__name__ for c in cls.__mro__}
    return {leaf}


def is_named_error(leaf: str, name: str) -> bool:
    """The raised class called ``leaf`` is the expected error ``name`` of a manifest row: the
    same class or a subclass, by its own name, by an alias ``incremesh.errors`` keeps
    (``NonPlanarFacetError`` for ``NonPlanarFacet``), or by the library's counterpart of a
    validator name (:data:`LIBRARY_NAMES`: ``FacetsIntersect`` is an ``IntersectionError``)."""
    names = _library_class_names(leaf)
    try:
        from incremesh import errors
    except ImportError:
        errors = None  # type: ignore[assignment]
    alias = getattr(errors, name, None) if errors is not None else None
    if isinstance(alias, type) and alias.__name__ in names:
        return True
    return name in names or bool(names & set(LIBRARY_NAMES.get(name, ())))


def expects_incomplete(rec: dict[str, Any]) -> bool:
    return str(rec.get("expected", "")).strip().lower() == "incomplete"


def expects_refusal(rec: dict[str, Any]) -> bool:
    return str(rec.get("expected", "")).strip().lower().startswith("error")


def refused_as_expected(rec: dict[str, Any]) -> bool:
    """The engine raised on an input the case expects to be refused (and, for ours, with the
    named error: ``as_expected`` is then true; other engines make no such claim)."""
    if rec.get("as_expected") is True and rec.get("verdict") == "error":
        return True
    return (
        not is_ours(rec["engine"])
        and expects_refusal(rec)
        and rec.get("status") == "error"
        and rec.get("as_expected") is not False
    )


def is_fatal(rec: dict[str, Any]) -> bool:
    """Whether the record makes ``harness run`` exit 1 (see the module docstring)."""
    if not is_ours(rec["engine"]):
        return False
    if rec.get("as_expected") is False:
        return True
    if rec["verdict"] == "fail":
        return True
    return rec["verdict"] == "incomplete" and not expects_incomplete(rec)


def grade(rec: dict[str, Any]) -> str | None:
    """The record's grade (one of :data:`GRADES`), or None when it was skipped."""
    v = rec["verdict"]
    if v == "skipped":
        return None
    if refused_as_expected(rec):
        return "pass"
    if v == "incomplete" and expects_incomplete(rec) and rec.get("as_expected") is not False:
        return "pass"
    return v if v in RANK else "error"
