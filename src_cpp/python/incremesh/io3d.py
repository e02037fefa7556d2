"""Mesh writers for 2D and 3D: Triangle's and TetGen's ``.node``, ``.ele``, ``.face`` and VTK ``.vtu``.

Owns :func:`write_node`, :func:`write_ele`, :func:`write_face`, :func:`write_vtu`,
:func:`write_text` (plain arrays or text in), :func:`exact_point_data` (the exact definitions
of a result's vertices as ``.vtu`` point data) and :func:`write_mesh3d` (a
:class:`incremesh.Mesh3DResult`, as ``incremesh`` and ``Mesh3DResult.write`` write it). The
``incremesh`` command writes 2D meshes (:class:`incremesh.Mesh2DResult`) with the same
functions: Triangle's ``.node`` and ``.ele`` have TetGen's layout with one coordinate and one
corner fewer. Every number is written with the shortest decimal that reads back to the same
double (Python's ``repr``), so a file read back gives the rounded vertices bit for bit. Each
file is written to a temporary file beside it and then renamed, so a failed write never leaves
a half-written file.

The formats (one record per line; ``#`` starts a comment):

- ``.node``: ``<#points> <dimension> <#attributes> <#markers (0/1)>``, then
  ``<i> <x> <y> [<z>] [marker]``;
- ``.ele``: ``<#cells> <corners: 3 or 4> <#attributes>``, then ``<i> <v0> ... [attribute]``;
  the region attribute column (Triangle's and TetGen's ``-A``) is written when asked for;
- ``.face``: ``<#triangles> <#markers (0/1)>``, then ``<i> <v0> <v1> <v2> [marker]``; the
  marker is the input facet's boundary marker (TetGen's convention).

Numbering starts at ``index_base`` (0 by default, as TetGen's ``-z``; 1 as TetGen without it).
Tetrahedra keep this library's orientation: ``orient3d(v0, v1, v2, v3) = +1`` in the README's
convention (det[v1 - v0; v2 - v0; v3 - v0] > 0), which is the opposite of TetGen's own output
order. The ``.vtu`` file (VTK XML, ASCII) holds the cells (triangles in 2D, at z = 0;
tetrahedra in 3D, then the boundary triangles as a second block), with cell data such as
``region``, ``attribute``, ``facet`` and ``marker`` and the point data of
:func:`exact_point_data`: the exact position of every Steiner point, which the rounded
coordinates alone do not give (a rounded facet point is in general off its slanted facet).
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

__all__ = [
    "exact_point_data",
    "write_ele",
    "write_face",
    "write_mesh3d",
    "write_node",
    "write_text",
    "write_vtu",
]

FORMATS = ("node", "ele", "face", "vtu")


@contextlib.contextmanager
def _atomic(path: str | Path) -> Iterator[IO[str]]:
    dest = Path(path)
    if not dest.parent.is_dir():
        raise FileNotFoundError(f"{dest}: directory {dest.parent} does not exist")
    fd, tmp = tempfile.mkstemp(prefix=f".{dest.name}.", suffix=".tmp", dir=str(dest.parent))
    if hasattr(os, "fchmod"):  # mkstemp's 0600 -> the mode a plain open() would give
        umask = os.umask(0)
        os.umask(umask)
        os.fchmod(fd, 0o666 & ~umask)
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


def _rows(a: Any, cols: int | tuple[int, ...], what: str, dtype: Any) -> np.ndarray:
    """``a`` as an (k, c) array, c one of ``cols``; an empty ``a`` as (0, first of cols)."""
    allowed = (cols,) if isinstance(cols, int) else cols
    arr = np.asarray(a, dtype=dtype)
    if arr.size == 0:
        return arr.reshape(0, arr.shape[1] if arr.ndim == 2 and arr.shape[1] in allowed
                           else allowed[0])  # fmt: skip
    if arr.ndim != 2 or arr.shape[1] not in allowed:
        want = " or ".join(str(c) for c in allowed)
        raise ValueError(f"{what} must be an (k, {want}) array, got shape {arr.shape}")
    return arr


def _column(a: Any, n: int, what: str, dtype: Any) -> np.ndarray | None:
    if a is None:
        return None
    arr = np.asarray(a, dtype=dtype).reshape(-1)
    if len(arr) != n:
        raise ValueError(f"{what} has {len(arr)} entries for {n} rows")
    return arr


def _records(
    path: str | Path,
    header: str,
    rows: np.ndarray,
    fmt: Any,
    tail: np.ndarray | None,
    tail_fmt: Any,
    index_base: int,
) -> Path:
    """One header line, then per row ``<i> <row values> [tail value]`` (the shared layout of
    .node, .ele and .face)."""
    with _atomic(path) as fh:
        fh.write(header + "\n")
        for i, row in enumerate(rows):
            end = "" if tail is None else " " + tail_fmt(tail[i])
            fh.write(" ".join([str(i + index_base), *map(fmt, row)]) + end + "\n")
    return Path(path)


def write_text(path: str | Path, text: str) -> Path:
    """Write ``text`` to ``path`` atomically (a temporary file beside it, then renamed)."""
    with _atomic(path) as fh:
        fh.write(text)
    return Path(path)


def write_node(
    path: str | Path,
    vertices: npt.ArrayLike,
    *,
    markers: npt.ArrayLike | None = None,
    index_base: int = 0,
) -> Path:
    """``.node``: the (n, 3) or (n, 2) ``vertices``, optionally with one integer marker each."""
    v = _rows(vertices, (3, 2), "vertices", np.float64)
    m = _column(markers, len(v), "markers", np.int64)
    header = f"{len(v)} {v.shape[1]} 0 {0 if m is None else 1}"
    return _records(path, header, v, _num, m, lambda x: str(int(x)), index_base)


def write_ele(
    path: str | Path,
    cells: npt.ArrayLike,
    *,
    attributes: npt.ArrayLike | None = None,
    index_base: int = 0,
) -> Path:
    """``.ele``: (m, 4) tetrahedra or (m, 3) triangles as vertex ids, optionally one attribute
    (e.g. the region's) each."""
    t = _rows(cells, (4, 3), "cells", np.int64)
    a = _column(attributes, len(t), "attributes", np.float64)
    header = f"{len(t)} {t.shape[1]} {0 if a is None else 1}"
    return _records(path, header, t + index_base, str, a, _num, index_base)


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
    header = f"{len(t)} {0 if m is None else 1}"
    return _records(path, header, t + index_base, str, m, lambda x: str(int(x)), index_base)


def _data_array(fh: IO[str], name: str, values: np.ndarray, vtk_type: str, comps: int = 1) -> None:
    fmt = _num if vtk_type.startswith("Float") else (lambda x: str(int(x)))
    ncomp = f' NumberOfComponents="{comps}"' if comps > 1 else ""
    fh.write(f'        <DataArray type="{vtk_type}" Name="{name}"{ncomp} format="ascii">\n')
    flat = values.reshape(-1)
    for k in range(0, len(flat), 12):
        fh.write("          " + " ".join(fmt(x) for x in flat[k : k + 12]) + "\n")
    fh.write("        </DataArray>\n")


VTK_TRIANGLE, VTK_TETRA = 5, 10


def write_vtu(
    path: str | Path,
    vertices: npt.ArrayLike,
    cells: npt.ArrayLike,
    *,
    triangles: npt.ArrayLike | None = None,
    cell_data: dict[str, Sequence[Any]] | None = None,
    point_data: dict[str, npt.ArrayLike] | None = None,
) -> Path:
    """VTK XML unstructured grid (ASCII) of a 3D or a 2D mesh.

    3D: (n, 3) ``vertices``, (m, 4) tetrahedra as ``cells``, then the optional (k, 3)
    ``triangles`` as a second block of cells. 2D: (n, 2) ``vertices`` (written at z = 0) and
    (m, 3) triangles as ``cells``. ``cell_data`` maps a name to (values for ``cells``, values
    for ``triangles`` or None); ``point_data`` a name to one value per vertex. Integer arrays
    are written as Int64, others as Float64 (round-trip exact).
    """
    v = _rows(vertices, (3, 2), "vertices", np.float64)
    t = _rows(cells, (4, 3) if v.shape[1] == 3 else 3, "cells", np.int64)
    if v.shape[1] == 2:
        v = np.column_stack([v, np.zeros(len(v))])
    tri = _rows(np.zeros((0, 3)) if triangles is None else triangles, 3, "triangles", np.int64)
    k = t.shape[1]
    conn = np.concatenate([t.reshape(-1), tri.reshape(-1)])
    offsets = np.concatenate(
        [k * np.arange(1, len(t) + 1), k * len(t) + 3 * np.arange(1, len(tri) + 1)]
    )
    types = np.concatenate(
        [np.full(len(t), VTK_TETRA if k == 4 else VTK_TRIANGLE), np.full(len(tri), VTK_TRIANGLE)]
    )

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
            for name, (on_cells, on_tris) in cell_data.items():
                a, b = np.asarray(on_cells), np.asarray([] if on_tris is None else on_tris)
                if len(a) != len(t) or (len(tri) and len(b) != len(tri)):
                    raise ValueError(
                        f"cell data {name!r} must have one value per cell and triangle"
                    )
                both = np.concatenate([a, b.astype(a.dtype)]) if len(tri) else a
                _data_array(fh, name, both, kind(a))
            fh.write("      </CellData>\n")
        fh.write("    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n")
    return Path(path)


def exact_point_data(result: Any) -> dict[str, np.ndarray]:
    """The exact definitions of a mesh result's vertices, as ``.vtu`` point data.

    ``exact_a``, ``exact_b`` (input vertex ids) and ``exact_s``: a segment point is exactly
    ``P[a] + s (P[b] - P[a])``; in 3D also ``exact_o``, ``exact_p``, ``exact_q`` (input vertex
    ids) and ``exact_u``, ``exact_v``: a facet point is exactly ``P[o] + u (P[p] - P[o]) + v
    (P[q] - P[o])``. ``P`` are the input vertices, which are the first vertices of the mesh
    with the same ids; ids are -1 (and parameters 0) for a vertex that is exactly its
    coordinates. ``harness check`` reads them and decides on the exact positions.
    """
    kind = np.asarray(result.vertex_kind)
    seg = kind == 1
    ab = np.where(seg[:, None], np.asarray(result.vertex_segment_ab), -1).astype(np.int64)
    out = {
        "exact_a": ab[:, 0],
        "exact_b": ab[:, 1],
        "exact_s": np.where(seg, np.asarray(result.vertex_segment_s, dtype=np.float64), 0.0),
    }
    if hasattr(result, "vertex_face_frame"):
        face = kind == 2
        opq = np.where(face[:, None], np.asarray(result.vertex_face_frame), -1).astype(np.int64)
        uv = np.where(face[:, None], np.asarray(result.vertex_face_uv, dtype=np.float64), 0.0)
        out |= {"exact_o": opq[:, 0], "exact_p": opq[:, 1], "exact_q": opq[:, 2],
                "exact_u": uv[:, 0], "exact_v": uv[:, 1]}  # fmt: skip
    return out


def write_mesh3d(
    result: Any,
    path_prefix: str | Path,
    *,
    formats: Sequence[str] = FORMATS,
    index_base: int = 0,
    attributes: bool | None = None,
) -> list[Path]:
    """Write a :class:`incremesh.Mesh3DResult` as ``PREFIX.node``, ``.ele``, ``.face``
    (boundary triangles with their facets' markers) and ``.vtu`` (with
    :func:`exact_point_data`); ``formats`` selects among them. The ``.ele`` has the region
    attribute column when ``attributes`` is True, or, when it is None, when the input had
    regions. Returns the paths written."""
    unknown = sorted(set(formats) - set(FORMATS))
    if unknown:
        raise ValueError(f"write_mesh3d: unknown format(s) {unknown}; known: {list(FORMATS)}")
    prefix = str(path_prefix)
    out: list[Path] = []
    if attributes is None:
        attributes = bool(len(result.tet_region) and np.max(result.tet_region) > 0)
    if "node" in formats:
        out.append(write_node(prefix + ".node", result.vertices, index_base=index_base))
    if "ele" in formats:
        out.append(
            write_ele(
                prefix + ".ele",
                result.tetrahedra,
                attributes=result.tet_attribute if attributes else None,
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
                point_data={
                    "vertex_kind": np.asarray(result.vertex_kind, dtype=np.int64),
                    **exact_point_data(result),
                },
            )
        )
    return out
