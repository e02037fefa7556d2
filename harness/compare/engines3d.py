"""3D engine adapters: TetGen (``meshpy.tet``, or the ``tetgen`` package on a triangulated
surface) and CGAL Mesh_3 on a polyhedral domain (``cgal`` SWIG bindings).

Owns the translation of a 3D :class:`~harness.plc.PLC` and :class:`~harness.compare.base.Bounds`
into each tool's input and switches, and of its output back into a :class:`~harness.mesh.Mesh`.
"""

from __future__ import annotations

import os
import tempfile
import time

import numpy as np

from harness.compare.base import Bounds, Engine, EngineUnavailable, fixed
from harness.compare.surface import plc_surface
from harness.mesh import Mesh
from harness.plc import PLC


def _drop_unreferenced(vertices: np.ndarray, cells: np.ndarray, *others: np.ndarray | None):
    """Renumber so that only vertices used by ``cells`` remain; apply the map to ``others``."""
    used = np.unique(cells.ravel()) if len(cells) else np.zeros(0, dtype=np.int64)
    remap = -np.ones(len(vertices), dtype=np.int64)
    remap[used] = np.arange(len(used))
    out = [vertices[used], remap[cells]]
    for o in others:
        if o is None:
            out.append(None)
        else:
            keep = np.all(remap[o] >= 0, axis=1)
            out.append((remap[o][keep], keep))
    return out



def _orient_like_us(V: np.ndarray, C: np.ndarray) -> np.ndarray:
    """Reorder third-party tets to our orientation convention (orient3d = +1).

    Engines use one convention for all their tets; the majority sign of the float volumes tells
    which. This only relabels the engine's output: the validity check then decides every tet's
    orientation exactly, so a tet the engine got wrong still fails there.
    """
    if len(C) == 0:
        return C
    a, b, c, d = (V[C[:, k]] for k in range(4))
    vol = np.einsum("ij,ij->i", np.cross(b - a, c - a), d - a)
    return C[:, [0, 1, 3, 2]] if np.median(vol) < 0 else C

class TetGenEngine(Engine):
    name = "tetgen"
    dims = (3,)
    promises = (
        "TetGen (Si), switches -pq<ratio>a<vol>: constrained Delaunay tetrahedralization that "
        "conforms to every input facet and segment (boundary recovered with Steiner points); "
        "radius-edge bound guaranteed only for inputs without angles below 60 degrees."
    )
    promised = frozenset({"validity", "conformity", "constrained_delaunay", "quality"})

    def _backend(self) -> str | None:
        try:
            import meshpy.tet  # noqa: F401

            return "meshpy"
        except ImportError:
            pass
        try:
            import tetgen  # noqa: F401

            return "tetgen"
        except ImportError:
            return None

    def available(self) -> tuple[bool, str]:
        b = self._backend()
        if b is None:
            return False, "neither 'meshpy' nor 'tetgen' python package is installed"
        return True, f"TetGen via {'meshpy.tet' if b == 'meshpy' else 'tetgen (pyvista)'}"

    def switches(self, bounds: Bounds) -> str:
        s = "pQ"
        if bounds.radius_edge is not None:
            s += "q" + fixed(bounds.radius_edge, 6)
        if bounds.max_size is not None:
            s += "a" + fixed(bounds.max_size)
        return s

    def mesh(self, plc: PLC, bounds: Bounds, budget: float) -> Mesh:
        backend = self._backend()
        if backend is None:
            raise EngineUnavailable("neither 'meshpy' nor 'tetgen' is installed")
        sw = self.switches(bounds)
        if backend == "meshpy":
            from meshpy import tet

            mi = tet.MeshInfo()
            mi.set_points([tuple(map(float, p)) for p in plc.vertices])
            facets = [[[int(x) for x in poly] for poly in f.polygons] for f in plc.facets]
            holestarts = [
                [tuple(map(float, h)) for h in np.asarray(f.holes).reshape(-1, 3)]
                for f in plc.facets
            ]
            mi.set_facets_ex(
                facets, facet_holestarts=holestarts, markers=list(range(1, len(facets) + 1))
            )
            if plc.holes is not None and len(plc.holes):
                mi.set_holes([tuple(map(float, h)) for h in plc.holes])
            t0 = time.perf_counter()
            out = tet.tetrahedralize(mi, tet.Options(sw))
            dt = time.perf_counter() - t0
            V = np.asarray(out.points, dtype=np.float64).reshape(-1, 3)
            C = np.asarray(out.elements, dtype=np.int64).reshape(-1, 4)
            F = np.asarray(out.faces, dtype=np.int64).reshape(-1, 3)
            FM = np.asarray(out.face_markers, dtype=np.int64).ravel() - 1
        else:
            import tetgen

            sv, st = plc_surface(plc)
            t0 = time.perf_counter()
            tg = tetgen.TetGen(sv, st.astype(np.int32))
            V, C, _attr, _ = tg.tetrahedralize(switches=sw)
            dt = time.perf_counter() - t0
            V = np.asarray(V, dtype=np.float64)
            C = np.asarray(C, dtype=np.int64).reshape(-1, 4)
            F, FM = None, None
        # TetGen orders each tet so that orient3d is negative in our convention; flip to positive.
        C = _orient_like_us(V, C)
        return Mesh(
            vertices=V,
            cells=C,
            dim=3,
            faces=F,
            face_markers=FM,
            engine=self.name,
            info={
                "time_s": dt,
                "switches": sw
                + (
                    " (meshpy.tet)"
                    if backend == "meshpy"
                    else " (tetgen pkg, triangulated surface)"
                ),
                "promise": "constrained_delaunay",
                "complete": True,
            },
        )


class CgalMesh3Engine(Engine):
    name = "cgal-mesh3"
    dims = (3,)
    promises = (
        "CGAL Mesh_3 on a Polyhedral_mesh_domain_3 without feature protection: a restricted "
        "Delaunay mesh whose boundary approximates the input surface (facet_distance bound), "
        "not conforming to input edges or facets; judged by Hausdorff distance."
    )
    promised = frozenset({"validity", "quality"})
    approximates_boundary = True

    def available(self) -> tuple[bool, str]:
        try:
            from CGAL import CGAL_Mesh_3  # noqa: F401
            from CGAL.CGAL_Polyhedron_3 import Polyhedron_3  # noqa: F401
        except ImportError as exc:
            return False, f"python package 'cgal' (CGAL SWIG bindings) not installed ({exc})"
        try:
            import meshio  # noqa: F401
        except ImportError as exc:
            return False, f"'meshio' is needed to read CGAL's Medit output ({exc})"
        return True, "cgal (PyPI, SWIG bindings)"

    def mesh(self, plc: PLC, bounds: Bounds, budget: float) -> Mesh:
        try:
            import meshio
            from CGAL import CGAL_Mesh_3 as M3
            from CGAL.CGAL_Polyhedron_3 import Polyhedron_3
        except ImportError as exc:
            raise EngineUnavailable(str(exc)) from exc
        if not plc.facets:
            # (CGAL's polyhedron builder segfaults on a surface without facets.)
            raise ValueError("CGAL Mesh_3 meshes a closed facet surface; the input has no facets")
        sv, st = plc_surface(plc, oriented=True)
        diag = float(np.linalg.norm(sv.max(axis=0) - sv.min(axis=0)))
        # CGAL's cell_size bounds the circumradius. Of all tets with circumradius R the regular
        # one has the largest volume, 8 R^3 / (9 sqrt 3); so R = (9 sqrt(3) V / 8)^(1/3) keeps
        # every tet within the volume bound V. Without a bound: a tenth of the diagonal.
        if bounds.max_size is not None:
            h = (9.0 * np.sqrt(3.0) * bounds.max_size / 8.0) ** (1.0 / 3.0)
        else:
            h = diag / 10.0
        ratio = bounds.radius_edge if bounds.radius_edge is not None else 0.0
        with tempfile.TemporaryDirectory(prefix="incremesh-cgal-") as tmp:
            off, med = os.path.join(tmp, "in.off"), os.path.join(tmp, "out.mesh")
            with open(off, "w") as fh:
                fh.write(f"OFF\n{len(sv)} {len(st)} 0\n")
                fh.writelines(" ".join(repr(float(x)) for x in p) + "\n" for p in sv)
                fh.writelines(f"3 {t[0]} {t[1]} {t[2]}\n" for t in st)
            t0 = time.perf_counter()
            poly = Polyhedron_3(off)
            if poly.size_of_facets() != len(st):
                raise ValueError(
                    f"CGAL read {poly.size_of_facets()} of {len(st)} facets (not a valid polyhedron)"
                )
            domain = M3.Polyhedral_mesh_domain_3(poly)
            crit = M3.Default_mesh_criteria()
            crit.facet_angle(25).facet_size(h).facet_distance(diag / 200.0).cell_size(h)
            if ratio:
                crit.cell_radius_edge_ratio(ratio)
            params = M3.Mesh_3_parameters()
            params.no_perturb()
            params.no_exude()
            c3t3 = M3.make_mesh_3(domain, crit, params)
            dt = time.perf_counter() - t0
            c3t3.output_to_medit(med)
            m = meshio.read(med)
        V = np.asarray(m.points, dtype=np.float64)
        C = np.concatenate(
            [b.data for b in m.cells if b.type == "tetra"] or [np.zeros((0, 4))]
        ).astype(np.int64)
        V, C = _drop_unreferenced(V, C)
        C = _orient_like_us(V, C)
        return Mesh(
            vertices=V,
            cells=C,
            dim=3,
            engine=self.name,
            info={
                "time_s": dt,
                "switches": f"cell_radius_edge_ratio={ratio:g} cell_size=facet_size={h:.6g} "
                f"facet_distance={diag / 200.0:.6g} facet_angle=25 no_perturb no_exude",
                "promise": "approximates_boundary",
                "complete": True,
            },
        )
