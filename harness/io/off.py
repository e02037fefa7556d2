"""OFF reader and writer (our own: meshio's OFF reader accepts triangles only and calls
``sys.exit`` on anything else, measured in tests/test_io_meshio.py).

Reads ``OFF``, ``NOFF`` (per-vertex normals), ``COFF``/``CNOFF``/``STOFF`` variants (extra
per-vertex values are ignored), counts on the magic line (``OFF 836 1696 0``), a non-zero edge
count, polygonal faces of any size, trailing colour values on face lines, ``#`` comments.
Binary OFF and 4D OFF are rejected with :class:`UnsupportedFormatError`.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from harness.errors import UnsupportedFormatError
from harness.io._atomic import atomic_writer
from harness.io._text import Lines, read_text
from harness.io.surface import SurfaceData
from harness.plc import PLC

_MAGIC = re.compile(r"^(ST)?(C)?(N)?(4)?(n)?OFF$")


def read_off(path: str | Path) -> SurfaceData:
    path = Path(path)
    lines = Lines(read_text(path), str(path))
    toks = lines.next("OFF header")
    m = _MAGIC.match(toks[0])
    if m is None:
        raise lines.error(f"not an OFF file: header {toks[0]!r}")
    if m.group(4) or m.group(5):
        raise UnsupportedFormatError(f"{toks[0]} (4D / nD OFF) is not supported",
                                     str(path), lines.line)
    rest = toks[1:]
    if rest and rest[0].upper() == "BINARY":
        raise UnsupportedFormatError("binary OFF is not supported", str(path), lines.line)
    if len(rest) < 2:
        rest = lines.next("OFF counts")
        lines.need(rest, 2, "OFF counts")
    nv = lines.count(rest[0], "number of vertices")
    nf = lines.count(rest[1], "number of faces")
    verts = np.empty((nv, 3))
    for i in range(nv):
        t = lines.next(f"vertex {i}")
        lines.need(t, 3, f"vertex {i}")
        verts[i] = [lines.float(t[k], f"vertex {i} coordinate {k}") for k in range(3)]
    faces: list[np.ndarray] = []
    face_lines: list[int] = []
    for f in range(nf):
        t = lines.next(f"face {f}")
        k = lines.count(t[0], f"face {f} number of corners")
        lines.need(t, 1 + k, f"face {f}")
        idx = [lines.int(t[1 + j], f"face {f} corner {j}") for j in range(k)]
        for v in idx:
            if not 0 <= v < nv:
                raise lines.error(f"face {f}: vertex index {v} out of range [0,{nv - 1}]")
        faces.append(np.asarray(idx, dtype=np.int64))
        face_lines.append(lines.line)
    return SurfaceData(vertices=verts, faces=faces, path=str(path), fmt="off",
                       face_lines=face_lines)


def write_off(plc: PLC, path: str | Path) -> None:
    """A 3D PLC whose facets are single polygons, as OFF (every float round-trip exact)."""
    from harness.errors import WriteError

    if plc.dim != 3:
        raise WriteError(f"{path}: OFF holds 3D surfaces only")
    rows = ["OFF", f"{plc.n_vertices} {len(plc.facets)} 0"]
    rows += [" ".join(repr(float(x)) for x in v) for v in plc.vertices]
    for i, f in enumerate(plc.facets):
        if len(f.polygons) != 1 or len(np.asarray(f.holes).reshape(-1, 3)):
            raise WriteError(f"{path}: facet {i} has several polygons or holes; OFF cannot "
                             "hold it (write .poly instead)")
        p = f.polygons[0]
        rows.append(" ".join([str(len(p))] + [str(int(v)) for v in p]))
    with atomic_writer(path) as fh:
        fh.write("\n".join(rows) + "\n")
