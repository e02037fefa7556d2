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
from typing import Any

import numpy as np


@dataclass
class Facet:
    polygons: list[np.ndarray]  # each a 1-D int64 array of vertex ids (a closed loop if len >= 3)
    holes: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))  # (h, 3) points in the plane
    marker: int = 0

    def edges(self) -> list[tuple[int, int]]:
        """The edges of the facet's polygons as (min, max) vertex-id pairs (a 2-vertex polygon
        is one edge, a loop of k >= 3 vertices k edges; repeats kept)."""
        out: list[tuple[int, int]] = []
        for poly in self.polygons:
            p = [int(v) for v in np.asarray(poly, dtype=np.int64).ravel()]
            if len(p) == 2:
                out.append((min(p), max(p)))
            elif len(p) >= 3:
                out += [(min(a, b), max(a, b)) for a, b in zip(p, p[1:] + p[:1])]
        return out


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
    # Added by harness.io: per-vertex attributes (Triangle/TetGen), shape (n, a); None = none.
    vertex_attributes: np.ndarray | None = None
    # Reader provenance: source path, format, and e.g. the vertex map of a weld
    # (``info["vertex_map"][i]`` = new index of original vertex i when merge_duplicates=True).
    info: dict[str, Any] = field(default_factory=dict)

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
        edges = [e for f in self.facets for e in f.edges()]
        if not edges:
            return np.zeros((0, 2), dtype=np.int64)
        return np.unique(np.asarray(edges, dtype=np.int64), axis=0)

    def all_edges(self) -> np.ndarray:
        """Input segments plus facet edges, sorted and de-duplicated."""
        segs = np.sort(self.segments, axis=1) if len(self.segments) else self.segments
        both = np.concatenate([segs, self.facet_edges()]) if self.dim == 3 else segs
        if len(both) == 0:
            return np.zeros((0, 2), dtype=np.int64)
        return np.unique(both, axis=0)

    def same_model(self, other: PLC) -> bool:
        """True if ``other`` describes exactly the same model (coordinates bit for bit).

        Compares dim, vertices, segments, facets (polygons, holes, markers), holes, regions and
        the optional marker/attribute arrays (None and all-zero markers are treated as equal).
        ``name`` and ``info`` are provenance and are not compared.
        """
        return not self.differences(other)

    def differences(self, other: PLC) -> list[str]:
        """Human-readable list of the ways ``other`` differs from this model (empty if none)."""
        out: list[str] = []

        def arr_eq(a: np.ndarray | None, b: np.ndarray | None, zero_is_none: bool) -> bool:
            if zero_is_none:
                a = None if a is None or not np.any(a) else a
                b = None if b is None or not np.any(b) else b
            if a is None or b is None:
                return a is None and b is None
            a, b = np.asarray(a), np.asarray(b)
            return a.shape == b.shape and bool(np.array_equal(a, b))

        if self.dim != other.dim:
            return [f"dim {self.dim} != {other.dim}"]
        if not arr_eq(self.vertices, other.vertices, False):
            out.append("vertices differ")
        if not arr_eq(self.segments, other.segments, False):
            out.append("segments differ")
        if not arr_eq(self.holes, other.holes, False):
            out.append("holes differ")
        for nm in ("vertex_markers", "segment_markers"):
            if not arr_eq(getattr(self, nm), getattr(other, nm), True):
                out.append(f"{nm} differ")
        va, vb = self.vertex_attributes, other.vertex_attributes
        has_attrs = (va is not None and va.size) or (vb is not None and vb.size)
        if has_attrs and not arr_eq(va, vb, False):
            out.append("vertex_attributes differ")
        if len(self.facets) != len(other.facets):
            out.append(f"{len(self.facets)} facets != {len(other.facets)}")
        else:
            for i, (f, g) in enumerate(zip(self.facets, other.facets)):
                if f.marker != g.marker or len(f.polygons) != len(g.polygons):
                    out.append(f"facet {i} differs (marker or polygon count)")
                    continue
                if any(not np.array_equal(np.asarray(p), np.asarray(q))
                       for p, q in zip(f.polygons, g.polygons)):
                    out.append(f"facet {i} polygons differ")
                if not arr_eq(np.asarray(f.holes).reshape(-1, 3),
                              np.asarray(g.holes).reshape(-1, 3), False):
                    out.append(f"facet {i} holes differ")
        if len(self.regions) != len(other.regions):
            out.append(f"{len(self.regions)} regions != {len(other.regions)}")
        else:
            for i, (r, s) in enumerate(zip(self.regions, other.regions)):
                if (not np.array_equal(np.asarray(r.point), np.asarray(s.point))
                        or r.attribute != s.attribute or r.max_size != s.max_size):
                    out.append(f"region {i} differs")
        return out
