"""Which formats meshio reads correctly: the measurements behind harness.io's choice of
reader per format (ours for OFF/OBJ/STL/TetGen, meshio's for PLY/Medit)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from _corpus import locate, require

import harness.io as hio

meshio = pytest.importorskip("meshio")


def test_meshio_off_rejects_polygons_by_exiting(tmp_path: Path) -> None:
    """meshio's OFF reader handles triangles only and its generic read() calls sys.exit."""
    p = tmp_path / "q.off"
    p.write_text("OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n")
    with pytest.raises(SystemExit):
        meshio.read(str(p))
    assert hio.read(p).facets[0].polygons[0].tolist() == [0, 1, 2, 3]


def test_meshio_obj_fails_on_line_continuation(tmp_path: Path) -> None:
    p = tmp_path / "q.obj"
    p.write_text("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 \\\n3 4\n")
    with pytest.raises(Exception):  # noqa: B017 - whatever meshio raises, it does not read it
        meshio.obj.read(str(p))
    assert hio.read(p).facets[0].polygons[0].tolist() == [0, 1, 2, 3]


def _same_surface(a: np.ndarray, ta: list, b: np.ndarray, tb: np.ndarray) -> bool:
    """Same set of triangles by exact corner coordinates."""
    ka = sorted(tuple(sorted(tuple(a[i]) for i in t)) for t in ta)
    kb = sorted(tuple(sorted(tuple(b[i]) for i in t)) for t in tb)
    return ka == kb


def _found(names: list[str]) -> list[Path]:
    """The named corpus files that are present (the repository's copies always are)."""
    return require([p for p in map(locate, names) if p is not None], ", ".join(names))


STL = _found(["gmsh__lever.stl", "trimesh__octagonal_pocket.stl", "trimesh__multibody.stl",
              "trimesh__soup.stl"])
PLY_OFF = _found(["meshlab__non_manif_hole.ply", "wmdata__hour_glass.off"])


@pytest.mark.parametrize("path", STL, ids=[p.name for p in STL])
def test_our_stl_reader_agrees_with_meshio(path: Path) -> None:
    plc = hio.read(path)
    m = meshio.stl.read(str(path))
    tris = np.concatenate([c.data for c in m.cells if c.type == "triangle"])
    assert _same_surface(plc.vertices, [f.polygons[0] for f in plc.facets],
                         np.asarray(m.points, dtype=np.float64), tris)


@pytest.mark.parametrize("path", PLY_OFF, ids=[p.name for p in PLY_OFF])
def test_meshio_ply_matches_our_off_on_same_data(path: Path, tmp_path: Path) -> None:
    """PLY through meshio is bit-exact: write our PLC as binary PLY with meshio, read it back."""
    plc = hio.read(path)
    tris = np.asarray([f.polygons[0] for f in plc.facets], dtype=np.int64)
    for binary in (False, True):
        out = tmp_path / f"x{int(binary)}.ply"
        meshio.write(str(out), meshio.Mesh(plc.vertices, [("triangle", tris)]), binary=binary)
        back = hio.read(out)
        assert np.array_equal(back.vertices, plc.vertices)
        assert [f.polygons[0].tolist() for f in back.facets] == tris.tolist()
