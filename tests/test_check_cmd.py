"""Tests of ``harness check``: exit 0 on a good mesh of an input, 1 on meshes broken on
purpose (a flipped triangle, a missing triangle, a 3D mesh with a tet removed), 2 when a file
cannot be read or the checks are unavailable; the JSON it writes lists every check."""

from __future__ import annotations

import json

import meshio
import numpy as np
import pytest

from harness.check_cmd import MeshReadError, read_mesh
from harness.cli import main
from harness.report import checking

SQUARE_POLY = "4 2 0 0\n1 0 0\n2 1 0\n3 1 1\n4 0 1\n4 0\n1 1 2\n2 2 3\n3 3 4\n4 4 1\n0\n"
SQ_PTS = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0.5, 0.5, 0]], float)
# the square fanned around its centre: conforming, Delaunay (cocircular, none strictly inside)
SQ_GOOD = np.array([[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]])


def _checks_or_skip():
    ok, why = checking.checks_available()
    if not ok:
        pytest.skip(why)


def _write(tmp_path, cells, name="m.vtu", pts=SQ_PTS, kind="triangle"):
    path = tmp_path / name
    meshio.write(str(path), meshio.Mesh(pts, [(kind, np.asarray(cells))]))
    return str(path)


def _input(tmp_path):
    p = tmp_path / "sq.poly"
    p.write_text(SQUARE_POLY)
    return str(p)


def test_good_mesh_exits_0_and_writes_json(tmp_path, capsys):
    _checks_or_skip()
    out = tmp_path / "r.json"
    rc = main(
        [
            "check",
            "--input",
            _input(tmp_path),
            "--mesh",
            _write(tmp_path, SQ_GOOD),
            "--json",
            str(out),
        ]
    )
    text = capsys.readouterr().out
    assert rc == 0, text
    doc = json.loads(out.read_text())
    assert doc["passed"] is True and doc["results"]
    assert all(r["passed"] for r in doc["results"] if r["applicable"])
    assert "PASS" in text


@pytest.mark.parametrize(
    "cells",
    [
        SQ_GOOD[[0, 1, 2]],  # a triangle missing: the area is not the domain's
        np.array([[0, 4, 1], [1, 2, 4], [2, 3, 4], [3, 0, 4]]),  # one triangle flipped
    ],
    ids=["missing-triangle", "flipped-triangle"],
)
def test_broken_mesh_exits_1(tmp_path, capsys, cells):
    _checks_or_skip()
    out = tmp_path / "r.json"
    rc = main(
        [
            "check",
            "--input",
            _input(tmp_path),
            "--mesh",
            _write(tmp_path, cells),
            "--json",
            str(out),
        ]
    )
    text = capsys.readouterr().out
    assert rc == 1, text
    assert "FAIL" in text
    assert json.loads(out.read_text())["passed"] is False


def test_broken_3d_mesh_exits_1(tmp_path, capsys):
    _checks_or_skip()
    pytest.importorskip("meshpy.tet")
    from harness.compare import Bounds, get_engine
    from harness.io import write_plc
    from harness.report.cases import cube

    plc = cube()
    inp = tmp_path / "cube.poly"
    write_plc(plc, str(inp))
    m = get_engine("tetgen").mesh(plc, Bounds(radius_edge=2.0, max_size=0.05), 30)
    good = _write(tmp_path, m.cells, "good.vtu", m.vertices, "tetra")
    bad = _write(tmp_path, m.cells[1:], "bad.vtu", m.vertices, "tetra")
    assert main(["check", "--input", str(inp), "--mesh", good]) == 0, capsys.readouterr().out
    assert main(["check", "--input", str(inp), "--mesh", bad]) == 1, capsys.readouterr().out


def test_checks_unavailable_exits_2_not_pass(tmp_path, monkeypatch, capsys):
    def gone():
        raise checking.ChecksUnavailable("harness.checks.run_all unavailable (test)")

    monkeypatch.setattr(checking, "_run_all", gone)
    rc = main(["check", "--input", _input(tmp_path), "--mesh", _write(tmp_path, SQ_GOOD)])
    assert rc == 2
    assert "unavailable" in capsys.readouterr().err


def test_unreadable_files_exit_2(tmp_path, capsys):
    garbage = tmp_path / "junk.vtu"
    garbage.write_text("not a mesh")
    assert main(["check", "--input", _input(tmp_path), "--mesh", str(garbage)]) == 2
    assert "junk.vtu" in capsys.readouterr().err
    assert main(["check", "--input", str(tmp_path / "none.poly"), "--mesh", str(garbage)]) == 2


def test_read_mesh_names_wrong_cell_kind(tmp_path):
    path = _write(tmp_path, SQ_GOOD)
    with pytest.raises(MeshReadError, match="tetrahedron"):
        read_mesh(path, 3)
    m = read_mesh(path, 2)
    assert m.dim == 2 and m.vertices.shape == (5, 2) and len(m.cells) == 4


def test_raising_check_exits_2(tmp_path, monkeypatch, capsys):
    _checks_or_skip()
    import harness.checks as hc

    real = hc.run_all

    def flaky(mesh, plc=None, *, bounds=None, skip=(), options=None):
        if "delaunay" not in set(skip):
            raise RuntimeError("delaunay check bug")
        return real(mesh, plc, bounds=bounds, skip=skip, options=options)

    monkeypatch.setattr(hc, "run_all", flaky)
    rc = main(["check", "--input", _input(tmp_path), "--mesh", _write(tmp_path, SQ_GOOD)])
    captured = capsys.readouterr()
    assert rc == 2
    assert "ERROR" in captured.out and "delaunay" in captured.err


# --- bad input, raised checks, one verdict with harness run -------------------------------

NAN_POLY = "4 2 0 0\n1 0 0\n2 1 0\n3 1 nan\n4 0 1\n4 0\n1 1 2\n2 2 3\n3 3 4\n4 4 1\n0\n"
# a bow tie: segments 1-2 and 3-4 cross
CROSS_POLY = "4 2 0 0\n1 0 0\n2 1 1\n3 1 0\n4 0 1\n4 0\n1 1 2\n2 2 3\n3 3 4\n4 4 1\n0\n"


def test_invalid_input_is_named_with_its_own_exit_code(tmp_path, capsys):
    mesh = _write(tmp_path, SQ_GOOD)
    for text, name in ((NAN_POLY, "CoordinateError"), (CROSS_POLY, "IntersectionError")):
        p = tmp_path / "in.poly"
        p.write_text(text)
        out = tmp_path / "r.json"
        assert main(["check", "--input", str(p), "--mesh", mesh, "--json", str(out)]) == 3
        err = capsys.readouterr().err
        assert f"invalid input {p}: {name}" in err and any(c.isdigit() for c in err)
        assert not out.exists()  # nothing was checked against an invalid input


def test_raised_checks_are_counted_as_raised_never_passed(tmp_path, capsys):
    _checks_or_skip()
    p = tmp_path / "nan.poly"
    p.write_text(NAN_POLY)
    out = tmp_path / "r.json"
    rc = main(["check", "--input", str(p), "--mesh", _write(tmp_path, SQ_GOOD),
               "--no-validate", "--json", str(out)])  # fmt: skip
    text = capsys.readouterr().out
    assert rc == 2
    doc = json.loads(out.read_text())
    n = doc["summary"]["error"]
    assert n >= 1 and doc["verdict"] == "unchecked" and doc["passed"] is False
    assert f"0 passed, 0 failed, 0 incomplete, {n} raised" in text
    assert doc["input_validation"].startswith("CoordinateError")


def _wedge_case(radius_edge=None):
    from harness.compare import Bounds
    from harness.report.cases import Case, wedge_2d

    return Case("wedge_15deg", 2, Bounds(radius_edge=radius_edge, max_size=0.005), "test",
                plc=wedge_2d(15.0))  # fmt: skip


def test_run_and_check_give_one_verdict_for_one_mesh(tmp_path, capsys):
    """The 15-degree wedge with max area 0.005 (the case harness run passed while harness check
    failed it): the run's record and harness check on the same mesh written by the incremesh
    command's writer, with the same input and bounds, go through one code path and agree
    check by check."""
    _checks_or_skip()
    incremesh = pytest.importorskip("incremesh")
    from incremesh.cli import write_vtu

    from harness.io import write_plc
    from harness.report.record import make_record

    case = _wedge_case()
    rec = make_record(case, "incremesh", 30.0, 60.0)
    r = incremesh.mesh2d(case.plc.vertices, case.plc.segments, max_area=0.005)  # as the engine
    assert (len(r.vertices), len(r.triangles)) == (
        rec["counts"]["vertices"], rec["counts"]["cells"]
    )  # fmt: skip
    inp, path, out = tmp_path / "wedge.poly", tmp_path / "wedge.vtu", tmp_path / "r.json"
    write_plc(case.plc, str(inp))
    assert write_vtu(path, r)
    rc = main(["check", "--input", str(inp), "--mesh", str(path), "--max-size", "0.005",
               "--json", str(out)])  # fmt: skip
    text = capsys.readouterr().out
    doc = json.loads(out.read_text())
    assert rc == 0 and doc["verdict"] == rec["verdict"] == "pass", text
    # every check of the mesh agrees; termination judges the run (the engine's report of
    # completion), which a mesh file does not carry
    assert [(c["name"], c["outcome"]) for c in doc["results"] if c["name"] != "termination"] == [
        (c["name"], c["outcome"]) for c in rec["checks"]["results"] if c["name"] != "termination"
    ]
    # without the exact definitions in the file, the rounded segment vertices are not exactly
    # on their segments: a different mesh, and conformity says so
    bare = _write(tmp_path, r.triangles, "bare.vtu",
                  np.column_stack([r.vertices, np.zeros(len(r.vertices))]))  # fmt: skip
    assert main(["check", "--input", str(inp), "--mesh", bare, "--max-size", "0.005"]) == 1
    assert "conformity" in capsys.readouterr().out


def test_an_oversized_cell_fails_whatever_the_engine_excuses(tmp_path):
    """A small input angle excuses a cell's shape, never its size: harness run used to pass the
    wedge meshed as one triangle of area 0.129 (listed as small-angle) against max area 0.005."""
    _checks_or_skip()
    from harness.mesh import Mesh
    from harness.report.checking import judge

    case = _wedge_case()
    one = Mesh(case.plc.vertices.copy(), np.array([[0, 1, 2]]), dim=2,
               info={"small_angle_cells": [0]})  # fmt: skip
    j = judge(one, case.plc, case.bounds)
    q = next(r for r in j.results if r["name"] == "quality")
    assert j.verdict == "fail" and q["outcome"] == "fail" and "size" in q["message"]
