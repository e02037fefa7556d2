"""The 3D quality mesher: fully incremental Delaunay refinement (Miller-Pav-Walkington, Section 4).

Owns :func:`mesh3d` and its result :class:`Mesh3DResult`. The engine is C++
(``src_cpp/mesh3d/mesh3d.hpp``, the scheduler of Definition 4.1 and the routines of Figures 6
and 7 in ``src_cpp/refine/``); this module turns a piecewise linear complex, given as a
:class:`harness.plc.PLC`-like object or as arrays, into the engine's input, checks the options,
and returns numpy arrays (indices int64).

What a complete result promises (``complete`` True):

- every tetrahedron is positively oriented (``orient3d`` of README's convention is +1 on the
  exact positions), and the tetrahedra tile the domain exactly: the exterior and the volume
  holes removed (Section 6);
- conformity: every input facet is a union of output triangles (``triangles``) and every input
  edge a union of output edges (``subsegments``), with every Steiner point exactly on its
  feature, as its provenance says (below); except the facets that lie outside the domain
  (``exterior_facets``: a dangling facet, one edge of which is on no other facet, with the
  exterior or a volume hole on both sides; TetGen removes them the same way) and the input
  edges on such facets only;
- the tetrahedralization is Delaunay with open balls (no vertex strictly inside any
  tetrahedron's circumsphere), decided exactly on the exact positions;
- every tetrahedron is within ``max_radius_edge`` and its volume bound, except those listed in
  ``unrefined`` with a reason (:data:`UNREFINED_REASONS`);
- each facet's own 2D mesh (``facet_triangles``) equals the 3D mesh's triangles on that facet
  (Lemma 4.7 of the paper: the work order of Definition 4.1 inserts shared vertices into every
  mesh in the same order, so the problem of Figure 5 cannot occur).

Exact positions. ``vertices`` are roundings; the exact point of vertex ``i`` is, by
``vertex_kind[i]``: 0 an input vertex (exactly its input coordinates), 1 a segment point
``A + s (B - A)`` with ``(A, B) = vertex_segment_ab[i]`` (input vertex ids) and
``s = vertex_segment_s[i]``, 2 a facet point ``O + u (P - O) + v (Q - O)`` with
``(O, P, Q) = vertex_face_frame[i]`` (three input vertices of facet ``vertex_face[i]``) and
``(u, v) = vertex_face_uv[i]``, 3 a volume point (exactly its doubles).

A PLC without facets (a point set, with free segments or not) is meshed in its convex hull, as
TetGen does: the hull's triangles are facets for the engine but are not reported as input
facets (``triangles`` and ``facet_triangles`` are empty, and ``vertex_segment`` is -1 on the
hull's edges; the exact provenance columns still give every position).

Non-planar facets raise :class:`~incremesh.plc.NonPlanarFacetError` naming the facet and a
vertex off its plane. Facets that are planar only up to rounding (exported CAD surfaces) can be
split into exactly planar triangles first with ``harness.validate.validate(plc,
split_nonplanar=True).plc`` (exact ear clipping), then meshed.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from incremesh import _core
from incremesh.errors import ERROR_BY_STATUS, BadIndex, EmptyDomain
from incremesh.mesh2d import UNREFINED_REASONS
from incremesh.plc import PLCAngles, _angles

__all__ = ["DEFAULTS", "UNREFINED_REASONS", "VERTEX_KINDS", "Mesh3DResult", "mesh3d"]

VERTEX_KINDS = {0: "input", 1: "segment", 2: "facet", 3: "volume"}

# The engine's own defaults (Mesh3DOptions in src_cpp/mesh3d/mesh3d.hpp), one source for both.
DEFAULTS: dict[str, Any] = dict(_core.mesh3d_defaults())

_INT32_MAX = 2**31 - 1
_I64 = np.dtype(np.int64)


@dataclass
class Mesh3DResult:
    """What :func:`mesh3d` returns; arrays are numpy, indices int64 (-1 where not applicable)."""

    vertices: npt.NDArray[np.float64]  # (n, 3) rounded positions; input vertices first, same ids
    tetrahedra: npt.NDArray[np.int64]  # (m, 4) positively oriented
    tet_region: npt.NDArray[np.int64]  # (m,) 0 default, k + 1 for regions[k]
    tet_attribute: npt.NDArray[np.float64]  # (m,) the region's attribute (0 by default)
    vertex_kind: npt.NDArray[np.int8]  # (n,) VERTEX_KINDS: 0 input, 1 segment, 2 facet, 3 volume
    vertex_segment: npt.NDArray[np.int64]  # (n,) input edge (row of ``edges``) of a segment point
    vertex_segment_ab: npt.NDArray[np.int64]  # (n, 2) input vertex ids A, B ...
    vertex_segment_s: npt.NDArray[np.float64]  # (n,) ... and s: exactly A + s (B - A)
    vertex_face: npt.NDArray[np.int64]  # (n,) input facet of a facet point
    vertex_face_frame: npt.NDArray[np.int64]  # (n, 3) input vertex ids O, P, Q ...
    vertex_face_uv: npt.NDArray[np.float64]  # (n, 2) ... and u, v: exactly O + u (P-O) + v (Q-O)
    triangles: npt.NDArray[np.int64]  # (k, 3) the 3D mesh's triangles lying on input facets
    triangle_facet: npt.NDArray[np.int64]  # (k,) input facet of each
    triangle_marker: npt.NDArray[np.int64]  # (k,) that facet's marker
    facet_triangles: npt.NDArray[np.int64]  # (j, 3) the "in" triangles of each facet's own 2D mesh
    facet_triangle_facet: npt.NDArray[np.int64]  # (j,) their facet
    edges: npt.NDArray[np.int64]  # (e, 2) input edges (segments and facet polygon edges), a < b
    edge_segment: npt.NDArray[np.int64]  # (e,) input segment of each edge, -1 for a facet edge only
    subsegments: npt.NDArray[np.int64]  # (s, 2) output edges lying on input edges
    subsegment_edge: npt.NDArray[np.int64]  # (s,) the input edge (row of ``edges``) of each
    complete: bool
    stop_reason: str  # "complete", "max_steiner" or "time_limit"
    unrefined: npt.NDArray[np.int64]  # tetrahedra left over a bound ...
    unrefined_reason: npt.NDArray[np.int8]  # ... and why (UNREFINED_REASONS)
    # input facets outside the domain, not meshed (the promise's exception, above)
    exterior_facets: npt.NDArray[np.int64] = field(default_factory=lambda: np.zeros(0, np.int64))
    # counts and timings of the run; predicate_calls and predicate_exact are read off the
    # process-wide counters (incremesh.predicates.stats) before and after the meshing, so
    # meshing calls running at the same time in other Python threads add theirs in
    stats: dict[str, Any] = field(default_factory=dict)
    # Theorem 5.2's classification of the input (incremesh.plc.PLCAngles): the smallest
    # segment-segment, segment-facet, facet-facet and dihedral angles with the features making
    # them, and whether the input meets the theorem's hypotheses. A report on the input that
    # the meshing does not use: mesh3d leaves it to the first reading (incremesh.plc's
    # analyze_plc on the same checked input, the same values), which then keeps it.
    hypotheses: PLCAngles | None = None

    def write(
        self,
        path_prefix: str | Path,
        *,
        formats: Sequence[str] = ("node", "ele", "face", "vtu"),
        index_base: int = 0,
    ) -> list[Path]:
        """Write ``PREFIX.node/.ele/.face`` (TetGen's formats) and ``PREFIX.vtu``; see
        :func:`incremesh.io3d.write_mesh3d`. Returns the paths written."""
        from incremesh.io3d import write_mesh3d

        return write_mesh3d(self, path_prefix, formats=formats, index_base=index_base)


class _DeferredAngles:
    """Theorem 5.2's classification of an input mesh3d has checked, for its first reading."""

    __slots__ = ("arrays",)

    def __init__(self, arrays: dict[str, np.ndarray]) -> None:
        # copies: the caller's arrays may change before the first reading
        self.arrays = {k: np.array(arrays[k]) for k in (
            "vertices", "segments", "facet_ptr", "poly_ptr", "poly_vertices", "facet_hole_ptr",
            "facet_holes")}

    def __call__(self) -> PLCAngles:
        a = self.arrays
        r = _core.analyze_plc(a["vertices"], a["segments"], a["facet_ptr"], a["poly_ptr"],
                              a["poly_vertices"], a["facet_hole_ptr"], a["facet_holes"],
                              False, True, -1.0)
        if r["status"] != "ok":  # not expected: mesh3d checked this input with the same code
            raise RuntimeError(f"mesh3d: classifying the checked input failed: {r['message']}")
        return _angles(r["angles"])


def _get_hypotheses(self: Mesh3DResult) -> PLCAngles | None:
    h = self.__dict__.get("hypotheses")
    if isinstance(h, _DeferredAngles):
        h = self.__dict__["hypotheses"] = h()
    return h


def _set_hypotheses(self: Mesh3DResult, value: Any) -> None:
    self.__dict__["hypotheses"] = value


# The field stays a dataclass field (its __init__ argument, fields(), repr, ==); reading it
# computes a deferred classification once.
Mesh3DResult.hypotheses = property(  # type: ignore[assignment]
    _get_hypotheses, _set_hypotheses,
    doc="Theorem 5.2's classification of the input (incremesh.plc.PLCAngles), computed when "
        "first read.")


# --------------------------------------------------------------------------- input


def _is_plc(x: Any) -> bool:
    # (facet_arrays first: hasattr(x, "facets") builds a MergedPLC's facet list)
    return not isinstance(x, np.ndarray) and hasattr(x, "vertices") and (
        callable(getattr(x, "facet_arrays", None)) or hasattr(x, "facets"))


def _index_array(x: Any, what: str) -> npt.NDArray[np.int64]:
    a = np.asarray(x)
    if a.size == 0:
        return np.zeros(0, dtype=np.int64)
    if not (a.dtype.kind in "iu" and a.ndim == 1):
        raise ValueError(
            f"mesh3d: {what} must list integer vertex indices, got {a.dtype} {a.shape}"
        )
    return a.astype(np.int64)


def _float_rows(x: Any, cols: int, what: str) -> npt.NDArray[np.float64]:
    if x is None:
        return np.zeros((0, cols), dtype=np.float64)
    try:
        a = np.asarray(x, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"mesh3d: {what} must be a (k, {cols}) array of numbers ({exc})") from None
    if a.size == 0:
        return np.zeros((0, cols), dtype=np.float64)
    if a.ndim == 1 and a.shape[0] == cols:
        a = a.reshape(1, cols)
    if a.ndim != 2 or a.shape[1] != cols:
        raise ValueError(f"mesh3d: {what} must be a (k, {cols}) array, got shape {a.shape}")
    return np.ascontiguousarray(a)


def _facet_parts(f: Any, i: int) -> tuple[list[npt.NDArray[np.int64]], Any, int | None]:
    """(polygons, hole points or None, marker or None) of one facet given in any accepted form."""
    if hasattr(f, "polygons"):
        polys = [p if type(p) is np.ndarray and (p.dtype is _I64 or p.dtype == _I64) and p.ndim == 1
                 else _index_array(p, f"facet {i} polygon {k}") for k, p in enumerate(f.polygons)]
        return polys, getattr(f, "holes", None), getattr(f, "marker", None)
    if (
        isinstance(f, np.ndarray)
        and f.ndim == 1
        or (isinstance(f, Sequence) and len(f) and all(isinstance(v, numbers.Integral) for v in f))
    ):
        return [_index_array(f, f"facet {i}")], None, None  # a single polygon
    if isinstance(f, (np.ndarray, Sequence)):
        return [_index_array(p, f"facet {i} polygon {k}") for k, p in enumerate(f)], None, None
    raise ValueError(
        f"mesh3d: facet {i} must be a list of polygons (vertex index lists), got {type(f).__name__}"
    )


def _regions(regions: Any) -> npt.NDArray[np.float64]:
    """Rows (x, y, z, attribute, max_volume); max_volume <= 0 means none (TetGen's -1)."""
    if regions is None:
        return np.zeros((0, 5))
    rows = []
    for k, r in enumerate(regions):
        if hasattr(r, "point"):
            mx = getattr(r, "max_size", None)
            vals = [
                *np.asarray(r.point, dtype=np.float64).ravel(),
                float(getattr(r, "attribute", 0.0)),
                -1.0 if mx is None else float(mx),
            ]
        else:
            try:
                vals = [-1.0 if x is None else float(x) for x in r]
            except (TypeError, ValueError):
                raise ValueError(
                    f"mesh3d: region {k} must be numbers (x, y, z, attribute[, max_volume]), "
                    f"got {r!r}"
                ) from None
        if len(vals) not in (4, 5):
            raise ValueError(
                f"mesh3d: region {k} must be (x, y, z, attribute[, max_volume]), "
                f"got {len(vals)} values"
            )
        rows.append(vals + [-1.0] * (5 - len(vals)))
    return np.asarray(rows, dtype=np.float64).reshape(-1, 5)


def _raise(status: str, r: dict[str, Any]) -> None:
    """The named exception of a bad input: the table of incremesh.plc, as analyze_plc raises."""
    feats = tuple((f["kind"], int(f["id"])) for f in (r["feature_a"], r["feature_b"]) if f["kind"])
    raise ERROR_BY_STATUS[status](f"mesh3d: {r['message']}", r["element"], r["other"], feats)


def _flatten(
    vertices: Any, facets: Any, segments: Any, facet_markers: Any, facet_holes: Any,
    rows: dict[str, np.ndarray] | None = None,
) -> dict[str, np.ndarray]:
    """The engine's compressed rows; ``rows``: the facets' already (a MergedPLC's)."""
    try:
        v = np.asarray(vertices, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"mesh3d: vertices must be an (n, 3) array of floats ({exc})") from None
    if v.ndim != 2 or v.shape[1] != 3:
        raise ValueError(f"mesh3d: vertices must be an (n, 3) array, got shape {v.shape}")
    if segments is None or np.asarray(segments).size == 0:
        s = np.zeros((0, 2), dtype=np.int64)
    else:
        s = np.asarray(segments)
        if s.ndim != 2 or s.shape[1] != 2 or not np.issubdtype(s.dtype, np.integer):
            raise ValueError(
                f"mesh3d: segments must be an (k, 2) integer array, got {s.dtype} {s.shape}"
            )
        s = np.ascontiguousarray(s, dtype=np.int64)
    if rows is not None:
        return _checked_rows(v, s, dict(rows))
    facets = [] if facets is None else list(facets)
    nf = len(facets)
    if facet_markers is not None and len(facet_markers) != nf:
        raise ValueError(f"mesh3d: facet_markers has {len(facet_markers)} entries for {nf} facets")
    if facet_holes is not None and len(facet_holes) != nf:
        raise ValueError(f"mesh3d: facet_holes has {len(facet_holes)} entries for {nf} facets")
    polys: list[np.ndarray] = []
    facet_ptr, hole_ptr = [0], [0]
    holes: list[np.ndarray] = []
    markers = [0] * nf  # an int64 array at the end (item assignment into numpy is slower)
    for i, f in enumerate(facets):
        ps = getattr(f, "polygons", None)
        if (  # the common case (a harness.plc.Facet with one int64 loop), without a call
            type(ps) is list
            and len(ps) == 1
            and type(ps[0]) is np.ndarray
            and ps[0].dtype is _I64
            and ps[0].ndim == 1
        ):
            fh, fm = getattr(f, "holes", None), getattr(f, "marker", None)
        else:
            ps, fh, fm = _facet_parts(f, i)
        polys.extend(ps)
        facet_ptr.append(len(polys))
        if facet_holes is not None:
            fh = facet_holes[i]
        if fh is None or (
            (type(fh) in (list, tuple) and not fh) or (isinstance(fh, np.ndarray) and fh.size == 0)
        ):
            hole_ptr.append(hole_ptr[-1])
        else:
            h = _float_rows(fh, 3, f"facet {i} holes")
            holes.append(h)
            hole_ptr.append(hole_ptr[-1] + len(h))
        m = facet_markers[i] if facet_markers is not None else fm
        if type(m) is int:  # the common case first: numbers.Integral is an ABC check
            markers[i] = m
        elif m is not None:
            if not isinstance(m, numbers.Integral) or isinstance(m, bool):
                raise ValueError(f"mesh3d: facet {i} marker must be an integer, got {m!r}")
            markers[i] = int(m)
    poly_ptr = np.zeros(len(polys) + 1, dtype=np.int64)
    if polys:
        np.cumsum([len(p) for p in polys], out=poly_ptr[1:])
    pv = np.concatenate(polys) if polys else np.zeros(0, dtype=np.int64)
    return _checked_rows(v, s, {
        "poly_vertices": pv,
        "poly_ptr": poly_ptr,
        "facet_ptr": np.asarray(facet_ptr, dtype=np.int64),
        "facet_holes": np.concatenate(holes) if holes else np.zeros((0, 3)),
        "facet_hole_ptr": np.asarray(hole_ptr, dtype=np.int64),
        "facet_markers": np.asarray(markers, dtype=np.int64).reshape(nf),
    })


def _checked_rows(v: np.ndarray, s: np.ndarray, rows: dict[str, np.ndarray]
                  ) -> dict[str, np.ndarray]:
    """The engine's arguments: indices beyond 32 bits cannot reach the engine, so they are
    named here as the engine would name them."""
    n, pv = v.shape[0], rows["poly_vertices"]
    poly_ptr, facet_ptr = rows["poly_ptr"], rows["facet_ptr"]
    for what, arr in (("segment", s.reshape(-1)), ("facet", pv)):
        big = np.nonzero(np.abs(arr) > _INT32_MAX)[0]
        if len(big):
            k = int(big[0])
            if what == "segment":
                elem = k // 2
            else:
                poly = int(np.searchsorted(poly_ptr, k, side="right")) - 1
                elem = int(np.searchsorted(facet_ptr, poly, side="right")) - 1
            raise BadIndex(
                f"mesh3d: {what} {elem} refers to vertex {int(arr[k])}, which does not exist "
                f"({n} vertices)",
                int(arr[k]),
            )
    return {"vertices": np.ascontiguousarray(v), "segments": s, **rows}


# --------------------------------------------------------------------------- options


def _number(name: str, x: Any) -> float:
    if isinstance(x, bool) or not isinstance(x, numbers.Real) or not math.isfinite(float(x)):
        raise ValueError(f"mesh3d: {name} must be a finite number, got {x!r}")
    return float(x)


def _bound(name: str, x: Any, lo: float, switch: str) -> float:
    """A ratio bound: None -> -1 (no bound), else a number >= lo."""
    if x is None:
        return -1.0
    v = _number(name, x)
    if v < lo:
        raise ValueError(f"mesh3d: {name} ({switch}) must be >= {lo:g}, got {x!r}")
    return v


def _positive(name: str, x: Any, switch: str) -> float:
    if x is None:
        return -1.0
    v = _number(name, x)
    if not v > 0:
        raise ValueError(f"mesh3d: {name} ({switch}) must be > 0, got {x!r}")
    return v


def mesh3d(
    plc: Any,
    facets: Any = None,
    *,
    segments: npt.ArrayLike | None = None,
    holes: npt.ArrayLike | None = None,
    regions: Any = None,
    facet_markers: Sequence[int] | None = None,
    facet_holes: Sequence[npt.ArrayLike] | None = None,
    max_radius_edge: float | None = DEFAULTS["max_radius_edge"],
    max_facet_radius_edge: float | None = DEFAULTS["max_facet_radius_edge"],
    max_volume: float | None = None,
    max_steiner: int | None = None,
    time_limit: float | None = None,
    small_angle: float = DEFAULTS["small_angle"],
    self_check: bool = False,
    verbose: bool | int = False,
    threads: int = DEFAULTS["threads"],
    _rounded_points: bool = False,
) -> Mesh3DResult:
    """Quality conforming Delaunay tetrahedralization of a 3D piecewise linear complex.

    Input, either form:

    - ``mesh3d(plc, ...)``: a :class:`harness.plc.PLC` (what ``harness.io.read(path)`` returns,
      any object with ``vertices``, ``segments``, ``facets`` (each with ``polygons``, ``holes``,
      ``marker``), ``holes`` and ``regions`` (each with ``point``, ``attribute``,
      ``max_size``)). TetGen's facets: each a list of polygons, a polygon of >= 3 vertices a
      loop, of 2 an edge inside the facet, of 1 an isolated vertex of the facet; hole points in
      the facet's plane mark the facet's holes.
    - ``mesh3d(vertices, facets, segments=..., holes=..., regions=..., facet_markers=...,
      facet_holes=...)``: ``vertices`` (n, 3) floats; ``facets`` a list whose items are each a
      list of polygons (vertex-index lists) or a single polygon (one list of indices), or an
      (f, k) integer array of single-polygon facets; ``segments`` (k, 2) free input edges;
      ``holes`` (h, 3) volume hole seeds; ``regions`` rows ``(x, y, z, attribute[,
      max_volume])`` (TetGen's region list; a max_volume <= 0 means none); ``facet_markers``
      (f,) integers copied to ``triangle_marker``; ``facet_holes`` per facet an (h, 3) array.

    Options (keyword-only; TetGen's switch in brackets):

    - ``max_radius_edge`` [``-q``]: bound on every tetrahedron's circumradius / shortest edge;
      default 2.0 as TetGen's; at least 1; ``None``: no quality refinement. The paper proves
      termination for bounds above 2 sqrt(2) on inputs meeting Theorem 5.2's angle hypotheses;
      smaller bounds and other inputs end too, on the budgets below at worst.
    - ``max_facet_radius_edge`` (no TetGen switch): the bound rho_2 of the facets' own 2D meshes
      (Figure 4's rm-tri refines facet triangles above it); default 1.5 (at least sqrt(2), the
      2D mesher's termination bound, on which the 3D analysis builds); at least 1; ``None``
      refines facets only as conformity and the tetrahedra require.
    - ``max_volume`` [``-a<volume>``]: bound on every tetrahedron's volume; ``None``: none.
      Regions may carry their own bound [``-a`` with ``-A``], which applies inside them.
    - regions' attributes [``-A``]: ``tet_region`` and ``tet_attribute`` of the result.
    - ``max_steiner`` [``-S<n>``]: budget on Steiner points of every kind (default 10**7).
    - ``time_limit`` (no TetGen switch): seconds of wall time; ``None``: none.
      Running out of a budget returns the mesh so far with ``complete=False`` and the budget in
      ``stop_reason``; it never raises and never hangs. The time limit stops the refinement;
      finishing the partial mesh (its domain marked, its cells over a bound listed with reason
      ``budget``, the arrays written) comes on top, in time proportional to its size (a tenth
      of the limit or less; corpus/real/trimesh__7_8ths_cube.stl returned after 10.6 s with a
      limit of 10 s and after 21.9 s with 20 s).
    - ``small_angle`` (no TetGen switch): input angles (between segments, segment and facet,
      facets) below this many degrees, in [0, 90], are protected: elements whose refinement a
      small input angle forces are left and reported in ``unrefined`` (default 60).
    - ``self_check`` [``-C``]: run the engine's exact self-checks at the end (validity,
      conformity, local Delaunay, each facet mesh = the 3D mesh on it): ``stats["self_check"]``.
    - ``verbose`` [``-V``]: a progress line on stderr every few seconds.
    - ``threads`` (no TetGen switch): threads to use, default 1. With 2 or more, the input's
      intersection check and then the small-angle classification of the refinement run on a
      second thread while the first sets the refinement up and inserts the input points; the
      refinement itself runs on one thread (more than 2 use 2 today). The result is the same,
      bit for bit, whatever the number.
    - ``_rounded_points``: benchmark only, not a user option (bench/bench_exact_points.py):
      every Steiner point is rounded to its doubles and taken as exact by the 3D mesh and the
      refinement decisions (the facets' own 2D meshes keep exact points: they need exactly
      coplanar ones), to measure what exact Steiner points cost. The mesh is then not exactly
      conforming and nothing the module docstring promises is certified.

    Bad input raises a named :class:`incremesh.plc.PLCError` subclass (``ValueError``) whose
    message names the offending vertex, segment, facet or seed; a bad option raises
    ``ValueError`` naming the option. See the module docstring for what the result promises.
    """
    if _is_plc(plc):
        given = {
            "facets": facets,
            "segments": segments,
            "holes": holes,
            "regions": regions,
            "facet_markers": facet_markers,
            "facet_holes": facet_holes,
        }
        extra = sorted(k for k, x in given.items() if x is not None)
        if extra:
            raise ValueError(
                f"mesh3d: a PLC object carries its own {', '.join(extra)}; do not pass them too"
            )
        if int(getattr(plc, "dim", 3)) != 3:
            raise ValueError(f"mesh3d: the PLC is {plc.dim}D; use incremesh.mesh2d for 2D inputs")
        vertices = plc.vertices
        # a MergedPLC (incremesh.plc.merge_coplanar) hands its compressed rows over as they are
        as_rows = getattr(plc, "facet_arrays", None)
        rows = as_rows() if callable(as_rows) else None
        facets = None if rows is not None else plc.facets
        segments = getattr(plc, "segments", None)
        holes, regions = getattr(plc, "holes", None), getattr(plc, "regions", None)
    else:
        vertices, rows = plc, None
    if rows is not None:
        hull = len(rows["facet_ptr"]) <= 1
    else:
        hull = facets is None or len(facets) == 0
    if hull:  # a point set (and free segments): meshed in its convex hull, as TetGen does
        facets, facet_markers, facet_holes, rows = _hull_facets(vertices), None, None, None
    arrays = _flatten(vertices, facets, segments, facet_markers, facet_holes, rows)
    h = _float_rows(holes, 3, "holes")
    r = _regions(regions)
    if max_steiner is not None and (
        isinstance(max_steiner, bool)
        or not isinstance(max_steiner, numbers.Integral)
        or max_steiner < 0
    ):
        raise ValueError(f"mesh3d: max_steiner (-S) must be an integer >= 0, got {max_steiner!r}")
    if not isinstance(verbose, (bool, numbers.Integral)) or verbose < 0:
        raise ValueError(f"mesh3d: verbose (-V) must be a bool or an integer >= 0, got {verbose!r}")
    if isinstance(threads, bool) or not isinstance(threads, numbers.Integral) or threads < 1:
        raise ValueError(f"mesh3d: threads must be an integer >= 1, got {threads!r}")
    angle = _number("small_angle", small_angle)
    if not 0 <= angle <= 90:
        raise ValueError(f"mesh3d: small_angle must be in [0, 90] degrees, got {small_angle!r}")
    d = _core.mesh3d_raw(
        holes=h,
        regions=r,
        max_radius_edge=_bound("max_radius_edge", max_radius_edge, 1.0, "-q"),
        max_facet_radius_edge=_bound("max_facet_radius_edge", max_facet_radius_edge, 1.0, "rho_2"),
        max_volume=_positive("max_volume", max_volume, "-a"),
        max_steiner=int(DEFAULTS["max_steiner"] if max_steiner is None else max_steiner),
        time_limit=_positive("time_limit", time_limit, "seconds"),
        small_angle=angle,
        self_check=bool(self_check),
        verbose=int(verbose),
        threads=min(int(threads), 2**31 - 1),
        rounded_points=bool(_rounded_points),
        classify_angles=False,  # (the result classifies on first reading: _DeferredAngles)
        **arrays,
    )
    status = d.pop("status")
    if status != "ok":
        _raise(status, d)
    for k in ("message", "element", "other", "feature_a", "feature_b"):
        d.pop(k)
    d.pop("angles")  # None: not classified in the meshing call
    hypotheses = _DeferredAngles(arrays)
    if d["stop_reason"] == "complete" and len(d["tetrahedra"]) == 0:
        raise _empty_domain(arrays, hull, len(h))
    if hull:
        # the hull's triangles were the engine's facets, not the input's: not reported as such
        for k in ("triangles", "facet_triangles"):
            d[k] = np.zeros((0, 3), dtype=np.int64)
        for k in ("triangle_facet", "triangle_marker", "facet_triangle_facet", "exterior_facets"):
            d[k] = np.zeros(0, dtype=np.int64)
        # ... and their edges are not input edges: keep the input segments only
        keep = d["edge_segment"] >= 0
        new_id = np.cumsum(keep) - 1
        on_segment = keep[d["subsegment_edge"]] if len(d["subsegment_edge"]) else keep[:0]
        d["subsegments"] = d["subsegments"][on_segment]
        d["subsegment_edge"] = new_id[d["subsegment_edge"][on_segment]]
        vs = d["vertex_segment"]
        d["vertex_segment"] = np.where(vs >= 0, np.where(keep[vs], new_id[vs], -1), -1)
        d["edges"], d["edge_segment"] = d["edges"][keep], d["edge_segment"][keep]
    return Mesh3DResult(**d, hypotheses=hypotheses)


def _hull_facets(vertices: Any) -> list[list[int]]:
    """The triangles of the convex hull of ``vertices`` (from their exact Delaunay
    tetrahedralization: the faces on one tetrahedron only), or [] when there is no
    tetrahedralization (fewer than four affinely independent points, or an input the engine
    will refuse with its own named error)."""
    from incremesh.delaunay3d import delaunay3d

    try:
        tets = delaunay3d(np.asarray(vertices, dtype=np.float64).reshape(-1, 3))
    except (ValueError, TypeError):
        return []
    faces = np.concatenate([tets[:, [1, 2, 3]], tets[:, [0, 3, 2]], tets[:, [0, 1, 3]],
                            tets[:, [0, 2, 1]]])
    key = np.sort(faces, axis=1)
    _, first, count = np.unique(key, axis=0, return_index=True, return_counts=True)
    return [list(map(int, faces[i])) for i in np.sort(first[count == 1])]


def _empty_domain(arrays: dict[str, np.ndarray], hull: bool, holes: int) -> EmptyDomain:
    """The named error for an input that encloses no volume, naming why."""
    if hull:
        return EmptyDomain("mesh3d: the input has no facets and its points are flat (no four "
                           "affinely independent vertices): there is no volume to mesh")
    pv, pp, fp = (arrays[k] for k in ("poly_vertices", "poly_ptr", "facet_ptr"))
    uses: dict[tuple[int, int], list[int]] = {}
    for f in range(len(fp) - 1):
        for q in range(int(fp[f]), int(fp[f + 1])):
            loop = pv[int(pp[q]):int(pp[q + 1])].tolist()
            if len(loop) < 3:
                continue
            for a, b in zip(loop, loop[1:] + loop[:1]):
                uses.setdefault((min(a, b), max(a, b)), []).append(f)
    lone = sorted((e, fs[0]) for e, fs in uses.items() if len(fs) == 1)
    if lone:
        (a, b), f = lone[0]
        return EmptyDomain(
            f"mesh3d: the facets enclose no volume: edge ({a}, {b}) of facet {f} lies on no "
            f"other facet ({len(lone)} such edges): the surface is open", element=f)
    why = f" (the {holes} volume hole seeds remove every part)" if holes else ""
    return EmptyDomain(f"mesh3d: the facets enclose no volume{why}")
