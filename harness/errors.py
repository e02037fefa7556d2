"""The harness's named exceptions for bad input (files and PLC models).

Owned here: the exception hierarchy raised by :mod:`harness.io` (reading and writing files) and
:mod:`harness.validate` (exact validation of a PLC, Definition 2.1 of the paper). Every message
names the offending elements (vertex, edge, facet indices) and, for files, the file and line.

Hierarchy::

    InputError (ValueError)
      ParseError              malformed file: bad token, count, index; names file and line
      InvalidIndexError       a model element refers to a vertex that does not exist
        UnsupportedFormatError  no reader/writer for this extension or content
      CoordinateError         non-finite coordinate or |x| > 2**100
      DuplicateVertexError    two vertices with exactly equal coordinates
      ZeroLengthEdgeError     an edge whose two ends are the same vertex or coincide
      NonPlanarFacetError     a facet whose vertices are not exactly coplanar
      DegenerateFacetError    a facet with < 3 distinct vertices, or all collinear
      IntersectionError       two features meet improperly (PLS not closed under intersection)
      DuplicateFacetError     two facets with the same vertex set / segment given twice
      OpenBoundaryError       volume requested but some facet edge is shared by an odd number
    WriteError (OSError)      a writer failed (the target file is left untouched)
"""

from __future__ import annotations


class InputError(ValueError):
    """Base class of every bad-input error raised by the harness."""


class ParseError(InputError):
    """A file could not be parsed. ``path`` and ``line`` (1-based, or None) name the place."""

    def __init__(self, message: str, path: str | None = None, line: int | None = None) -> None:
        self.path = path
        self.line = line
        where = ""
        if path is not None:
            where = f"{path}:{line}: " if line is not None else f"{path}: "
        super().__init__(where + message)


class UnsupportedFormatError(ParseError):
    """No reader (or writer) for this file's extension or content."""


class CoordinateError(InputError):
    """A coordinate is not finite or lies outside the predicates' range |x| <= 2**100."""


class DuplicateVertexError(InputError):
    """Two input vertices have exactly equal coordinates."""


class ZeroLengthEdgeError(InputError):
    """An edge (segment or facet polygon side) has two equal end vertices."""


class NonPlanarFacetError(InputError):
    """A facet's vertices are not exactly coplanar."""


class DegenerateFacetError(InputError):
    """A facet has fewer than three distinct vertices, or all of them are collinear."""


class IntersectionError(InputError):
    """Two features intersect other than in a shared vertex or edge."""


class DuplicateFacetError(InputError):
    """Two facets (or two segments) are the same element given twice."""


class OpenBoundaryError(InputError):
    """The domain was requested as a volume but its boundary is not closed."""


class WriteError(OSError):
    """Writing a file failed; the destination was not modified."""


class InvalidIndexError(InputError):
    """An element refers to a vertex index that does not exist."""
