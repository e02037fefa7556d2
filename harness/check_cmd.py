"""``harness check --input PLC_FILE --mesh MESH_FILE [--json OUT]``.

Owns the subcommand: read the input (``harness.io.read``) and validate it exactly
(``harness.validate``: a bad input is reported by its named error, and nothing is checked
against it), read the mesh (``harness.io.read_mesh`` when the io module provides it,
otherwise ``meshio``), judge it with :func:`harness.report.checking.judge` -- the same code
path and verdict as ``harness run`` -- print a table, optionally write the results as JSON.

Exit status (the table of :data:`harness.cli.EXIT_CODES`): 0 every applicable check passed;
1 a check failed; 2 a file could not be read, the checks are unavailable, a check raised, or no
check applies (never a silent pass); 3 the input is invalid (the validator's named error is
printed). A mesh file says nothing about whether its engine completed, so the verdict
``incomplete`` of ``harness run`` does not arise here (were it to, it would exit 1: not a pass).
"""

from __future__ import annotations

import argparse
import json
import sys
from fractions import Fraction
from typing import Any

import numpy as np

from harness.compare.base import Bounds
from harness.mesh import Mesh
from harness.plc import PLC

EXIT_PASS, EXIT_FAIL, EXIT_UNCHECKED, EXIT_INVALID_INPUT = 0, 1, 2, 3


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
        "--no-validate",
        action="store_true",
        help="check the mesh even if the input is invalid (default: stop with exit status 3)",
    )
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
        from harness.cli import install_hint

        raise RuntimeError(
            f"neither harness.io.read_mesh nor meshio is available ({exc}){install_hint(exc)}"
        ) from exc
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
        return Mesh(pts, np.concatenate(tris), dim=2, engine=f"file:{path}",
                    exact_vertices=_exact_points(path, pts, m.point_data))  # fmt: skip
    if not tets:
        raise MeshReadError(f"{path}: no tetrahedron cells for a 3D input")
    faces = np.concatenate(tris).astype(np.int64) if tris else None
    return Mesh(pts, np.concatenate(tets), dim=3, faces=faces, engine=f"file:{path}",
                exact_vertices=_exact_points(path, pts, m.point_data))  # fmt: skip


def _exact_points(path: str, pts: np.ndarray, data: dict[str, Any]) -> list | None:
    """Exact positions from the point data the ``incremesh`` command writes: vertex i is
    exactly ``P[a] + s (P[b] - P[a])`` when ``exact_a[i] >= 0`` (a segment point), exactly
    ``P[o] + u (P[p] - P[o]) + v (P[q] - P[o])`` when ``exact_o[i] >= 0`` (a facet point, 3D),
    else exactly its coordinates. None when the file has no such data."""
    if not all(k in data for k in ("exact_a", "exact_b", "exact_s")):
        return None
    n = len(pts)

    def column(name: str, dtype: Any) -> np.ndarray:
        c = np.asarray(data[name]).astype(dtype).ravel()
        if len(c) != n:
            raise MeshReadError(f"{path}: {name} does not have one value per point")
        return c

    a, b, s = column("exact_a", np.int64), column("exact_b", np.int64), column("exact_s", float)
    faces = all(k in data for k in ("exact_o", "exact_p", "exact_q", "exact_u", "exact_v"))
    if faces:
        opq = np.column_stack([column(k, np.int64) for k in ("exact_o", "exact_p", "exact_q")])
        uv = np.column_stack([column(k, float) for k in ("exact_u", "exact_v")])
    P = [tuple(Fraction(float(x)) for x in p) for p in pts]

    def frame(i: int, ids: list[int], params: list[float]) -> list[Fraction]:
        if not all(0 <= j < n and j != i for j in ids):
            raise MeshReadError(f"{path}: point {i}: exact definition refers to points "
                                f"{', '.join(map(str, ids))}")  # fmt: skip
        if not all(np.isfinite(params)):
            raise MeshReadError(f"{path}: point {i}: an exact parameter is not finite")
        return [Fraction(float(t)) for t in params]

    out = []
    for i in range(n):
        if a[i] >= 0:
            (si,) = frame(i, [int(a[i]), int(b[i])], [s[i]])
            A, B = P[int(a[i])], P[int(b[i])]
            out.append(tuple(A[k] + si * (B[k] - A[k]) for k in range(len(A))))
        elif faces and opq[i, 0] >= 0:
            u, v = frame(i, [int(j) for j in opq[i]], list(uv[i]))
            O, Q1, Q2 = (P[int(j)] for j in opq[i])
            out.append(tuple(O[k] + u * (Q1[k] - O[k]) + v * (Q2[k] - O[k])
                             for k in range(len(O))))  # fmt: skip
        else:
            out.append(P[i])
    return out


def _table(results: list[dict[str, Any]]) -> str:
    rows = [("check", "result", "message")]
    label = {"pass": "PASS", "fail": "FAIL", "incomplete": "INCOMPLETE", "error": "ERROR",
             "n/a": "n/a", "not-promised": "not promised"}  # fmt: skip
    for r in results:
        msg = r["message"]
        if r["outcome"] in ("fail", "incomplete") and r.get("witness") not in (None, [], {}):
            msg += f"  witness={json.dumps(r['witness'], default=str)[:120]}"
        rows.append((r["name"], label.get(r["outcome"], r["outcome"]), msg))
    w0 = max(len(r[0]) for r in rows)
    w1 = max(len(r[1]) for r in rows)
    lines = [f"{a:<{w0}}  {b:<{w1}}  {c}" for a, b, c in rows]
    lines.insert(1, "-" * min(100, max(len(x) for x in lines)))
    return "\n".join(lines)


def _validate(plc: PLC) -> str:
    """"" if ``plc`` is a valid input, else ``"ErrorName: message"`` of the exact validator."""
    from harness.errors import InputError
    from harness.validate import validate

    try:
        validate(plc, angles=False)
    except InputError as exc:
        return f"{type(exc).__name__}: {exc}"
    return ""


def run(ns: argparse.Namespace) -> int:
    from harness.report.checking import judge

    try:
        plc = read_plc(ns.input)
    except Exception as exc:  # noqa: BLE001 - report which file and why
        print(
            f"harness check: cannot read input {ns.input}: {type(exc).__name__}: {exc}",
            file=sys.stderr,
        )
        return EXIT_UNCHECKED
    invalid = _validate(plc)
    if invalid:
        print(f"harness check: invalid input {ns.input}: {invalid}", file=sys.stderr)
        if not ns.no_validate:
            return EXIT_INVALID_INPUT
    try:
        mesh = read_mesh(ns.mesh, plc.dim)
    except Exception as exc:  # noqa: BLE001
        print(
            f"harness check: cannot read mesh {ns.mesh}: {type(exc).__name__}: {exc}",
            file=sys.stderr,
        )
        return EXIT_UNCHECKED
    bounds = None
    if ns.radius_edge is not None or ns.max_size is not None:
        bounds = Bounds(radius_edge=ns.radius_edge, max_size=ns.max_size)
    j = judge(mesh, plc, bounds)
    if j.status != "ok":
        print(f"harness check: {j.message}", file=sys.stderr)
        return EXIT_UNCHECKED
    print(f"input {ns.input}: {plc.dim}D, {plc.n_vertices} vertices; mesh {ns.mesh}: "
          f"{len(mesh.vertices)} vertices, {len(mesh.cells)} cells")  # fmt: skip
    print(_table(j.results))
    sm = j.summary
    failed = [r["name"] for r in j.results if r["outcome"] == "fail"]
    incomplete = [r["name"] for r in j.results if r["outcome"] == "incomplete"]
    errored = [r["name"] for r in j.results if r["outcome"] == "error"]
    applicable = sm["pass"] + sm["fail"] + sm["incomplete"] + sm["error"] + sm["not_promised"]
    print(
        f"verdict: {j.verdict}; of {applicable} applicable checks {sm['pass']} passed, "
        f"{sm['fail']} failed, {sm['incomplete']} incomplete, {sm['error']} raised"
        + (f"; FAILED: {', '.join(failed)}" if failed else "")
        + (f"; INCOMPLETE: {', '.join(incomplete)}" if incomplete else "")
        + (f"; RAISED: {', '.join(errored)}" if errored else "")
    )
    if ns.json:
        doc = {
            "schema": "incremesh-check/1",
            "input": ns.input,
            "mesh": ns.mesh,
            "input_validation": invalid or "ok",
            "verdict": j.verdict,
            "passed": j.verdict == "pass",
            "summary": sm,
            "results": j.results,
        }
        with open(ns.json, "w") as fh:
            json.dump(doc, fh, indent=1, default=str)
    if errored:
        print(f"harness check: check(s) raised: {', '.join(errored)}", file=sys.stderr)
    if applicable == 0:
        print("harness check: no check applies to this input/mesh pair", file=sys.stderr)
        return EXIT_UNCHECKED
    if failed or j.verdict == "incomplete":  # an incomplete mesh is not a pass
        return EXIT_FAIL
    return EXIT_PASS if j.verdict == "pass" else EXIT_UNCHECKED
