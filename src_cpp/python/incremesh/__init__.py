"""incremesh: exact, fully incremental Delaunay refinement meshing (Miller, Pav, Walkington 2002).

The compiled core lives in :mod:`incremesh._core`; this package is its thin Python face.

- :mod:`incremesh.predicates` -- exact geometric predicates (orient2d, orient3d, incircle,
  insphere, encroachment tests) on input points and exact implicit points.
- :class:`SegmentPoint`, :class:`FacePoint` -- Steiner points that lie exactly on their segment
  or face.
- :mod:`incremesh.constructions` -- midpoints and circumcentres with error bounds.
- :func:`delaunay2d`, :func:`delaunay3d`, :func:`triangulate_in_plane` -- exact Delaunay kernels.
- :func:`mesh2d` -- the 2D quality mesher (Section 3 of the paper).
- :func:`mesh3d` -- the 3D quality mesher (Section 4 of the paper); :mod:`incremesh.io3d` writes
  its meshes (TetGen's .node/.ele/.face, VTK .vtu).
- :mod:`incremesh.plc` -- the library's exact input checks (improper intersections included),
  containment relations and the Theorem 5.2 classification of the input angles.
- :mod:`incremesh.errors` -- the named exceptions for bad input (all ``ValueError``), also
  importable from ``incremesh`` itself.
"""

from incremesh import errors, io3d, plc, predicates
from incremesh._core import FacePoint, SegmentPoint
from incremesh.constructions import circumcenter, facet_circumcenter, segment_midpoint
from incremesh.delaunay2d import delaunay2d, triangulate_in_plane
from incremesh.delaunay3d import delaunay3d
from incremesh.errors import (
    BadIndex,
    CoordinateOutOfRange,
    DegenerateFacet,
    DuplicateFacet,
    DuplicateFeature,
    DuplicateSegment,
    DuplicateVertex,
    EmptyDomain,
    FacetsIntersect,
    ImproperIntersection,
    NonFiniteCoordinate,
    NonPlanarFacet,
    PLCError,
    SegmentFacetIntersect,
    SegmentsIntersect,
    VertexInEdge,
    VertexInFacet,
    VertexOnFeature,
    ZeroLengthEdge,
)
from incremesh.mesh2d import Mesh2DResult, mesh2d
from incremesh.mesh3d import Mesh3DResult, mesh3d

__version__ = "0.1.0"

__all__ = [
    "BadIndex",
    "CoordinateOutOfRange",
    "DegenerateFacet",
    "DuplicateFacet",
    "DuplicateFeature",
    "DuplicateSegment",
    "DuplicateVertex",
    "EmptyDomain",
    "FacePoint",
    "FacetsIntersect",
    "ImproperIntersection",
    "Mesh2DResult",
    "Mesh3DResult",
    "NonFiniteCoordinate",
    "NonPlanarFacet",
    "PLCError",
    "SegmentFacetIntersect",
    "SegmentPoint",
    "SegmentsIntersect",
    "VertexInEdge",
    "VertexInFacet",
    "VertexOnFeature",
    "ZeroLengthEdge",
    "circumcenter",
    "delaunay2d",
    "delaunay3d",
    "errors",
    "facet_circumcenter",
    "io3d",
    "mesh2d",
    "mesh3d",
    "plc",
    "predicates",
    "segment_midpoint",
    "triangulate_in_plane",
]
