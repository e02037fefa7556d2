"""The library's named exceptions for bad input (one class per way an input can be bad).

Every class is a :class:`ValueError` subclass raised by :func:`incremesh.plc.analyze_plc` (and
by every mesher that validates its input through it), with a message naming the offending
features and their ids. Hierarchy::

    PLCError (ValueError)
      NonFiniteCoordinate      a coordinate is nan or infinite
      CoordinateOutOfRange     |x| > 2**100 (the predicates' proven range)
      BadIndex                 an element refers to a vertex that does not exist
      DuplicateVertex          two vertices with exactly equal coordinates
      ZeroLengthEdge           an edge from a vertex to itself
      DuplicateFeature
        DuplicateSegment       a segment given twice
        DuplicateFacet         two facets with the same vertex set
      DegenerateFacet          no polygons, < 3 distinct vertices, or all collinear
      NonPlanarFacet           a facet whose vertices are not exactly coplanar
      ImproperIntersection     two features meet other than in features both contain
        VertexOnFeature
          VertexInEdge         a vertex strictly inside an edge
          VertexInFacet        a vertex inside a facet that does not list it
        SegmentsIntersect      two input segments cross or overlap
        SegmentFacetIntersect  a segment crosses a facet, runs through it, or crosses its edge
        FacetsIntersect        two facets cross or overlap (or a facet crosses itself)
      EmptyDomain              the facets enclose no volume (mesh3d): an open surface, or
                               hole seeds in every part; a point set with no volume

Each exception carries ``status`` (the library's status name), ``element`` and ``other`` (the
ids the message names first) and ``features``: for the intersection errors the two features as
``(kind, id)`` pairs, kind one of ``"vertex"``, ``"segment"``, ``"facet"``.

The names used before this module existed (``NonFiniteError``, ``OutOfRangeError``,
``BadIndexError``, ``DuplicateVertexError``, ``ZeroLengthEdgeError``, ``DegenerateFacetError``,
``NonPlanarFacetError``, ``DuplicateFacetError``, ``DuplicateSegmentError``) are aliases of the classes above.
"""

from __future__ import annotations


class PLCError(ValueError):
    """An input the library cannot mesh; the message names the features involved."""

    status = ""

    def __init__(self, message: str, element: int = -1, other: int = -1,
                 features: tuple[tuple[str, int], ...] = ()) -> None:
        super().__init__(message)
        self.element = element
        self.other = other
        self.features = features


class NonFiniteCoordinate(PLCError):
    """A vertex coordinate is nan or infinite (the message names the vertex and coordinate)."""

    status = "non_finite"


class CoordinateOutOfRange(PLCError):
    """A vertex coordinate exceeds 2**100 in magnitude, the range in which the predicates'
    floating-point filters are proven."""

    status = "out_of_range"


class BadIndex(PLCError):
    """A segment or facet refers to a vertex index that does not exist."""

    status = "bad_index"


class DuplicateVertex(PLCError):
    """Two vertices have exactly equal coordinates (weld them, e.g. with
    ``harness.io.read(path, merge_duplicates=True)``)."""

    status = "duplicate_vertex"


class ZeroLengthEdge(PLCError):
    """A segment, or a side of a facet polygon, joins a vertex to itself."""

    status = "zero_length_edge"


class DuplicateFeature(PLCError):
    """The same feature is given twice."""


class DuplicateSegment(DuplicateFeature):
    """Two segments join the same two vertices."""

    status = "duplicate_segment"


class DuplicateFacet(DuplicateFeature):
    """Two facets have the same set of vertices."""

    status = "duplicate_facet"


class DegenerateFacet(PLCError):
    """A facet has no polygons, an empty polygon, fewer than three distinct vertices, or only
    collinear ones."""

    status = "degenerate_facet"


class NonPlanarFacet(PLCError):
    """A facet's vertices are not exactly coplanar; the message names the facet, the first
    vertex off the plane of its frame, and the exact ``orient3d`` sign.

    A facet from a file whose coordinates were rounded (OFF/STL/OBJ exports of planar
    polygons) is usually planar only to a few ulps. Split such facets into triangles (each
    exactly planar) with the harness's exact ear clipping, then validate the result::

        from harness.validate import validate
        report = validate(plc, split_nonplanar=True)  # raises on any other problem
        relations = incremesh.plc.analyze_plc(report.plc)

    ``split_nonplanar`` handles facets made of one loop and no hole points; the split model
    is ``report.plc`` (``report.split_facets`` maps each old facet to its triangles).
    """

    status = "non_planar_facet"


class ImproperIntersection(PLCError):
    """Two features meet other than in a vertex or edge both of them list (the PLC is not
    closed under intersection, Definition 2.1 of the paper)."""


class VertexOnFeature(ImproperIntersection):
    """A vertex lies inside an edge or a facet that does not list it."""


class VertexInEdge(VertexOnFeature):
    """A vertex lies strictly between the two ends of an edge (a T-junction)."""

    status = "vertex_in_edge"


class VertexInFacet(VertexOnFeature):
    """A vertex lies inside a facet that does not list it."""

    status = "vertex_in_facet"


class SegmentsIntersect(ImproperIntersection):
    """Two input segments cross at a point inside both, or overlap along a line."""

    status = "segments_intersect"


class SegmentFacetIntersect(ImproperIntersection):
    """A segment crosses a facet, runs through its interior between two of its vertices, or
    crosses or overlaps one of its edges."""

    status = "segment_facet_intersect"


class FacetsIntersect(ImproperIntersection):
    """Two facets intersect other than along vertices and edges both list: an edge of one
    crosses the other (or an edge of it), runs through its interior, or the two are coplanar
    and overlap. Also a facet whose own polygons cross."""

    status = "facets_intersect"


class EmptyDomain(PLCError):
    """The input encloses no volume, so :func:`incremesh.mesh3d` has no tetrahedron to return:
    the facets do not close (the message names an edge that lies on only one facet), every
    closed part holds a hole seed, or a point set without facets is flat. A PLC may have open
    or dangling facets inside a volume (they are meshed as internal facets); only an input
    with nothing inside raises this."""

    status = "empty_domain"


ERROR_BY_STATUS: dict[str, type[PLCError]] = {
    cls.status: cls
    for cls in (NonFiniteCoordinate, CoordinateOutOfRange, BadIndex, DuplicateVertex,
                ZeroLengthEdge, DuplicateSegment, DuplicateFacet, DegenerateFacet, NonPlanarFacet,
                VertexInEdge, VertexInFacet, SegmentsIntersect, SegmentFacetIntersect,
                FacetsIntersect, EmptyDomain)
}

# The names used before this module (kept working).
NonFiniteError = NonFiniteCoordinate
OutOfRangeError = CoordinateOutOfRange
BadIndexError = BadIndex
DuplicateVertexError = DuplicateVertex
ZeroLengthEdgeError = ZeroLengthEdge
DegenerateFacetError = DegenerateFacet
NonPlanarFacetError = NonPlanarFacet
DuplicateFacetError = DuplicateFacet
DuplicateSegmentError = DuplicateSegment

__all__ = [
    "ERROR_BY_STATUS",
    "BadIndex",
    "BadIndexError",
    "CoordinateOutOfRange",
    "DegenerateFacet",
    "DegenerateFacetError",
    "DuplicateFacet",
    "DuplicateFacetError",
    "DuplicateFeature",
    "DuplicateSegment",
    "DuplicateSegmentError",
    "DuplicateVertex",
    "DuplicateVertexError",
    "EmptyDomain",
    "FacetsIntersect",
    "ImproperIntersection",
    "NonFiniteCoordinate",
    "NonFiniteError",
    "NonPlanarFacet",
    "NonPlanarFacetError",
    "OutOfRangeError",
    "PLCError",
    "SegmentFacetIntersect",
    "SegmentsIntersect",
    "VertexInEdge",
    "VertexInFacet",
    "VertexOnFeature",
    "ZeroLengthEdge",
    "ZeroLengthEdgeError",
]
