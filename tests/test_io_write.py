"""Writers of harness.io: meshes (.vtu/.mesh/.msh via meshio, TetGen/Triangle ours), PLCs
(.poly/.smesh/.off), atomicity, and exact read -> write -> read round trips."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from _corpus import require

import harness.io as hio
from harness.errors import WriteError
from harness.io import tetgen
from harness.mesh import Mesh
from harness.plc import PLC, Facet, Region

meshio = pytest.importorskip("meshio")
REAL = Path(__file__).resolve().parent.parent / "corpus" / "real"

CUBE_V = np.array([(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0),
                   (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)], dtype=np.float64) * 0.1
# 6 tets around the main diagonal 0-6
TETS = np.array([[0, 1, 2, 6], [0, 2, 3, 6], [0, 3, 7, 6], [0, 7, 4, 6], [0, 4, 5, 6],
                 [0, 5, 1, 6]])
QUADS = [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)]
FACES = np.array([t for q in QUADS for t in ((q[0], q[1], q[2]), (q[0], q[2], q[3]))])
FACE_MARKERS = np.repeat(np.arange(6), 2)


def cube_mesh() -> Mesh:
    return Mesh(vertices=CUBE_V, cells=TETS, faces=FACES, face_markers=FACE_MARKERS,
                cell_attributes=np.array([1, 1, 1, 2, 2, 2], dtype=np.float64))


@pytest.mark.parametrize("ext", [".vtu", ".mesh", ".msh"])
def test_meshio_formats_round_trip(tmp_path: Path, ext: str) -> None:
    out = tmp_path / f"cube{ext}"
    assert hio.write(cube_mesh(), out) == [out]
    m = meshio.read(str(out))
    assert np.array_equal(np.asarray(m.points)[:, :3], CUBE_V)
    blocks = {c.type: c.data for c in m.cells}
    assert np.array_equal(blocks["tetra"], TETS)
    assert np.array_equal(blocks["triangle"], FACES)
    key = {".vtu": "marker", ".mesh": "medit:ref", ".msh": "gmsh:physical"}[ext]
    tri_block = next(i for i, c in enumerate(m.cells) if c.type == "triangle")
    assert np.array_equal(np.asarray(m.cell_data[key][tri_block]), FACE_MARKERS)


def test_tetgen_mesh_files_carry_facet_ids(tmp_path: Path) -> None:
    files = hio.write(cube_mesh(), tmp_path / "cube.node")
    assert sorted(p.suffix for p in files) == [".ele", ".face", ".node"]
    back = tetgen.read_node(tmp_path / "cube.node")
    assert np.array_equal(back.vertices, CUBE_V)
    ele = np.loadtxt(tmp_path / "cube.ele", skiprows=1, dtype=np.float64)
    assert np.array_equal(ele[:, 1:5].astype(int), TETS) and ele[:, 5].tolist() == [1] * 3 + [2] * 3
    face = np.loadtxt(tmp_path / "cube.face", skiprows=1, dtype=np.int64)
    assert np.array_equal(face[:, 1:4], FACES) and np.array_equal(face[:, 4], FACE_MARKERS)


def test_triangle_mesh_files_2d(tmp_path: Path) -> None:
    m = Mesh(vertices=np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=np.float64),
             cells=np.array([[0, 1, 2], [0, 2, 3]]), edges=np.array([[0, 1], [1, 2]]),
             edge_markers=np.array([4, 5]))
    files = hio.write(m, tmp_path / "sq.poly")
    assert sorted(p.suffix for p in files) == [".ele", ".node", ".poly"]
    poly = tetgen.read_poly(tmp_path / "sq.poly")  # node count 0: vertices from sq.node
    assert poly.segments.tolist() == [[0, 1], [1, 2]] and poly.segment_markers.tolist() == [4, 5]


def test_unknown_mesh_extension(tmp_path: Path) -> None:
    with pytest.raises(WriteError, match="no mesh writer"):
        hio.write(cube_mesh(), tmp_path / "x.abc")


def test_failed_write_leaves_old_file_and_no_temp(tmp_path: Path, monkeypatch) -> None:
    out = tmp_path / "cube.vtu"
    out.write_text("previous content")

    def broken(path, *a, **k):  # writes half a file, then fails
        Path(path).write_text("<half")
        raise RuntimeError("disk full")

    monkeypatch.setattr(meshio, "write", broken)
    with pytest.raises(RuntimeError, match="disk full"):
        hio.write(cube_mesh(), out)
    assert out.read_text() == "previous content"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["cube.vtu"]


def test_failed_plc_write_is_atomic(tmp_path: Path) -> None:
    out = tmp_path / "x.smesh"
    out.write_text("old")
    plc = PLC(dim=3, vertices=CUBE_V,
              facets=[Facet(polygons=[np.array(q), np.array([0, 6])]) for q in QUADS])
    with pytest.raises(WriteError, match="facet 0 has 2 polygons"):
        hio.write_plc(plc, out)
    assert out.read_text() == "old" and len(list(tmp_path.iterdir())) == 1


# ----------------------------------------------------------------------------- round trips


def rich_plc_3d() -> PLC:
    v = np.vstack([CUBE_V, [[0.02, 0.03, 0.1], [0.07, 0.03, 0.1], [0.05, 0.08, 0.1]]])
    v[1, 0] = 0.1 + 2.0**-40  # a coordinate with many significant bits
    facets = [Facet(polygons=[np.array(q)], marker=i + 1) for i, q in enumerate(QUADS)]
    facets[1] = Facet(polygons=[np.array(QUADS[1]), np.array([8, 9, 10])],
                      holes=np.array([[0.05, 0.045, 0.1]]), marker=7)
    return PLC(dim=3, vertices=v, facets=facets, holes=np.array([[5.0, 5.0, 5.0]]),
               regions=[Region(point=np.array([0.05, 0.05, 0.05]), attribute=3.0,
                               max_size=1e-4)],
               vertex_markers=np.arange(11), vertex_attributes=np.arange(22.0).reshape(11, 2))


def rich_plc_2d() -> PLC:
    v = np.array([[0, 0], [3, 0], [3, 3], [0, 3], [1, 1], [2, 1], [1.5, 2 + 1e-12]])
    segs = np.array([[0, 1], [1, 2], [2, 3], [3, 0], [4, 5], [5, 6], [6, 4]])
    return PLC(dim=2, vertices=v, segments=segs, holes=np.array([[1.5, 1.3]]),
               segment_markers=np.arange(7), vertex_markers=np.ones(7, dtype=np.int64),
               regions=[Region(point=np.array([0.5, 0.5]), attribute=2.0, max_size=None)])


@pytest.mark.parametrize("ext", [".poly"])
def test_round_trip_rich_3d(tmp_path: Path, ext: str) -> None:
    plc = rich_plc_3d()
    hio.write_plc(plc, tmp_path / f"r{ext}")
    back = hio.read(tmp_path / f"r{ext}")
    assert plc.differences(back) == []


def test_round_trip_rich_2d(tmp_path: Path) -> None:
    plc = rich_plc_2d()
    hio.write_plc(plc, tmp_path / "r.poly")
    assert plc.differences(hio.read(tmp_path / "r.poly")) == []


def test_round_trip_detects_a_change(tmp_path: Path) -> None:
    """The comparison used by the round-trip tests can fail."""
    plc = rich_plc_3d()
    hio.write_plc(plc, tmp_path / "r.poly")
    back = hio.read(tmp_path / "r.poly")
    back.vertices[1, 0] = 0.1
    back.facets[1].holes[0, 0] += 1e-9
    assert plc.differences(back) == ["vertices differ", "facet 1 holes differ"]


def _real_small() -> list[Path]:
    """The repository's small real inputs; none found is a failure, not a skip."""
    files = sorted(p for p in REAL.iterdir() if p.suffix.lower() in hio.READ_EXTENSIONS
                   and p.stat().st_size < 60_000) if REAL.is_dir() else []
    return require(files, "the round trips of real files")


@pytest.mark.parametrize("path", _real_small(), ids=lambda p: p.name)
@pytest.mark.parametrize("ext", [".poly", ".smesh", ".off"])
def test_round_trip_real_files(tmp_path: Path, path: Path, ext: str) -> None:
    plc = hio.read(path)
    single = all(len(f.polygons) == 1 and len(f.holes) == 0 for f in plc.facets)
    if ext != ".poly" and (plc.dim == 2 or not single):
        pytest.skip(f"{ext} cannot hold this model")
    extras = plc.regions or len(plc.holes) or any(f.marker for f in plc.facets)
    if ext == ".off" and extras:
        pytest.skip("OFF holds no markers, holes or regions")
    out = tmp_path / f"rt{ext}"
    hio.write_plc(plc, out)
    back = hio.read(out)
    assert plc.differences(back) == []


@pytest.mark.parametrize("path", [p for p in _real_small() if p.suffix.lower() != ".poly"][:6],
                         ids=lambda p: p.name)
def test_round_trip_merged_coplanar(tmp_path: Path, path: Path) -> None:
    plc = hio.read(path, merge_duplicates=True, merge_coplanar=True)
    hio.write_plc(plc, tmp_path / "m.poly")
    assert plc.differences(hio.read(tmp_path / "m.poly")) == []
