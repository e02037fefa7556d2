"""The output model every engine's mesh is turned into before it is checked.

One dataclass for ours, TetGen's, CGAL's and Triangle's meshes, so that the checks in
:mod:`harness.checks` and the writers in :mod:`harness.io` see a single shape.

Exact positions: library output vertices are roundings of exact implicit points (segment
points ``A + t (B - A)``, face points ``O + u (P - O) + v (Q - O)``). When an engine reports
them, ``exact_vertices`` holds each vertex's exact coordinates as a tuple of
:class:`fractions.Fraction`; checks use it in preference to the rounded ``vertices``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

import numpy as np


@dataclass
class Mesh:
    vertices: np.ndarray  # (n, dim) float64, rounded positions
    cells: np.ndarray  # (m, dim + 1) int64: triangles (2D) or tetrahedra (3D)
    dim: int = 0  # 2 or 3; inferred from vertices when 0
    # Boundary/constraint elements, when the engine reports them:
    edges: np.ndarray | None = None  # (k, 2) subsegments (mesh edges on input segments)
    # (k,) the input feature each edge lies on: 2D, a plc.segments index; 3D, a plc.all_edges()
    # index (segments and facet edges).
    edge_markers: np.ndarray | None = None
    faces: np.ndarray | None = None  # (k, 3) 3D only: mesh triangles on input facets
    face_markers: np.ndarray | None = None  # (k,) id of the input facet each lies on
    cell_attributes: np.ndarray | None = None  # (m,) region attribute per cell
    # Exact positions, if known: list of tuples of Fractions (len n).
    exact_vertices: list[tuple[Fraction, ...]] | None = None
    # Per input facet, the facet's own 2D triangulation reported by the mesher (3D only):
    # facet id -> (k, 3) vertex-id triangles.
    facet_triangulations: dict[int, np.ndarray] | None = None
    engine: str = ""
    # Whatever else the engine reported (complete flag, stop reason, statistics, timings).
    info: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.vertices = np.asarray(self.vertices, dtype=np.float64)
        if self.dim == 0:
            self.dim = int(self.vertices.shape[1]) if self.vertices.ndim == 2 else 0
        self.cells = np.asarray(self.cells, dtype=np.int64).reshape(-1, self.dim + 1)

    def exact_point(self, i: int) -> tuple[Fraction, ...]:
        """The exact position of vertex ``i`` as Fractions (the rounded one if none is known)."""
        if self.exact_vertices is not None:
            return self.exact_vertices[i]
        return tuple(Fraction(float(x)) for x in self.vertices[i])
