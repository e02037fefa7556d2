"""The output model every engine's mesh is turned into before it is checked.

One dataclass for ours, TetGen's, CGAL's and Triangle's meshes, so that the checks in
:mod:`harness.checks` and the writers in :mod:`harness.io` see a single shape.

Exact positions: library output vertices are roundings of exact implicit points (segment
points ``A + t (B - A)``, face points ``O + u (P - O) + v (Q - O)``). When an engine reports
them, ``exact_vertices`` holds each vertex's exact coordinates as a tuple of
:class:`fractions.Fraction`; checks use it in preference to the rounded ``vertices``.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

import numpy as np


class ExactDefinitions(Sequence):
    """The exact positions of a library result's vertices, kept as their definitions (input
    vertex ids and double parameters, a few numbers per vertex) and turned into Fractions on
    first use, all at once, then kept. Pickling sends the definitions only: a run that no
    check reads (an incomplete one) costs nothing for its million vertices.

    Vertex i is ``a + s (b - a)`` when ``seg[i] >= 0`` (``ab[i]`` input vertex ids, ``s[i]``),
    else ``o + u (p - o) + v (q - o)`` when ``face[i] >= 0`` (``frame[i]``, ``uv[i]``), else
    exactly its doubles ``rounded[i]``; ``base`` holds the input vertices' doubles."""

    def __init__(self, base: np.ndarray, rounded: np.ndarray, seg: np.ndarray, ab: np.ndarray,
                 s: np.ndarray, face: np.ndarray | None = None, frame: np.ndarray | None = None,
                 uv: np.ndarray | None = None) -> None:
        self.base, self.rounded = np.asarray(base, np.float64), np.asarray(rounded, np.float64)
        self.seg, self.ab, self.s = seg, ab, s
        self.face, self.frame, self.uv = face, frame, uv
        self._points: list[tuple[Fraction, ...]] | None = None

    def __len__(self) -> int:
        return len(self.rounded)

    def __getitem__(self, i: Any) -> Any:
        return self.points()[i]

    def __iter__(self) -> Iterator[tuple[Fraction, ...]]:
        return iter(self.points())

    def __getstate__(self) -> dict[str, Any]:
        return {k: v for k, v in self.__dict__.items() if k != "_points"}

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__dict__.update(state)
        self._points = None

    def points(self) -> list[tuple[Fraction, ...]]:
        if self._points is None:
            dim = self.rounded.shape[1] if self.rounded.ndim == 2 else self.base.shape[1]
            P = [tuple(Fraction(float(x)) for x in p) for p in self.base]
            out: list[tuple[Fraction, ...]] = []
            seg, ab, s = self.seg, self.ab, self.s
            face, frame, uv = self.face, self.frame, self.uv
            for i in range(len(self.rounded)):
                if seg[i] >= 0:
                    a, b = P[int(ab[i, 0])], P[int(ab[i, 1])]
                    si = Fraction(float(s[i]))
                    out.append(tuple(a[k] + si * (b[k] - a[k]) for k in range(dim)))
                elif face is not None and face[i] >= 0:
                    o, p, q = (P[int(j)] for j in frame[i])
                    u, v = Fraction(float(uv[i, 0])), Fraction(float(uv[i, 1]))
                    out.append(tuple(o[k] + u * (p[k] - o[k]) + v * (q[k] - o[k])
                                     for k in range(dim)))
                else:
                    out.append(tuple(Fraction(float(x)) for x in self.rounded[i]))
            self._points = out
        return self._points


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
    # Exact positions, if known: a sequence of tuples of Fractions (len n), e.g. a list or
    # an ExactDefinitions.
    exact_vertices: Sequence[tuple[Fraction, ...]] | None = None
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
