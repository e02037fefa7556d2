"""The library's own exact input checks and containment relations (``src_cpp/plc/``).

:func:`analyze_plc` checks a piecewise linear complex with the library's predicates and
returns the relations the meshers use: every edge (input segment or facet edge) with the
facets it bounds, per vertex its edges and facets, the containing dimension of each input
vertex (Definition 2.2: 0, input vertices being polytopes of dimension 0), and per facet the
three input vertices of its exact frame (the face points of that facet are defined on it).

A problem raises a named :class:`PLCError` subclass whose message names the element(s).
The harness validates independently and more completely (``harness.validate``: also
improper intersections, closed boundaries, input angles); this is the library's door.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from incremesh import _core


class PLCError(ValueError):
    """An input the library cannot mesh; ``element``/``other`` name the ids involved."""

    def __init__(self, message: str, element: int = -1, other: int = -1) -> None:
        super().__init__(message)
        self.element = element
        self.other = other


class NonFiniteError(PLCError):
    pass


class OutOfRangeError(PLCError):
    pass


class BadIndexError(PLCError):
    pass


class DuplicateVertexError(PLCError):
    pass


class ZeroLengthEdgeError(PLCError):
    pass


class DegenerateFacetError(PLCError):
    pass


class NonPlanarFacetError(PLCError):
    pass


_ERRORS: dict[str, type[PLCError]] = {
    "non_finite": NonFiniteError,
    "out_of_range": OutOfRangeError,
    "bad_index": BadIndexError,
    "duplicate_vertex": DuplicateVertexError,
    "zero_length_edge": ZeroLengthEdgeError,
    "degenerate_facet": DegenerateFacetError,
    "non_planar_facet": NonPlanarFacetError,
}


@dataclass
class PLCRelations:
    frames: np.ndarray  # (f, 3) vertex ids of each facet's exact frame
    edges: np.ndarray  # (e, 2) sorted vertex pairs
    edge_segment: np.ndarray  # (e,) input segment id or -1
    edge_facets: list[list[int]]  # facets bounded by each edge
    vertex_edges: list[list[int]]
    vertex_facets: list[list[int]]
    containing_dim: np.ndarray  # (n,)


def analyze_plc(vertices: Any, segments: Any = None,
                facets: Sequence[Sequence[Sequence[int]]] | None = None) -> PLCRelations:
    """Check a PLC exactly and compute its relations.

    ``vertices`` (n, 2) or (n, 3); ``segments`` (k, 2) vertex ids; ``facets`` (3D) a list of
    facets, each a list of polygons (vertex-id loops; 2 ids: an edge in the facet; 1: a point).
    Accepts a :class:`harness.plc.PLC` as the only argument too.
    """
    if hasattr(vertices, "vertices") and hasattr(vertices, "facets"):
        plc = vertices
        vertices, segments = plc.vertices, plc.segments
        facets = [[list(map(int, p)) for p in f.polygons] for f in plc.facets]
    V = np.ascontiguousarray(vertices, dtype=np.float64)
    S = np.zeros((0, 2), np.int64) if segments is None else np.asarray(segments, dtype=np.int64).reshape(-1, 2)
    F = [[list(map(int, p)) for p in f] for f in (facets or [])]
    r = _core.analyze_plc(V, S, F)
    if r["status"] != "ok":
        raise _ERRORS[r["status"]](r["message"], r["element"], r["other"])
    return PLCRelations(
        frames=np.asarray(r["frames"]), edges=np.asarray(r["edges"]), edge_segment=np.asarray(r["edge_segment"]),
        edge_facets=r["edge_facets"], vertex_edges=r["vertex_edges"], vertex_facets=r["vertex_facets"],
        containing_dim=np.asarray(r["containing_dim"], dtype=np.int8),
    )


__all__ = [
    "BadIndexError", "DegenerateFacetError", "DuplicateVertexError", "NonFiniteError", "NonPlanarFacetError",
    "OutOfRangeError", "PLCError", "PLCRelations", "ZeroLengthEdgeError", "analyze_plc",
]
