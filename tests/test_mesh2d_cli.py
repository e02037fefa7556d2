"""Tests of the ``incremesh`` console command (src_cpp/python/incremesh/cli.py).

Regressions: the command rewrote its input (``INPUT.poly`` was replaced by the output's
``.poly``, which had lost the holes, so meshing the square annulus three times gave 96, 136
and 136 triangles). Now the outputs follow Triangle's naming beside the input, the input is
never touched, and the written ``.poly`` keeps holes and regions, so meshing it again gives the
same mesh.
"""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import numpy as np
import pytest
from incremesh.cli import build_parser, main, output_base, parse_switches

ROOT = Path(__file__).resolve().parent.parent
REAL = ROOT / "corpus" / "real"
FAMILIES = ROOT / "corpus" / "families"


def _copy(src: Path, tmp_path: Path) -> Path:
    dst = tmp_path / src.name
    shutil.copyfile(src, dst)
    return dst


def _read_mesh(base: Path) -> tuple[np.ndarray, set, np.ndarray]:
    """(vertices, {(sorted triangle): attribute}, vertex markers) of Triangle output files."""
    node = [ln.split() for ln in _path(base, ".node").read_text().splitlines()]
    ele = [ln.split() for ln in _path(base, ".ele").read_text().splitlines()]
    nv, nt, na = int(node[0][0]), int(ele[0][0]), int(ele[0][2])
    first = int(node[1][0])
    v = np.array([[float(x) for x in r[1:3]] for r in node[1 : 1 + nv]])
    marks = np.array([int(r[3]) for r in node[1 : 1 + nv]])
    tris = {
        (tuple(sorted(int(x) - first for x in r[1:4])), float(r[4]) if na else 0.0)
        for r in ele[1 : 1 + nt]
    }
    return v, tris, marks


def _path(base: Path, suffix: str) -> Path:
    return base.with_name(base.name + suffix)


def test_parse_triangle_switches() -> None:
    s = parse_switches("-pq30a0.01cQV")
    assert (s.pslg, s.min_angle, s.max_area, s.convex_hull, s.quiet, s.verbose) == (
        True, 30.0, 0.01, True, True, True,
    )  # fmt: skip
    s = parse_switches("pqa")
    assert s.min_angle == 20.7 and s.regional_area and s.max_area is None
    s = parse_switches("pzPAD")
    assert s.zero_based and s.no_poly
    for bad in ("-px", "-pY", "-pe"):  # unsupported Triangle switches are named, never ignored
        with pytest.raises(ValueError, match=f"unknown or unsupported switch '{bad[-1]}'"):
            parse_switches(bad)


def test_output_names_follow_triangle() -> None:
    assert output_base("dir/box.poly") == Path("dir/box.1")
    assert output_base("dir/box.1.poly") == Path("dir/box.2")
    assert output_base("box.9.node") == Path("box.10")
    assert output_base("box.poly", "X.1") == Path("X.1")  # -o X.1 keeps the name
    assert output_base("box.poly", "out/mesh.node") == Path("out/mesh")


def test_input_is_never_modified_and_outputs_sit_beside_it(tmp_path: Path) -> None:
    src = _copy(FAMILIES / "fam2d_l_shape2d.poly", tmp_path)
    before = src.read_bytes()
    assert main([str(src), "-pq30a0.01", "-Q"]) == 0
    assert src.read_bytes() == before
    for suffix in (".node", ".ele", ".poly"):
        assert (tmp_path / f"fam2d_l_shape2d.1{suffix}").is_file()


def test_remeshing_the_written_poly_gives_the_same_mesh(tmp_path: Path) -> None:
    """A corpus file with holes and regions: the .1.poly carries them, .2 equals .1."""
    src = _copy(REAL / "ours__map.poly", tmp_path)
    before = src.read_bytes()
    assert main([str(src), "-pq30a", "-Q"]) == 0
    assert main([str(tmp_path / "ours__map.1.poly"), "-pq30a", "-Q"]) == 0
    assert src.read_bytes() == before
    import harness.io as hio

    inp, out1 = hio.read(src), hio.read(tmp_path / "ours__map.1.poly")
    assert np.array_equal(out1.holes, inp.holes) and len(out1.holes) == 3
    assert [(tuple(r.point), r.attribute, r.max_size) for r in out1.regions] == [
        (tuple(r.point), r.attribute, r.max_size) for r in inp.regions
    ]
    v1, t1, m1 = _read_mesh(tmp_path / "ours__map.1")
    v2, t2, m2 = _read_mesh(tmp_path / "ours__map.2")
    assert np.array_equal(v1, v2) and t1 == t2 and np.array_equal(m1, m2)
    assert len({a for _, a in t1}) == 3  # land, islands, the lake island


def test_square_annulus_three_times_keeps_its_hole(tmp_path: Path) -> None:
    src = _copy(FAMILIES / "fam2d_square_annulus.poly", tmp_path)
    counts = []
    inp = src
    for k in (1, 2, 3):
        assert main([str(inp), "-pq20", "-Q"]) == 0
        counts.append(len(_read_mesh(tmp_path / f"fam2d_square_annulus.{k}")[1]))
        inp = tmp_path / f"fam2d_square_annulus.{k}.poly"
    assert counts[0] == counts[1] == counts[2]


def test_output_name_as_given_and_refusal_to_overwrite_the_input(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    src = _copy(FAMILIES / "fam2d_square.poly", tmp_path)
    before = src.read_bytes()
    assert main([str(src), "-pq", "-Q", "-o", str(tmp_path / "X.1")]) == 0
    assert (tmp_path / "X.1.node").is_file() and (tmp_path / "X.1.poly").is_file()
    assert main([str(src), "-pq", "-Q", "-o", str(tmp_path / "fam2d_square")]) == 1
    assert "would overwrite the input" in capsys.readouterr().err
    assert src.read_bytes() == before
    # a .1.poly reads the .1.node beside it: meshing it into .1 again is refused too
    one = tmp_path / "X.1.poly"
    assert main([str(one), "-pq", "-Q", "-o", str(tmp_path / "X.1")]) == 1


def test_zero_based_numbering_and_no_poly(tmp_path: Path) -> None:
    src = _copy(FAMILIES / "fam2d_square.poly", tmp_path)
    assert main([str(src), "-pqzP", "-Q"]) == 0
    node = (tmp_path / "fam2d_square.1.node").read_text().splitlines()
    ele = (tmp_path / "fam2d_square.1.ele").read_text().splitlines()
    assert node[1].split()[0] == "0" and ele[1].split()[0] == "0"
    assert min(int(x) for ln in ele[1:] for x in ln.split()[1:4]) == 0
    assert not (tmp_path / "fam2d_square.1.poly").exists()


def test_point_set_without_p_meshes_the_hull(tmp_path: Path) -> None:
    node = tmp_path / "pts.node"
    node.write_text("5 2 0 0\n1 0 0\n2 1 0\n3 1 1\n4 0 1\n5 0.25 0.5\n")
    assert main([str(node), "-Q"]) == 0
    v, tris, marks = _read_mesh(tmp_path / "pts.1")
    assert len(v) >= 5 and tris and int(marks[4]) == 0  # the free vertex is not on a segment


def test_incomplete_mesh_exits_2(tmp_path: Path) -> None:
    src = _copy(FAMILIES / "fam2d_square.poly", tmp_path)
    assert main([str(src), "-pq30a0.0001", "-Q", "--max-steiner", "10"]) == 2
    assert (tmp_path / "fam2d_square.1.ele").is_file()


def test_help_speaks_to_users(capsys: pytest.CaptureFixture[str]) -> None:
    ap = build_parser()
    for action in ap._actions:
        assert action.help, action.dest
    with pytest.raises(SystemExit) as exc:
        main(["--help"])
    assert exc.value.code == 0
    text = capsys.readouterr().out
    assert not re.search(r"\bissue\b", text, re.IGNORECASE)
    for switch in ("p", "q[ANGLE]", "a[AREA]", "A", "c", "D", "z", "P", "Q", "V"):
        assert re.search(rf"^  {re.escape(switch)}\s", text, re.MULTILINE), switch
    assert "Exit status" in text


def test_cli_bad_file_exits_1_with_message(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bad = tmp_path / "bad.poly"
    bad.write_text("garbage\n")
    assert main([str(bad), "-pq"]) == 1
    assert "incremesh: error" in capsys.readouterr().err
    cross = tmp_path / "cross.poly"
    cross.write_text("4 2 0 0\n1 0 0\n2 1 1\n3 1 0\n4 0 1\n2 0\n1 1 2\n2 3 4\n0\n")
    assert main([str(cross), "-pQ"]) == 1
    assert "crosses" in capsys.readouterr().err
    assert main([str(tmp_path / "none.poly"), "-pQ"]) == 1
    assert main([str(FAMILIES / "fam2d_square.poly"), "-pk"]) == 1  # unknown switch
    assert "unsupported switch 'k'" in capsys.readouterr().err
    with pytest.raises(SystemExit) as exc:  # a usage error is an error too
        main([str(bad), "--no-such-option"])
    assert exc.value.code == 1


def test_options_of_3d_inputs_are_refused_by_name(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A 3D long option on a 2D input is an error naming it; nothing is written."""
    src = _copy(FAMILIES / "fam2d_square.poly", tmp_path)
    assert main([str(src), "-pq", "-Q", "--max-volume", "0.1"]) == 1
    assert "--max-volume applies to 3D inputs" in capsys.readouterr().err
    assert main([str(src), "-pqS10"]) == 1  # TetGen's S is not one of Triangle's switches
    assert "unsupported switch 'S'" in capsys.readouterr().err
    assert not list(tmp_path.glob("fam2d_square.1.*"))
