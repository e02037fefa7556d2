"""Tests of harness.report: quality metrics on cells with known values, histograms, the
summary schema validator (fed broken summaries), check classification against promises,
manifest/option parsing, pictures and the HTML writer."""

from __future__ import annotations

import json
import math
import os
from pathlib import Path

import numpy as np
import pytest

from harness.compare.base import Bounds
from harness.mesh import Mesh
from harness.report.cases import default_cases, parse_options, read_manifest
from harness.report.checking import classify, lfs_ratio
from harness.report.metrics import (
    RADIUS_EDGE_BINS,
    dihedral_angles,
    histogram,
    measure,
    mesh_metrics,
    radius_edge,
    triangle_angles,
)
from harness.report.schema import SCHEMA_ID, validate_summary

EQUI = Mesh(np.array([[0, 0], [1, 0], [0.5, math.sqrt(3) / 2]]), np.array([[0, 1, 2]]), dim=2)
REG_TET = Mesh(
    np.array([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]], float),
    np.array([[0, 1, 2, 3]]),
    dim=3,
)


def test_radius_edge_known_cells():
    assert math.isclose(radius_edge(EQUI)[0], 1 / math.sqrt(3))
    assert math.isclose(radius_edge(REG_TET)[0], math.sqrt(6) / 4)
    right = Mesh(np.array([[0, 0], [1, 0], [0, 1]], float), np.array([[0, 1, 2]]), dim=2)
    assert math.isclose(radius_edge(right)[0], math.sqrt(2) / 2)


def test_degenerate_cell_has_infinite_ratio():
    flat = Mesh(np.array([[0, 0], [1, 0], [2, 0]], float), np.array([[0, 1, 2]]), dim=2)
    assert radius_edge(flat)[0] == np.inf


def test_angles_known_cells():
    assert np.allclose(triangle_angles(EQUI), 60.0)
    assert np.allclose(dihedral_angles(REG_TET), math.degrees(math.acos(1 / 3)))


def test_measure_and_metrics():
    assert math.isclose(measure(EQUI), math.sqrt(3) / 4)
    assert math.isclose(measure(REG_TET), 8 / 3)
    m = mesh_metrics(REG_TET)
    assert m["counts"] == {"vertices": 4, "cells": 1, "boundary_triangles": 4, "unused_vertices": 0}
    assert math.isclose(m["quality"]["min_dihedral_deg"]["min"], 70.528779, abs_tol=1e-5)
    assert sum(m["histograms"]["radius_edge"]["counts"]) == 1


def test_histogram_counts_everything_in_fixed_bins():
    vals = np.array([0.1, 0.52, 1.0, 3.99, 100.0, np.inf])
    h = histogram(vals, RADIUS_EDGE_BINS)
    assert h["n"] == 6 and sum(h["counts"]) == 6
    assert h["counts"][0] == 1 + 1  # 0.1 clipped into the first bin, 0.52 in it too
    assert h["counts"][-1] == 3  # 3.99, 100 and inf in the last bin


def _minimal_summary():
    case = {
        "name": "c",
        "dim": 2,
        "source": "embedded",
        "bounds": Bounds().to_json(),
        "expected": "meshes",
    }
    rec = {
        "case": "c", "engine": "triangle", "dim": 2, "status": "ok", "message": "", "wall_s": 0.1,
        "time_s": 0.01, "counts": {"vertices": 3, "cells": 1}, "quality": {}, "lfs_ratio": None,
        "checks": {"status": "ok", "results": [{"name": "validity", "passed": True, "applicable": True,
                                                "message": "", "outcome": "pass"}]},
        "hausdorff": {"status": "n/a"}, "picture": None, "verdict": "pass",
    }  # fmt: skip
    return {"schema": SCHEMA_ID, "run": {}, "cases": [case], "records": [rec], "totals": {}}


def test_schema_accepts_minimal_summary():
    assert validate_summary(_minimal_summary()) == []


@pytest.mark.parametrize(
    "breakage,needle",
    [
        (lambda d: d.update(schema="incremesh-report/0"), "schema"),
        (lambda d: d["records"][0].pop("verdict"), "verdict"),
        (lambda d: d["records"][0].update(status="fine"), "status"),
        (lambda d: d["records"][0].update(case="nope"), "not listed"),
        (lambda d: d["records"][0].update(counts=None), "without counts"),
        (lambda d: d["records"][0]["checks"]["results"][0].update(outcome="maybe"), "outcome"),
        (lambda d: d["records"][0].update(dim=True), "dim"),
        (lambda d: d.pop("records"), "records"),
    ],
)
def test_schema_rejects_broken_summary(breakage, needle):
    d = _minimal_summary()
    breakage(d)
    errs = validate_summary(d)
    assert errs and any(needle in e for e in errs), errs


def test_classify_respects_promises():
    res = [
        {"name": "conformity", "passed": False, "applicable": True, "message": ""},
        {"name": "delaunay", "passed": False, "applicable": True, "message": ""},
        {"name": "validity", "passed": True, "applicable": True, "message": ""},
        {"name": "termination", "passed": False, "applicable": False, "message": ""},
    ]
    approx = {r["name"]: r["outcome"] for r in classify(res, frozenset({"validity", "quality"}))}
    assert approx == {
        "conformity": "not-promised",
        "delaunay": "not-promised",
        "validity": "pass",
        "termination": "n/a",
    }
    full = {
        r["name"]: r["outcome"]
        for r in classify(res, frozenset({"validity", "conformity", "delaunay"}))
    }
    assert full["conformity"] == "fail" and full["delaunay"] == "fail"


def test_lfs_ratio_extraction():
    res = [{"name": "lfs", "passed": True, "applicable": True, "message": "",
            "metrics": {"max_ratio": 2.5, "ratios": [1.0, 2.5]}}]  # fmt: skip
    assert lfs_ratio(res) == {"check": "lfs", "max": 2.5, "values": [1.0, 2.5]}
    assert lfs_ratio([{"name": "validity", "metrics": {}}]) is None


def test_parse_options():
    b = parse_options("q30 a0.01", 2)
    assert math.isclose(b.radius_edge, 1.0) and b.max_size == 0.01
    b = parse_options("radius_edge=2.5;max_volume=0.001", 3)
    assert b.radius_edge == 2.5 and b.max_size == 0.001
    b = parse_options("-pq1.5", 3)
    assert b.radius_edge == 1.5
    assert parse_options("", 2).radius_edge == math.sqrt(2)
    assert parse_options("-p", 3).radius_edge is None
    assert math.isclose(parse_options("-pq20.7", 2).min_angle_deg, 20.7)


def test_read_manifest_with_poly_file(tmp_path):
    (tmp_path / "sq.poly").write_text(
        "4 2 0 0\n1 0 0\n2 1 0\n3 1 1\n4 0 1\n4 0\n1 1 2\n2 2 3\n3 3 4\n4 4 1\n0\n"
    )
    (tmp_path / "MANIFEST.tsv").write_text(
        "file\tdim\toptions\texpected\treason\nsq.poly\t2\tq25 a0.05\tmeshes\tunit square\nmissing.poly\t2\t\tmeshes\t\n"
    )
    cases, notes = read_manifest(str(tmp_path / "MANIFEST.tsv"))
    assert notes == []
    assert [c.name for c in cases] == ["sq", "missing"]
    sq, missing = cases
    if sq.load_status == "skipped":
        pytest.skip(sq.load_error)
    assert sq.plc is not None and sq.plc.n_vertices == 4 and len(sq.plc.segments) == 4
    assert sq.bounds.max_size == 0.05 and sq.reason == "unit square"
    # a repository manifest lists only files it ships: a missing one is an error record
    assert missing.plc is None and missing.load_status == "error"
    assert "not present" in missing.load_error and "missing.poly" in missing.load_error


def test_default_cases_quick_subset():
    full, quick = default_cases(), default_cases(quick=True)
    assert {c.name for c in quick} < {c.name for c in full}
    assert {c.dim for c in quick} == {2, 3}


def test_pictures_and_html(tmp_path):
    from harness.report.html import write_html
    from harness.report.pictures import draw_mesh

    p2 = draw_mesh(EQUI, str(tmp_path / "a.png"), title="equi")
    p3 = draw_mesh(REG_TET, str(tmp_path / "b.png"), title="tet")
    for p in (p2, p3):
        with open(p, "rb") as fh:
            assert fh.read(8) == b"\x89PNG\r\n\x1a\n"
    d = _minimal_summary()
    d["created"] = "now"
    d["run"] = {"engines": [{"name": "triangle", "available": True, "detail": "x", "promises": "p", "promised": []}],
                "checks": {"available": True, "detail": ""}, "budget_s": 1.0, "wall_s": 1.0,
                "host": {"python": "3", "cpus": 2}}  # fmt: skip
    d["totals"] = {
        "records": 1,
        "by_verdict": {"pass": 1, "fail": 0, "error": 0, "unchecked": 0, "skipped": 0},
        "unexpected": [],
    }
    d["records"][0].update(
        histograms=mesh_metrics(EQUI)["histograms"], picture="a.png", switches="pq"
    )
    path = write_html(json.loads(json.dumps(d)), str(tmp_path))
    text = Path(path).read_text()
    assert "<table>" in text and "a.png" in text and "triangle" in text
    assert os.path.exists(tmp_path / "plots" / "quality_2d.png")


def test_classify_approximating_engine_domain_only_failures():
    res = [
        {"name": "validity", "passed": False, "applicable": True, "message": "volume != domain",
         "passes_without_plc": True},
        {"name": "validity", "passed": False, "applicable": True, "message": "inverted tet",
         "passes_without_plc": False},
    ]  # fmt: skip
    promised = frozenset({"validity", "quality"})
    out = [r["outcome"] for r in classify(res, promised, approximates_boundary=True)]
    assert out == ["not-promised", "fail"]
    # an engine that promises to mesh the domain exactly gets no such allowance
    assert [r["outcome"] for r in classify(res, promised)] == ["fail", "fail"]


def test_lfs_ratio_from_check_histogram_rebinned():
    from harness.report.metrics import LFS_RATIO_BINS, rebin

    res = [{"name": "lfs", "passed": True, "applicable": True, "message": "",
            "metrics": {"lfs_ratio_max": 9.9, "lfs_ratio_percentiles": {"50": 6.5},
                        "lfs_ratio_histogram": {"counts": [3, 2, 5], "edges": [1.0, 2.0, 3.0, 40.0]}}}]  # fmt: skip
    lr = lfs_ratio(res)
    assert lr["max"] == 9.9 and lr["percentiles"] == {"50": 6.5}
    h = rebin(lr["source_histogram"]["counts"], lr["source_histogram"]["edges"], LFS_RATIO_BINS)
    assert h["n"] == 10 and sum(h["counts"]) == 10
    centre = np.digitize([1.5, 2.5, 21.5], LFS_RATIO_BINS) - 1
    assert [h["counts"][i] for i in centre] == [3, 2, 5]


def test_a_raising_check_costs_only_itself(monkeypatch):
    """run_all raising (a checker bug) is retried check by check; the raiser is an 'error'."""
    import harness.checks as hc
    from harness.report.checking import run_checks_inprocess

    real = hc.run_all

    def flaky(mesh, plc=None, *, bounds=None, skip=(), options=None):
        if "lfs" not in set(skip):
            raise ValueError("lfs exploded")
        return real(mesh, plc, bounds=bounds, skip=skip, options=options)

    monkeypatch.setattr(hc, "run_all", flaky)
    res = classify(run_checks_inprocess(EQUI, None, None), frozenset({"validity"}))
    by = {r["name"]: r for r in res}
    assert by["lfs"]["outcome"] == "error" and "lfs exploded" in by["lfs"]["message"]
    assert by["validity"]["outcome"] == "pass"
    assert len(res) == len(hc.CHECKS)


def test_record_survives_a_malformed_mesh(monkeypatch):
    """A mesh whose cells point past its vertices still gives a record (checks judge it)."""
    from harness.compare import EngineRun
    from harness.report import record
    from harness.report.cases import default_cases

    case = next(c for c in default_cases(quick=True) if c.name == "square")
    bad = Mesh(np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]), np.array([[0, 1, 7]]), dim=2)
    monkeypatch.setattr(record, "run_isolated", lambda *a: EngineRun("triangle", "ok", mesh=bad))
    rec = record.make_record(case, "triangle", 10, 30)
    assert rec["status"] == "ok" and rec["counts"]["cells"] == 1
    assert rec["verdict"] in ("fail", "unchecked")
    assert rec["verdict"] != "pass"


def test_validation_manifest_rows(tmp_path):
    """Rows of an io/validation manifest: flags, sub-folder files, left-out rows, unique names."""
    (tmp_path / "real").mkdir()
    (tmp_path / "real" / "sq.poly").write_text(
        "5 2 0 0\n1 0 0\n2 1 0\n3 1 1\n4 0 1\n5 0 0\n4 0\n1 1 2\n2 2 3\n3 3 4\n4 4 5\n0\n"
    )
    (tmp_path / "MANIFEST.tsv").write_text(
        "file\tdim\toptions\texpected\treason\n"
        "sq.poly\t2\t\terror:DuplicateVertexError\tvertex 5 repeats vertex 1\n"
        "sq.poly\t2\tmerge_duplicates\tvalid\twelded\n"
        "big.off\t3\tvolume,slow\tvalid\t\n"
        "surf.off\t3\t\tvalid\ta surface\n"
    )
    cases, notes = read_manifest(str(tmp_path / "MANIFEST.tsv"))
    assert [c.name for c in cases] == ["sq", "sq[merge_duplicates]"]
    assert len(notes) == 2 and "slow" in notes[0] and "surface" in notes[1]
    raw, welded = cases
    if raw.load_status == "skipped":
        pytest.skip(raw.load_error)
    assert raw.plc is not None and raw.plc.n_vertices == 5
    if raw.validation.startswith("unavailable"):
        pytest.skip(raw.validation)
    assert raw.validation.startswith("DuplicateVertexError")
    assert welded.plc.n_vertices == 4 and welded.validation == "ok"
    slow_cases, _ = read_manifest(str(tmp_path / "MANIFEST.tsv"), slow=True)
    assert "big" in [c.name for c in slow_cases]


def test_expected_outcomes():
    from harness.report.cases import Case
    from harness.report.record import _as_expected

    c = Case(name="x", dim=2, bounds=Bounds(), source="t", expected="error:DuplicateVertexError")
    assert _as_expected(c, "incremesh", "error", "error", "DuplicateVertexError: vertex 4") is True
    assert _as_expected(c, "incremesh", "ok", "pass", "") is False
    assert _as_expected(c, "triangle", "ok", "pass", "") is None  # a claim about us only
    c.expected = "valid"
    assert _as_expected(c, "triangle", "ok", "fail", "") is True
    assert _as_expected(c, "triangle", "crash", "error", "signal 11") is False
    c.expected = "TBD"
    assert _as_expected(c, "incremesh", "ok", "pass", "") is None
    # incomplete: our engine must return on its own budget (not be killed) with a mesh that is
    # incomplete, never wrong; a claim about us only
    c.expected = "incomplete"
    assert _as_expected(c, "incremesh", "ok", "incomplete", "") is True
    assert _as_expected(c, "incremesh", "ok", "fail", "") is False
    assert _as_expected(c, "incremesh", "timeout", "error", "exceeded the 60 s budget") is False
    assert _as_expected(c, "triangle", "ok", "fail", "") is None


def test_html_3d_case_shows_the_engines_side_by_side(tmp_path):
    """A 3D case's table: one row per engine (ours, TetGen, CGAL) with verdict, vertex and
    tetrahedron counts, worst radius-edge, smallest dihedral angle and time; the bounds line
    gives no 2D 'min angle' for a 3D radius-edge bound."""
    from harness.report.html import write_html

    d = _minimal_summary()
    d["created"] = "now"
    d["cases"][0].update(dim=3, bounds=Bounds(radius_edge=2.0).to_json())
    engines = [("incremesh3d", 63, 192, 0.707, 54.74), ("tetgen", 60, 173, 0.883, 42.05),
               ("cgal-mesh3", 901, 2475, 1.986, 1.39)]  # fmt: skip
    base = d["records"][0]
    d["records"] = []
    for name, nv, nt, re_max, dih in engines:
        rec = json.loads(json.dumps(base))
        rec.update(engine=name, dim=3, counts={"vertices": nv, "cells": nt},
                   quality={"radius_edge": {"max": re_max}, "min_dihedral_deg": {"min": dih}},
                   time_s=0.02, switches="")  # fmt: skip
        d["records"].append(rec)
    d["run"] = {"engines": [{"name": n, "available": True, "detail": "x", "promises": "p",
                             "promised": []} for n, *_ in engines],
                "checks": {"available": True, "detail": ""}, "budget_s": 1.0, "wall_s": 1.0,
                "host": {"python": "3", "cpus": 2}}  # fmt: skip
    d["totals"] = {"records": 3, "by_verdict": {"pass": 3}, "unexpected": []}
    text = Path(write_html(json.loads(json.dumps(d)), str(tmp_path))).read_text()
    case = text[text.index("id='case-c'"):]
    table = case[case.index("<table>"):case.index("</table>")]
    assert "<th>tetrahedra</th>" in table and "<th>min dihedral (deg)</th>" in table
    for name, nv, nt, re_max, dih in engines:
        row = table[table.index(f">{name}</b>"):]
        row = row[:row.index("</tr>")]
        for v in (str(nv), str(nt), f"{re_max:g}", f"{dih:g}"):
            assert f">{v}<" in row, (name, v, row)
    bounds_line = case[:case.index("<table>")]
    assert "radius-edge 2" in bounds_line and "min angle" not in bounds_line
