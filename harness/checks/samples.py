"""Small exact meshes and their PLCs, for testing the checks (and as known-good references).

Owns: dyadic grid meshes that are exactly Delaunay (every square / cube split the same way,
all its corners cocircular / cospherical, no other vertex inside) and the matching PLCs:

- :func:`square_grid` - the k x k grid of unit squares scaled to ``size``, two triangles each;
- :func:`cube_grid` - the k x k x k grid of cubes, six tetrahedra each (Kuhn's subdivision
  along the main diagonal, so neighbouring cubes' faces match);
- :func:`square_plc` / :func:`cube_plc` - the PSLG / PLC of the square / box.
"""

from __future__ import annotations

import itertools

import numpy as np

from ..mesh import Mesh
from ..plc import PLC, Facet
from .bulk import exact_frame, orient2d_dets, orient3d_dets, signs

__all__ = ["cube_grid", "cube_plc", "delaunay_mesh", "orient_cells", "square_grid", "square_plc"]


def square_grid(k: int = 1, size: float = 1.0) -> Mesh:
    """(k+1)^2 vertices, 2 k^2 counterclockwise triangles covering [0, size]^2."""
    h = size / k
    idx = {}
    verts = []
    for i in range(k + 1):
        for j in range(k + 1):
            idx[i, j] = len(verts)
            verts.append((i * h, j * h))
    tris = []
    for i in range(k):
        for j in range(k):
            a, b, c, d = idx[i, j], idx[i + 1, j], idx[i + 1, j + 1], idx[i, j + 1]
            tris += [(a, b, c), (a, c, d)]
    return Mesh(np.asarray(verts, float), np.asarray(tris, np.int64), engine="samples")


def square_plc(size: float = 1.0, k: int = 1) -> PLC:
    """The square [0, size]^2 as a PSLG, each side split into k segments (grid vertices)."""
    h = size / k
    ring = (
        [(i * h, 0.0) for i in range(k)]
        + [(size, j * h) for j in range(k)]
        + [(size - i * h, size) for i in range(k)]
        + [(0.0, size - j * h) for j in range(k)]
    )
    n = len(ring)
    segs = [(i, (i + 1) % n) for i in range(n)]
    return PLC(dim=2, vertices=np.asarray(ring, float), segments=np.asarray(segs), name="square")


# Kuhn's six tetrahedra of the unit cube, as paths 000 -> 111 through the corners
# (one per permutation of the axes); corner index = 4x + 2y + z.
def _kuhn() -> list[tuple[int, int, int, int]]:
    out = []
    for perm in itertools.permutations(range(3)):
        p = [0, 0, 0]
        path = [0]
        for ax in perm:
            p[ax] = 1
            path.append(4 * p[0] + 2 * p[1] + p[2])
        out.append(tuple(path))
    return out


def cube_grid(k: int = 1, size: float = 1.0) -> Mesh:
    """(k+1)^3 vertices, 6 k^3 positively oriented tetrahedra covering [0, size]^3."""
    h = size / k
    idx = {}
    verts = []
    for i, j, l in itertools.product(range(k + 1), repeat=3):
        idx[i, j, l] = len(verts)
        verts.append((i * h, j * h, l * h))
    V = np.asarray(verts, float)
    tets = []
    for i, j, l in itertools.product(range(k), repeat=3):
        corner = [idx[i + (c >> 2 & 1), j + (c >> 1 & 1), l + (c & 1)] for c in range(8)]
        for path in _kuhn():
            tets.append([corner[c] for c in path])
    T = np.asarray(tets, np.int64)
    a = V[T[:, 0]]
    det = np.einsum("ij,ij->i", V[T[:, 1]] - a, np.cross(V[T[:, 2]] - a, V[T[:, 3]] - a))
    flip = det < 0  # well-shaped tets: far from zero (validity re-checks exactly)
    T[flip, 0], T[flip, 1] = T[flip, 1], T[flip, 0].copy()
    return Mesh(V, T, engine="samples")


def cube_plc(size: float = 1.0) -> PLC:
    """The cube [0, size]^3 as a PLC: 8 vertices (index 4x + 2y + z) and 6 square facets."""
    V = np.asarray([(x, y, z) for x in (0, size) for y in (0, size) for z in (0, size)], float)
    quads = [[0, 1, 3, 2], [4, 5, 7, 6], [0, 1, 5, 4], [2, 3, 7, 6], [0, 2, 6, 4], [1, 3, 7, 5]]
    return PLC(dim=3, vertices=V, facets=[Facet([np.asarray(q)]) for q in quads], name="cube")


def orient_cells(vertices: np.ndarray, cells: np.ndarray) -> np.ndarray:
    """``cells`` with the first two vertices swapped where the exact orientation is negative."""
    V = np.asarray(vertices, dtype=np.float64)
    C = np.array(cells, dtype=np.int64)
    (P,) = exact_frame(V, dim=V.shape[1])
    cols = [C[:, i] for i in range(C.shape[1])]
    det = orient2d_dets(P.ints, *cols) if V.shape[1] == 2 else orient3d_dets(P.ints, *cols)
    neg = signs(det) < 0
    C[neg, 0], C[neg, 1] = C[neg, 1], C[neg, 0].copy()
    return C


def delaunay_mesh(points: np.ndarray) -> Mesh:
    """scipy's (Qhull's) Delaunay triangulation of ``points``, positively oriented (exactly).

    Qhull decides in floating point: use it on points in general position (it is a source of
    test meshes here, the checks are what decide)."""
    from scipy.spatial import Delaunay

    P = np.asarray(points, dtype=np.float64)
    return Mesh(P, orient_cells(P, Delaunay(P).simplices), engine="scipy")
