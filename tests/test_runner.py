"""Tests of ``harness run``: a tiny serial run (``--workers 0``) writes a schema-valid
summary.json and an index.html with pictures; the Dask path gives the same records; a bad
engine name is refused."""

from __future__ import annotations

import json
import os
import sys

import pytest

from harness.cli import main
from harness.report.schema import SCHEMA_ID, validate_summary


def _expected_rc(summary):
    ours = [r for r in summary["records"] if r["engine"].startswith("incremesh")]
    return 1 if any(r["verdict"] == "fail" or r.get("as_expected") is False for r in ours) else 0


def _run(tmp_path, *extra):
    out = tmp_path / "rep"
    empty = tmp_path / "nocorpus"
    empty.mkdir(exist_ok=True)
    rc = main(["run", "--corpus", str(empty), "--out", str(out), "--budget", "30", *extra])
    with open(out / "summary.json") as fh:
        summary = json.load(fh)
    return rc, out, summary


def test_tiny_serial_run_writes_valid_summary_and_html(tmp_path, capsys):
    rc, out, summary = _run(
        tmp_path, "--workers", "0", "--cases", "square", "cube",
        "--engines", "incremesh", "triangle", "tetgen", "cgal-mesh2",
    )  # fmt: skip
    assert summary["schema"] == SCHEMA_ID
    assert validate_summary(summary) == []
    assert rc == _expected_rc(summary)
    pairs = {(r["case"], r["engine"]) for r in summary["records"]}
    # engines only get the cases of their dimension
    assert pairs == {
        ("square", "incremesh"), ("square", "triangle"), ("square", "cgal-mesh2"),
        ("cube", "tetgen"),
    }  # fmt: skip
    for r in summary["records"]:
        if r["status"] == "ok":
            assert r["counts"]["cells"] > 0
            assert r["picture"] and os.path.exists(out / r["picture"])
            assert sum(r["histograms"]["radius_edge"]["counts"]) == r["counts"]["cells"]
        else:
            assert r["message"], r  # every non-ok status says why
    html = (out / "index.html").read_text()
    assert "<table>" in html and "Overview" in html
    for r in summary["records"]:
        if r["picture"]:
            assert r["picture"] in html
    printed = capsys.readouterr().out
    assert (
        f"[{len(summary['records'])}/{len(summary['records'])}]" in printed
    )  # progress per record


def test_dask_local_cluster_run(tmp_path):
    pytest.importorskip("dask.distributed")
    rc, _out, summary = _run(
        tmp_path, "--workers", "1", "--cases", "square", "--engines", "triangle"
    )
    assert validate_summary(summary) == []
    assert [r["engine"] for r in summary["records"]] == ["triangle"]
    assert rc == _expected_rc(summary)


def test_unknown_engine_is_refused(tmp_path, capsys):
    rc = main(["run", "--workers", "0", "--out", str(tmp_path), "--engines", "nosuch"])
    assert rc == 2
    assert "nosuch" in capsys.readouterr().err


def test_existing_scheduler_run(tmp_path):
    distributed = pytest.importorskip("dask.distributed")
    with distributed.LocalCluster(
        n_workers=1, threads_per_worker=1, processes=False, dashboard_address=None
    ) as cluster:
        rc, out, summary = _run(
            tmp_path, "--scheduler", cluster.scheduler_address, "--cases", "square",
            "--engines", "triangle",
        )  # fmt: skip
    assert validate_summary(summary) == []
    assert summary["run"]["scheduler"] == cluster.scheduler_address
    (rec,) = summary["records"]
    assert "_picture_png" not in rec  # shipped as bytes, written by the client
    if rec["status"] == "ok":
        assert os.path.exists(out / rec["picture"])
    assert rc == _expected_rc(summary)


def test_without_dask_runs_serially(tmp_path, monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "dask.distributed", None)
    rc, _out, summary = _run(
        tmp_path, "--workers", "2", "--cases", "square", "--engines", "triangle"
    )
    assert "running serially" in capsys.readouterr().out
    assert validate_summary(summary) == []
    assert rc == _expected_rc(summary)


def test_interrupted_run_still_writes_partial_report(tmp_path, monkeypatch):
    from harness import runner

    real = runner.make_record
    calls = []

    def stop_after_one(case, eng, budget, check_budget):
        if calls:
            raise KeyboardInterrupt
        calls.append(1)
        return real(case, eng, budget, check_budget)

    monkeypatch.setattr(runner, "make_record", stop_after_one)
    rc, _out, summary = _run(
        tmp_path, "--workers", "0", "--cases", "square", "cube", "--engines", "triangle", "tetgen"
    )
    assert rc == 1
    assert summary["run"]["interrupted"] is True
    assert [(r["case"], r["engine"]) for r in summary["records"]] == [("square", "triangle")]
    assert [c["name"] for c in summary["cases"]] == ["square"]
    assert validate_summary(summary) == []


def test_rerender_from_summary(tmp_path):
    _rc, out, summary = _run(
        tmp_path, "--workers", "0", "--cases", "square", "--engines", "triangle"
    )
    (out / "index.html").unlink()
    assert main(["run", "--out", str(out), "--rerender"]) == 0
    assert "square" in (out / "index.html").read_text()
    summary["schema"] = "other/0"
    (out / "summary.json").write_text(json.dumps(summary))
    assert main(["run", "--out", str(out), "--rerender"]) == 2
