"""Regressions and improvements between two runs (``harness diff``, ``harness run --baseline``).

Owns :class:`Thresholds`, :func:`diff_summaries` and :class:`Diff`. Records of the two
summaries (schema ``incremesh-report/1``) are paired by (case, engine). For each pair, a
*regression* is any of:

* ``verdict``: the record's grade got worse on the scale ``pass < unchecked < incomplete <
  error < fail`` (:func:`harness.report.verdicts.grade`: a refusal or a budget stop the case
  expects grades as a pass);
* ``error`` / ``timeout`` / ``crash``: the engine newly raises, is newly killed at its budget,
  or its process newly dies (on the scale ``ok < error < timeout < crash``; reported instead of
  the verdict change and the change of expectation it causes, and also when the record
  failed before);
* ``expectation``: the outcome is newly not the case's expected outcome (for another reason
  than a new error, timeout or crash);
* ``vertices``: the output's vertex count grew by more than ``vertices_ratio`` (default 1.10:
  more than 10 %);
* ``time``: the engine's meshing time grew by more than ``time_ratio`` (default 2: more than
  twice as long) *and* by more than ``time_min_s`` seconds (default 1), so that the timing
  noise of a shared machine on short runs is not a regression;
* ``lfs_ratio`` / ``size_constant``: a measured constant grew by more than ``constant_ratio``
  (default 1.10): max over output vertices of lfs/lfs_0 (the empirical 1 + C_1 of Corollary
  5.3), or output vertices over the integral of lfs^-d (the constant of the size bound).

An *improvement* is the mirror image of each (a better grade, a new pass of the expectation, a
count, time or constant that shrank past the same factor; a status that got better is listed as
the verdict it improves). Sizes, times and constants are
compared only when both records meshed under the same bounds; pairs whose case bounds changed
are listed separately, as are records present in one run only and records skipped in either
(an engine not installed). Nothing is inferred: every number shown is read from the two files.
"""

from __future__ import annotations

import json
import os
from dataclasses import asdict, dataclass, field
from typing import Any

from harness.report.schema import validate_summary
from harness.report.verdicts import RANK, grade

# An engine's status, worse is higher: a named exception, a kill at the budget, a dead process.
SEVERITY = {"ok": 0, "skipped": 0, "error": 1, "timeout": 2, "crash": 3}


@dataclass(frozen=True)
class Thresholds:
    """How much a number may grow before it is a regression (see the module docstring)."""

    time_ratio: float = 2.0
    time_min_s: float = 1.0
    vertices_ratio: float = 1.10
    constant_ratio: float = 1.10

    def describe(self) -> str:
        return (f"time x{self.time_ratio:g} and +{self.time_min_s:g} s; vertices, lfs ratio and "
                f"size constant x{self.vertices_ratio:g} / x{self.constant_ratio:g}")  # fmt: skip


@dataclass
class Change:
    """One regression or improvement of one (case, engine) pair."""

    case: str
    engine: str
    kind: str  # verdict | error | timeout | crash | expectation | vertices | time | lfs_ratio
    # | size_constant
    old: Any
    new: Any
    detail: str = ""

    def line(self) -> str:
        what = {"vertices": "vertices", "time": "engine time", "lfs_ratio": "max lfs/lfs_0",
                "size_constant": "size constant"}.get(self.kind, self.kind)  # fmt: skip
        if self.kind == "time":
            text = f"{what} {self.old:.3f} s -> {self.new:.3f} s (x{_ratio(self.old, self.new)})"
        elif self.kind in ("vertices", "lfs_ratio", "size_constant"):
            text = f"{what} {_num(self.old)} -> {_num(self.new)} (x{_ratio(self.old, self.new)})"
        elif self.kind in SEVERITY:
            how = {"timeout": "times out", "crash": "crashes"}.get(self.kind, "errors")
            text = f"newly {how}: status {self.old} -> {self.new}"
        elif self.kind == "expectation":
            text = f"as expected: {self.old} -> {self.new}"
        else:
            text = f"verdict {self.old} -> {self.new}"
        return f"{self.case} / {self.engine}: {text}" + (f" ({self.detail})" if self.detail else "")


def _num(x: float) -> str:
    return f"{x:.6g}"


def _ratio(old: float, new: float) -> str:
    return f"{new / old:.3g}" if old else "inf"


@dataclass
class Diff:
    """Everything :func:`diff_summaries` found; :meth:`text` prints it, :meth:`to_json` stores it."""

    old: str
    new: str
    thresholds: Thresholds
    regressions: list[Change] = field(default_factory=list)
    improvements: list[Change] = field(default_factory=list)
    compared: int = 0
    only_old: list[str] = field(default_factory=list)
    only_new: list[str] = field(default_factory=list)
    skipped: list[str] = field(default_factory=list)
    bounds_changed: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)

    def text(self) -> str:
        out = [
            (
                f"harness diff: {self.old} -> {self.new}: {self.compared} records compared, "
                f"{len(self.regressions)} regressions, {len(self.improvements)} improvements"
            )
        ]
        out += [f"note: {n}" for n in self.notes]
        for title, items in (("regressions", self.regressions),
                             ("improvements", self.improvements)):  # fmt: skip
            if items:
                out.append(f"{title} ({len(items)}):")
                out += [f"  {c.line()}" for c in items]
        for title, names in (
            ("only in the old run", self.only_old),
            ("only in the new run", self.only_new),
            ("skipped in either run (not compared)", self.skipped),
            ("case bounds changed (sizes, times and constants not compared)",
             self.bounds_changed),
        ):  # fmt: skip
            if names:
                shown = ", ".join(names[:10]) + (", ..." if len(names) > 10 else "")
                out.append(f"{title} ({len(names)}): {shown}")
        out.append(f"thresholds: {self.thresholds.describe()}")
        return "\n".join(out)

    def to_json(self) -> dict[str, Any]:
        return {
            "schema": "incremesh-diff/1",
            "old": self.old,
            "new": self.new,
            "thresholds": asdict(self.thresholds),
            "compared": self.compared,
            "regressions": [asdict(c) for c in self.regressions],
            "improvements": [asdict(c) for c in self.improvements],
            "only_old": self.only_old,
            "only_new": self.only_new,
            "skipped": self.skipped,
            "bounds_changed": self.bounds_changed,
            "notes": self.notes,
        }


class SummaryError(ValueError):
    """A summary.json could not be read or is not a valid ``incremesh-report/1`` document."""


def load_summary(path: str) -> dict[str, Any]:
    """The summary at ``path`` (a summary.json, or a report folder holding one), validated."""
    if os.path.isdir(path):
        path = os.path.join(path, "summary.json")
    try:
        with open(path) as fh:
            doc = json.load(fh)
    except (OSError, ValueError) as exc:
        raise SummaryError(f"cannot read {path}: {exc}") from exc
    problems = validate_summary(doc)
    if problems:
        raise SummaryError(f"{path} is not a valid summary: " + "; ".join(problems[:5]))
    return doc


def _number(x: Any) -> float | None:
    if isinstance(x, bool) or not isinstance(x, (int, float)):
        return None
    return float(x)


def _measures(rec: dict[str, Any]) -> dict[str, float | None]:
    lr = rec.get("lfs_ratio") or {}
    return {
        "vertices": _number((rec.get("counts") or {}).get("vertices")),
        "time": _number(rec.get("time_s")),
        "lfs_ratio": _number(lr.get("max")),
        "size_constant": _number(lr.get("size_constant")),
    }


def _grew(old: float, new: float, kind: str, th: Thresholds) -> int:
    """+1 if ``new`` is a regression against ``old``, -1 an improvement, 0 neither."""
    if kind == "time":
        if new > old * th.time_ratio and new - old > th.time_min_s:
            return 1
        if old > new * th.time_ratio and old - new > th.time_min_s:
            return -1
        return 0
    ratio = th.vertices_ratio if kind == "vertices" else th.constant_ratio
    if new > old * ratio:
        return 1
    if old > new * ratio:
        return -1
    return 0


def _reason(rec: dict[str, Any]) -> str:
    """Why a record has its verdict, in a few words (the failed checks, or the message)."""
    failed = [c["name"] for c in (rec.get("checks") or {}).get("results", [])
              if c.get("outcome") in ("fail", "incomplete", "error")]  # fmt: skip
    if failed:
        return ", ".join(failed)
    return str(rec.get("message") or (rec.get("checks") or {}).get("message") or "")[:120]


def _compare(
    a: dict[str, Any], b: dict[str, Any], th: Thresholds, same_bounds: bool
) -> tuple[list[Change], list[Change]]:
    key = (b["case"], b["engine"])
    reg: list[Change] = []
    imp: list[Change] = []
    ga, gb = grade(a), grade(b)
    assert ga is not None and gb is not None
    sa, sb = SEVERITY.get(a["status"], 0), SEVERITY.get(b["status"], 0)
    ea, eb = a.get("as_expected"), b.get("as_expected")
    expect = f"expected {b.get('expected', '')!r}"
    # Newly errors, times out or crashes (unless it is a refusal the case expects), or no longer
    # does: the status change explains the change of expectation it causes, in one line.
    status_reg = sb > sa and gb != "pass"
    status_imp = sa > sb and RANK[gb] < RANK[ga]
    if status_reg:
        why = str(b.get("message", ""))[:160]
        if eb is False and ea is not False:
            why = f"{why}; {expect}" if why else expect
        reg.append(Change(*key, b["status"], a["status"], b["status"], why))
    elif RANK[gb] > RANK[ga]:
        reg.append(Change(*key, "verdict", a["verdict"], b["verdict"], _reason(b)))
    elif RANK[gb] < RANK[ga]:
        imp.append(Change(*key, "verdict", a["verdict"], b["verdict"], _reason(a)))
    if eb is False and ea is not False and not status_reg:
        reg.append(Change(*key, "expectation", ea, eb, expect))
    elif ea is False and eb is not False and not status_imp:
        imp.append(Change(*key, "expectation", ea, eb, expect))
    if same_bounds and a["status"] == "ok" and b["status"] == "ok":
        ma, mb = _measures(a), _measures(b)
        for kind in ("vertices", "time", "lfs_ratio", "size_constant"):
            old, new = ma[kind], mb[kind]
            if old is None or new is None:
                continue
            s = _grew(old, new, kind, th)
            if s > 0:
                reg.append(Change(*key, kind, old, new))
            elif s < 0:
                imp.append(Change(*key, kind, old, new))
    return reg, imp


def diff_summaries(
    old: dict[str, Any],
    new: dict[str, Any],
    thresholds: Thresholds | None = None,
    *,
    engines: list[str] | None = None,
    labels: tuple[str, str] = ("old", "new"),
) -> Diff:
    """Regressions and improvements from ``old`` to ``new`` (see the module docstring);
    ``engines`` restricts the comparison to those engines' records."""
    th = thresholds or Thresholds()
    d = Diff(labels[0], labels[1], th)

    def keep(r: dict[str, Any]) -> bool:
        return engines is None or r["engine"] in engines

    ra = {(r["case"], r["engine"]): r for r in old["records"] if keep(r)}
    rb = {(r["case"], r["engine"]): r for r in new["records"] if keep(r)}
    ba = {c["name"]: c.get("bounds") for c in old["cases"]}
    bb = {c["name"]: c.get("bounds") for c in new["cases"]}
    for s, label in ((old, labels[0]), (new, labels[1])):
        if (s.get("run") or {}).get("interrupted"):
            d.notes.append(f"the {label} run was interrupted: it holds only the records that "
                           "had finished")  # fmt: skip
    d.only_old = [f"{c}/{e}" for (c, e) in ra if (c, e) not in rb]
    d.only_new = [f"{c}/{e}" for (c, e) in rb if (c, e) not in ra]
    for key, b in rb.items():
        a = ra.get(key)
        if a is None:
            continue
        name = f"{key[0]}/{key[1]}"
        if grade(a) is None or grade(b) is None:
            d.skipped.append(name)
            continue
        same = ba.get(key[0]) == bb.get(key[0])
        if not same:
            d.bounds_changed.append(name)
        reg, imp = _compare(a, b, th, same)
        d.regressions += reg
        d.improvements += imp
        d.compared += 1
    return d


def add_threshold_arguments(p: Any) -> None:
    """The ``--time-ratio``/``--time-min``/``--vertices-ratio``/``--constant-ratio`` options."""
    t = Thresholds()
    g = p.add_argument_group("regression thresholds")
    g.add_argument("--time-ratio", type=float, default=t.time_ratio, metavar="X",
                   help="engine time is a regression when it grows more than X times "
                        f"(default {t.time_ratio:g}) ...")  # fmt: skip
    g.add_argument(
        "--time-min",
        type=float,
        default=t.time_min_s,
        metavar="S",
        help=f"... and by more than S seconds (default {t.time_min_s:g})",
    )
    g.add_argument("--vertices-ratio", type=float, default=t.vertices_ratio, metavar="X",
                   help="vertex count is a regression when it grows more than X times "
                        f"(default {t.vertices_ratio:g})")  # fmt: skip
    g.add_argument("--constant-ratio", type=float, default=t.constant_ratio, metavar="X",
                   help="max lfs/lfs_0 and the size constant are regressions when they grow "
                        f"more than X times (default {t.constant_ratio:g})")  # fmt: skip


def thresholds_from(ns: Any) -> Thresholds:
    """The :class:`Thresholds` of parsed ``add_threshold_arguments`` options; ValueError if a
    ratio is below 1 or the minimum time is negative."""
    th = Thresholds(ns.time_ratio, ns.time_min, ns.vertices_ratio, ns.constant_ratio)
    for name in ("time_ratio", "vertices_ratio", "constant_ratio"):
        if not getattr(th, name) >= 1.0:
            raise ValueError(f"--{name.replace('_', '-')} must be at least 1, got "
                             f"{getattr(th, name)!r}")  # fmt: skip
    if not th.time_min_s >= 0.0:
        raise ValueError(f"--time-min must be at least 0, got {th.time_min_s!r}")
    return th
