"""Reading input files into the PLC model and writing meshes and PLCs.

``read(path, **opts)`` returns a :class:`harness.plc.PLC` (2D or 3D, by content) or raises a
named :class:`harness.errors.InputError` subclass (``ParseError`` for malformed files, with
file and line). It only parses: call :func:`harness.validate.validate` for the exact checks.

Formats read (by extension, case-insensitive):

=========================  ==================================================  ==========
extension                  content                                             reader
=========================  ==================================================  ==========
.poly                      TetGen PLC (3D) or Triangle PSLG (2D), by header    ours
.smesh                     TetGen surface mesh PLC                             ours
.node                      TetGen/Triangle point set                           ours
.off                       OFF/NOFF/COFF, polygonal faces                      ours
.stl                       ASCII or binary (size rule), multi-solid            ours
.obj                       Wavefront OBJ (faces, polylines, continuations)     ours
.ply                       ASCII, binary little/big endian                     meshio
.mesh                      Medit (Triangles, Quadrilaterals)                   meshio
=========================  ==================================================  ==========

Options: ``merge_duplicates`` (any format: weld exactly equal vertices, map old -> new in
``plc.info["vertex_map"]``); for surfaces (OFF/STL/OBJ/PLY/Medit) ``merge_coplanar`` (merge exactly coplanar
adjacent triangles into polygonal facets, see :mod:`harness.io.surface`). STL corners are
always identified by exact coordinates, since the format has no shared vertices.

``write(mesh, path)`` writes a :class:`harness.mesh.Mesh` (``.vtu``, ``.mesh``, ``.msh``,
``.node/.ele/.face``, 2D ``.poly``); ``write_plc(plc, path)`` writes a PLC (``.poly``,
``.smesh``, ``.off``, ``.node``). All writes are atomic (temporary file + rename).
"""

from __future__ import annotations

from pathlib import Path

from harness.errors import UnsupportedFormatError, WriteError
from harness.mesh import Mesh
from harness.plc import PLC

__all__ = ["READ_EXTENSIONS", "SURFACE_EXTENSIONS", "read", "write", "write_plc"]

SURFACE_EXTENSIONS = (".off", ".stl", ".obj", ".ply", ".mesh")
READ_EXTENSIONS = (".poly", ".smesh", ".node") + SURFACE_EXTENSIONS


def read(path: str | Path, *, merge_duplicates: bool = False, merge_coplanar: bool = False,
         fmt: str | None = None) -> PLC:
    """Read ``path`` into a PLC; ``fmt`` (an extension such as ``"off"``) overrides the name."""
    from harness.io import tetgen
    from harness.io.surface import to_plc, weld_plc

    path = Path(path)
    ext = "." + fmt.lstrip(".").lower() if fmt else path.suffix.lower()
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no such file")
    tet = {".poly": tetgen.read_poly, ".smesh": tetgen.read_smesh, ".node": tetgen.read_node}
    if ext in tet:
        plc = tet[ext](path)
        return weld_plc(plc) if merge_duplicates else plc
    if ext == ".off":
        from harness.io.off import read_off

        surf = read_off(path)
    elif ext == ".stl":
        from harness.io.stl import read_stl

        surf = read_stl(path)
    elif ext == ".obj":
        from harness.io.obj import read_obj

        surf = read_obj(path)
    elif ext in (".ply", ".mesh"):
        from harness.io.meshio_formats import read_meshio_surface

        surf = read_meshio_surface(path, "ply" if ext == ".ply" else "medit")
    else:
        raise UnsupportedFormatError(f"no reader for extension {ext!r} "
                                     f"(known: {', '.join(READ_EXTENSIONS)})", str(path))
    return to_plc(surf, merge_duplicates=merge_duplicates, merge_coplanar=merge_coplanar)


def write(mesh: Mesh, path: str | Path) -> list[Path]:
    """Write an output mesh by extension (atomic); returns the paths written."""
    from harness.io.meshout import write_mesh

    return write_mesh(mesh, path)


def write_plc(plc: PLC, path: str | Path) -> Path:
    """Write a PLC as ``.poly`` (2D/3D), ``.smesh`` or ``.off`` (3D), ``.node`` (atomic)."""
    from harness.io import tetgen
    from harness.io.off import write_off

    path = Path(path)
    ext = path.suffix.lower()
    if ext == ".poly":
        tetgen.write_poly(plc, path)
    elif ext == ".smesh":
        tetgen.write_smesh(plc, path)
    elif ext == ".off":
        write_off(plc, path)
    elif ext == ".node":
        tetgen.write_node(plc, path)
    else:
        raise WriteError(f"{path}: no PLC writer for {ext!r} (use .poly, .smesh, .off, .node)")
    return path
