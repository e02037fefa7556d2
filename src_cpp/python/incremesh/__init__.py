"""incremesh: exact, fully incremental Delaunay refinement meshing (Miller, Pav, Walkington 2002).

The compiled core lives in :mod:`incremesh._core`; this package is its thin Python face.

- :mod:`incremesh.predicates` -- exact geometric predicates (orient2d, orient3d, incircle,
  insphere, encroachment tests) on input points and exact implicit points.
- :class:`SegmentPoint`, :class:`FacePoint` -- Steiner points that lie exactly on their segment
  or face.
- :mod:`incremesh.constructions` -- midpoints and circumcentres with error bounds.
"""

from incremesh import predicates
from incremesh._core import FacePoint, SegmentPoint
from incremesh.constructions import circumcenter, facet_circumcenter, segment_midpoint

__version__ = "0.1.0"

__all__ = [
    "FacePoint",
    "SegmentPoint",
    "circumcenter",
    "facet_circumcenter",
    "predicates",
    "segment_midpoint",
]

# Kernels and meshers register below (one import per module).
from .delaunay2d import delaunay2d, triangulate_in_plane  # noqa: E402, F401
from .delaunay3d import delaunay3d  # noqa: E402
from .mesh2d import Mesh2DResult, mesh2d  # noqa: E402, F401
from . import plc  # noqa: E402, F401
