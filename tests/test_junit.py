"""Tests of ``harness run --junit``: the XML parses back, has the structure JUnit consumers
read (Jenkins' and GitLab's dialect: ``testsuites > testsuite > testcase`` with the counting
attributes, at most one ``failure``/``error``/``skipped`` per test case, before its
``system-out``), its counts agree with its test cases, and each kind of record maps to the
result the module docstring of :mod:`harness.report.junit` states -- a failed check carries its
message and witness, an incomplete run of ours is not a pass."""

from __future__ import annotations

import json
import re
import xml.etree.ElementTree as ET

import pytest
from _summaries import check, record, summary

from harness.report.diff import Change, Diff, Thresholds
from harness.report.junit import junit_xml, result_of, write_junit

# The JUnit schema elements consumers rely on: element -> (required attributes, optional
# attributes, allowed children). Jenkins' junit plugin, GitLab and the GitHub/Azure reporters
# all read this subset.
SCHEMA: dict[str, tuple[set[str], set[str], set[str]]] = {
    "testsuites": ({"tests", "failures", "errors"}, {"name", "skipped", "time", "disabled"},
                   {"testsuite"}),
    "testsuite": ({"name", "tests", "failures", "errors", "skipped", "time"},
                  {"timestamp", "hostname", "id", "package", "disabled", "file"},
                  {"properties", "testcase", "system-out", "system-err"}),
    "properties": (set(), set(), {"property"}),
    "property": ({"name", "value"}, set(), set()),
    "testcase": ({"name", "classname", "time"}, {"file", "line", "assertions"},
                 {"failure", "error", "skipped", "system-out", "system-err"}),
    "failure": ({"message", "type"}, set(), set()),
    "error": ({"message", "type"}, set(), set()),
    "skipped": ({"message"}, set(), set()),
    "system-out": (set(), set(), set()),
    "system-err": (set(), set(), set()),
}  # fmt: skip
COUNTS = ("tests", "failures", "errors", "skipped")
RESULTS = ("failure", "error", "skipped")


def _conforms(el: ET.Element, where: str = "") -> list[str]:
    """Problems of ``el`` against :data:`SCHEMA` (empty when it conforms)."""
    where = f"{where}/{el.tag}"
    if el.tag not in SCHEMA:
        return [f"{where}: unknown element"]
    req, opt, kids = SCHEMA[el.tag]
    errs = [f"{where}: lacks @{a}" for a in sorted(req - set(el.attrib))]
    errs += [f"{where}: unknown @{a}" for a in sorted(set(el.attrib) - req - opt)]
    for a in COUNTS:
        if a in el.attrib and not re.fullmatch(r"\d+", el.attrib[a]):
            errs.append(f"{where}: @{a}={el.attrib[a]!r} is not a count")
    if "time" in el.attrib and not re.fullmatch(r"\d+(\.\d+)?", el.attrib["time"]):
        errs.append(f"{where}: @time={el.attrib['time']!r} is not a number of seconds")
    if "timestamp" in el.attrib and not re.fullmatch(
        r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d", el.attrib["timestamp"]
    ):
        errs.append(f"{where}: @timestamp={el.attrib['timestamp']!r} is not ISO 8601 local")
    for child in el:
        if child.tag not in kids:
            errs.append(f"{where}: <{child.tag}> not allowed here")
        errs += _conforms(child, where)
    if el.tag == "testcase":
        tags = [c.tag for c in el]
        if sum(t in RESULTS for t in tags) > 1:
            errs.append(f"{where}[{el.get('name')}]: more than one result element")
        if "system-out" in tags and any(t in RESULTS for t in tags[tags.index("system-out"):]):
            errs.append(f"{where}[{el.get('name')}]: result element after system-out")
    return errs


def _counts_agree(root: ET.Element) -> list[str]:
    errs = []
    tot = dict.fromkeys(COUNTS, 0)
    for suite in root.iter("testsuite"):
        cases = suite.findall("testcase")
        got = {
            "tests": len(cases),
            "failures": sum(c.find("failure") is not None for c in cases),
            "errors": sum(c.find("error") is not None for c in cases),
            "skipped": sum(c.find("skipped") is not None for c in cases),
        }
        for k, v in got.items():
            tot[k] += v
            if int(suite.get(k, -1)) != v:
                errs.append(f"suite {suite.get('name')}: @{k}={suite.get(k)} but {v} test cases")
    for k, v in tot.items():
        if int(root.get(k, -1)) != v:
            errs.append(f"testsuites: @{k}={root.get(k)} but {v} in its suites")
    return errs


def _parse_back(doc, tmp_path, diff=None) -> ET.Element:
    path = tmp_path / "junit.xml"
    write_junit(doc, str(path), diff)
    text = path.read_bytes()
    assert text.startswith((b"<?xml version='1.0' encoding='UTF-8'?>",
                            b'<?xml version="1.0" encoding="UTF-8"?>'))  # fmt: skip
    root = ET.fromstring(text)
    assert _conforms(root) == [] and _counts_agree(root) == []
    return root


def _cases(root: ET.Element) -> dict[tuple[str, str], ET.Element]:
    return {(c.get("classname"), c.get("name")): c for c in root.iter("testcase")}


WITNESS = {"cell": 7, "vertices": [[0.0, 0.0], [1.0, 0.0], [0.5, 0.01]], "ratio": 25.0}


def _zoo():
    """One record of each kind the JUnit writer distinguishes."""
    bad_quality = check("quality", "fail", "1 triangle above radius-edge 1.414", WITNESS)
    budget_left = check("quality", "incomplete", "incomplete: 3 cells left by the budget")
    return [
        record("ok", "incremesh"),
        record("bad", "incremesh", checks=[check("validity"), bad_quality]),
        record("stopped", "incremesh", checks=[check("validity"), budget_left]),
        record("stopped_as_told", "incremesh", checks=[check("validity"), budget_left],
               expected="incomplete", as_expected=True),
        record("slow", "incremesh", status="timeout", message="exceeded the 60 s budget (killed)",
               as_expected=False),
        record("unverified", "incremesh", check_status="timeout",
               check_message="exceeded the 240 s budget (killed)"),
        record("refused", "incremesh", status="error", expected="error:DuplicateVertexError",
               message="DuplicateVertexError: vertices 2 and 5", as_expected=True),
        record("refused", "triangle", status="error", expected="error:DuplicateVertexError",
               message="triangle refused"),
        record("meshed_bad_input", "incremesh", expected="error:IntersectionError",
               as_expected=False),
        record("ok", "triangle", status="skipped", message="triangle not installed"),
    ]  # fmt: skip


def test_every_kind_of_record_maps_to_its_junit_result(tmp_path):
    root = _parse_back(summary(_zoo()), tmp_path)
    got = {}
    for (cls, name), el in _cases(root).items():
        res = next((c for c in el if c.tag in RESULTS), None)
        got[(cls.split(".", 1)[1], name)] = (
            "pass" if res is None else res.tag, None if res is None else res.get("type")
        )
    assert got == {
        ("incremesh", "ok"): ("pass", None),
        ("incremesh", "bad"): ("failure", "check"),
        ("incremesh", "stopped"): ("failure", "incomplete"),  # an incomplete run is not a pass
        ("incremesh", "stopped_as_told"): ("skipped", None),  # ... nor when expected
        ("incremesh", "slow"): ("error", "timeout"),
        ("incremesh", "unverified"): ("error", "unchecked"),
        ("incremesh", "refused"): ("pass", None),
        ("triangle", "refused"): ("pass", None),
        ("incremesh", "meshed_bad_input"): ("failure", "not-as-expected"),
        ("triangle", "ok"): ("skipped", None),
    }


def test_failure_carries_the_checks_message_and_witness(tmp_path):
    root = _parse_back(summary(_zoo()), tmp_path)
    fail = _cases(root)[("harness.incremesh", "bad")].find("failure")
    assert "quality" in fail.get("message") and "radius-edge 1.414" in fail.get("message")
    assert "quality (quality): 1 triangle above radius-edge 1.414" in fail.text
    (line,) = [ln for ln in fail.text.splitlines() if "witness:" in ln]
    assert json.loads(line.split("witness:", 1)[1]) == WITNESS


def test_a_timeout_and_an_error_are_junit_errors(tmp_path):
    recs = [record("slow", "tetgen", dim=3, status="timeout", message="exceeded the 60 s budget"),
            record("dies", "tetgen", dim=3, status="crash", message="killed by signal 11")]  # fmt: skip
    root = _parse_back(summary(recs), tmp_path)
    err = {n: el.find("error") for (_c, n), el in _cases(root).items()}
    assert err["slow"].get("type") == "timeout" and "60 s" in err["slow"].get("message")
    assert err["dies"].get("type") == "crash" and "signal 11" in err["dies"].get("message")


def test_suites_per_engine_with_counts_times_and_sources(tmp_path):
    doc = summary(_zoo())
    root = _parse_back(doc, tmp_path)
    suites = {s.get("name"): s for s in root.findall("testsuite")}
    assert list(suites) == ["harness.incremesh", "harness.triangle"]
    inc = suites["harness.incremesh"]
    assert (inc.get("tests"), inc.get("failures"), inc.get("errors"), inc.get("skipped")) == (
        "8", "3", "2", "1")  # fmt: skip
    assert inc.get("timestamp") == "2026-12-14T10:00:00"
    props = {p.get("name"): p.get("value") for p in inc.iter("property")}
    assert props["promises"] == "incremesh promises"
    for el in root.iter("testcase"):
        assert el.get("file") == f"corpus/{el.get('name')}.poly"
        assert float(el.get("time")) == pytest.approx(1.25)  # engine process + checks process
        assert el.find("system-out") is not None and "verdict" in el.find("system-out").text
    assert float(root.get("time")) == pytest.approx(1.25 * len(doc["records"]), abs=1e-3)


def test_control_characters_do_not_break_the_xml(tmp_path):
    r = record("odd", "incremesh", status="error", message="bad byte \x00\x07 in \x1b input",
               as_expected=False)  # fmt: skip
    root = _parse_back(summary([r]), tmp_path)
    msg = next(root.iter("error")).get("message")
    assert "bad byte" in msg and "\x00" not in msg


def test_baseline_regressions_are_a_suite_of_their_own(tmp_path):
    doc = summary([record("ok", "incremesh")])
    th = Thresholds()
    none = Diff("old/summary.json", "new", th)
    root = _parse_back(doc, tmp_path, none)
    (base,) = [s for s in root.findall("testsuite") if s.get("name") == "harness.baseline"]
    assert base.get("tests") == "1" and base.get("failures") == "0"
    some = Diff("old/summary.json", "new", th, regressions=[
        Change("ok", "incremesh", "vertices", 100.0, 150.0),
        Change("ok", "incremesh", "time", 1.0, 3.0)])  # fmt: skip
    root = _parse_back(doc, tmp_path, some)
    (base,) = [s for s in root.findall("testsuite") if s.get("name") == "harness.baseline"]
    (case,) = base.findall("testcase")
    assert case.get("name") == "ok/incremesh"
    fail = case.find("failure")
    assert fail.get("type") == "regression" and fail.get("message") == "vertices; time"
    assert "vertices 100 -> 150 (x1.5)" in fail.text and "1.000 s -> 3.000 s" in fail.text


def test_the_result_mapping_is_one_function(tmp_path):
    """The XML holds exactly what :func:`result_of` says for each record."""
    doc = summary(_zoo())
    root = junit_xml(doc)
    for rec in doc["records"]:
        kind, _type, msg, _text = result_of(rec)
        el = _cases(root)[(f"harness.{rec['engine']}", rec["case"])]
        res = next((c for c in el if c.tag in RESULTS), None)
        assert (res is None) == (kind == "pass")
        if res is not None:
            assert res.tag == kind and res.get("message") == msg
