"""Tests of the ``incremesh`` console command (src_cpp/python/incremesh/cli.py)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from _corpus import locate, require
from incremesh.cli import main, parse_switches

import harness.io as hio

# Triangle's "A" when the shared corpus is there, else the repository's square annulus
A_POLY = require([p for p in (locate("triangle__A.poly"), locate("fam2d_square_annulus.poly"))
                  if p is not None], "the CLI test")[0]


def test_parse_triangle_switches() -> None:
    s = parse_switches("-pq30a0.01cQV")
    assert (s.pslg, s.min_angle, s.max_area, s.convex_hull, s.quiet, s.verbose) == (True, 30.0, 0.01, True, True, True)
    s = parse_switches("pqa")
    assert s.min_angle == 20.7 and s.regional_area and s.max_area is None
    with pytest.raises(ValueError, match="unknown or unsupported switch 'x'"):
        parse_switches("-px")


def test_cli_meshes_a_poly_and_writes_triangle_files(tmp_path: Path) -> None:
    out = tmp_path / "A1"
    n_in = hio.read(A_POLY).n_vertices
    assert main([str(A_POLY), "-pq30Q", "-o", str(out)]) == 0
    node = (out.with_suffix(".node")).read_text().split("\n")
    ele = (out.with_suffix(".ele")).read_text().split("\n")
    nv, nt = int(node[0].split()[0]), int(ele[0].split()[0])
    assert nv > n_in and nt > n_in  # refined: more vertices and triangles than input vertices
    tris = np.array([[int(x) for x in ln.split()[1:4]] for ln in ele[1:1 + nt]])
    assert tris.min() == 1 and tris.max() <= nv


def test_cli_bad_file_exits_nonzero_with_message(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "bad.poly"
    bad.write_text("garbage\n")
    assert main([str(bad), "-pq"]) == 1
    assert "incremesh: error" in capsys.readouterr().err
    cross = tmp_path / "cross.poly"
    cross.write_text("4 2 0 0\n1 0 0\n2 1 1\n3 1 0\n4 0 1\n2 0\n1 1 2\n2 3 4\n0\n")
    assert main([str(cross), "-pQ"]) == 1
    assert "crosses" in capsys.readouterr().err
