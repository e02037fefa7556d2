"""Adapters for our own library (``incremesh``), behind the same interface as the others.

2D: ``incremesh.mesh2d`` (Section 3 of the paper). 3D: ``incremesh.mesh3d`` (Section 4); the
3D adapter reports itself unavailable when the installed library has no ``mesh3d``.

The exact positions of our Steiner points are rebuilt from what the library reports (segment
points exactly ``a + s (b - a)``, facet points exactly ``o + u (p - o) + v (q - o)``, with
``a, b, o, p, q`` input vertices), so the checks use exact coordinates rather than the rounded
doubles. Both adapters share the exact positions and the report of completion, unrefined cells
(under the keys the quality check reads) and statistics.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from harness.compare.base import Bounds, Engine, EngineUnavailable
from harness.mesh import ExactDefinitions, Mesh
from harness.plc import PLC

# Our meshers get this share of the harness's budget as their own time limit, so that they stop
# themselves and return an honest incomplete result before the harness would kill them. The
# rest pays for what follows the limit and grows with the partial mesh: finishing it, the exact
# positions of its Steiner points and the transfer from the child process (on
# corpus/real/trimesh__7_8ths_cube.stl, 1.3 M tetrahedra after a 24 s limit: 5 s more; with a
# share of 0.8 its 120 s corpus row overran).
OWN_BUDGET_SHARE = 0.6


def _import_incremesh() -> Any:
    try:
        import incremesh
    except ImportError as exc:
        raise EngineUnavailable(f"incremesh is not built/installed ({exc})") from exc
    return incremesh


def _first_attr(obj: Any, *names: str) -> Any:
    for n in names:
        if isinstance(obj, dict) and n in obj:
            return obj[n]
        if hasattr(obj, n):
            return getattr(obj, n)
    return None


def _exact_positions(plc: PLC, res: Any, n: int) -> ExactDefinitions | None:
    """Exact vertex positions from the result's exact definitions, when it reports them.

    A segment point is exactly ``a + s (b - a)`` with ``(a, b) = vertex_segment_ab`` (input
    vertex ids) and ``s = vertex_segment_s``; a facet point (3D) exactly ``o + u (p - o) +
    v (q - o)`` with ``(o, p, q) = vertex_face_frame`` and ``(u, v) = vertex_face_uv``; any
    other vertex is exactly its doubles (input vertices are, and volume or interior Steiner
    points are free points). Kept as definitions, made Fractions when a check first reads them.
    """
    seg = _first_attr(res, "vertex_segment")
    ab = _first_attr(res, "vertex_segment_ab")
    s = _first_attr(res, "vertex_segment_s")
    if seg is None or ab is None or s is None:
        return None
    dim = plc.dim
    seg = np.asarray(seg).ravel()
    ab = np.asarray(ab, dtype=np.int64).reshape(-1, 2)
    s = np.asarray(s, dtype=np.float64).ravel()
    verts = np.asarray(_first_attr(res, "vertices"), dtype=np.float64)
    if not (len(seg) == len(ab) == len(s) == n):
        return None
    face = frame = uv = None
    if dim == 3:
        face = _first_attr(res, "vertex_face")
        frame = _first_attr(res, "vertex_face_frame")
        uv = _first_attr(res, "vertex_face_uv")
        if face is None or frame is None or uv is None:
            return None
        face = np.asarray(face).ravel()
        frame = np.asarray(frame, dtype=np.int64).reshape(-1, 3)
        uv = np.asarray(uv, dtype=np.float64).reshape(-1, 2)
        if not (len(face) == len(frame) == len(uv) == n):
            return None
    return ExactDefinitions(plc.vertices, verts, seg, ab, s, face, frame, uv)


def _result_info(
    res: Any, kw: dict[str, Any], dt: float, module: str, cells: str
) -> dict[str, Any]:
    """What both meshers report beside the mesh: timing, switches, completion, unrefined cells
    (under the keys the checks read), statistics. ``module`` holds ``UNREFINED_REASONS``;
    ``cells`` names the cells in the count key (``unrefined_<cells>``)."""
    complete = _first_attr(res, "complete")
    info: dict[str, Any] = {
        "time_s": dt,
        "switches": " ".join(f"{k}={v if np.isscalar(v) or v is None else '<array>'}"
                             for k, v in kw.items()),
        "promise": "conforming_delaunay",
        "complete": bool(complete) if complete is not None else None,
        "stop_reason": str(_first_attr(res, "stop_reason") or ""),
    }
    unref = _first_attr(res, "unrefined")
    if unref is not None:
        # Cells the mesher left above a bound, and why (small input angle, budget...): the
        # checks may exempt them, the report shows them.
        ids = np.asarray(unref, dtype=np.int64).ravel()
        why_raw = _first_attr(res, "unrefined_reason")
        why = np.asarray([] if why_raw is None else why_raw, dtype=np.int64).ravel()
        info[f"unrefined_{cells}"] = len(ids)
        info["unrefined"] = ids.tolist()
        if len(why) == len(ids):
            import importlib

            names = getattr(importlib.import_module(module), "UNREFINED_REASONS", {})
            info["unrefined_reason"] = [str(names.get(int(w), int(w))) for w in why]
            # Cells a small input angle forces are excused by the quality check (the mesher's
            # documented promise); those left by a budget or precision are not.
            info["small_angle_cells"] = [
                int(i) for i, w in zip(ids, why) if names.get(int(w)) == "small_input_angle"
            ]
    stats = _first_attr(res, "stats")
    if stats is not None:
        try:
            info["stats"] = {
                str(k): (v if np.isscalar(v) else str(v)) for k, v in dict(stats).items()
            }
        except (TypeError, ValueError):
            info["stats"] = str(stats)
    return info


def _regions_rows(plc: PLC) -> np.ndarray:
    """The PLC's regions as rows (point..., attribute, max size or -1)."""
    return np.array(
        [
            [
                *map(float, r.point),
                float(r.attribute),
                -1.0 if r.max_size is None else float(r.max_size),
            ]
            for r in plc.regions
        ]
    ).reshape(len(plc.regions), plc.dim + 2)


class Ours2DEngine(Engine):
    name = "incremesh"
    dims = (2,)
    promises = (
        "incremesh.mesh2d (this project, Section 3 of Miller-Pav-Walkington): conforming "
        "Delaunay triangulation with exact predicates; Steiner points exactly on their "
        "segments; radius-edge bound except where a small input angle justifies it."
    )
    promised = frozenset({"validity", "conformity", "delaunay", "constrained_delaunay", "quality"})

    def available(self) -> tuple[bool, str]:
        try:
            im = _import_incremesh()
        except EngineUnavailable as exc:
            return False, str(exc)
        if not hasattr(im, "mesh2d"):
            return False, "incremesh.mesh2d not implemented yet"
        return True, f"incremesh {getattr(im, '__version__', '(dev)')}"

    def mesh(self, plc: PLC, bounds: Bounds, budget: float) -> Mesh:
        im = _import_incremesh()
        if not hasattr(im, "mesh2d"):
            raise EngineUnavailable("incremesh.mesh2d not implemented yet")
        kw: dict[str, Any] = {"time_limit": OWN_BUDGET_SHARE * float(budget)}
        if not len(plc.segments):
            kw["convex_hull"] = True  # a point set: mesh its hull, as Triangle's -c
        if plc.holes is not None and len(plc.holes):
            kw["holes"] = plc.holes
        if bounds.radius_edge is not None:
            kw["max_radius_edge"] = float(bounds.radius_edge)
        if bounds.max_size is not None:
            kw["max_area"] = float(bounds.max_size)
        if plc.regions:
            kw["regions"] = _regions_rows(plc)
        t0 = time.perf_counter()
        res = im.mesh2d(plc.vertices, plc.segments, **kw)
        dt = time.perf_counter() - t0
        V = np.asarray(_first_attr(res, "vertices"), dtype=np.float64)
        T = np.asarray(_first_attr(res, "triangles"), dtype=np.int64)
        sub = _first_attr(res, "subsegments", "edges")
        sub_id = _first_attr(res, "subsegment_ids", "subsegment_segment", "edge_markers")
        info = _result_info(res, kw, dt, "incremesh.mesh2d", "triangles")
        return Mesh(
            vertices=V,
            cells=T,
            dim=2,
            edges=None if sub is None else np.asarray(sub, dtype=np.int64).reshape(-1, 2),
            edge_markers=None if sub_id is None else np.asarray(sub_id, dtype=np.int64).ravel(),
            exact_vertices=_exact_positions(plc, res, len(V)),
            engine=self.name,
            info=info,
        )


def _input_edge_labels(plc: PLC, res: Any) -> np.ndarray:
    """Each subsegment's input edge as an index of ``plc.all_edges()`` (the harness's order,
    harness/mesh.py); the library numbers its input edges its own way (``res.edges``, pairs of
    input vertex ids). An edge the harness does not know gets -1 (the check reports it)."""
    known = {(int(a), int(b)): k for k, (a, b) in enumerate(plc.all_edges().tolist())}
    ends = np.sort(np.asarray(_first_attr(res, "edges"), dtype=np.int64).reshape(-1, 2), axis=1)
    ids = np.asarray([known.get((int(a), int(b)), -1) for a, b in ends.tolist()], dtype=np.int64)
    lab = np.asarray(_first_attr(res, "subsegment_edge"), dtype=np.int64).ravel()
    return ids[lab] if len(lab) else lab


class Ours3DEngine(Engine):
    name = "incremesh3d"
    dims = (3,)
    promises = (
        "incremesh 3D mesher (Section 4 of Miller-Pav-Walkington): conforming Delaunay "
        "tetrahedralization, exact, Steiner points exactly on their segments and facets."
    )
    promised = frozenset({"validity", "conformity", "delaunay", "constrained_delaunay", "quality"})

    def available(self) -> tuple[bool, str]:
        try:
            im = _import_incremesh()
        except EngineUnavailable as exc:
            return False, str(exc)
        if not hasattr(im, "mesh3d"):
            return False, (
                "incremesh 3D PLC mesher not implemented yet (only delaunay3d of point sets exists)"
            )
        return True, f"incremesh {getattr(im, '__version__', '(dev)')}"

    def mesh(self, plc: PLC, bounds: Bounds, budget: float) -> Mesh:
        ok, why = self.available()
        if not ok:
            raise EngineUnavailable(why)
        im = _import_incremesh()
        # The PLC itself carries the volume holes, the regions (attribute, max volume), the
        # facets' hole points and markers: incremesh.mesh3d reads them from it.
        kw: dict[str, Any] = {
            "time_limit": OWN_BUDGET_SHARE * float(budget),
            "max_radius_edge": None if bounds.radius_edge is None else float(bounds.radius_edge),
        }
        rho2 = getattr(bounds, "facet_radius_edge", None)  # harness.certify's CertBounds
        if rho2 is not None:
            kw["max_facet_radius_edge"] = float(rho2)
        if bounds.max_size is not None:
            kw["max_volume"] = float(bounds.max_size)
        t0 = time.perf_counter()
        res = im.mesh3d(plc, **kw)
        dt = time.perf_counter() - t0
        V = np.asarray(_first_attr(res, "vertices"), dtype=np.float64).reshape(-1, 3)
        info = _result_info(res, kw, dt, "incremesh.mesh3d", "tetrahedra")
        # Each facet's own 2D mesh, kept by the mesher apart from the 3D mesh (the agreement
        # check compares the two: Lemma 4.7 of the paper).
        ft = np.asarray(_first_attr(res, "facet_triangles"), dtype=np.int64).reshape(-1, 3)
        ftf = np.asarray(_first_attr(res, "facet_triangle_facet"), dtype=np.int64).ravel()
        info["facet_triangles"] = ft
        info["facet_triangle_facet"] = ftf
        info["hypotheses"] = _first_attr(res, "hypotheses")
        order = np.argsort(ftf, kind="stable")
        cuts = np.searchsorted(ftf[order], np.arange(len(plc.facets) + 1))
        per_facet = {f: ft[order[cuts[f]:cuts[f + 1]]] for f in range(len(plc.facets))}
        return Mesh(
            vertices=V,
            cells=np.asarray(_first_attr(res, "tetrahedra"), dtype=np.int64).reshape(-1, 4),
            dim=3,
            edges=np.asarray(_first_attr(res, "subsegments"), dtype=np.int64).reshape(-1, 2),
            edge_markers=_input_edge_labels(plc, res),
            faces=np.asarray(_first_attr(res, "triangles"), dtype=np.int64).reshape(-1, 3),
            face_markers=np.asarray(_first_attr(res, "triangle_facet"), dtype=np.int64).ravel(),
            cell_attributes=np.asarray(_first_attr(res, "tet_attribute"), dtype=np.float64).ravel()
            if plc.regions else None,
            exact_vertices=_exact_positions(plc, res, len(V)),
            facet_triangulations=per_facet,
            engine=self.name,
            info=info,
        )
