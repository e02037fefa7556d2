"""PLY and Medit ``.mesh`` surfaces, read through meshio's format readers.

meshio reads both correctly on every corpus file (ASCII and binary PLY of both endians, Medit
with Triangles/Quadrilaterals/Tetrahedra and unknown keywords), cross-checked in
tests/test_io_meshio.py. We call the format modules directly (``meshio.ply.read``,
``meshio.medit.read``): the generic ``meshio.read`` calls ``sys.exit`` on failure. Any exception
meshio raises on a malformed file becomes a :class:`ParseError` naming the file; indices are
then checked here. Medit ``Edges`` (ridges) and volume cells are ignored: the surface is the
Triangles and Quadrilaterals sections, their reference numbers become facet markers.
"""

from __future__ import annotations

import contextlib
import io
import warnings
from pathlib import Path
from typing import Any

import numpy as np

from harness.errors import ParseError, UnsupportedFormatError
from harness.io.surface import SurfaceData

_SURFACE_TYPES = ("triangle", "quad", "polygon")


def _meshio_read(path: Path, fmt: str) -> Any:
    import meshio

    reader = {"ply": meshio.ply.read, "medit": meshio.medit.read}[fmt]
    try:
        with warnings.catch_warnings(), contextlib.redirect_stdout(io.StringIO()):
            warnings.simplefilter("ignore")
            return reader(str(path))
    except (KeyboardInterrupt, SystemExit):
        raise
    except BaseException as exc:  # noqa: BLE001 - meshio raises many types on bad files
        msg = str(exc).strip().splitlines()[0][:200] if str(exc).strip() else ""
        raise ParseError(f"malformed {fmt} file (meshio: {type(exc).__name__}: {msg})",
                         str(path)) from None


def read_meshio_surface(path: str | Path, fmt: str) -> SurfaceData:
    path = Path(path)
    m = _meshio_read(path, fmt)
    pts = np.asarray(m.points)
    if pts.ndim != 2 or pts.shape[1] not in (2, 3):
        raise ParseError(f"vertex array of shape {pts.shape} is not 2D/3D points", str(path))
    if pts.shape[1] == 2:
        raise UnsupportedFormatError("2D surface meshes are not PLC inputs (use a .poly)",
                                     str(path))
    try:
        pts = pts.astype(np.float64)
    except (TypeError, ValueError):
        raise ParseError("vertex coordinates are not numbers", str(path)) from None
    faces: list[np.ndarray] = []
    markers: list[int] = []
    refs = m.cell_data.get("medit:ref") if fmt == "medit" else None
    for bi, block in enumerate(m.cells):
        if block.type not in _SURFACE_TYPES:
            continue
        data = block.data
        rows = list(data) if not isinstance(data, np.ndarray) or data.dtype == object \
            else list(np.asarray(data))
        ref = None if refs is None else np.asarray(refs[bi])
        for k, row in enumerate(rows):
            try:
                r = np.asarray(row, dtype=np.int64).reshape(-1)
            except (TypeError, ValueError):
                raise ParseError(f"{block.type} {k}: non-integer vertex indices",
                                 str(path)) from None
            faces.append(r)
            markers.append(int(ref[k]) if ref is not None and k < len(ref) else 0)
    n = len(pts)
    for k, f in enumerate(faces):
        if len(f) < 3:
            raise ParseError(f"face {k}: {len(f)} corners (need at least 3)", str(path))
        bad = f[(f < 0) | (f >= n)]
        if len(bad):
            raise ParseError(f"face {k}: vertex index {int(bad[0])} out of range [0,{n - 1}]",
                             str(path))
    return SurfaceData(vertices=pts, faces=faces, markers=np.asarray(markers, dtype=np.int64),
                       path=str(path), fmt=fmt)
