"""``harness fuzz``: isolation of library calls, shrinking, findings on disk, exact checks.

Owns: tests of :mod:`harness.fuzz`. The isolation is tested with targets that misbehave on
purpose (abort, segfault, hang, raise, wrong output): each becomes a finding with its input,
and the worker, and so the campaign, survives it.
"""

from __future__ import annotations

import json
import os
import time
from pathlib import Path

import numpy as np
import pytest

import harness.io as hio
from harness import fuzz
from harness.cli import main as cli_main
from harness.plc import PLC


def abort_here(n: int) -> int:
    """A test-local target: aborts the process on n > 2 (as a failed C++ assert would)."""
    if n > 2:
        os.abort()
    return n * 10


# --------------------------------------------------------------------------- the worker


HERE = f"{abort_here.__module__}:abort_here"  # importable in the worker (pytest's sys.path)


def test_caller_survives_abort_segfault_hang_and_raise() -> None:
    with fuzz.IsolatedCaller(timeout=2.0) as caller:
        ok = caller.call(HERE, 1)
        assert (ok.status, ok.value) == ("ok", 10)
        crash = caller.call(HERE, 3)
        assert crash.status == "crash" and crash.exitcode == -6 and "SIGABRT" in crash.error
        again = caller.call(HERE, 2)  # a fresh worker answers
        assert (again.status, again.value) == ("ok", 20)
        seg = caller.call("harness.fuzz:probe_segfault", 3, np.zeros((7, 3)))
        assert seg.status == "crash" and "SIGSEGV" in seg.error
        t0 = time.perf_counter()
        hang = caller.call("harness.fuzz:probe_hang", 3, np.zeros((7, 3)))
        assert hang.status == "timeout" and time.perf_counter() - t0 < 10
        err = caller.call("harness.fuzz:probe_raise", 3, np.zeros((7, 3)))
        assert err.status == "error" and err.error.startswith("ArithmeticError")
        assert "probe_raise" in err.traceback
        assert caller.call(HERE, 0).status == "ok"
        assert caller.restarts == 4  # first start + after abort, segfault and hang


# --------------------------------------------------------------------------- campaigns


def _read_records(out: Path) -> list[dict]:
    return [json.loads(p.read_text()) for p in sorted(out.glob("fuzz_*.json"))]


def test_raise_campaign_shrinks_to_minimal_input(tmp_path: Path) -> None:
    res = fuzz.run_campaign(fuzz.TARGETS["probe-raise"], examples=30, seed=1, out=tmp_path,
                            timeout=10, log=lambda _m: None)
    assert res.status == "ran" and [f.kind for f in res.findings] == ["error"]
    rec = _read_records(tmp_path)[0]
    assert rec["target"] == "probe-raise" and "ArithmeticError" in rec["error"]
    # the probe raises on more than 6 points: Hypothesis shrinks to exactly 7
    assert rec["n_vertices"] == 7
    assert (tmp_path / rec["input_file"]).is_file()
    manifest = (tmp_path / "MANIFEST.tsv").read_text().splitlines()
    assert manifest[1].split("\t") == ["file", "dim", "options", "expected", "reason"]
    assert manifest[2].startswith(rec["input_file"] + "\t3\t")


def test_later_rounds_find_a_second_bug(tmp_path: Path) -> None:
    """Hypothesis stops at the first failure; the next round skips it and finds the other."""
    res = fuzz.run_campaign(fuzz.TARGETS["probe-mixed"], examples=60, seed=0, out=tmp_path,
                            timeout=10, log=lambda _m: None)
    errors = sorted(f.error.split(":")[0] for f in res.findings)
    assert errors == ["ArithmeticError", "ValueError"]
    sizes = sorted(f.n_vertices for f in res.findings)
    assert sizes == [7, 11]  # each shrunk to the smallest input showing it
    assert len(_read_records(tmp_path)) == 2


def test_crash_and_hang_are_findings_not_the_end(tmp_path: Path) -> None:
    for name, kind in (("probe-abort", "crash"), ("probe-hang", "timeout")):
        res = fuzz.run_campaign(fuzz.TARGETS[name], examples=10, seed=0, out=tmp_path,
                                timeout=1.0, shrink=False, max_rounds=1, log=lambda _m: None)
        assert [f.kind for f in res.findings] == [kind]
    recs = {r["target"]: r for r in _read_records(tmp_path)}
    assert recs["probe-abort"]["exitcode"] == -6
    assert "no answer within 1 s (call)" in recs["probe-hang"]["error"]
    assert len((tmp_path / "MANIFEST.tsv").read_text().splitlines()) == 4


def test_crash_shrinking_respects_its_budget(tmp_path: Path) -> None:
    t0 = time.perf_counter()
    res = fuzz.run_campaign(fuzz.TARGETS["probe-segfault"], examples=10, seed=0,
                            out=tmp_path, timeout=5.0, shrink_budget=2.0, max_rounds=1,
                            log=lambda _m: None)
    assert [f.kind for f in res.findings] == ["crash"]
    assert res.findings[0].n_vertices >= 7
    assert time.perf_counter() - t0 < 60


def test_wrong_output_is_a_finding(tmp_path: Path) -> None:
    target = fuzz.TARGETS["probe-wrong"]
    if not target.available()[0]:
        pytest.skip(target.available()[1])
    res = fuzz.run_campaign(target, examples=5, seed=0, out=tmp_path, timeout=10,
                            log=lambda _m: None)
    assert [f.kind for f in res.findings] == ["wrong"]
    assert any("orientation -1" in p for p in res.findings[0].problems)


def test_campaign_is_deterministic(tmp_path: Path) -> None:
    a = fuzz.run_campaign(fuzz.TARGETS["probe-raise"], examples=20, seed=5,
                          out=tmp_path / "a", timeout=10, log=lambda _m: None)
    b = fuzz.run_campaign(fuzz.TARGETS["probe-raise"], examples=20, seed=5,
                          out=tmp_path / "b", timeout=10, log=lambda _m: None)
    assert a.calls == b.calls
    fa, fb = a.findings[0], b.findings[0]
    assert (tmp_path / "a" / fa.input_file).read_bytes() == \
        (tmp_path / "b" / fb.input_file).read_bytes()


def test_missing_target_is_skipped_with_a_message(tmp_path: Path) -> None:
    missing = fuzz.Target("nothing", 2, fuzz._points(2), "harness.fuzz:call_delaunay",
                          lambda plc, t: (), fuzz.delaunay_problems,
                          lambda: (False, "incremesh.nothing does not exist yet"))
    msgs: list[str] = []
    res = fuzz.run_campaign(missing, examples=5, out=tmp_path, log=msgs.append)
    assert res.status == "skipped" and "does not exist" in msgs[0]
    assert list(tmp_path.iterdir()) == []


# --------------------------------------------------------------------------- the checks


def _cube_points() -> PLC:
    pts = [(x, y, z) for x in (0.0, 1.0) for y in (0.0, 1.0) for z in (0.0, 1.0)]
    return PLC(dim=3, vertices=pts + [(0.5, 0.5, 0.5)])


def _fan_tets(plc: PLC) -> np.ndarray:
    """A valid triangulation of cube + centre: the centre joined to two triangles per face."""
    from harness.checks import exact

    c = 8
    faces = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    tets = []
    P = [tuple(v) for v in plc.vertices]
    for a, b, cc, d in faces:
        for tri in ((a, b, cc), (a, cc, d)):
            t = [tri[0], tri[1], tri[2], c]
            if exact.orient3d(*(P[i] for i in t)) < 0:
                t[0], t[1] = t[1], t[0]
            tets.append(t)
    return np.array(tets)


def test_delaunay_problems_accepts_a_valid_triangulation() -> None:
    plc = _cube_points()
    assert fuzz.delaunay_problems(plc, _fan_tets(plc)) == []


def test_delaunay_problems_detects_broken_outputs() -> None:
    plc = _cube_points()
    good = _fan_tets(plc)
    flipped = good.copy()
    flipped[3, [0, 1]] = flipped[3, [1, 0]]
    assert any("orientation" in p for p in fuzz.delaunay_problems(plc, flipped))
    assert any("not the hull" in p or "not vertices" in p
               for p in fuzz.delaunay_problems(plc, good[:-1]))
    assert fuzz.delaunay_problems(plc, good[:, :3]) != []  # wrong shape
    assert fuzz.delaunay_problems(plc, good + 100) != []  # indices out of range
    # two points missing: the output is a triangulation of fewer points
    sub = PLC(dim=3, vertices=np.vstack([plc.vertices, [[0.25, 0.25, 0.25]]]))
    assert any("not vertices" in p for p in fuzz.delaunay_problems(sub, good))


def test_delaunay_problems_detects_a_non_delaunay_triangulation() -> None:
    # square with a point near its centre, triangulated by a fan from a corner: not Delaunay
    plc = PLC(dim=2, vertices=[(0.0, 0.0), (4.0, 0.0), (4.0, 4.0), (0.0, 4.0), (2.0, 1.0)])
    fan = np.array([[0, 1, 4], [0, 4, 2], [0, 2, 3], [1, 2, 4]])
    assert fuzz.delaunay_problems(plc, fan, use_checks=False) == []  # valid, covers the hull
    if not hasattr(__import__("harness.checks", fromlist=["run_all"]), "run_all"):
        pytest.skip("harness.checks.run_all not available")
    assert any("delaunay" in p for p in fuzz.delaunay_problems(plc, fan))


def test_library_delaunay_passes_on_a_degenerate_grid() -> None:
    target = fuzz.TARGETS["delaunay3d"]
    if not target.available()[0]:
        pytest.skip(target.available()[1])
    pts = np.array([[x, y, z] for x in range(3) for y in range(3) for z in range(3)], float)
    plc = PLC(dim=3, vertices=pts)
    with fuzz.IsolatedCaller(30) as caller:
        out = caller.call(target.func, *target.args(plc, 30))
    assert out.status == "ok"
    assert fuzz.delaunay_problems(plc, out.value) == []


# --------------------------------------------------------------------------- CLI


def test_cli_lists_and_runs_probe(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert cli_main(["fuzz", "--list"]) == 0
    assert "probe-abort" in capsys.readouterr().out
    code = cli_main(["fuzz", "--target", "probe-raise", "--examples", "10", "--out",
                     str(tmp_path), "--no-shrink"])
    assert code == 1
    assert "1 finding(s)" in capsys.readouterr().out
    assert cli_main(["fuzz", "--target", "no-such-target"]) == 2


def test_mesh_problems_on_good_and_broken_2d_meshes() -> None:
    pytest.importorskip("harness.checks").run_all  # noqa: B018 - the checks must exist
    from fractions import Fraction

    from harness.generators import families2d
    from harness.mesh import Mesh

    plc = families2d.unit_square()
    V = plc.vertices
    # corners in the order the builder made them: (0,0), (1,0), (1,1), (0,1)
    good = Mesh(vertices=V, cells=np.array([[0, 1, 2], [0, 2, 3]]), dim=2,
                exact_vertices=[tuple(Fraction(float(c)) for c in v) for v in V])
    assert fuzz.mesh_problems(plc, good) == []
    half = Mesh(vertices=V, cells=np.array([[0, 1, 2]]), dim=2,
                exact_vertices=good.exact_vertices)
    assert fuzz.mesh_problems(plc, half) != []


def test_library_mesh2d_passes_on_the_annulus() -> None:
    target = fuzz.TARGETS["mesh2d"]
    if not target.available()[0]:
        pytest.skip(target.available()[1])
    from harness.generators import families2d

    plc = families2d.square_annulus()
    with fuzz.IsolatedCaller(60) as caller:
        out = caller.call(target.func, *target.args(plc, 60))
    assert out.status == "ok", out.error
    assert out.value.exact_vertices is not None
    assert fuzz.mesh_problems(plc, out.value) == []
    # the same mesh judged against the square without its hole: the exact area differs
    filled = families2d.square_annulus()
    filled.holes = np.zeros((0, 2))
    assert any("area" in p for p in fuzz.mesh_problems(filled, out.value))


def test_incomplete_run_is_a_finding() -> None:
    from harness.mesh import Mesh

    partial = Mesh(vertices=np.zeros((5, 2)), cells=np.zeros((0, 3)), dim=2,
                   info={"complete": False, "stop_reason": "max_steiner"})
    assert fuzz.mesh_problems(PLC(dim=2, vertices=np.zeros((0, 2))), partial) == [
        "incomplete: stopped on max_steiner with 5 vertices"]


def _slanted(pts2: list[tuple[int, int]]) -> PLC:
    """Integer (x, y) mapped to o + x u + y v on the slanted plane of u = (1,2,2), v = (2,1,-2)."""
    u, v = (1, 2, 2), (2, 1, -2)
    return PLC(dim=3, vertices=[[float(x * u[k] + y * v[k]) for k in range(3)] for x, y in pts2])


def test_plane_triangulation_problems_good_and_broken() -> None:
    # a kite: (0,0), (4,0), (4,1), (0,3) in plane coordinates; u and v are orthogonal with
    # equal lengths, so in-plane circles are circles: (4,1) is inside the circle of the
    # other three, and the Delaunay diagonal is 0-2
    plc = _slanted([(0, 0), (4, 0), (4, 1), (0, 3)])
    good = np.array([[0, 1, 2], [0, 2, 3]])
    assert fuzz.plane_triangulation_problems(plc, good) == []
    flipped = good.copy()
    flipped[1] = flipped[1, [0, 2, 1]]
    assert any("orientation" in p for p in fuzz.plane_triangulation_problems(plc, flipped))
    other_diagonal = np.array([[0, 1, 3], [1, 2, 3]])
    assert any("diametral ball" in p
               for p in fuzz.plane_triangulation_problems(plc, other_diagonal))
    assert any("hull" in p or "not vertices" in p
               for p in fuzz.plane_triangulation_problems(plc, good[:1]))


def test_library_in_plane_on_cocircular_slanted_points() -> None:
    target = fuzz.TARGETS["in-plane"]
    if not target.available()[0]:
        pytest.skip(target.available()[1])
    from harness.generators.families2d import pythagorean_pairs

    plc = _slanted(pythagorean_pairs(25))  # 12 exactly cocircular points in a slanted plane
    with fuzz.IsolatedCaller(30) as caller:
        out = caller.call(target.func, *target.args(plc, 30))
    assert out.status == "ok", out.error
    assert fuzz.plane_triangulation_problems(plc, out.value) == []


def test_default_targets_are_the_library_ones(tmp_path: Path,
                                              capsys: pytest.CaptureFixture[str]) -> None:
    defaults = [n for n, t in fuzz.TARGETS.items() if not (t.probe or t.comparator)]
    assert set(defaults) == {"delaunay3d", "delaunay2d", "in-plane", "mesh2d", "mesh2d-q30",
                             "mesh3d", "threads3d", "angles3d", "angles2d"}
    assert all(fuzz.TARGETS[n].func.startswith("harness.fuzz:call_") for n in defaults)


# --------------------------------------------------------------------------- 3D meshers


def test_mesh3d_and_cmp_tetgen3d_share_the_machinery() -> None:
    ours, tg = fuzz.TARGETS["mesh3d"], fuzz.TARGETS["cmp-tetgen3d"]
    assert ours.strategy is tg.strategy is fuzz._plc3_degenerate
    assert ours.func == tg.func == "harness.fuzz:call_engine"
    assert ours.args(PLC(dim=3, vertices=np.zeros((0, 3))), 10.0)[::2] == ("incremesh3d", 2.0)
    assert tg.args(PLC(dim=3, vertices=np.zeros((0, 3))), 10.0)[::2] == ("tetgen", 2.0)
    assert not ours.comparator and tg.comparator
    from harness.compare import get_engine

    assert ours.available() == get_engine("incremesh3d").available()


def _tetgen_cube() -> tuple[PLC, object]:
    from harness.generators import families3d

    plc = families3d.unit_cube()
    with fuzz.IsolatedCaller(60) as caller:
        out = caller.call("harness.fuzz:call_engine", "tetgen", plc, 2.0, 30.0)
    assert out.status == "ok", out.error
    return plc, out.value


def test_mesh3d_problems_judges_wrong_incomplete_and_overrunning_meshes() -> None:
    import copy

    plc, mesh = _tetgen_cube()
    assert mesh.info["budget_s"] == 30.0
    assert fuzz.mesh3d_problems(plc, mesh) == []
    flipped = copy.deepcopy(mesh)
    flipped.cells[0, [0, 1]] = flipped.cells[0, [1, 0]]
    assert any(p.startswith("validity") for p in fuzz.mesh3d_problems(plc, flipped))
    holed = copy.deepcopy(mesh)
    holed.cells = holed.cells[1:]
    assert fuzz.mesh3d_problems(plc, holed) != []
    slow = copy.deepcopy(mesh)
    slow.info["time_s"] = 46.5  # > 1.5 x 30 + 1
    assert fuzz.mesh3d_problems(plc, slow)[0].startswith("budget overrun")
    slow.info["time_s"] = 45.5
    assert fuzz.mesh3d_problems(plc, slow) == []
    partial = copy.deepcopy(mesh)
    partial.info["complete"] = False
    partial.info["stop_reason"] = "time_limit"
    assert fuzz.mesh3d_problems(plc, partial)[0].startswith("incomplete: stopped on time_limit")


def test_cmp_tetgen3d_campaign_runs_on_the_degenerate_strategies(tmp_path: Path) -> None:
    """The mesh3d machinery, end to end, with TetGen as the engine under test."""
    res = fuzz.run_campaign(fuzz.TARGETS["cmp-tetgen3d"], examples=6, seed=0, out=tmp_path,
                            timeout=30, shrink=False, log=lambda _m: None)
    assert res.status == "ran" and res.calls >= 1
    for f in res.findings:  # TetGen's own findings, written with their manifest rows
        assert (tmp_path / f.input_file).is_file() and f.target == "cmp-tetgen3d"
        assert f.input_file in (tmp_path / "MANIFEST.tsv").read_text()


def test_manifest_keeps_rows_edited_by_hand(tmp_path: Path) -> None:
    rec = {"target": "t", "kind": "wrong", "error": "", "problems": ["p"],
           "input_file": "fuzz_t_wrong_1.poly", "dim": 3, "options": "-pq2.0"}
    (tmp_path / "fuzz_t_wrong_1.json").write_text(json.dumps(rec))
    fuzz.write_regression_manifest(tmp_path)
    rows = (tmp_path / "MANIFEST.tsv").read_text().splitlines()
    assert rows[2] == "fuzz_t_wrong_1.poly\t3\t-pq2.0\tmesh\tfuzz t wrong: p"
    edited = "fuzz_t_wrong_1.poly\t3\t-pq2.0 slow\tincomplete\tknown: a limitation"
    (tmp_path / "MANIFEST.tsv").write_text("\n".join(rows[:2] + [edited]) + "\n")
    (tmp_path / "fuzz_t_wrong_2.json").write_text(json.dumps(
        {**rec, "input_file": "fuzz_t_wrong_2.poly"}))
    fuzz.write_regression_manifest(tmp_path)
    rows = (tmp_path / "MANIFEST.tsv").read_text().splitlines()
    assert rows[2] == edited and rows[3].startswith("fuzz_t_wrong_2.poly\t3\t-pq2.0\tmesh")

def test_report_counts_examples_distinct_inputs_and_calls(tmp_path: Path) -> None:
    """Asked for 20 examples, the report said "19 calls": Hypothesis may repeat an input, which
    is judged once. The report now says how many examples ran, how many were distinct, and
    how many calls that took."""
    lines: list[str] = []
    res = fuzz.run_campaign(fuzz.TARGETS["delaunay2d"], examples=20, seed=0, out=tmp_path,
                            timeout=20, log=lines.append)
    assert not res.findings
    assert res.examples == 20 and 0 < res.distinct <= 20 and res.calls == res.distinct
    assert f"20 examples ({res.distinct} distinct inputs, {res.calls} calls)" in lines[-1]


def test_threads3d_compares_two_threads_with_one(tmp_path: Path) -> None:
    """The two-thread target: the same digest on a real input, a finding when the two differ
    (a changed digest, an error on one side only), none for runs stopped by their time limit;
    and a short campaign with no finding."""
    pytest.importorskip("incremesh")
    plc = hio.read(Path(__file__).resolve().parent.parent / "corpus" / "families" / "fam3d_cube.poly")
    runs = fuzz.call_mesh3d_threads(plc, 30.0)
    assert runs[1][0] == "ok" and runs[1] == runs[2]
    assert fuzz.threads_problems(plc, runs) == []
    changed = {1: runs[1], 2: ("ok", "0" * 64, runs[2][2])}
    assert len(fuzz.threads_problems(plc, changed)) == 1
    refused = {1: runs[1], 2: ("error", "FacetsIntersect", "mesh3d: facets 0 and 1 intersect")}
    assert "FacetsIntersect" in fuzz.threads_problems(plc, refused)[0]
    timed = {1: ("ok", "a" * 64, "time_limit"), 2: ("ok", "b" * 64, "complete")}
    assert fuzz.threads_problems(plc, timed) == []
    res = fuzz.run_campaign(fuzz.TARGETS["threads3d"], examples=8, seed=0, out=tmp_path,
                            timeout=30, shrink=False)
    assert res.calls > 0 and not res.findings, res.findings


def test_small_angle_targets_compare_with_the_exact_classification(tmp_path: Path) -> None:
    pytest.importorskip("incremesh")
    path = Path(__file__).resolve().parent.parent / "corpus" / "regressions" / (
        "angles_regular_tetrahedron_60.poly")
    plc = hio.read(path)
    counts = fuzz.call_small_angles(plc)
    assert counts is not None and counts[60.0] == 12
    assert fuzz.small_angle_problems(plc, counts) == []
    # a wrong count (the doubles' classification before it was exact: 24 at 60 degrees) fails
    wrong = {**counts, 60.0: 24}
    probs = fuzz.small_angle_problems(plc, wrong)
    assert len(probs) == 1 and "library 24, harness 12" in probs[0]
    for name in ("angles3d", "angles2d"):
        res = fuzz.run_campaign(fuzz.TARGETS[name], examples=8, seed=0, out=tmp_path,
                                timeout=30, shrink=False)
        assert res.calls > 0 and not res.findings, (name, res.findings)
