"""Writers for 3D meshes: TetGen's ``.node``, ``.ele`` and ``.face`` formats and VTK ``.vtu``.

Owns :func:`write_node`, :func:`write_ele`, :func:`write_face`, :func:`write_vtu` (plain arrays
in) and :func:`write_mesh3d` (a :class:`incremesh.Mesh3DResult`, as ``incremesh`` and
``Mesh3DResult.write`` write it). Every number is written with the shortest decimal that reads
back to the same double (Python's ``repr``), so a file read back gives the rounded vertices bit
for bit. Each file is written to a temporary file beside it and then renamed, so a failed write
never leaves a half-written file.

TetGen's formats (one record per line; ``#`` starts a comment):

- ``.node``: ``<#points> 3 <#attributes> <#markers (0/1)>``, then ``<i> <x> <y> <z>``;
- ``.ele``: ``<#tetrahedra> 4 <#attributes>``, then ``<i> <v0> <v1> <v2> <v3> [attribute]``;
  the region attribute column (TetGen's ``-A``) is written when asked for;
- ``.face``: ``<#triangles> <#markers (0/1)>``, then ``<i> <v0> <v1> <v2> [marker]``; the
  marker is the input facet's boundary marker (TetGen's convention).

Numbering starts at ``index_base`` (0 by default, as TetGen's ``-z``; 1 as TetGen without it).
Tetrahedra keep this library's orientation: ``orient3d(v0, v1, v2, v3) = +1`` in the README's
convention (det[v1 - v0; v2 - v0; v3 - v0] > 0), which is the opposite of TetGen's own output
order. The ``.vtu`` file (VTK XML, ASCII) holds the tetrahedra and the boundary triangles as
two cell blocks, with cell data ``region``, ``attribute``, ``facet`` and ``marker`` and point
data ``vertex_kind``.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import IO, Any

import numpy as np
import numpy.typing as npt

__all__ = ["write_ele", "write_face", "write_mesh3d", "write_node", "write_vtu"]

FORMATS = ("node", "ele", "face", "vtu")


@contextlib.contextmanager
def _atomic(path: str | Path) -> Iterator[IO[str]]:
    dest = Path(path)
    if not dest.parent.is_dir():
        raise FileNotFoundError(f"{dest}: directory {dest.parent} does not exist")
    fd, tmp = tempfile.mkstemp(prefix=f".{dest.name}.", suffix=".tmp", dir=str(dest.parent))
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            yield fh
        os.replace(tmp, dest)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


def _num(x: float) -> str:
    return repr(float(x))


def _rows(a: Any, cols: int, what: str, dtype: Any) -> np.ndarray:
    arr = np.asarray(a, dtype=dtype)
    if arr.size == 0:
        return arr.reshape(0, cols)
    if arr.ndim != 2 or arr.shape[1] != cols:
        raise ValueError(f"{what} must be an (k, {cols}) array, got shape {arr.shape}")
    return arr


def _column(a: Any, n: int, what: str, dtype: Any) -> np.ndarray | None:
    if a is None:
        return None
    arr = np.asarray(a, dtype=dtype).reshape(-1)
    if len(arr) != n:
        raise ValueError(f"{what} has {len(arr)} entries for {n} rows")
    return arr


def write_node(
    path: str | Path,
    vertices: npt.ArrayLike,
    *,
    markers: npt.ArrayLike | None = None,
    index_base: int = 0,
) -> Path:
    """TetGen ``.node``: the (n, 3) ``vertices``, optionally with one integer marker each."""
    v = _rows(vertices, 3, "vertices", np.float64)
    m = _column(markers, len(v), "markers", np.int64)
    with _atomic(path) as fh:
        fh.write(f"{len(v)} 3 0 {0 if m is None else 1}\n")
        for i, p in enumerate(v):
            tail = "" if m is None else f" {int(m[i])}"
            fh.write(f"{i + index_base} {_num(p[0])} {_num(p[1])} {_num(p[2])}{tail}\n")
    return Path(path)


def write_ele(
    path: str | Path,
    tetrahedra: npt.ArrayLike,
    *,
    attributes: npt.ArrayLike | None = None,
    index_base: int = 0,
) -> Path:
    """TetGen ``.ele``: (m, 4) vertex ids, optionally one attribute (e.g. the region's) each."""
    t = _rows(tetrahedra, 4, "tetrahedra", np.int64)
    a = _column(attributes, len(t), "attributes", np.float64)
    with _atomic(path) as fh:
        fh.write(f"{len(t)} 4 {0 if a is None else 1}\n")
        for i, c in enumerate(t + index_base):
            tail = "" if a is None else f" {_num(a[i])}"
            fh.write(f"{i + index_base} {c[0]} {c[1]} {c[2]} {c[3]}{tail}\n")
    return Path(path)


def write_face(
    path: str | Path,
    triangles: npt.ArrayLike,
    *,
    markers: npt.ArrayLike | None = None,
    index_base: int = 0,
) -> Path:
    """TetGen ``.face``: (k, 3) vertex ids, optionally one boundary marker each."""
    t = _rows(triangles, 3, "triangles", np.int64)
    m = _column(markers, len(t), "markers", np.int64)
    with _atomic(path) as fh:
        fh.write(f"{len(t)} {0 if m is None else 1}\n")
        for i, c in enumerate(t + index_base):
            tail = "" if m is None else f" {int(m[i])}"
            fh.write(f"{i + index_base} {c[0]} {c[1]} {c[2]}{tail}\n")
    return Path(path)


def _data_array(fh: IO[str], name: str, values: np.ndarray, vtk_type: str, comps: int = 1) -> None:
    fmt = _num if vtk_type.startswith("Float") else (lambda x: str(int(x)))
    ncomp = f' NumberOfComponents="{comps}"' if comps > 1 else ""
    fh.write(f'        <DataArray type="{vtk_type}" Name="{name}"{ncomp} format="ascii">\n')
    flat = values.reshape(-1)
    for k in range(0, len(flat), 12):
        fh.write("          " + " ".join(fmt(x) for x in flat[k : k + 12]) + "\n")
    fh.write("        </DataArray>\n")


def write_vtu(
    path: str | Path,
    vertices: npt.ArrayLike,
    tetrahedra: npt.ArrayLike,
    *,
    triangles: npt.ArrayLike | None = None,
    cell_data: dict[str, Sequence[Any]] | None = None,
    point_data: dict[str, npt.ArrayLike] | None = None,
) -> Path:
    """VTK XML unstructured grid (ASCII): tetrahedra, then the optional triangles as cells.

    ``cell_data`` maps a name to (values for the tetrahedra, values for the triangles or None);
    ``point_data`` a name to one value per vertex. Integer arrays are written as Int64, others
    as Float64 (round-trip exact).
    """
    v = _rows(vertices, 3, "vertices", np.float64)
    t = _rows(tetrahedra, 4, "tetrahedra", np.int64)
    tri = _rows(np.zeros((0, 3)) if triangles is None else triangles, 3, "triangles", np.int64)
    conn = np.concatenate([t.reshape(-1), tri.reshape(-1)])
    offsets = np.concatenate(
        [4 * np.arange(1, len(t) + 1), 4 * len(t) + 3 * np.arange(1, len(tri) + 1)]
    )
    types = np.concatenate([np.full(len(t), 10), np.full(len(tri), 5)])  # VTK_TETRA, VTK_TRIANGLE

    def kind(a: np.ndarray) -> str:
        return "Int64" if np.issubdtype(a.dtype, np.integer) else "Float64"

    with _atomic(path) as fh:
        fh.write(
            '<?xml version="1.0"?>\n<VTKFile type="UnstructuredGrid" version="1.0" '
            'byte_order="LittleEndian" header_type="UInt64">\n  <UnstructuredGrid>\n'
            f'    <Piece NumberOfPoints="{len(v)}" NumberOfCells="{len(t) + len(tri)}">\n'
        )
        fh.write("      <Points>\n")
        _data_array(fh, "Points", v, "Float64", 3)
        fh.write("      </Points>\n      <Cells>\n")
        _data_array(fh, "connectivity", conn, "Int64")
        _data_array(fh, "offsets", offsets, "Int64")
        _data_array(fh, "types", types, "UInt8")
        fh.write("      </Cells>\n")
        if point_data:
            fh.write("      <PointData>\n")
            for name, vals in point_data.items():
                a = np.asarray(vals)
                if len(a) != len(v):
                    raise ValueError(
                        f"point data {name!r} has {len(a)} values for {len(v)} vertices"
                    )
                _data_array(fh, name, a, kind(a))
            fh.write("      </PointData>\n")
        if cell_data:
            fh.write("      <CellData>\n")
            for name, (on_tets, on_tris) in cell_data.items():
                a, b = np.asarray(on_tets), np.asarray([] if on_tris is None else on_tris)
                if len(a) != len(t) or (len(tri) and len(b) != len(tri)):
                    raise ValueError(
                        f"cell data {name!r} must have one value per tetrahedron and triangle"
                    )
                both = np.concatenate([a, b.astype(a.dtype)]) if len(tri) else a
                _data_array(fh, name, both, kind(a))
            fh.write("      </CellData>\n")
        fh.write("    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n")
    return Path(path)


def write_mesh3d(
    result: Any, path_prefix: str | Path, *, formats: Sequence[str] = FORMATS, index_base: int = 0
) -> list[Path]:
    """Write a :class:`incremesh.Mesh3DResult` as ``PREFIX.node``, ``.ele`` (with the region
    attribute column when the input had regions), ``.face`` (boundary triangles with their
    facets' markers) and ``.vtu``; ``formats`` selects among them. Returns the paths written."""
    unknown = sorted(set(formats) - set(FORMATS))
    if unknown:
        raise ValueError(f"write_mesh3d: unknown format(s) {unknown}; known: {list(FORMATS)}")
    prefix = str(path_prefix)
    out: list[Path] = []
    regions = bool(len(result.tet_region) and np.max(result.tet_region) > 0)
    if "node" in formats:
        out.append(write_node(prefix + ".node", result.vertices, index_base=index_base))
    if "ele" in formats:
        out.append(
            write_ele(
                prefix + ".ele",
                result.tetrahedra,
                attributes=result.tet_attribute if regions else None,
                index_base=index_base,
            )
        )
    if "face" in formats:
        out.append(
            write_face(
                prefix + ".face",
                result.triangles,
                markers=result.triangle_marker,
                index_base=index_base,
            )
        )
    if "vtu" in formats:
        k = len(result.triangles)
        out.append(
            write_vtu(
                prefix + ".vtu",
                result.vertices,
                result.tetrahedra,
                triangles=result.triangles,
                cell_data={
                    "region": (result.tet_region, np.full(k, -1)),
                    "attribute": (result.tet_attribute, np.zeros(k)),
                    "facet": (np.full(len(result.tetrahedra), -1), result.triangle_facet),
                    "marker": (
                        np.zeros(len(result.tetrahedra), dtype=np.int64),
                        result.triangle_marker,
                    ),
                },
                point_data={"vertex_kind": np.asarray(result.vertex_kind, dtype=np.int64)},
            )
        )
    return out
