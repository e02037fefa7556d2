"""Wavefront OBJ reader, our own: meshio's OBJ reader fails on line continuations (``\\``,
used by Rhino exports such as ``trimesh__wallhole.obj``), measured in tests/test_io_meshio.py.

Reads ``v x y z [w]`` (w must be 1 or absent: rational vertices are rejected), ``f`` with
``v``, ``v/vt``, ``v//vn``, ``v/vt/vn`` corners and negative (relative) indices, ``l``
polylines (become input segments), ``g``/``o`` groups (the group index is the facet marker).
Other statements (``vt``, ``vn``, ``usemtl``, ``s``, ``mtllib`` ...) are ignored.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from harness.io._text import Lines, read_text
from harness.io.surface import SurfaceData


def read_obj(path: str | Path) -> SurfaceData:
    path = Path(path)
    lines = Lines(_keep_line_numbers(read_text(path)), str(path))
    verts: list[list[float]] = []
    faces: list[np.ndarray] = []
    markers: list[int] = []
    face_lines: list[int] = []
    segs: list[tuple[int, int]] = []
    group = 0
    seen_group = False
    while not lines.at_end():
        t = lines.next("statement")
        key = t[0]
        if key == "v":
            lines.need(t, 4, "vertex")
            xyz = [lines.float(t[k], f"vertex {len(verts)} coordinate {k - 1}") for k in (1, 2, 3)]
            if len(t) > 4:
                w = lines.float(t[4], f"vertex {len(verts)} weight")
                if w != 1.0 and len(t) == 5:
                    raise lines.error(f"vertex {len(verts)}: homogeneous weight {w} != 1 "
                                      "is not supported")
            verts.append(xyz)
        elif key in ("f", "fo", "l"):
            idx = []
            for j, c in enumerate(t[1:]):
                head = c.split("/")[0]
                v = lines.int(head, f"{key} corner {j}")
                n = len(verts)
                v = v - 1 if v > 0 else n + v
                if not 0 <= v < n:
                    raise lines.error(f"{key} corner {j}: vertex index {head} out of range "
                                      f"(only {n} vertices so far)")
                idx.append(v)
            if key == "l":
                if len(idx) < 2:
                    raise lines.error("polyline with fewer than 2 vertices")
                segs.extend(zip(idx[:-1], idx[1:]))
            else:
                if len(idx) < 3:
                    raise lines.error(f"face with {len(idx)} corners (need at least 3)")
                faces.append(np.asarray(idx, dtype=np.int64))
                markers.append(group)
                face_lines.append(lines.line)
        elif key in ("g", "o"):
            if seen_group:
                group += 1
            seen_group = True
    return SurfaceData(vertices=np.asarray(verts, dtype=np.float64).reshape(-1, 3), faces=faces,
                       markers=np.asarray(markers, dtype=np.int64), path=str(path), fmt="obj",
                       face_lines=face_lines,
                       segments=np.asarray(segs, dtype=np.int64).reshape(-1, 2))


def _keep_line_numbers(text: str) -> str:
    """Join ``\\``-continued lines but pad with empty lines so later line numbers stay right."""
    out: list[str] = []
    pending = ""
    extra = 0
    for raw in text.splitlines():
        if raw.rstrip().endswith("\\"):
            pending += raw.rstrip()[:-1] + " "
            extra += 1
            continue
        out.append(pending + raw)
        out.extend([""] * extra)
        pending, extra = "", 0
    if pending:
        out.append(pending)
    return "\n".join(out)
