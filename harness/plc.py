"""The input model: a piecewise linear complex/system (Definition 2.1 of the paper), 2D or 3D.

This module owns the *data* of an input; reading files is :mod:`harness.io`, exact validation
is :mod:`harness.validate`. Everything here is plain numpy and dataclasses, so the harness,
the comparators and the library's bindings can all exchange it.

Conventions
-----------
- ``vertices`` is an (n, dim) float64 array; every other element refers to vertices by index.
- ``segments`` (input edges) is a (k, 2) int64 array. In 2D these are the PSLG's segments; in
  3D they are edges that must appear in the mesh beyond the facets' own boundary edges
  (the edges of facets are derived from the facets, see :meth:`PLC.facet_edges`).
- A 3D ``Facet`` is TetGen's facet: a list of polygons (vertex-index loops; a polygon of two
  vertices is an edge inside the facet, of one vertex an isolated vertex of the facet) plus hole
  points lying in the facet's plane. All polygons of one facet are coplanar.
- ``holes`` are points inside volumes (3D) or areas (2D) to be carved out; ``regions`` carry an
  attribute and a maximum cell size (area in 2D, volume in 3D).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class Facet:
    polygons: list[np.ndarray]  # each a 1-D int64 array of vertex ids (a closed loop if len >= 3)
    holes: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))  # (h, 3) points in the plane
    marker: int = 0


@dataclass
class Region:
    point: np.ndarray  # (dim,) a point inside the region
    attribute: float = 0.0
    max_size: float | None = None  # maximum area (2D) / volume (3D); None = unbounded


@dataclass
class PLC:
    dim: int
    vertices: np.ndarray  # (n, dim) float64
    segments: np.ndarray = field(default_factory=lambda: np.zeros((0, 2), dtype=np.int64))
    facets: list[Facet] = field(default_factory=list)  # 3D only
    holes: np.ndarray | None = None  # (h, dim)
    regions: list[Region] = field(default_factory=list)
    vertex_markers: np.ndarray | None = None  # (n,) int
    segment_markers: np.ndarray | None = None  # (k,) int
    name: str = ""

    def __post_init__(self) -> None:
        self.vertices = np.asarray(self.vertices, dtype=np.float64).reshape(-1, self.dim)
        self.segments = np.asarray(self.segments, dtype=np.int64).reshape(-1, 2)
        if self.holes is None:
            self.holes = np.zeros((0, self.dim))
        self.holes = np.asarray(self.holes, dtype=np.float64).reshape(-1, self.dim)

    @property
    def n_vertices(self) -> int:
        return int(self.vertices.shape[0])

    def facet_edges(self) -> np.ndarray:
        """All edges of all facet polygons (3D) as a sorted, de-duplicated (e, 2) array."""
        edges: list[tuple[int, int]] = []
        for f in self.facets:
            for poly in f.polygons:
                poly = np.asarray(poly, dtype=np.int64)
                if len(poly) == 2:
                    edges.append((int(poly[0]), int(poly[1])))
                elif len(poly) >= 3:
                    for i in range(len(poly)):
                        edges.append((int(poly[i]), int(poly[(i + 1) % len(poly)])))
        if not edges:
            return np.zeros((0, 2), dtype=np.int64)
        arr = np.sort(np.asarray(edges, dtype=np.int64), axis=1)
        return np.unique(arr, axis=0)

    def all_edges(self) -> np.ndarray:
        """Input segments plus facet edges, sorted and de-duplicated."""
        segs = np.sort(self.segments, axis=1) if len(self.segments) else self.segments
        both = np.concatenate([segs, self.facet_edges()]) if self.dim == 3 else segs
        if len(both) == 0:
            return np.zeros((0, 2), dtype=np.int64)
        return np.unique(both, axis=0)
