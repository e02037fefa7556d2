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


_PLY_SIZES = {"char": 1, "uchar": 1, "int8": 1, "uint8": 1, "short": 2, "ushort": 2, "int16": 2,
              "uint16": 2, "int": 4, "uint": 4, "int32": 4, "uint32": 4, "float": 4,
              "float32": 4, "double": 8, "float64": 8}


def check_ply_header(path: Path) -> None:
    """Reject PLY headers meshio would hang or over-allocate on (it loops forever when
    ``end_header`` is missing): the header must end, name a known format and property types,
    and declare no more elements than the body can hold."""
    data = path.read_bytes()
    if not data.startswith(b"ply"):
        raise ParseError("not a PLY file (no 'ply' magic)", str(path), 1)
    k = data.find(b"end_header")
    if k < 0:
        raise ParseError("PLY header has no 'end_header'", str(path))
    nl = data.find(b"\n", k)
    body = data[nl + 1:] if nl >= 0 else b""
    try:
        head = data[:k].decode("ascii").splitlines()
    except UnicodeDecodeError:
        raise ParseError("PLY header is not ASCII", str(path)) from None
    fmt = None
    min_bytes = 0
    n_items = 0
    count = 0
    for no, line in enumerate(head, start=1):
        t = line.split()
        if not t or t[0] in ("ply", "comment", "obj_info"):
            continue
        if t[0] == "format":
            if len(t) < 2 or t[1] not in ("ascii", "binary_little_endian", "binary_big_endian"):
                raise ParseError(f"unknown PLY format {line!r}", str(path), no)
            fmt = t[1]
        elif t[0] == "element":
            if len(t) < 3 or not t[2].isdigit():
                raise ParseError(f"bad PLY element line {line!r}", str(path), no)
            count = int(t[2])
            n_items += count
        elif t[0] == "property":
            if len(t) >= 5 and t[1] == "list":
                if t[2] not in _PLY_SIZES or t[3] not in _PLY_SIZES:
                    raise ParseError(f"bad PLY list property {line!r}", str(path), no)
                min_bytes += count * _PLY_SIZES[t[2]]
            elif len(t) >= 3 and t[1] in _PLY_SIZES:
                min_bytes += count * _PLY_SIZES[t[1]]
            else:
                raise ParseError(f"bad PLY property {line!r}", str(path), no)
        else:
            raise ParseError(f"unknown PLY header keyword {t[0]!r}", str(path), no)
    if fmt is None:
        raise ParseError("PLY header has no format line", str(path))
    if fmt == "ascii":
        if n_items > len(body.split(b"\n")):
            raise ParseError(f"PLY header declares {n_items} element lines, the body has fewer",
                             str(path))
    elif min_bytes > len(body):
        raise ParseError(f"PLY header declares at least {min_bytes} bytes of data, the body has "
                         f"{len(body)}", str(path))


def _meshio_read(path: Path, fmt: str) -> Any:
    import meshio

    if fmt == "ply":
        check_ply_header(path)

    reader = {"ply": meshio.ply.read, "medit": meshio.medit.read}[fmt]
    try:
        with warnings.catch_warnings(), contextlib.redirect_stdout(io.StringIO()):
            warnings.simplefilter("ignore")
            return reader(str(path))
    except Exception as exc:  # noqa: BLE001 - meshio raises many types on bad files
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
