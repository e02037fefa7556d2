"""Tests of ``harness run``: a tiny serial run (``--workers 0``) writes a schema-valid
summary.json and an index.html with pictures; the Dask path gives the same records, on a
LocalCluster and on a real ``dask scheduler`` with a ``dask worker`` started here; a bad engine
name is refused; per-engine budgets reach the records; ``--junit`` writes one test case per
record; ``--baseline`` finds a real regression and exits 1."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from harness.cli import main
from harness.report.schema import SCHEMA_ID, validate_summary
from harness.report.verdicts import is_fatal

ROOT = Path(__file__).resolve().parent.parent


def _expected_rc(summary):
    return 1 if any(is_fatal(r) for r in summary["records"]) else 0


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


def _env() -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = str(ROOT) + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    env.setdefault("OMP_NUM_THREADS", "1")
    return env


def _start(args: list[str], log: Path) -> subprocess.Popen:
    """A process in its own session (so that stopping it stops its children), output to log."""
    with open(log, "wb") as fh:
        return subprocess.Popen(args, stdout=fh, stderr=subprocess.STDOUT, cwd=ROOT, env=_env(),
                                start_new_session=True)  # fmt: skip


def _stop(proc: subprocess.Popen | None) -> None:
    if proc is None or proc.poll() is not None:
        return
    os.killpg(proc.pid, signal.SIGTERM)
    try:
        proc.wait(timeout=20)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait(timeout=20)


def _wait_for(what: str, ready, deadline: float, logs: list[Path]) -> None:
    while not ready():
        if time.monotonic() > deadline:
            tails = "\n".join(f"--- {p.name}:\n{p.read_text()[-2000:]}" for p in logs if p.exists())
            pytest.fail(f"{what} not ready in time\n{tails}")
        time.sleep(0.2)


def test_real_dask_scheduler_and_worker(tmp_path):
    """``--scheduler`` against a ``dask scheduler`` and a ``dask worker`` started here on
    localhost (stopped at the end, whatever happens). dask is a dependency of the harness
    extra: without it this test fails, it does not skip."""
    from distributed import Client  # an ImportError fails the test

    info = tmp_path / "scheduler.json"
    logs = [tmp_path / "scheduler.log", tmp_path / "worker.log"]
    deadline = time.monotonic() + 120  # starting both and seeing the worker join
    sched = worker = None
    try:
        sched = _start([sys.executable, "-m", "dask", "scheduler", "--host", "127.0.0.1",
                        "--port", "0", "--no-dashboard", "--scheduler-file", str(info)], logs[0])
        _wait_for("dask scheduler", lambda: info.exists() and info.stat().st_size > 0,
                  deadline, logs)
        address = json.loads(info.read_text())["address"]
        worker = _start([sys.executable, "-m", "dask", "worker", "--scheduler-file", str(info),
                         "--nworkers", "1", "--nthreads", "1", "--no-dashboard",
                         "--local-directory", str(tmp_path / "dask-worker")], logs[1])
        out = tmp_path / "rep"
        run = subprocess.run(
            [sys.executable, "-m", "harness", "run", "--scheduler", address, "--out", str(out),
             "--corpus", str(tmp_path), "--cases", "square", "cube", "--engines", "incremesh",
             "triangle", "tetgen", "--budget", "30", "--connect-timeout", "90"],
            cwd=ROOT, env=_env(), capture_output=True, text=True, timeout=600, check=False,
        )  # fmt: skip
        summary = json.loads((out / "summary.json").read_text())
        with Client(address, timeout=30) as client:
            workers = set(client.scheduler_info()["workers"])
    finally:
        _stop(worker)
        _stop(sched)
    assert worker.returncode is not None and sched.returncode is not None  # both stopped
    assert validate_summary(summary) == []
    assert summary["run"]["scheduler"] == address
    pairs = {(r["case"], r["engine"]) for r in summary["records"]}
    assert pairs == {("square", "incremesh"), ("square", "triangle"), ("cube", "tetgen")}
    for rec in summary["records"]:
        assert rec["worker"] in workers  # made on the worker started here, not in the client
        assert "_picture_png" not in rec  # shipped as bytes, written by the client
        if rec["status"] == "ok":
            assert os.path.exists(out / rec["picture"])
    assert run.returncode == _expected_rc(summary), run.stdout + run.stderr


def test_unreachable_scheduler_exits_2(tmp_path, capsys):
    import socket

    with socket.socket() as s:  # a port nothing listens on
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    t0 = time.monotonic()
    rc = main(["run", "--scheduler", f"tcp://127.0.0.1:{port}", "--connect-timeout", "2",
               "--corpus", str(tmp_path), "--out", str(tmp_path / "rep"), "--cases", "square",
               "--engines", "triangle"])  # fmt: skip
    assert rc == 2 and time.monotonic() - t0 < 30
    assert f"127.0.0.1:{port}" in capsys.readouterr().err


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


def test_per_engine_budgets_reach_the_records(tmp_path, capsys):
    rc, _out, summary = _run(
        tmp_path, "--workers", "0", "--cases", "square", "--engines", "triangle", "cgal-mesh2",
        "--engine-budget", "cgal-mesh2=12", "--check-budget", "7",
    )  # fmt: skip
    by = {r["engine"]: r for r in summary["records"]}
    assert by["triangle"]["budget_s"] == 30 and by["cgal-mesh2"]["budget_s"] == 12
    assert by["triangle"]["check_budget_s"] == 7 == by["cgal-mesh2"]["check_budget_s"]
    assert summary["run"]["engine_budgets_s"] == {"triangle": 30, "cgal-mesh2": 12}
    assert "budget 12 s, checks 7 s" in capsys.readouterr().out
    for bad in ("cgal-mesh2", "nosuch=3", "triangle=fast", "triangle=0"):
        rc = main(["run", "--workers", "0", "--out", str(tmp_path / "x"), "--cases", "square",
                   "--engines", "triangle", "--engine-budget", bad])  # fmt: skip
        assert rc == 2
        assert "--engine-budget" in capsys.readouterr().err or bad.endswith("=0")


def test_default_budgets_per_engine():
    import argparse

    from harness.runner import DEFAULT_BUDGET, ENGINE_BUDGETS, QUICK_BUDGET, engine_budgets

    ns = argparse.Namespace(engine_budget=[], budget=None, quick=False)
    got = engine_budgets(ns, ["incremesh", "incremesh3d", "tetgen"])
    assert got == {e: ENGINE_BUDGETS.get(e, DEFAULT_BUDGET) for e in got}
    ns.quick = True
    assert max(engine_budgets(ns, ["incremesh3d", "tetgen"]).values()) <= QUICK_BUDGET
    ns.quick, ns.budget = False, 5.0
    assert set(engine_budgets(ns, ["incremesh3d", "tetgen"]).values()) == {5.0}


def test_junit_of_a_real_run_has_one_test_case_per_record(tmp_path):
    junit = tmp_path / "ci" / "junit.xml"
    rc, _out, summary = _run(
        tmp_path, "--workers", "0", "--cases", "square", "cube",
        "--engines", "incremesh", "triangle", "tetgen", "--junit", str(junit),
    )  # fmt: skip
    root = ET.parse(junit).getroot()
    assert root.tag == "testsuites"
    got = {(c.get("classname"), c.get("name")) for c in root.iter("testcase")}
    assert got == {(f"harness.{r['engine']}", r["case"]) for r in summary["records"]}
    assert int(root.get("tests")) == len(summary["records"])
    for r in summary["records"]:
        (case,) = [c for c in root.iter("testcase")
                   if c.get("name") == r["case"] and c.get("classname").endswith(r["engine"])]  # fmt: skip
        failed = case.find("failure") is not None
        assert failed == (r["verdict"] != "error" and (
            r["verdict"] == "fail" or r["as_expected"] is False
            or (r["verdict"] == "incomplete" and r["expected"] != "incomplete")))  # fmt: skip
        checks_broke = r["checks"]["status"] in ("error", "crash", "timeout") or any(
            c["outcome"] == "error" for c in r["checks"]["results"])  # fmt: skip
        assert (case.find("error") is not None) == (
            (r["verdict"] == "error" and r["as_expected"] is not True)
            or (r["verdict"] == "unchecked" and checks_broke))  # fmt: skip
    assert rc == _expected_rc(summary)


def test_baseline_finds_a_real_regression(tmp_path, capsys):
    """The same run again is no regression. Triangle given too small a budget times out on a
    case it meshed before: a regression, listed in diff.json and in the JUnit file, but not
    fatal (a third-party engine). Against a baseline in which ours needed half the vertices,
    ours regresses: exit 1."""
    args = ["--workers", "0", "--cases", "square", "--engines", "incremesh", "triangle"]
    _rc, base, _s = _run(tmp_path, *args)
    other = tmp_path / "again"

    def again(*extra: str) -> tuple[int, str, dict]:
        rc = main(["run", "--corpus", str(tmp_path / "nocorpus"), "--out", str(other), *args,
                   *extra])  # fmt: skip
        return rc, capsys.readouterr().out, json.loads((other / "diff.json").read_text())

    capsys.readouterr()
    rc, text, diff = again("--baseline", str(base))
    assert rc == 0 and diff["regressions"] == [], text
    assert "0 regressions" in text
    junit = tmp_path / "junit.xml"
    rc, text, diff = again("--engine-budget", "triangle=0.01",
                           "--baseline", str(base / "summary.json"), "--junit", str(junit))  # fmt: skip
    assert rc == 0, text
    assert "square / triangle: newly times out: status ok -> timeout" in text
    assert [(c["case"], c["engine"], c["kind"]) for c in diff["regressions"]] == [
        ("square", "triangle", "timeout")]  # fmt: skip
    base_suite = [s for s in ET.parse(junit).getroot() if s.get("name") == "harness.baseline"]
    assert base_suite and base_suite[0].get("failures") == "1"
    # a baseline in which ours used half the vertices: our vertex count grew past 1.1x
    doc = json.loads((base / "summary.json").read_text())
    (ours,) = [r for r in doc["records"] if r["engine"] == "incremesh"]
    assert ours["status"] == "ok" and ours["counts"]["vertices"] > 10
    ours["counts"]["vertices"] //= 2
    (tmp_path / "halved.json").write_text(json.dumps(doc))
    rc, text, diff = again("--baseline", str(tmp_path / "halved.json"))
    assert rc == 1, text
    assert [(c["case"], c["engine"], c["kind"]) for c in diff["regressions"]] == [
        ("square", "incremesh", "vertices")]  # fmt: skip
    assert "1 regressions of ours fail the run: square/incremesh (vertices)" in text
    # a baseline that cannot be read stops the run before it starts
    rc = main(["run", "--out", str(other), *args, "--baseline", str(tmp_path / "nothing")])
    assert rc == 2 and "cannot read" in capsys.readouterr().err


def test_expected_error_names_match_the_library_classes() -> None:
    """A manifest row names the validator's error; ours raising the library's class for the
    same diagnosis (a subclass, an alias or the counterpart) is the expected outcome."""
    from harness.compare.base import Bounds
    from harness.report.cases import Case
    from harness.report.record import _as_expected

    def case(expected: str) -> Case:
        return Case(name="c", dim=3, bounds=Bounds(), source="test", expected=expected)

    ours = "incremesh3d"
    msg = {
        "inter": "FacetsIntersect: mesh3d: facets 1 and 6 overlap: they are coplanar",
        "open": "EmptyDomain: mesh3d: the facets enclose no volume: edge (0, 5) of facet 2",
        "planar": "NonPlanarFacet: mesh3d: facet 5 is not planar: vertex 5 is off the plane",
    }
    assert _as_expected(case("error:IntersectionError"), ours, "error", "error", msg["inter"])
    assert _as_expected(case("error:OpenBoundaryError"), ours, "error", "error", msg["open"])
    assert _as_expected(case("error:NonPlanarFacetError"), ours, "error", "error",
                        msg["planar"])  # fmt: skip
    assert _as_expected(case("error:FacetsIntersect"), ours, "error", "error", msg["inter"])
    # another diagnosis, or no error at all, is not the expected outcome
    assert not _as_expected(case("error:NonPlanarFacetError"), ours, "error", "error",
                            msg["open"])  # fmt: skip
    assert not _as_expected(case("error:IntersectionError"), ours, "error", "error",
                            msg["planar"])  # fmt: skip
    assert not _as_expected(case("error:IntersectionError"), ours, "ok", "pass", "")
    assert _as_expected(case("error:IntersectionError"), "tetgen", "error", "error", "x") is None
