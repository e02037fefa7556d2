"""STL reader (ASCII and binary), our own so that the binary/ASCII decision is explicit.

A file is binary exactly when its size is ``84 + 50 * n`` with ``n`` the little-endian uint32 at
byte 80: this is right even for binary files whose 80-byte header starts with ``solid`` (common
in CAD exports; ``trimesh__octagonal_pocket.stl``, ``gmsh__lever.stl``). Otherwise the file
must be ASCII (``solid ... facet normal ... outer loop vertex x y z ... endloop endfacet ...
endsolid``; several solids per file are read, each solid's index becomes the facet marker).
STL has no shared vertices: corners are identified by exactly equal coordinates (float32 in
binary files, widened exactly to float64).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from harness.errors import ParseError
from harness.io.surface import SurfaceData, weld_exact

_BIN_DTYPE = np.dtype([("normal", "<f4", (3,)), ("v", "<f4", (3, 3)), ("attr", "<u2")])


def is_binary_stl(data: bytes) -> bool:
    if len(data) < 84:
        return False
    n = int.from_bytes(data[80:84], "little")
    return len(data) == 84 + 50 * n


def read_stl(path: str | Path) -> SurfaceData:
    path = Path(path)
    data = path.read_bytes()
    if is_binary_stl(data):
        rec = np.frombuffer(data, dtype=_BIN_DTYPE, offset=84)
        corners = rec["v"].astype(np.float64).reshape(-1, 3)
        markers = np.zeros(len(rec), dtype=np.int64)
        fmt = "stl-binary"
        tri_lines: list[int] | None = None
        polys = None
    else:
        corners_l, polys, markers_l, tri_lines = _read_ascii(data, str(path))
        corners = np.asarray(corners_l, dtype=np.float64).reshape(-1, 3)
        markers = np.asarray(markers_l, dtype=np.int64)
        fmt = "stl-ascii"
    verts, inverse = weld_exact(corners)
    if polys is None:
        faces = [row for row in inverse.reshape(-1, 3)]
    else:
        faces, k = [], 0
        for n in polys:
            faces.append(inverse[k:k + n])
            k += n
    return SurfaceData(vertices=verts, faces=faces, markers=markers, path=str(path), fmt=fmt,
                       face_lines=tri_lines)


def _read_ascii(data: bytes, path: str) -> tuple[list[float], list[int], list[int], list[int]]:
    try:
        text = data.decode("ascii")
    except UnicodeDecodeError:
        raise ParseError("neither a binary STL (size is not 84 + 50 n) nor ASCII text",
                         path) from None
    toks: list[tuple[int, str]] = []
    for no, line in enumerate(text.splitlines(), start=1):
        toks.extend((no, t) for t in line.split())
    if not toks or toks[0][1].lower() != "solid":
        raise ParseError("neither a binary STL (size is not 84 + 50 n) nor an ASCII STL "
                         "starting with 'solid'", path, 1)
    corners: list[float] = []
    polys: list[int] = []
    markers: list[int] = []
    lines_of: list[int] = []
    solid = -1
    i, n = 0, len(toks)

    def expect(word: str) -> None:
        nonlocal i
        if i >= n:
            raise ParseError(f"unexpected end of file, expected {word!r}", path,
                             toks[-1][0])
        if toks[i][1].lower() != word:
            raise ParseError(f"expected {word!r}, found {toks[i][1]!r}", path, toks[i][0])
        i += 1

    def number() -> float:
        nonlocal i
        if i >= n:
            raise ParseError("unexpected end of file, expected a number", path, toks[-1][0])
        no, t = toks[i]
        try:
            x = float(t)
        except ValueError:
            raise ParseError(f"{t!r} is not a number", path, no) from None
        if "_" in t:
            raise ParseError(f"{t!r} is not a number", path, no)
        i += 1
        return x

    while i < n:
        expect("solid")
        solid += 1
        # the solid's name: everything up to the first 'facet'/'endsolid' on later tokens
        start_line = toks[i - 1][0]
        while i < n and toks[i][0] == start_line:
            i += 1
        while True:
            if i >= n:
                raise ParseError("unexpected end of file, expected 'facet' or 'endsolid'",
                                 path, toks[-1][0])
            w = toks[i][1].lower()
            if w == "endsolid":
                end_line = toks[i][0]
                i += 1
                while i < n and toks[i][0] == end_line:
                    i += 1
                break
            line_no = toks[i][0]
            expect("facet")
            expect("normal")
            for _ in range(3):
                number()
            expect("outer")
            expect("loop")
            k = 0
            while i < n and toks[i][1].lower() == "vertex":
                i += 1
                for _ in range(3):
                    corners.append(number())  # non-finite values are validation's to report
                k += 1
            if k < 3:
                raise ParseError(f"facet with {k} vertices (need at least 3)", path, line_no)
            expect("endloop")
            expect("endfacet")
            polys.append(k)
            markers.append(solid)
            lines_of.append(line_no)
    return corners, polys, markers, lines_of
