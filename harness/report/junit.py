"""A run's summary as JUnit XML, for CI systems (``harness run --junit FILE``).

Owns :func:`junit_xml` and :func:`write_junit`. The document is the common JUnit dialect that
Jenkins, GitLab, GitHub test reporters and Azure Pipelines read: a ``<testsuites>`` root with
one ``<testsuite>`` per engine, one ``<testcase>`` per (case, engine) record
(``name`` = the case, ``classname`` = ``harness.<engine>``, ``time`` in seconds, ``file`` =
the case's input), and in each test case at most one of:

* ``<failure type="check">``: a promised check failed; the message names the failed checks,
  the text holds each one's message and witness (the offending cells, as JSON);
* ``<failure type="incomplete">``: the engine stopped on its budget (an incomplete run is not a
  pass) on a case that does not expect that;
* ``<failure type="not-as-expected">``: the outcome is not the case's expected outcome (e.g. an
  input that must be refused was meshed);
* ``<error type="error|crash|timeout">``: the engine raised, died or was killed at its budget
  (the message says so when the case expected something else);
  ``<error type="unchecked">``: the checks themselves raised, crashed or ran out of time;
* ``<skipped>``: the engine is unavailable, no check applied, or the record is incomplete as
  the case expects (not a pass, not a failure).

With a baseline (``harness run --baseline``), a ``harness.baseline`` suite holds one failed test
case (``type="regression"``) per (case, engine) that regressed, or one passing test case.

An engine refusing an input that the case expects to be refused passes. Every engine's records
are reported this way; the exit status of ``harness run`` counts only ours
(:func:`harness.report.verdicts.is_fatal`). Each test case's ``<system-out>`` holds the record
in a few lines (status, verdict, counts, time, the engine's switches).
"""

from __future__ import annotations

import json
import os
import re
import xml.etree.ElementTree as ET
from typing import Any

from harness.report.verdicts import expects_incomplete, refused_as_expected

WITNESS_CHARS = 2000  # of each failed check's witness JSON in a failure's text
MESSAGE_CHARS = 500  # of a failure's message attribute

# Characters XML 1.0 cannot carry (ElementTree would write them and readers would refuse).
_BAD_XML = re.compile("[\x00-\x08\x0b\x0c\x0e-\x1f\ud800-\udfff\ufffe\uffff]")


def _text(s: Any, limit: int | None = None) -> str:
    t = _BAD_XML.sub("?", str(s))
    if limit is not None and len(t) > limit:
        t = t[: limit - 3] + "..."
    return t


def _seconds(rec: dict[str, Any]) -> float:
    """Wall seconds spent on the record: the engine's process plus the checks' process."""
    chk = rec.get("checks") or {}
    return float(rec.get("wall_s") or 0.0) + float(chk.get("wall_s") or 0.0)


def _witness(w: Any) -> str:
    return _text(json.dumps(w, default=str, sort_keys=True), WITNESS_CHARS)


def _failed_checks(rec: dict[str, Any], outcome: str) -> list[dict[str, Any]]:
    return [c for c in (rec.get("checks") or {}).get("results", []) if c.get("outcome") == outcome]


def _check_lines(checks: list[dict[str, Any]]) -> str:
    lines = []
    for c in checks:
        prop = f" ({c['property']})" if c.get("property") else ""
        lines.append(f"{c['name']}{prop}: {c.get('message', '')}")
        if c.get("witness") not in (None, [], {}, ""):
            lines.append(f"  witness: {_witness(c['witness'])}")
    return "\n".join(lines)


def result_of(rec: dict[str, Any]) -> tuple[str, str, str, str]:
    """(kind, type, message, text) of one record: kind is ``pass``, ``failure``, ``error`` or
    ``skipped`` (see the module docstring); ``type``, ``message`` and ``text`` are empty for
    a pass."""
    v = rec["verdict"]
    chk = rec.get("checks") or {}
    if v == "skipped":
        return "skipped", "skipped", rec.get("message") or "engine unavailable", ""
    if refused_as_expected(rec):
        return "pass", "", "", ""
    if v == "error":
        msg = rec.get("message") or rec["status"]
        if rec.get("as_expected") is False:
            msg += f" (the case expects {rec.get('expected')!r})"
        return "error", rec["status"], msg, ""
    if rec.get("as_expected") is False:
        got = f"status {rec['status']}, verdict {v}"
        why = rec.get("message") or chk.get("message") or ""
        msg = f"expected {rec.get('expected')!r}; got {got}" + (f": {why}" if why else "")
        failed = _failed_checks(rec, "fail") + _failed_checks(rec, "incomplete")
        return "failure", "not-as-expected", msg, _check_lines(failed)
    if v == "fail":
        failed = _failed_checks(rec, "fail")
        names = ", ".join(c["name"] for c in failed) or "a promised check"
        first = failed[0].get("message", "") if failed else ""
        return "failure", "check", f"failed: {names}" + (f" ({first})" if first else ""), \
            _check_lines(failed)  # fmt: skip
    if v == "incomplete":
        inc = _failed_checks(rec, "incomplete")
        reason = (rec.get("info") or {}).get("stop_reason") or ""
        msg = "incomplete: the engine stopped on its budget" + (f" ({reason})" if reason else "")
        if expects_incomplete(rec):
            return "skipped", "incomplete", msg + ", as the case expects", _check_lines(inc)
        return "failure", "incomplete", msg, _check_lines(inc)
    if v == "unchecked":
        errored = _failed_checks(rec, "error")
        if chk.get("status") in ("error", "crash", "timeout") or errored:
            msg = chk.get("message") or "; ".join(c.get("message", "") for c in errored)
            return "error", "unchecked", f"checks did not complete: {msg}", \
                _check_lines(errored)  # fmt: skip
        why = chk.get("message") or "no check applied"
        return "skipped", "unchecked", f"unchecked: {why}", ""
    return "pass", "", "", ""


def _system_out(rec: dict[str, Any]) -> str:
    cnt = rec.get("counts") or {}
    t = rec.get("time_s")
    lines = [
        (
            f"engine {rec['engine']}, case {rec['case']} ({rec['dim']}D): status {rec['status']}, "
            f"verdict {rec['verdict']}, expected {rec.get('expected', '')!r}"
        ),
        f"vertices {cnt.get('vertices', '-')}, cells {cnt.get('cells', '-')}, engine time "
        + (f"{t:.3f} s" if isinstance(t, (int, float)) else "-"),
    ]
    if rec.get("switches"):
        lines.append(f"switches: {rec['switches']}")
    if rec.get("message"):
        lines.append(f"message: {rec['message']}")
    sm = (rec.get("checks") or {}).get("summary") or {}
    if sm:
        lines.append("checks: " + ", ".join(f"{k} {v}" for k, v in sm.items()))
    return _text("\n".join(lines))


def _timestamp(created: str) -> str:
    """JUnit's timestamp: ISO 8601 date and time without a time zone (the run's UTC time)."""
    m = re.match(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d", created or "")
    return m.group(0) if m else "1970-01-01T00:00:00"


def _baseline_suite(root: ET.Element, diff: Any, stamp: str) -> dict[str, int]:
    """``harness.baseline``: one failed test case per (case, engine) that regressed against the
    baseline (``type="regression"``, one line per regression), or one passing test case."""
    suite = ET.SubElement(root, "testsuite", name="harness.baseline", timestamp=stamp)
    by: dict[str, list[Any]] = {}
    for c in diff.regressions:
        by.setdefault(f"{c.case}/{c.engine}", []).append(c)
    if not by:
        ET.SubElement(suite, "testcase", name=f"no regression against {diff.old}",
                      classname="harness.baseline", time="0.000")  # fmt: skip
    for name, changes in by.items():
        case = ET.SubElement(suite, "testcase", name=name, classname="harness.baseline",
                             time="0.000")  # fmt: skip
        el = ET.SubElement(
            case,
            "failure",
            type="regression",
            message=_text("; ".join(c.kind for c in changes), MESSAGE_CHARS),
        )
        el.text = _text("\n".join(c.line() for c in changes))
    counts = {"tests": max(1, len(by)), "failures": len(by), "errors": 0, "skipped": 0}
    for k, v in counts.items():
        suite.set(k, str(v))
    suite.set("time", "0.000")
    return counts


def junit_xml(summary: dict[str, Any], diff: Any = None) -> ET.Element:
    """The ``<testsuites>`` element of a summary (schema ``incremesh-report/1``); with ``diff``
    (a :class:`harness.report.diff.Diff` against a baseline), also the ``harness.baseline``
    suite, so that a run that fails on a regression shows it in CI too."""
    sources = {c["name"]: c.get("source", "") for c in summary.get("cases", [])}
    order = [e["name"] for e in summary.get("run", {}).get("engines", [])]
    records = summary.get("records", [])
    for r in records:
        if r["engine"] not in order:
            order.append(r["engine"])
    root = ET.Element("testsuites", name="harness run")
    totals = {"tests": 0, "failures": 0, "errors": 0, "skipped": 0}
    total_time = 0.0
    stamp = _timestamp(str(summary.get("created", "")))
    for engine in order:
        recs = [r for r in records if r["engine"] == engine]
        if not recs:
            continue
        suite = ET.SubElement(root, "testsuite", name=f"harness.{engine}", timestamp=stamp)
        eng = next((e for e in summary["run"].get("engines", []) if e["name"] == engine), None)
        if eng is not None:
            props = ET.SubElement(suite, "properties")
            for k in ("promises", "detail"):
                ET.SubElement(props, "property", name=k, value=_text(eng.get(k, "")))
            ET.SubElement(props, "property", name="promised",
                          value=" ".join(eng.get("promised", [])))  # fmt: skip
        counts = {"tests": 0, "failures": 0, "errors": 0, "skipped": 0}
        suite_time = 0.0
        for r in recs:
            secs = _seconds(r)
            case = ET.SubElement(suite, "testcase", name=r["case"], classname=f"harness.{engine}",
                                 time=f"{secs:.3f}")  # fmt: skip
            if sources.get(r["case"]):
                case.set("file", sources[r["case"]])
            kind, typ, msg, text = result_of(r)
            if kind != "pass":
                el = ET.SubElement(case, kind, message=_text(msg, MESSAGE_CHARS))
                if kind != "skipped":  # JUnit's <skipped> has a message only
                    el.set("type", typ)
                if text:
                    el.text = _text(text)
            ET.SubElement(case, "system-out").text = _system_out(r)
            counts["tests"] += 1
            key = {"failure": "failures", "error": "errors", "skipped": "skipped"}.get(kind)
            if key:
                counts[key] += 1
            suite_time += secs
        for k, v in counts.items():
            suite.set(k, str(v))
            totals[k] += v
        suite.set("time", f"{suite_time:.3f}")
        total_time += suite_time
    if diff is not None:
        for k, v in _baseline_suite(root, diff, stamp).items():
            totals[k] += v
    for k, v in totals.items():
        root.set(k, str(v))
    root.set("time", f"{total_time:.3f}")
    return root


def write_junit(summary: dict[str, Any], path: str, diff: Any = None) -> str:
    """Write the summary's JUnit XML to ``path`` (atomically: a temporary file, then renamed)."""
    root = junit_xml(summary, diff)
    ET.indent(root)
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    tmp = path + ".tmp"
    ET.ElementTree(root).write(tmp, encoding="UTF-8", xml_declaration=True)
    os.replace(tmp, path)
    return path
