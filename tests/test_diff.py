"""Tests of ``harness diff`` and :mod:`harness.report.diff`: each kind of regression the module
docstring lists is found (and its mirror image is an improvement, listed separately), numbers
below their thresholds are neither, what cannot be compared is listed but not judged, and the
command exits 1 on a regression, 0 without, 2 on a file it cannot use."""

from __future__ import annotations

import json

import pytest
from _summaries import check, clone, record, summary

from harness.cli import main
from harness.report.diff import Thresholds, diff_summaries


def _kinds(changes):
    return sorted((c.case, c.engine, c.kind) for c in changes)


def _pair(old_rec, new_rec, **kw):
    d = diff_summaries(summary([old_rec]), summary([new_rec]), **kw)
    return _kinds(d.regressions), _kinds(d.improvements)


BAD = [check("validity"), check("quality", "fail", "2 tets above radius-edge 2", {"cell": 3})]
LEFT = [check("validity"), check("quality", "incomplete", "incomplete: 2 cells left")]


@pytest.mark.parametrize(
    "old,new,kind",
    [
        (record("c", "incremesh3d"), record("c", "incremesh3d", checks=BAD), "verdict"),
        (record("c", "incremesh3d"), record("c", "incremesh3d", checks=LEFT), "verdict"),
        (record("c", "incremesh3d"), record("c", "incremesh3d", check_status="timeout"),
         "verdict"),
        (record("c", "incremesh3d"), record("c", "incremesh3d", status="error",
                                            message="RuntimeError: boom"), "error"),
        (record("c", "incremesh3d"), record("c", "incremesh3d", status="timeout"), "timeout"),
        (record("c", "incremesh3d", status="error"), record("c", "incremesh3d", status="crash"),
         "crash"),
        (record("c", "incremesh3d", as_expected=True),
         record("c", "incremesh3d", as_expected=False), "expectation"),
        (record("c", "incremesh3d", vertices=1000), record("c", "incremesh3d", vertices=1101),
         "vertices"),
        (record("c", "incremesh3d", time_s=1.0), record("c", "incremesh3d", time_s=2.5), "time"),
        (record("c", "incremesh3d", lfs_max=2.0), record("c", "incremesh3d", lfs_max=2.3),
         "lfs_ratio"),
    ],
)  # fmt: skip
def test_each_regression_is_found_and_its_reverse_is_an_improvement(old, new, kind):
    reg, imp = _pair(old, new)
    assert reg == [("c", "incremesh3d", kind)] and imp == []
    reg, imp = _pair(new, old)
    assert reg == []
    back = {"error": "verdict", "timeout": "verdict", "crash": []}.get(kind, kind)
    assert imp == ([] if back == [] else [("c", "incremesh3d", back)])


def test_between_a_wrong_mesh_and_a_timeout_both_ways_are_regressions():
    wrong = record("c", "incremesh3d", checks=BAD)
    killed = record("c", "incremesh3d", status="timeout", message="exceeded the 60 s budget")
    assert _pair(wrong, killed) == ([("c", "incremesh3d", "timeout")], [])  # newly times out
    assert _pair(killed, wrong) == ([("c", "incremesh3d", "verdict")], [])  # now a wrong mesh


def test_a_new_timeout_is_one_regression_with_its_expectation_in_the_detail():
    """As a real run records it: a case that must mesh, then a timeout, so the outcome is also
    not as expected; the status change explains both, in one line (and back, one improvement)."""
    meshed = record("c", "triangle", expected="meshes", as_expected=True)
    killed = record("c", "triangle", status="timeout", message="exceeded the 0.01 s budget",
                    expected="meshes", as_expected=False)  # fmt: skip
    d = diff_summaries(summary([meshed]), summary([killed]))
    assert _kinds(d.regressions) == [("c", "triangle", "timeout")] and d.improvements == []
    assert d.regressions[0].detail == "exceeded the 0.01 s budget; expected 'meshes'"
    assert _pair(killed, meshed) == ([], [("c", "triangle", "verdict")])
    # an expectation lost for another reason is still its own regression
    refused = record("c", "incremesh", status="error", message="DuplicateVertexError",
                     expected="error:DuplicateVertexError", as_expected=True)  # fmt: skip
    other = record("c", "incremesh", status="error", message="IntersectionError",
                   expected="error:DuplicateVertexError", as_expected=False)  # fmt: skip
    assert _pair(refused, other) == ([("c", "incremesh", "expectation"),
                                      ("c", "incremesh", "verdict")], [])  # fmt: skip


def test_size_constant_is_compared():
    a, b = record("c", "incremesh3d"), record("c", "incremesh3d")
    a["lfs_ratio"] = {"max": 2.0, "check": "lfs", "size_constant": 10.0}
    b["lfs_ratio"] = {"max": 2.0, "check": "lfs", "size_constant": 11.5}
    assert _pair(a, b) == ([("c", "incremesh3d", "size_constant")], [])


@pytest.mark.parametrize(
    "old,new",
    [
        (record("c", "tetgen", vertices=1000), record("c", "tetgen", vertices=1100)),  # +10 %
        (record("c", "tetgen", time_s=0.1), record("c", "tetgen", time_s=0.9)),  # x9, +0.8 s
        (record("c", "tetgen", time_s=10.0), record("c", "tetgen", time_s=19.0)),  # x1.9
        (record("c", "tetgen", lfs_max=2.0), record("c", "tetgen", lfs_max=2.2)),  # +10 %
    ],
)
def test_changes_within_the_thresholds_are_neither(old, new):
    assert _pair(old, new) == ([], [])
    assert _pair(new, old) == ([], [])


def test_thresholds_are_the_stated_ones_and_can_be_changed():
    t = Thresholds()
    assert (t.time_ratio, t.time_min_s, t.vertices_ratio, t.constant_ratio) == (2, 1, 1.1, 1.1)
    old, new = record("c", "tetgen", vertices=1000), record("c", "tetgen", vertices=1050)
    assert _pair(old, new, thresholds=Thresholds(vertices_ratio=1.01))[0] == [
        ("c", "tetgen", "vertices")
    ]


def test_expected_refusals_and_budget_stops_are_not_regressions():
    ok_refusal = record("dup", "incremesh", status="error", expected="error:DuplicateVertexError",
                        message="DuplicateVertexError", as_expected=True)  # fmt: skip
    was_meshed = record("dup", "incremesh", expected="error:DuplicateVertexError",
                        as_expected=False)  # fmt: skip
    assert _pair(was_meshed, ok_refusal) == ([], [("dup", "incremesh", "expectation")])
    assert _pair(ok_refusal, was_meshed) == ([("dup", "incremesh", "expectation")], [])
    told = record("q30", "incremesh", checks=LEFT, expected="incomplete", as_expected=True)
    assert _pair(record("q30", "incremesh", expected="incomplete"), told) == ([], [])


def test_what_cannot_be_compared_is_listed_not_judged():
    base = [record("a", "tetgen", dim=3), record("b", "tetgen", dim=3),
            record("c", "cgal-mesh3", dim=3)]  # fmt: skip
    old = summary(base)
    new = clone(old)
    new["records"] = [record("a", "tetgen", dim=3, vertices=500),
                      record("c", "cgal-mesh3", dim=3, status="skipped"),
                      record("d", "tetgen", dim=3)]  # fmt: skip
    new["cases"] = [c for c in new["cases"] if c["name"] != "b"] + summary(
        [record("d", "tetgen", dim=3)])["cases"]  # fmt: skip
    new["cases"][0]["bounds"] = {**new["cases"][0]["bounds"], "max_size": 0.001}
    d = diff_summaries(old, new)
    assert d.regressions == [] and d.improvements == []
    assert d.only_old == ["b/tetgen"] and d.only_new == ["d/tetgen"]
    assert d.skipped == ["c/cgal-mesh3"] and d.bounds_changed == ["a/tetgen"]
    assert d.compared == 1


def test_engines_restricts_the_comparison():
    old = summary([record("c", "tetgen", dim=3), record("c", "incremesh3d", dim=3)])
    new = summary([record("c", "tetgen", dim=3, status="crash"),
                   record("c", "incremesh3d", dim=3)])  # fmt: skip
    assert _kinds(diff_summaries(old, new).regressions) == [("c", "tetgen", "crash")]
    assert diff_summaries(old, new, engines=["incremesh3d"]).regressions == []


def _files(tmp_path, old, new):
    (tmp_path / "old").mkdir()
    (tmp_path / "new").mkdir()
    (tmp_path / "old" / "summary.json").write_text(json.dumps(old))
    (tmp_path / "new" / "summary.json").write_text(json.dumps(new))
    return str(tmp_path / "old" / "summary.json"), str(tmp_path / "new" / "summary.json")


def test_cli_exit_status_and_output(tmp_path, capsys):
    old = summary([record("cube", "incremesh3d", dim=3, vertices=200, time_s=1.0),
                   record("square", "incremesh", checks=BAD)])  # fmt: skip
    new = summary([record("cube", "incremesh3d", dim=3, vertices=300, time_s=4.0),
                   record("square", "incremesh")])  # fmt: skip
    a, b = _files(tmp_path, old, new)
    out = tmp_path / "diff.json"
    assert main(["diff", a, b, "--json", str(out)]) == 1
    text = capsys.readouterr().out
    reg = text[text.index("regressions (2):"): text.index("improvements (1):")]
    assert "cube / incremesh3d: vertices 200 -> 300 (x1.5)" in reg
    assert "cube / incremesh3d: engine time 1.000 s -> 4.000 s (x4)" in reg
    assert "square / incremesh: verdict fail -> pass" in text[text.index("improvements (1):"):]
    doc = json.loads(out.read_text())
    assert doc["schema"] == "incremesh-diff/1" and len(doc["regressions"]) == 2
    # the folders work too, and a looser threshold removes both regressions
    assert main(["diff", str(tmp_path / "old"), str(tmp_path / "new"), "--time-ratio", "5",
                 "--vertices-ratio", "2"]) == 0  # fmt: skip
    assert main(["diff", b, b]) == 0


def test_cli_unusable_files_exit_2(tmp_path, capsys):
    a, b = _files(tmp_path, summary([record("c", "tetgen")]), {"schema": "other/0"})
    assert main(["diff", a, b]) == 2
    assert "not a valid summary" in capsys.readouterr().err
    assert main(["diff", a, str(tmp_path / "missing.json")]) == 2
    assert "cannot read" in capsys.readouterr().err
    assert main(["diff", a, a, "--time-ratio", "0.5"]) == 2
    assert "--time-ratio must be at least 1" in capsys.readouterr().err
