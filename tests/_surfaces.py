"""Small hand-made surfaces shared by the tests of the readers, the merge and the CLI: the unit
cube (its six quads, each as two triangles) and a square ring of eight triangles (Figure 8's
face: an outer square, an inner one), with an OFF writer."""

from __future__ import annotations

CUBE_V = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)]
CUBE_QUADS = [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)]
CUBE_TRIS = [t for q in CUBE_QUADS for t in ((q[0], q[1], q[2]), (q[0], q[2], q[3]))]


def square_ring() -> tuple[list[tuple[float, float, float]], list[tuple[int, int, int]]]:
    """The ring between the squares [0, 4]^2 (vertices 0..3) and [1, 3]^2 (4..7) at z = 0."""
    v = [(0.0, 0.0, 0.0), (4.0, 0.0, 0.0), (4.0, 4.0, 0.0), (0.0, 4.0, 0.0),
         (1.0, 1.0, 0.0), (3.0, 1.0, 0.0), (3.0, 3.0, 0.0), (1.0, 3.0, 0.0)]
    tris = []
    for k in range(4):
        a, b, c, d = k, (k + 1) % 4, 4 + (k + 1) % 4, 4 + k
        tris += [(a, b, c), (a, c, d)]
    return v, tris


def off_text(v: list, faces: list) -> str:
    return (f"OFF\n{len(v)} {len(faces)} 0\n" + "".join(f"{x!r} {y!r} {z!r}\n" for x, y, z in v)
            + "".join(f"{len(f)} " + " ".join(map(str, f)) + "\n" for f in faces))
