"""Tests of the ``incremesh`` command's 3D front end (src_cpp/python/incremesh/cli.py).

Each test runs the command on a copy of a corpus 3D input and reads the written files back with
the harness's own readers (``harness.io.tetgen.read_tetgen_mesh`` for ``.node/.ele/.face``,
``harness.check_cmd.read_mesh`` for the exact definitions in the ``.vtu``), then judges the mesh
with the harness's exact checks. Every exit status is earned by a real call.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from fractions import Fraction
from pathlib import Path

import pytest
from _surfaces import CUBE_TRIS, CUBE_V, off_text
from incremesh.cli import build_parser, main, parse_tetgen_switches

from harness.check_cmd import read_mesh
from harness.checks import CheckContext, run_all
from harness.io import read
from harness.io.tetgen import read_tetgen_mesh
from harness.mesh import Mesh

ROOT = Path(__file__).resolve().parent.parent
FAMILIES = ROOT / "corpus" / "families"
SUFFIXES = (".node", ".ele", ".face", ".vtu")
ONLY_VALIDITY_CONFORMITY = ("delaunay", "constrained_delaunay", "agreement", "quality", "lfs",
                            "termination")  # fmt: skip


def _copy(name: str, tmp_path: Path) -> Path:
    dst = tmp_path / name
    shutil.copyfile(FAMILIES / name, dst)
    return dst


def _out(base: Path, suffix: str) -> Path:
    return base.with_name(base.name + suffix)


def _written(base: Path, exact: bool = True) -> Mesh:
    """The mesh of ``base.node/.ele/.face``, with the exact positions of the ``.vtu``."""
    m = read_tetgen_mesh(base)
    if exact:
        v = read_mesh(str(_out(base, ".vtu")), 3)
        assert v.vertices.tobytes() == m.vertices.tobytes()  # the same rounded vertices
        assert (v.cells == m.cells).all()
        m.exact_vertices = v.exact_vertices
    return m


def _problems(m: Mesh, plc) -> list[str]:
    """Validity and conformity (exact); the .face markers are boundary markers, not facet ids,
    so they are checked separately (:func:`_marker_problems`)."""
    labelled = m.face_markers
    m.face_markers = None
    try:
        res = run_all(m, plc, skip=ONLY_VALIDITY_CONFORMITY)
    finally:
        m.face_markers = labelled
    return [f"{r.name}: {r.message}" for r in res if not (r.applicable and r.passed)]


def _marker_problems(m: Mesh, plc) -> list[str]:
    """The .face rows are exactly the triangles the checks find on the input facets, each with
    its facet's marker."""
    ctx = CheckContext(m, plc)
    topo = ctx.topology
    found = {
        tuple(sorted(map(int, topo.facets[t]))): int(plc.facets[f].marker)
        for f, info in ctx.facet_triangles().items()
        for t in info["triangles"]
    }
    told = {tuple(sorted(map(int, t))): int(k) for t, k in zip(m.faces, m.face_markers)}
    return [] if (found == told and len(told) == len(m.faces)) else ["face markers differ"]


def _volume(m: Mesh, tet) -> Fraction:
    a, b, c, d = (m.exact_point(int(i)) for i in tet)
    u, v, w = ([p[k] - a[k] for k in range(3)] for p in (b, c, d))
    det = (u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0])
           + u[2] * (v[0] * w[1] - v[1] * w[0]))  # fmt: skip
    return det / 6


def test_parse_tetgen_switches() -> None:
    s = parse_tetgen_switches("-pq1.414a1e-3S100AQVCz")
    assert (s.plc, s.max_radius_edge, s.max_volume, s.max_steiner) == (True, 1.414, 1e-3, 100)
    assert s.region_attributes and s.quiet and s.verbose and s.self_check and s.zero_based
    s = parse_tetgen_switches("pqa")
    assert s.max_radius_edge == 2.0 and s.region_volumes and s.max_volume is None
    assert parse_tetgen_switches("a.5E-2").max_volume == 0.005
    assert parse_tetgen_switches("S1e3").max_steiner == 1000
    for bad, why in (("pq1.5/10", "minimum dihedral angle"), ("pS", "whole number"),
                     ("pS2.5", "whole number"), ("pc", "unsupported switch 'c'"),
                     ("pq/", "number must follow")):  # fmt: skip
        with pytest.raises(ValueError, match=why):
            parse_tetgen_switches(bad)


def test_pyramid_mesh_from_the_written_files_passes_the_exact_checks(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Figure 8's cube minus a pyramid (slanted facets: facet points), -pq2.0a0.001."""
    src = _copy("fam3d_cube_minus_pyramid.poly", tmp_path)
    before = src.read_bytes()
    assert main([str(src), "-pq2.0a0.001"]) == 0
    out = capsys.readouterr().out
    assert re.match(r"\d+ vertices, \d+ tetrahedra, worst radius-edge [\d.]+, complete, ", out)
    assert src.read_bytes() == before
    base = tmp_path / "fam3d_cube_minus_pyramid.1"
    assert all(_out(base, s).is_file() for s in SUFFIXES)
    plc = read(src)
    m = _written(base)
    assert _problems(m, plc) == []
    assert _marker_problems(m, plc) == []
    assert max(_volume(m, t) for t in m.cells) <= Fraction(1, 1000)


def test_written_exact_definitions_are_what_make_slanted_facets_conform(tmp_path: Path) -> None:
    """The octahedron's facets are slanted (normals (+-1, +-1, +-1)): its facet and segment
    points are implicit, and their rounded coordinates leave the facets' planes. The mesh
    read with the exact definitions of the .vtu conforms; the rounded .node alone does not,
    and the check says so. (On the pyramid above, whose slanted facets are symmetric about
    axis planes, the rounded points may happen to stay on their planes.)"""
    src = _copy("fam3d_octahedron.poly", tmp_path)
    assert main([str(src), "-pq2.0a0.01", "-Q"]) == 0
    base = tmp_path / "fam3d_octahedron.1"
    plc = read(src)
    assert _problems(_written(base), plc) == []
    assert any("conformity" in p for p in _problems(_written(base, exact=False), plc))


def test_regions_attributes_and_regional_volumes(tmp_path: Path) -> None:
    """The 2 x 2 x 2 grid of cubes (eight regions, internal facets with marker 2), region 0
    given a volume bound of 1/1000: with -pqaA the .ele carries each region's attribute and
    region 0's bound holds inside it only; without A there is no attribute column."""
    src = _copy("fam3d_cube_grid_2.poly", tmp_path)
    text = src.read_text()
    assert "0 0.25 0.25 0.25 0.0 -1.0" in text
    src.write_text(text.replace("0 0.25 0.25 0.25 0.0 -1.0", "0 0.25 0.25 0.25 0.0 0.001"))
    before = src.read_bytes()
    assert main([str(src), "-pqaA", "-Q"]) == 0
    assert src.read_bytes() == before
    base = tmp_path / "fam3d_cube_grid_2.1"
    plc = read(src)
    m = _written(base)
    assert _problems(m, plc) == [] and _marker_problems(m, plc) == []
    assert {int(k) for k in m.face_markers} == {1, 2}
    assert m.cell_attributes is not None
    big_outside = False
    for k, t in enumerate(m.cells):
        c = [sum(m.exact_point(int(i))[a] for i in t) / 4 for a in range(3)]
        octant = 4 * (c[0] > Fraction(1, 2)) + 2 * (c[1] > Fraction(1, 2)) + (c[2] > Fraction(1, 2))
        assert m.cell_attributes[k] == float(octant)
        vol = _volume(m, t)
        if octant == 0:
            assert vol <= Fraction(1, 1000)
        big_outside |= vol > Fraction(1, 1000)
    assert big_outside  # the regional bound applies inside its region only
    assert main([str(src), "-pq", "-Q", "-o", str(tmp_path / "noA")]) == 0
    assert (tmp_path / "noA.ele").read_text().splitlines()[0].split()[2] == "0"


def test_switches_and_long_options_write_the_same_bytes_in_a_subprocess(tmp_path: Path) -> None:
    """The installed command as a separate process, with switches, against the in-process
    command with long options (and two threads): the same four files, byte for byte."""
    src = _copy("fam3d_cube.poly", tmp_path)
    before = src.read_bytes()
    proc = subprocess.run(
        [sys.executable, "-m", "incremesh.cli", str(src), "-pq1.5a0.01zC"],
        check=False, capture_output=True, text=True, timeout=600, cwd=tmp_path,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    assert "complete" in proc.stdout and "self-check: ok" in proc.stdout
    assert src.read_bytes() == before
    assert main([str(src), "--plc", "--max-radius-edge", "1.5", "--max-volume", "1e-2",
                 "--zero-based", "--self-check", "--quiet", "--threads", "2",
                 "-o", str(tmp_path / "long")]) == 0  # fmt: skip
    for s in SUFFIXES:
        assert _out(tmp_path / "fam3d_cube.1", s).read_bytes() == _out(tmp_path / "long", s).read_bytes()
    assert (tmp_path / "long.ele").read_text().splitlines()[1].split()[0] == "0"  # z
    assert _problems(_written(tmp_path / "long"), read(src)) == []


def test_a_budget_stop_writes_the_mesh_and_exits_3(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    src = _copy("fam3d_cube_minus_pyramid.poly", tmp_path)
    assert main([str(src), "-pq2a0.001S10", "-Q"]) == 3
    err = capsys.readouterr().err
    assert re.search(r"INCOMPLETE: stopped by max_steiner; .* (\d+) tetrahedra left over a "
                     r"bound \(\1 budget\)", err), err  # fmt: skip
    base = tmp_path / "fam3d_cube_minus_pyramid.1"
    assert all(_out(base, s).is_file() for s in SUFFIXES)
    assert main([str(src), "-pq2a0.001", "--max-steiner", "10", "-Q", "-o",
                 str(tmp_path / "long")]) == 3  # fmt: skip
    for s in SUFFIXES:
        assert _out(base, s).read_bytes() == _out(tmp_path / "long", s).read_bytes()
    assert main([str(src), "-pqS0", "-Q", "-o", str(tmp_path / "zero")]) == 3
    assert len(read_tetgen_mesh(tmp_path / "zero").cells) > 0  # the mesh so far, written


def test_a_non_planar_facet_exits_1_with_its_named_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    src = _copy("fam3d_cube_nudged.poly", tmp_path)
    before = src.read_bytes()
    assert main([str(src), "-pq2"]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert err.startswith("incremesh: error: NonPlanarFacet: ") and "facet 5" in err
    assert src.read_bytes() == before
    assert not list(tmp_path.glob("fam3d_cube_nudged.1.*"))


@pytest.mark.parametrize(
    ("args", "why"),
    [
        (["-pq1.5/10"], "minimum dihedral angle"),
        (["-pqk"], "unsupported switch 'k'"),
        (["-pq", "--min-angle", "30"], "--min-angle applies to 2D inputs"),
        (["-pq0.5"], "ValueError: mesh3d: max_radius_edge (-q) must be >= 1"),
        (["-pa-1"], "unsupported switch '-'"),
        (["-pq", "--threads", "0"], "ValueError: mesh3d: threads must be an integer >= 1"),
    ],
)
def test_bad_switches_and_options_exit_1(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], args: list[str], why: str
) -> None:
    src = _copy("fam3d_cube.poly", tmp_path)
    assert main([str(src), *args]) == 1
    assert why in capsys.readouterr().err
    assert not list(tmp_path.glob("fam3d_cube.1.*"))


def test_usage_error_and_refused_output_name_exit_1(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    src = _copy("fam3d_cube.poly", tmp_path)
    with pytest.raises(SystemExit) as exc:
        main([str(src), "-pq", "--no-such-option"])
    assert exc.value.code == 1
    assert main([str(src), "-pq", "-o", str(tmp_path / "fam3d_cube")]) == 1  # its .node
    assert "would overwrite the input" in capsys.readouterr().err


def test_smesh_and_poly_of_one_input_give_the_same_mesh(tmp_path: Path) -> None:
    for ext in (".poly", ".smesh"):
        assert main([str(_copy("fam3d_l_shape" + ext, tmp_path)), "-pq2a0.05", "-Q",
                     "-o", str(tmp_path / ext[1:])]) == 0  # fmt: skip
    for s in (".node", ".ele", ".face"):
        assert (tmp_path / f"poly{s}").read_bytes() == (tmp_path / f"smesh{s}").read_bytes()


def test_without_p_the_vertices_hull_is_meshed(tmp_path: Path) -> None:
    src = _copy("fam3d_cube.poly", tmp_path)
    assert main([str(src), "-q", "-Q"]) == 0
    m = _written(tmp_path / "fam3d_cube.1")
    assert _problems(m, read(src)) == []  # the cube is its vertices' hull
    assert len(m.faces) == 0  # no input facets: no .face rows


def test_verbose_prints_statistics_and_harness_check_reads_the_vtu(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from harness.cli import main as harness_main

    src = _copy("fam3d_cube_minus_pyramid.poly", tmp_path)
    assert main([str(src), "-pq2a0.01V"]) == 0
    out = capsys.readouterr().out
    assert "radius-edge ratio histogram" in out and "predicate_calls" in out
    vtu = str(tmp_path / "fam3d_cube_minus_pyramid.1.vtu")
    args = ["check", "--input", str(src), "--mesh", vtu, "--radius-edge", "2", "--max-size",
            "0.01"]  # fmt: skip
    assert harness_main(args) == 0, capsys.readouterr().out


def test_help_lists_the_3d_switches_beside_the_2d_ones(capsys: pytest.CaptureFixture[str]) -> None:
    for action in build_parser()._actions:
        assert action.help, action.dest
    with pytest.raises(SystemExit) as exc:
        main(["--help"])
    assert exc.value.code == 0
    text = capsys.readouterr().out
    assert not re.search(r"\bissue\b", text, re.IGNORECASE)
    three = text[text.index("3D inputs (.poly"):]
    for switch in ("p", "q[RATIO]", "a[VOLUME]", "A", "S<N>", "C", "D", "z", "Q", "V"):
        assert re.search(rf"^  {re.escape(switch)}\s", three, re.MULTILINE), switch
    for opt in ("--max-radius-edge", "--max-volume", "--max-steiner", "--time-limit",
                "--small-angle", "--max-facet-radius-edge", "--self-check", "--quiet",
                "--verbose", "--merge-coplanar"):  # fmt: skip
        assert opt in text, opt
    assert "3 (3D)" in text


def test_a_facet_outside_the_domain_is_named_in_a_warning(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """corpus/regressions/dangling_flap_exterior.poly: its 7th facet, a flap outside the cube,
    is removed with the exterior; the run says which (1-based, -z: 0-based) and still exits 0.
    Its inward twin gets no warning."""
    regressions = ROOT / "corpus" / "regressions"
    src = tmp_path / "flap.poly"
    shutil.copyfile(regressions / "dangling_flap_exterior.poly", src)
    assert main([str(src), "-pq2.0", "-Q"]) == 0
    err = capsys.readouterr().err
    assert "1 facets lie outside the domain" in err and err.rstrip().endswith(": 7")
    assert main([str(src), "-pq2.0z", "-Q"]) == 0
    assert capsys.readouterr().err.rstrip().endswith(": 6")
    shutil.copyfile(regressions / "dangling_flap_interior.poly", src)
    assert main([str(src), "-pq2.0", "-Q"]) == 0
    assert "outside the domain" not in capsys.readouterr().err


def test_merge_coplanar_merges_a_triangulated_cube(tmp_path: Path,
                                                  capsys: pytest.CaptureFixture[str]) -> None:
    """A surface's exactly coplanar triangles are merged by default (the library's exact
    merge; TetGen merges too): the cube's 12 triangles become 6 squares, so the mesh needs no
    point on their diagonals (8 vertices, 12 boundary triangles). M (--no-merge-coplanar)
    keeps the triangles, whose diagonals a conforming mesh then keeps and splits."""
    src = tmp_path / "cube.off"
    src.write_text(off_text(CUBE_V, CUBE_TRIS))
    assert main([str(src), "-pq2.0", "-o", str(tmp_path / "d")]) == 0
    assert "merged 12 surface triangles into 6 facets" in capsys.readouterr().out
    assert main([str(src), "-pq2.0", "-Q", "--merge-coplanar", "-o", str(tmp_path / "m")]) == 0
    assert main([str(src), "-pq2.0M", "-Q", "-o", str(tmp_path / "u")]) == 0
    assert main([str(src), "-pq2.0", "-Q", "--no-merge-coplanar", "-o", str(tmp_path / "n")]) == 0

    def count(path: Path) -> int:
        return int(path.read_text().split()[0])

    for base in ("d", "m"):
        assert count(tmp_path / f"{base}.node") == 8 and count(tmp_path / f"{base}.face") == 12
    assert count(tmp_path / "u.node") > 8
    assert (tmp_path / "u.node").read_text() == (tmp_path / "n.node").read_text()
