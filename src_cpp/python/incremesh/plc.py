"""The library's own exact input door and the Theorem 5.2 classification (``src_cpp/plc/``).

:func:`analyze_plc` checks a piecewise linear complex (2D: a PSLG; 3D: TetGen facets made of
polygons, with hole points, plus free segments) with the library's exact predicates — no
tolerance anywhere — and returns the relations the meshers use: every edge (input segment or
facet polygon side) with the facets it bounds, per vertex its edges and facets, the containing
dimension of each input vertex (Definition 2.2: 0, input vertices being polytopes of dimension
0), and per facet the three input vertices of its exact frame and its projection axis.

Checks, in order; the first problem raises a named :class:`~incremesh.errors.PLCError`
subclass (all ``ValueError``) whose message names the features and their ids:

1. coordinates finite (:class:`NonFiniteCoordinate`) and ``|x| <= 2**100``
   (:class:`CoordinateOutOfRange`); indices valid (:class:`BadIndex`); no empty facet or
   polygon (:class:`DegenerateFacet`);
2. :class:`DuplicateVertex`, :class:`ZeroLengthEdge`, :class:`DuplicateSegment`,
   :class:`DuplicateFacet` (same vertex set);
3. facets with >= 3 distinct, not all collinear vertices (:class:`DegenerateFacet`), exactly
   planar (:class:`NonPlanarFacet`, which says how to split such facets);
4. improper intersections (:class:`ImproperIntersection` and its subclasses): a vertex inside
   an edge (:class:`VertexInEdge`) or a facet (:class:`VertexInFacet`) that does not list it;
   segments crossing or overlapping (:class:`SegmentsIntersect`); a segment crossing a facet,
   running through its interior, or crossing one of its edges (:class:`SegmentFacetIntersect`);
   facets crossing, overlapping when coplanar, or a facet crossing itself
   (:class:`FacetsIntersect`).

A facet's region follows TetGen: the innermost loop around a point decides, and a loop is cut
out when a hole point lies in it (``src_cpp/plc/facet_region.hpp``). The harness validates
independently with exact rationals (``harness.validate``); the two agree on every corpus file
and family (``tests/test_plc_intersections.py``).

Speed: candidates come from a bounding-box tree over exact boxes, then exact tests. Measured
with ``python bench/bench_validate.py`` on the 2-core development machine (16 Dec 2026, load
average about 12 from other jobs, so CPU seconds — process_time, best of 3 — not wall time):
whole ``analyze_plc`` call (Python conversion included) / its C++ intersection stage /
``harness.validate`` (the independent exact Python validator) —
cgal__fandisk.off (12,946 triangles) 0.31 s / 0.26 s / 10.8 s;
cgal__u_arch.off (24,726) 0.48 s / 0.56 s / 24.5 s;
manifold__112932.stl (7,880 long triangles over large flat regions) 0.29 s / 0.26 s / 17.6 s;
a closed torus of 100,352 triangles (``harness.generators.families3d.torus()``) 1.5 s /
0.81 s / 54 s. The stage-4 figure is from one run and the call's from the best of three, so
under load the former can exceed the latter.

:func:`classify` measures the input angles of Theorem 5.2 (the smallest segment-segment,
segment-facet and facet-facet ray angles and the smallest dihedral angle, each with the two
features realising it) and whether the input meets the theorem's hypotheses.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from incremesh import _core
from incremesh.errors import (
    ERROR_BY_STATUS,
    BadIndexError,
    DegenerateFacetError,
    DuplicateVertexError,
    NonFiniteError,
    NonPlanarFacetError,
    OutOfRangeError,
    PLCError,
    ZeroLengthEdgeError,
)

THRESHOLDS: dict[str, float] = dict(_core.THEOREM_5_2_THRESHOLDS)
"""Theorem 5.2's bounds in degrees: segment_segment (> 60), segment_facet and facet_facet
(> arccos(1 / (2 sqrt 2)) = 69.295...), dihedral (>= 90)."""


@dataclass
class PLCRelations:
    frames: np.ndarray  # (f, 3) vertex ids of each facet's exact frame
    edges: np.ndarray  # (e, 2) sorted vertex pairs
    edge_segment: np.ndarray  # (e,) input segment id or -1
    edge_facets: list[list[int]]  # facets bounded by each edge
    vertex_edges: list[list[int]]
    vertex_facets: list[list[int]]
    containing_dim: np.ndarray  # (n,)
    axes: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))  # (f,) projection axis
    # False when time_limit stopped the intersection check: the input is then not certified
    # (stop_reason says where it stopped).
    complete: bool = True
    stop_reason: str = "complete"
    seconds: dict[str, float] = field(default_factory=dict)  # C++ CPU seconds per part
    angles: PLCAngles | None = None  # with analyze_plc(..., angles=True)


@dataclass
class PLCAngle:
    """One minimum angle of Theorem 5.2: ``degrees`` (nan if no such pair), where it is
    realised (``at``: a vertex; for dihedral angles an edge, index into ``edges``) and the two
    features (``a``, ``b``: two edge ids for segment_segment; an edge id and a facet id for
    segment_facet; two facet ids for facet_facet and dihedral)."""

    degrees: float = math.nan
    at: int = -1
    a: int = -1
    b: int = -1

    def __eq__(self, other: object) -> bool:
        # "no such pair" (nan) equals "no such pair": results of equal inputs compare equal
        if not isinstance(other, PLCAngle):
            return NotImplemented
        same = self.degrees == other.degrees or (
            math.isnan(self.degrees) and math.isnan(other.degrees))
        return same and (self.at, self.a, self.b) == (other.at, other.a, other.b)

    __hash__ = None  # type: ignore[assignment]  # mutable, as a plain dataclass


@dataclass
class PLCAngles:
    """The input angles of Theorem 5.2 and whether the input meets its hypotheses."""

    segment_segment: PLCAngle
    segment_facet: PLCAngle
    facet_facet: PLCAngle
    dihedral: PLCAngle
    segment_segment_ok: bool
    segment_facet_ok: bool
    facet_facet_ok: bool
    dihedral_ok: bool
    meets_hypotheses: bool
    thresholds: dict[str, float] = field(default_factory=lambda: dict(THRESHOLDS))

    @property
    def violations(self) -> list[str]:
        """One line per hypothesis the input breaks, naming the angle and its features."""
        out = []
        for name, ok, rel in (("segment_segment", self.segment_segment_ok, ">"),
                              ("segment_facet", self.segment_facet_ok, ">"),
                              ("facet_facet", self.facet_facet_ok, ">"),
                              ("dihedral", self.dihedral_ok, ">=")):
            if not ok:
                a: PLCAngle = getattr(self, name)
                out.append(f"{name} angle {a.degrees:.4f} degrees (needs {rel} "
                           f"{self.thresholds[name]:.4f}) at {a.at} between {a.a} and {a.b}")
        return out


def _flatten_facets(facets: Any, holes: Sequence[Any] | None
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(facet_ptr, poly_ptr, poly_verts, hole_ptr, holes) in compressed rows."""
    if isinstance(facets, np.ndarray) and facets.ndim == 2:  # one loop per row
        f, k = facets.shape
        fptr = np.arange(f + 1, dtype=np.int64)
        pptr = np.arange(f + 1, dtype=np.int64) * k
        verts = np.ascontiguousarray(facets, dtype=np.int64).reshape(-1)
        facet_list: list[Any] = []
    else:
        facet_list = list(facets) if facets is not None else []
        per_facet = [fac if (ps := getattr(fac, "polygons", None)) is None else ps for fac in facet_list]
        counts = list(map(len, per_facet))
        fptr = np.zeros(len(per_facet) + 1, dtype=np.int64)
        if counts.count(1) == len(counts):  # one loop per facet (a triangulated surface)
            polys = [q[0] for q in per_facet]
            fptr[1:] = np.arange(1, len(per_facet) + 1)
        else:
            polys = [p for q in per_facet for p in q]
            np.cumsum(np.asarray(counts, dtype=np.int64), out=fptr[1:])
        lens = list(map(len, polys))
        pptr = np.zeros(len(polys) + 1, dtype=np.int64)
        np.cumsum(np.asarray(lens, dtype=np.int64), out=pptr[1:])
        nonempty = [p for p, n in zip(polys, lens) if n] if 0 in lens else polys
        verts = (np.concatenate(nonempty).astype(np.int64, copy=False) if nonempty
                 else np.zeros(0, np.int64))
    n_f = len(fptr) - 1
    if holes is None:
        hole_lists = [getattr(fac, "holes", None) for fac in facet_list]
    else:  # the given list first, then the facets' own
        hole_lists = [holes[f] if f < len(holes) else
                      (getattr(facet_list[f], "holes", None) if facet_list else None) for f in range(n_f)]
    hptr = np.zeros(n_f + 1, dtype=np.int64)
    if not any(h is not None and len(h) for h in hole_lists):  # (a surface: no facet has holes)
        return fptr, pptr, verts, hptr, np.zeros((0, 3), dtype=np.float64)
    hole_rows: list[np.ndarray] = []
    count = 0
    for f, h in enumerate(hole_lists):
        if h is not None and len(h):
            arr = np.asarray(h, dtype=np.float64).reshape(-1, 3)
            hole_rows.append(arr)
            count += len(arr)
        hptr[f + 1] = count
    hole_arr = np.concatenate(hole_rows)
    return fptr, pptr, verts, hptr, np.ascontiguousarray(hole_arr, dtype=np.float64).reshape(-1, 3)


def _angles(d: dict[str, Any]) -> PLCAngles:
    def one(k: str) -> PLCAngle:
        a = d[k]
        return PLCAngle(float(a["degrees"]), int(a["at"]), int(a["a"]), int(a["b"]))

    return PLCAngles(
        segment_segment=one("segment_segment"), segment_facet=one("segment_facet"),
        facet_facet=one("facet_facet"), dihedral=one("dihedral"),
        segment_segment_ok=bool(d["segment_segment_ok"]),
        segment_facet_ok=bool(d["segment_facet_ok"]),
        facet_facet_ok=bool(d["facet_facet_ok"]), dihedral_ok=bool(d["dihedral_ok"]),
        meets_hypotheses=bool(d["meets_hypotheses"]),
    )


def analyze_plc(vertices: Any, segments: Any = None, facets: Any = None, *,
                holes: Sequence[Any] | None = None, intersections: bool = True,
                angles: bool = False, time_limit: float | None = None) -> PLCRelations:
    """Check a PLC exactly and compute its relations; raise a named error on bad input.

    ``vertices`` (n, 2) or (n, 3); ``segments`` (k, 2) vertex ids; ``facets`` (3D) a list of
    facets, each a list of polygons (vertex-id loops; 2 ids: an edge in the facet; 1: a
    point), or an (f, k) integer array of single-loop facets (e.g. triangles). ``holes``: per
    facet, its hole points ((h, 3) array-likes). A :class:`harness.plc.PLC` is accepted as the
    only argument (its facets' holes included).

    ``intersections=False`` skips stage 4 (the relations of a possibly improper input);
    ``angles=True`` also classifies the angles of Theorem 5.2 (``.angles``, see
    :func:`classify`); ``time_limit`` (seconds) bounds stage 4: when it runs out the result
    has ``complete=False`` and ``stop_reason`` says where it stopped (nothing is raised).
    """
    if hasattr(vertices, "vertices") and hasattr(vertices, "facets"):
        plc = vertices
        vertices, segments, facets = plc.vertices, plc.segments, plc.facets
    V = np.ascontiguousarray(vertices, dtype=np.float64)
    if V.ndim != 2 or V.shape[1] not in (2, 3):
        raise ValueError("analyze_plc: vertices must be an (n, 2) or (n, 3) array, "
                         f"got shape {V.shape}")
    S = (np.zeros((0, 2), np.int64) if segments is None
         else np.asarray(segments, dtype=np.int64).reshape(-1, 2))
    fptr, pptr, pverts, hptr, hpts = _flatten_facets(facets, holes)
    if time_limit is not None and not time_limit > 0:
        raise ValueError(f"analyze_plc: time_limit must be > 0 seconds, got {time_limit}")
    r = _core.analyze_plc(V, S, fptr, pptr, pverts, hptr, hpts, intersections, angles,
                          -1.0 if time_limit is None else float(time_limit))
    if r["status"] != "ok":
        fa, fb = r["feature_a"], r["feature_b"]
        feats = tuple((f["kind"], int(f["id"])) for f in (fa, fb) if f["kind"])
        raise ERROR_BY_STATUS[r["status"]](r["message"], r["element"], r["other"], feats)
    return PLCRelations(
        frames=np.asarray(r["frames"]).reshape(-1, 3), edges=np.asarray(r["edges"]).reshape(-1, 2),
        edge_segment=np.asarray(r["edge_segment"]), edge_facets=r["edge_facets"],
        vertex_edges=r["vertex_edges"], vertex_facets=r["vertex_facets"],
        containing_dim=np.asarray(r["containing_dim"], dtype=np.int8), axes=np.asarray(r["axes"]),
        complete=bool(r["complete"]), stop_reason="complete" if r["complete"] else r["message"],
        seconds=dict(r["seconds"]), angles=_angles(r["angles"]) if angles else None,
    )


def classify(vertices: Any, segments: Any = None, facets: Any = None, *,
             holes: Sequence[Any] | None = None) -> PLCAngles:
    """The input angles of Theorem 5.2 (degrees, with the features realising each minimum)
    and whether the input meets the theorem's hypotheses.

    Measured after the full exact validation of :func:`analyze_plc` (same arguments; a bad
    input raises its named error): the smallest angle between two edges at a vertex
    (``segment_segment``, needs > 60), between an edge and a facet through its end not listing
    it (``segment_facet``, needs > arccos(1/(2 sqrt 2)) = 69.295...), between rays into two
    facets meeting at a vertex but sharing no edge there (``facet_facet``, same bound), and
    the smallest dihedral angle between facets listing a common edge (``dihedral``, needs
    >= 90). Angles are doubles (measures); the facet geometry they rest on (which sectors
    around a vertex, which sides of an edge belong to a facet) is decided exactly.
    """
    rel = analyze_plc(vertices, segments, facets, holes=holes, angles=True)
    assert rel.angles is not None
    return rel.angles


@dataclass
class MergedFacet:
    """A facet of :func:`merge_coplanar`'s result, as :class:`harness.plc.Facet` has it."""

    polygons: list[np.ndarray]
    holes: np.ndarray
    marker: int = 0


class MergedPLC:
    """:func:`merge_coplanar`'s result, a PLC that :func:`incremesh.mesh3d` takes as it is.

    ``facets[f]`` covers the input facets ``groups[f]`` (increasing ids); ``segments``,
    ``holes`` and ``regions`` are the input's, unchanged. The merge keeps its facets in
    compressed rows (:meth:`facet_arrays`); ``facets`` and ``groups`` are built from them when
    first read, and :func:`incremesh.mesh3d` reads the rows directly while ``facets`` has not
    been built (once it has, it reads the list, with any change made to it).
    """

    dim = 3

    def __init__(self, vertices: np.ndarray, rows: dict[str, np.ndarray], segments: Any = None,
                 holes: Any = None, regions: Any = None, name: str = "") -> None:
        self.vertices = vertices
        self.segments, self.holes, self.regions, self.name = segments, holes, regions, name
        self._rows = rows
        self._facets: list[MergedFacet] | None = None
        self._groups: list[np.ndarray] | None = None

    @property
    def facets(self) -> list[MergedFacet]:
        if self._facets is None:
            r = self._rows
            fp, pp, pv, hp = r["facet_ptr"], r["poly_ptr"], r["poly_verts"], r["hole_ptr"]
            hs, mk = r["holes"], r["markers"]
            self._facets = [
                MergedFacet(polygons=[pv[pp[p]:pp[p + 1]] for p in range(fp[f], fp[f + 1])],
                            holes=hs[hp[f]:hp[f + 1]], marker=int(mk[f]))
                for f in range(len(fp) - 1)
            ]
        return self._facets

    @property
    def groups(self) -> list[np.ndarray]:
        if self._groups is None:
            gp, gf = self._rows["group_ptr"], self._rows["group_facets"]
            self._groups = [gf[gp[f]:gp[f + 1]] for f in range(len(gp) - 1)]
        return self._groups

    def facet_arrays(self) -> dict[str, np.ndarray] | None:
        """The facets as :func:`incremesh.mesh3d`'s compressed rows (``facet_ptr``,
        ``poly_ptr``, ``poly_vertices``, ``facet_hole_ptr``, ``facet_holes``,
        ``facet_markers``, all int64 but the (h, 3) float hole points), or None once
        ``facets`` has been built (the list may have been changed since)."""
        if self._facets is not None:
            return None
        r = self._rows
        return {"facet_ptr": r["facet_ptr"], "poly_ptr": r["poly_ptr"],
                "poly_vertices": r["poly_verts"], "facet_hole_ptr": r["hole_ptr"],
                "facet_holes": np.ascontiguousarray(r["holes"], dtype=np.float64).reshape(-1, 3),
                "facet_markers": r["markers"]}

    def __repr__(self) -> str:
        return (f"MergedPLC({len(self.vertices)} vertices, {len(self._rows['facet_ptr']) - 1} "
                f"facets{', ' + repr(self.name) if self.name else ''})")


def _polygon_lists(facets: Any) -> Any:
    """Facets as lists of polygons: a (f, k) array stays; an item that is one polygon (a flat
    list of indices) becomes a one-polygon facet; objects with ``polygons`` stay."""
    if isinstance(facets, np.ndarray) and facets.ndim == 2:
        return facets
    out = []
    for fac in facets:
        if hasattr(fac, "polygons"):
            out.append(fac)
        elif len(fac) and np.ndim(fac[0]) == 0:
            out.append([fac])
        else:
            out.append(fac)
    return out


def merge_coplanar(plc: Any, facets: Any = None, *, facet_markers: Sequence[int] | None = None,
                   facet_holes: Sequence[Any] | None = None) -> MergedPLC:
    """Merge the exactly coplanar triangles of a triangulated surface into polygonal facets.

    TetGen merges adjacent coplanar facets by default (within a tolerance, ``-T``; ``-M``
    turns it off); a conforming mesh keeps every facet's edges, so a flat face given as many
    triangles costs segment points on every edge between them. This is the exact merge
    (``src_cpp/plc/merge_coplanar.hpp``): triangle facets sharing an edge that no third
    triangle uses are joined when they carry the same marker, are exactly coplanar
    (``orient3d`` = 0) and lie on opposite sides of the edge; a joined group becomes one facet
    whose polygons are its boundary loops (largest first) and its vertices on no loop (as
    one-vertex polygons), with a hole point inside every inner loop. A group whose boundary
    touches itself at a vertex stays as its triangles. Other facets are kept. The result is
    what ``harness.io``'s independent merge (``merge_coplanar=True`` when reading) gives, facet
    for facet.

    Input: a PLC-like object (``vertices``, ``facets`` with ``polygons``/``holes``/``marker``;
    ``segments``, ``holes`` and ``regions`` are passed through), or ``vertices`` and
    ``facets`` as :func:`incremesh.mesh3d` takes them, with ``facet_markers`` and
    ``facet_holes``. A vertex index out of range raises :class:`BadIndexError` naming the
    facet. On the 24,726 triangles of ``corpus/real/cgal__u_arch.off`` (600 facets after it)
    it takes about 0.025 s from the PLC object and 0.0125 s from ``(vertices, (f, 3)
    triangles)`` arrays (the rest is reading the objects' facets; fandisk, 12,946 triangles:
    0.011 s and 0.0044 s); the result's ``facets`` list is built when first read (0.0055 s and
    0.027 s), which :func:`incremesh.mesh3d` does not need.
    """
    if not isinstance(plc, np.ndarray) and hasattr(plc, "vertices") and hasattr(plc, "facets"):
        if int(getattr(plc, "dim", 3)) != 3:
            raise ValueError(f"merge_coplanar: the PLC is {plc.dim}D; facets to merge are 3D")
        vertices, facet_list = plc.vertices, list(plc.facets)
        segments, holes, regions = (getattr(plc, "segments", None), getattr(plc, "holes", None),
                                    getattr(plc, "regions", None))
        try:  # (every facet with an integer marker: one array)
            markers = np.array([f.marker for f in facet_list], dtype=np.int64)
        except (AttributeError, TypeError, ValueError):
            markers = [int(getattr(f, "marker", 0) or 0) for f in facet_list]
        name = str(getattr(plc, "name", "") or "")
        flat = _flatten_facets(facet_list, None)
    else:
        vertices, segments, holes, regions, name = plc, None, None, None, ""
        facet_list = _polygon_lists(facets if facets is not None else [])
        flat = _flatten_facets(facet_list, facet_holes)
        nf = len(flat[0]) - 1
        markers = [0] * nf if facet_markers is None else [int(m) for m in facet_markers]
        if len(markers) != nf:
            raise ValueError(f"merge_coplanar: {len(markers)} facet markers for {nf} facets")
    v = np.ascontiguousarray(np.asarray(vertices, dtype=np.float64))
    if v.size and (v.ndim != 2 or v.shape[1] != 3):
        raise ValueError(f"merge_coplanar: vertices must be an (n, 3) array, got shape {v.shape}")
    v = v.reshape(-1, 3)
    fptr, pptr, verts, hptr, hole_arr = flat
    try:
        r = _core.merge_coplanar(v, fptr, pptr, verts, hptr, hole_arr,
                                 np.asarray(markers, dtype=np.int64))
    except IndexError as e:
        raise BadIndexError(f"merge_coplanar: {e}") from None
    rows = {k: np.ascontiguousarray(r[k], dtype=np.float64 if k == "holes" else np.int64)
            for k in ("facet_ptr", "poly_ptr", "poly_verts", "hole_ptr", "holes", "markers",
                      "group_ptr", "group_facets")}
    return MergedPLC(v, rows, segments=segments, holes=holes, regions=regions, name=name)


__all__ = [
    "THRESHOLDS",
    "BadIndexError",
    "DegenerateFacetError",
    "DuplicateVertexError",
    "MergedFacet",
    "MergedPLC",
    "NonFiniteError",
    "NonPlanarFacetError",
    "OutOfRangeError",
    "PLCAngle",
    "PLCAngles",
    "PLCError",
    "PLCRelations",
    "ZeroLengthEdgeError",
    "analyze_plc",
    "classify",
    "merge_coplanar",
]
