"""2D engine adapters: Triangle (``triangle`` on PyPI) and CGAL Mesh_2 (``cgal`` SWIG bindings:
the Delaunay refinement mesher, and the conforming Delaunay construction without refinement).

Owns the translation of a 2D :class:`~harness.plc.PLC` and :class:`~harness.compare.base.Bounds`
into each tool's input and switches, and of its output back into a :class:`~harness.mesh.Mesh`.
"""

from __future__ import annotations

import math
import time
from typing import Any

import numpy as np

from harness.compare.base import Bounds, Engine, EngineUnavailable, fixed
from harness.mesh import Mesh
from harness.plc import PLC


class TriangleEngine(Engine):
    name = "triangle"
    dims = (2,)
    promises = (
        "Triangle (Shewchuk), switches -pqD: conforming Delaunay triangulation of the PSLG "
        "(every triangle truly Delaunay, segments split into Delaunay edges); minimum angle "
        "bound guaranteed up to 28.6 degrees (radius-edge >= 1.02)."
    )
    promised = frozenset({"validity", "conformity", "delaunay", "constrained_delaunay", "quality"})

    def available(self) -> tuple[bool, str]:
        try:
            import triangle  # noqa: F401
        except ImportError as exc:
            return False, f"python package 'triangle' not installed ({exc})"
        return True, "triangle (PyPI)"

    def switches(self, plc: PLC, bounds: Bounds) -> str:
        # Without segments (a point set) there is no boundary to eat up to: mesh the hull.
        s = "pDQ" if len(plc.segments) else "pcDQ"
        if bounds.min_angle_deg is not None:
            s += "q" + fixed(bounds.min_angle_deg, 6)
        if bounds.max_size is not None:
            s += "a" + fixed(bounds.max_size)
        return s

    def mesh(self, plc: PLC, bounds: Bounds, budget: float) -> Mesh:
        try:
            import triangle
        except ImportError as exc:
            raise EngineUnavailable(str(exc)) from exc
        data: dict[str, np.ndarray] = {"vertices": plc.vertices}
        if len(plc.segments):
            data["segments"] = plc.segments.astype(np.int32)
            data["segment_markers"] = np.arange(1, len(plc.segments) + 1, dtype=np.int32)
        if plc.holes is not None and len(plc.holes):
            data["holes"] = plc.holes
        sw = self.switches(plc, bounds)
        t0 = time.perf_counter()
        out = triangle.triangulate(data, sw)
        dt = time.perf_counter() - t0
        edges = out.get("segments")
        markers = out.get("segment_markers")
        return Mesh(
            vertices=np.asarray(out["vertices"], dtype=np.float64),
            cells=np.asarray(out.get("triangles", np.zeros((0, 3))), dtype=np.int64),
            dim=2,
            edges=None if edges is None else np.asarray(edges, dtype=np.int64),
            edge_markers=None
            if markers is None
            else np.asarray(markers, dtype=np.int64).ravel() - 1,
            engine=self.name,
            info={"time_s": dt, "switches": sw, "promise": "conforming_delaunay", "complete": True},
        )


def _cgal_mesh2_available() -> tuple[bool, str]:
    """Both CGAL Mesh_2 engines need the same SWIG module."""
    try:
        from CGAL import CGAL_Mesh_2  # noqa: F401
    except ImportError as exc:
        return False, f"python package 'cgal' (CGAL SWIG bindings) not installed ({exc})"
    return True, "cgal (PyPI, SWIG bindings)"


class CgalMesh2Engine(Engine):
    name = "cgal-mesh2"
    dims = (2,)
    promises = (
        "CGAL Mesh_2 (Delaunay_mesher_2 on a constrained Delaunay triangulation): constrained "
        "Delaunay triangulation refined to the shape bound B = sin^2(min angle) (terminates for "
        "angles up to about 20.7 degrees) and size bound on edge length; not conforming Delaunay."
    )
    promised = frozenset({"validity", "conformity", "constrained_delaunay", "quality"})

    def available(self) -> tuple[bool, str]:
        return _cgal_mesh2_available()

    def mesh(self, plc: PLC, bounds: Bounds, budget: float) -> Mesh:
        try:
            from CGAL import CGAL_Mesh_2 as M2
            from CGAL.CGAL_Kernel import Point_2
        except ImportError as exc:
            raise EngineUnavailable(str(exc)) from exc
        shape = 0.0
        if bounds.min_angle_deg is not None:
            # CGAL's shape bound B is sin^2 of the minimum angle (0.125 ~ 20.7 degrees).
            shape = min(0.125, math.sin(math.radians(bounds.min_angle_deg)) ** 2)
        size = 0.0
        if bounds.max_size is not None:
            # Size bound is on edge length: the edge of an equilateral triangle of that area.
            size = math.sqrt(4.0 * bounds.max_size / math.sqrt(3.0))
        t0 = time.perf_counter()
        cdt = M2.Mesh_2_Constrained_Delaunay_triangulation_2()
        handles = [cdt.insert(Point_2(float(x), float(y))) for x, y in plc.vertices]
        for a, b in plc.segments:
            cdt.insert_constraint(handles[int(a)], handles[int(b)])
        seeds = [
            Point_2(float(x), float(y)) for x, y in (plc.holes if plc.holes is not None else [])
        ]
        criteria = M2.Delaunay_mesh_size_criteria_2(shape, size)
        M2.refine_Delaunay_mesh_2(cdt, seeds, criteria, False)  # seeds mark holes (outside)
        dt = time.perf_counter() - t0
        index: dict[tuple[float, float], int] = {}
        verts: list[tuple[float, float]] = []
        for v in cdt.finite_vertices():
            p = v.point()
            key = (p.x(), p.y())
            if key not in index:
                index[key] = len(verts)
                verts.append(key)
        tris = []
        for f in cdt.finite_faces():
            if not f.is_in_domain():
                continue
            tri = []
            for k in range(3):
                p = f.vertex(k).point()
                tri.append(index[(p.x(), p.y())])
            tris.append(tri)
        return Mesh(
            vertices=np.asarray(verts, dtype=np.float64).reshape(-1, 2),
            cells=np.asarray(tris, dtype=np.int64).reshape(-1, 3),
            dim=2,
            engine=self.name,
            info={
                "time_s": dt,
                "switches": f"Delaunay_mesh_size_criteria_2(B={shape:.6f}, S={size:.6g}), "
                f"{len(seeds)} hole seeds",
                "promise": "constrained_delaunay",
                "complete": True,
            },
        )


def _cgal_cdt(plc: PLC) -> tuple[Any, Any, Any]:
    """A CGAL Mesh_2 constrained Delaunay triangulation of the PSLG (and the modules)."""
    from CGAL import CGAL_Mesh_2 as M2
    from CGAL.CGAL_Kernel import Point_2

    cdt = M2.Mesh_2_Constrained_Delaunay_triangulation_2()
    handles = [cdt.insert(Point_2(float(x), float(y))) for x, y in plc.vertices]
    for a, b in plc.segments:
        cdt.insert_constraint(handles[int(a)], handles[int(b)])
    return cdt, M2, Point_2


def _eaten(cdt: Any, M2: Any, starts: list[Any]) -> set[Any]:
    """Faces reachable from ``starts`` without crossing a constrained edge (Triangle's rule)."""
    edge = M2.Mesh_2_Constrained_Delaunay_triangulation_2_Edge
    seen = set(starts)
    stack = list(starts)
    while stack:
        f = stack.pop()
        for i in range(3):
            if cdt.is_constrained(edge(f, i)):
                continue
            g = f.neighbor(i)
            if g not in seen:
                seen.add(g)
                stack.append(g)
    return seen


class CgalConform2Engine(Engine):
    name = "cgal-conform2"
    dims = (2,)
    promises = (
        "CGAL Mesh_2 make_conforming_Delaunay_2: conforming Delaunay triangulation of the PSLG "
        "(constrained edges split until every triangle is Delaunay); no quality or size "
        "refinement, so the bounds of the case are not asked for."
    )
    promised = frozenset({"validity", "conformity", "delaunay", "constrained_delaunay"})

    def available(self) -> tuple[bool, str]:
        return _cgal_mesh2_available()

    def mesh(self, plc: PLC, bounds: Bounds, budget: float) -> Mesh:
        try:
            t0 = time.perf_counter()
            cdt, M2, Point_2 = _cgal_cdt(plc)
            M2.make_conforming_Delaunay_2(cdt)
            dt = time.perf_counter() - t0
        except ImportError as exc:
            raise EngineUnavailable(str(exc)) from exc
        # The domain, as Triangle defines it: faces reachable from the outside or from a hole
        # seed without crossing a segment are removed (a combinatorial flood, no geometry).
        starts = [f for f in cdt.all_faces() if cdt.is_infinite(f)]
        # Without segments (a point set) the domain is the convex hull: only the infinite
        # faces are out.
        out = _eaten(cdt, M2, starts) if len(plc.segments) else set(starts)
        for h in plc.holes if plc.holes is not None else []:
            f = cdt.locate(Point_2(float(h[0]), float(h[1])))
            if f not in out:
                out |= _eaten(cdt, M2, [f])
        index: dict[tuple[float, float], int] = {}
        verts: list[tuple[float, float]] = []
        for v in cdt.finite_vertices():
            p = v.point()
            index.setdefault((p.x(), p.y()), len(verts))
            if len(index) > len(verts):
                verts.append((p.x(), p.y()))
        tris = []
        for f in cdt.finite_faces():
            if f in out:
                continue
            tris.append(
                [index[(f.vertex(k).point().x(), f.vertex(k).point().y())] for k in range(3)]
            )
        return Mesh(
            vertices=np.asarray(verts, dtype=np.float64).reshape(-1, 2),
            cells=np.asarray(tris, dtype=np.int64).reshape(-1, 3),
            dim=2,
            engine=self.name,
            info={
                "time_s": dt,
                "switches": f"make_conforming_Delaunay_2, {len(plc.holes)} hole seeds (no refinement)",
                "promise": "conforming_delaunay",
                "complete": True,
            },
        )
