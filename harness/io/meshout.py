"""Writing output meshes (:class:`harness.mesh.Mesh`): ``.vtu``, Medit ``.mesh``, Gmsh ``.msh``
through meshio (round trips checked in tests/test_io_write.py), TetGen/Triangle files ours.

Each file is written to a temporary file in the destination directory and renamed over the
destination, so a failed write never leaves a partial file. Boundary triangles (``Mesh.faces``,
3D) and subsegments (``Mesh.edges``, 2D) are written as a second cell block carrying the input
facet/segment id (``face_markers``/``edge_markers``) as their reference: ``medit:ref`` in
Medit, the physical tag in Gmsh, a ``marker`` cell array in VTU (cells carry their region
attribute there, or 0).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from harness.errors import WriteError
from harness.io._atomic import atomic_via
from harness.mesh import Mesh


def _meshio_mesh(mesh: Mesh, fmt: str):  # -> meshio.Mesh
    import meshio

    cell_type = "triangle" if mesh.dim == 2 else "tetra"
    blocks = [(cell_type, np.asarray(mesh.cells, dtype=np.int64))]
    ca = mesh.cell_attributes
    cell_marks = (np.zeros(len(mesh.cells), dtype=np.int64) if ca is None
                  else np.asarray(ca).astype(np.int64))
    marks = [cell_marks]
    if mesh.dim == 3 and mesh.faces is not None and len(mesh.faces):
        blocks.append(("triangle", np.asarray(mesh.faces, dtype=np.int64)))
        fm = mesh.face_markers
        marks.append(np.zeros(len(mesh.faces), dtype=np.int64) if fm is None
                     else np.asarray(fm, dtype=np.int64))
    if mesh.dim == 2 and mesh.edges is not None and len(mesh.edges):
        blocks.append(("line", np.asarray(mesh.edges, dtype=np.int64)))
        em = mesh.edge_markers
        marks.append(np.zeros(len(mesh.edges), dtype=np.int64) if em is None
                     else np.asarray(em, dtype=np.int64))
    key = {"medit": "medit:ref", "vtu": "marker"}.get(fmt)
    if fmt == "gmsh":
        cell_data = {"gmsh:physical": marks, "gmsh:geometrical": marks}
    else:
        assert key is not None
        cell_data = {key: marks}
    return meshio.Mesh(np.asarray(mesh.vertices, dtype=np.float64), blocks, cell_data=cell_data)


def write_mesh(mesh: Mesh, path: str | Path) -> list[Path]:
    """Write ``mesh`` by extension; returns the files written."""
    import meshio

    path = Path(path)
    ext = path.suffix.lower()
    if ext in (".node", ".ele", ".face") or (ext == ".poly" and mesh.dim == 2):
        from harness.io.tetgen import write_tetgen_mesh

        return write_tetgen_mesh(mesh, path)
    fmt = {".vtu": "vtu", ".mesh": "medit", ".msh": "gmsh"}.get(ext)
    if fmt is None:
        raise WriteError(f"{path}: no mesh writer for extension {ext!r} "
                         "(use .vtu, .mesh, .msh, .node/.ele/.face, or .poly for 2D)")
    m = _meshio_mesh(mesh, fmt)

    def go(tmp: Path) -> None:
        if fmt == "gmsh":
            meshio.write(str(tmp), m, file_format="gmsh22", binary=False)
        elif fmt == "vtu":
            meshio.write(str(tmp), m, file_format="vtu", binary=True)
        else:
            meshio.write(str(tmp), m, file_format=fmt)

    atomic_via(path, go)
    return [path]
