"""``harness check --input PLC_FILE --mesh MESH_FILE [--json OUT]``.

Owns the subcommand: read the input (``harness.io.read``) and the mesh (``harness.io.read_mesh``
when the io module provides it, otherwise ``meshio``), run every applicable check of
``harness.checks.run_all``, print a table, optionally write the results as JSON, and exit
1 if any applicable check fails (0 if all pass; 2 if a file cannot be read, the checks are
unavailable or one of them raised -- never a silent pass).
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

import numpy as np

from harness.compare.base import Bounds
from harness.mesh import Mesh
from harness.plc import PLC


class MeshReadError(ValueError):
    """A mesh file could not be read as a triangle (2D) or tetrahedron (3D) mesh."""


def add_parser(subparsers: Any) -> None:
    p = subparsers.add_parser("check", help="run every applicable check on a mesh of an input")
    p.add_argument(
        "--input", required=True, help="the input PLC/PSLG file (.poly, .off, .smesh, ...)"
    )
    p.add_argument(
        "--mesh", required=True, help="the mesh file (.vtu, .mesh, .msh, .ele/.node, ...)"
    )
    p.add_argument("--json", default=None, help="write the check results to this JSON file")
    p.add_argument(
        "--radius-edge", type=float, default=None, help="radius-edge bound to check against"
    )
    p.add_argument(
        "--max-size",
        type=float,
        default=None,
        help="maximum area (2D) / volume (3D) to check against",
    )
    p.set_defaults(func=run)


def read_plc(path: str) -> PLC:
    try:
        from harness.io import read
    except ImportError as exc:
        raise RuntimeError(f"harness.io.read unavailable ({exc})") from exc
    return read(path)


def read_mesh(path: str, dim: int | None = None) -> Mesh:
    """A :class:`Mesh` from a file: harness.io's mesh reader if it has one, else meshio.

    ``dim`` (the input's dimension) selects triangles (2D) or tetrahedra (3D); without it the
    highest-dimensional cells present are used. Raises :class:`MeshReadError` naming the file.
    """
    try:
        from harness import io as hio

        reader = getattr(hio, "read_mesh", None)
    except ImportError:
        reader = None
    if reader is not None:
        return reader(path)
    try:
        import meshio
    except ImportError as exc:
        raise RuntimeError(f"neither harness.io.read_mesh nor meshio is available ({exc})") from exc
    try:
        m = meshio.read(path)
    except (Exception, SystemExit) as exc:  # meshio calls sys.exit on an unreadable file
        raise MeshReadError(f"{path}: cannot read mesh ({type(exc).__name__}: {exc})") from exc
    tets = [b.data for b in m.cells if b.type == "tetra"]
    tris = [b.data for b in m.cells if b.type == "triangle"]
    if dim is None:
        dim = 3 if tets else 2
    pts = np.asarray(m.points, dtype=np.float64)
    if dim == 2:
        if not tris:
            raise MeshReadError(f"{path}: no triangle cells for a 2D input")
        if pts.shape[1] == 3:
            if np.any(pts[:, 2] != 0):
                raise MeshReadError(f"{path}: 2D input but mesh points have non-zero z")
            pts = pts[:, :2]
        return Mesh(pts, np.concatenate(tris), dim=2, engine=f"file:{path}")
    if not tets:
        raise MeshReadError(f"{path}: no tetrahedron cells for a 3D input")
    faces = np.concatenate(tris).astype(np.int64) if tris else None
    return Mesh(pts, np.concatenate(tets), dim=3, faces=faces, engine=f"file:{path}")


def _table(results: list[dict[str, Any]]) -> str:
    rows = [("check", "result", "message")]
    for r in results:
        res = "n/a" if not r["applicable"] else ("PASS" if r["passed"] else "FAIL")
        if r.get("error"):
            res = "ERROR"
        msg = r["message"]
        if r["applicable"] and not r["passed"] and r.get("witness") not in (None, [], {}):
            msg += f"  witness={json.dumps(r['witness'], default=str)[:120]}"
        rows.append((r["name"], res, msg))
    w0 = max(len(r[0]) for r in rows)
    w1 = max(len(r[1]) for r in rows)
    lines = [f"{a:<{w0}}  {b:<{w1}}  {c}" for a, b, c in rows]
    lines.insert(1, "-" * min(100, max(len(x) for x in lines)))
    return "\n".join(lines)


def run(ns: argparse.Namespace) -> int:
    from harness.report.checking import ChecksUnavailable, run_checks_inprocess

    try:
        plc = read_plc(ns.input)
    except Exception as exc:  # noqa: BLE001 - report which file and why
        print(
            f"harness check: cannot read input {ns.input}: {type(exc).__name__}: {exc}",
            file=sys.stderr,
        )
        return 2
    try:
        mesh = read_mesh(ns.mesh, plc.dim)
    except Exception as exc:  # noqa: BLE001
        print(
            f"harness check: cannot read mesh {ns.mesh}: {type(exc).__name__}: {exc}",
            file=sys.stderr,
        )
        return 2
    bounds = None
    if ns.radius_edge is not None or ns.max_size is not None:
        bounds = Bounds(radius_edge=ns.radius_edge, max_size=ns.max_size)
    try:
        results = run_checks_inprocess(mesh, plc, bounds)
    except ChecksUnavailable as exc:
        print(f"harness check: {exc}", file=sys.stderr)
        return 2
    print(f"input {ns.input}: {plc.dim}D, {plc.n_vertices} vertices; mesh {ns.mesh}: "
          f"{len(mesh.vertices)} vertices, {len(mesh.cells)} cells")  # fmt: skip
    print(_table(results))
    errored = [r["name"] for r in results if r.get("error")]
    failed = [
        r["name"] for r in results if r["applicable"] and not r["passed"] and not r.get("error")
    ]
    applicable = sum(1 for r in results if r["applicable"])
    print(
        f"{applicable - len(failed)} of {applicable} applicable checks passed"
        + (f"; FAILED: {', '.join(failed)}" if failed else "")
    )
    if ns.json:
        doc = {
            "schema": "incremesh-check/1",
            "input": ns.input,
            "mesh": ns.mesh,
            "passed": not failed and not errored,
            "results": results,
        }
        with open(ns.json, "w") as fh:
            json.dump(doc, fh, indent=1, default=str)
    if errored:
        print(f"harness check: check(s) raised: {', '.join(errored)}", file=sys.stderr)
    if applicable == 0:
        print("harness check: no check applies to this input/mesh pair", file=sys.stderr)
        return 2
    if failed:
        return 1
    return 2 if errored else 0
