"""``harness fuzz``: Hypothesis-driven campaigns over the generators, library calls isolated.

Owns: the ``fuzz`` subcommand, the campaign loop, the isolated worker, the exact output
properties checked per target, and the findings written to ``--out``
(default ``corpus/regressions/``).

Targets (``harness fuzz --list``): ``delaunay3d``, ``delaunay2d``, ``in-plane`` (Delaunay
triangulation of coplanar 3D points inside their plane), ``mesh2d`` (20.7 degrees),
``mesh2d-q30`` (30 degrees), ``mesh3d`` (radius-edge 2), ``threads3d`` (the 3D mesher with
two threads against one), ``angles3d``, ``angles2d`` (the small-angle classification). A target whose library function is
missing is skipped with a message. Findings go to ``OUT/MANIFEST.tsv`` with the expected
outcome ``mesh``; a row already listed there (e.g. corrected by hand to a known limitation)
is kept as it is.

How a campaign works. A Hypothesis test is built from the target's strategy and run
programmatically (``max_examples = --examples``, ``hypothesis.seed(--seed)``, no example
database: the same command gives the same campaign). Each example is sent to a worker process
(``multiprocessing``, *spawn* start method) which calls the library; the parent waits at most
``--timeout`` seconds for the call (starting the worker does not count). A worker that dies
(segfault, abort) is a ``crash`` finding; one that does not answer in time is killed and is a
``timeout`` finding; an exception raised by the library on a valid input is an ``error``
finding; an output that fails an exact property (or a run that stopped on its budget) is a
``wrong`` finding; a checker that raises is a ``check-error`` finding. Each kind raises its
own exception class, so Hypothesis shrinks each separately (new calls during shrinking are
bounded by ``--shrink-budget`` seconds); the worker is restarted and the campaign goes on.
Hypothesis stops generating at the first failure, so a campaign runs in rounds: findings of
earlier rounds count as known (same kind and message up to numbers) and the next round, with
the next seed, looks for different ones. The shrunk input of each finding is written as a
``.node`` (point sets) or ``.poly`` file with a JSON record (target, kind, error, traceback,
exit code, input file, problems) and listed in ``OUT/MANIFEST.tsv`` with its expected outcome.

Properties checked, exactly (:mod:`harness.checks.exact`, Fractions; never ``incremesh``):
Delaunay targets: indices in range, every input point a vertex, every simplex positively
oriented, the union is the convex hull (all points on the inner side or the plane of every
boundary face), then :func:`harness.checks.run_all` (validity; Delaunay: empty open
circumballs). In-plane: the same structure in the projection onto the coordinate plane most
parallel to the points' plane, and no point strictly inside a triangle's diametral ball in
3D. Meshers: the run completed, :func:`harness.checks.run_all` (validity, conformity,
Delaunay) and the exact area equal to the PSLG's domain area
(:func:`harness.generators.families2d.pslg_domain_area`).

The 3D mesher target ``mesh3d`` runs our mesher through its :mod:`harness.compare` adapter on
the degenerate PLC strategies (:func:`harness.generators.strategies.plc3_inputs`: cospherical
and coplanar sets, grids of cubes, slanted facets, one-ulp perturbations, thin slabs, small
dihedral angles) with a budget of 0.4 x ``--timeout``; it is judged by
:func:`mesh3d_problems`: the run completed, the exact structural checks and the 2D/3D
agreement of each facet's own mesh (when the mesher reports one) pass, and the call did not
overrun its budget (:func:`budget_problems`). ``cmp-tetgen3d`` is the same target with TetGen
as the engine under test (judged by the checks TetGen promises), which proves the machinery
on a real engine.

The target ``threads3d`` meshes each input with one thread and with two (radius-edge 2, the
same budgets) and asks for the same result bit for bit, or the same named error with the same
message (:func:`threads_problems`); runs stopped by their time limit are not compared.

The small-angle targets ``angles3d`` and ``angles2d`` compare the meshers' classification of
the input's feature pairs meeting below a threshold (60, 45, 37.5 and 70 degrees; the
library's ``stats["small_angle_pairs"]``) with the harness's exact one
(:class:`harness.checks.excuses.InputFeatures`): the counts must be equal.

Comparator targets (``cmp-triangle``, ``cmp-tetgen``, ``cmp-tetgen3d``; only when named) run
another engine through :mod:`harness.compare` and judge it by the checks it promises, which
exercises the checks on real meshes. Probe targets (``probe-abort``, ``probe-segfault``, ``probe-hang``,
``probe-raise``, ``probe-mixed``, ``probe-wrong``; only when named) misbehave on purpose on
some inputs: they show, and the tests check, that the isolation turns each misbehaviour into
a finding rather than the end of the campaign.
"""

from __future__ import annotations

import argparse
import functools
import hashlib
import importlib
import json
import math
import multiprocessing as mp
import re
import sys
import time
import traceback
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from fractions import Fraction
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from harness.plc import PLC

if TYPE_CHECKING:
    from hypothesis import strategies as st

DEFAULT_OUT = Path("corpus") / "regressions"
KINDS = ("crash", "timeout", "error", "wrong", "check-error")


# --------------------------------------------------------------------------- isolation


@dataclass
class Outcome:
    """What one isolated call did: ``ok`` (with ``value``), ``error``, ``crash``, ``timeout``."""

    status: str
    value: Any = None
    error: str = ""
    traceback: str = ""
    exitcode: int | None = None
    seconds: float = 0.0


def _resolve(path: str) -> Callable[..., Any]:
    mod, _, name = path.partition(":")
    obj: Any = importlib.import_module(mod)
    for part in name.split("."):
        obj = getattr(obj, part)
    return obj  # type: ignore[no-any-return]


def _worker_main(conn: Any) -> None:
    """Worker loop. Messages: ("load", path) imports a function and answers ("ready",);
    ("call", path, args) calls it and answers ("ok", value) or ("error", message, traceback);
    None ends the loop."""
    funcs: dict[str, Callable[..., Any]] = {}
    while True:
        try:
            msg = conn.recv()
        except EOFError:
            return
        if msg is None:
            return
        try:
            if msg[0] == "load":
                funcs[msg[1]] = _resolve(msg[1])
                reply: tuple[Any, ...] = ("ready",)
            else:
                _, path, args = msg
                fn = funcs.get(path) or _resolve(path)
                reply = ("ok", fn(*args))
        except Exception as exc:  # noqa: BLE001 - every library error is reported back
            reply = ("error", f"{type(exc).__name__}: {exc}", traceback.format_exc())
        try:
            conn.send(reply)
        except Exception as exc:  # noqa: BLE001 - e.g. an unpicklable result
            conn.send(("error", f"unpicklable result: {type(exc).__name__}: {exc}", ""))


class IsolatedCaller:
    """Calls ``module:function`` in a spawned worker process with a per-call timeout.

    One worker serves many calls (spawning costs an interpreter start); after a crash or a
    timeout the worker is gone or killed and a fresh one is started on the next call. Starting
    the worker and importing the function (``startup_timeout``) do not count against the
    call's ``timeout``: only the call itself does."""

    def __init__(self, timeout: float = 20.0, startup_timeout: float = 120.0) -> None:
        self.timeout = float(timeout)
        self.startup_timeout = float(startup_timeout)
        self._ctx = mp.get_context("spawn")
        self._proc: Any = None
        self._conn: Any = None
        self._loaded: set[str] = set()
        self.restarts = 0

    def _start(self) -> None:
        parent, child = self._ctx.Pipe()
        self._proc = self._ctx.Process(target=_worker_main, args=(child,), daemon=True)
        self._proc.start()
        child.close()
        self._conn = parent
        self._loaded = set()
        self.restarts += 1

    def _discard(self) -> int | None:
        proc, self._proc = self._proc, None
        if self._conn is not None:
            self._conn.close()
            self._conn = None
        if proc is None:
            return None
        if proc.is_alive():
            proc.kill()
        proc.join(5)
        return proc.exitcode  # type: ignore[no-any-return]

    def _roundtrip(self, msg: tuple[Any, ...], timeout: float, what: str,
                   t0: float) -> Outcome | tuple[Any, ...]:
        try:
            self._conn.send(msg)
            if not self._conn.poll(timeout):
                self._discard()
                return Outcome("timeout", error=f"no answer within {timeout:g} s ({what})",
                               seconds=time.perf_counter() - t0)
            return self._conn.recv()  # type: ignore[no-any-return]
        except (EOFError, BrokenPipeError, ConnectionResetError, OSError):
            code = self._discard()
            return Outcome("crash", error=_describe_exit(code) + f" ({what})", exitcode=code,
                           seconds=time.perf_counter() - t0)

    def call(self, path: str, *args: Any) -> Outcome:
        if self._proc is None or not self._proc.is_alive():
            self._discard()
            self._start()
        t0 = time.perf_counter()
        if path not in self._loaded:
            r = self._roundtrip(("load", path), self.startup_timeout, "loading " + path, t0)
            if isinstance(r, Outcome):
                return r
            if r[0] == "error":
                return Outcome("error", error=r[1], traceback=r[2],
                               seconds=time.perf_counter() - t0)
            self._loaded.add(path)
        t0 = time.perf_counter()
        reply = self._roundtrip(("call", path, args), self.timeout, "call", t0)
        if isinstance(reply, Outcome):
            return reply
        dt = time.perf_counter() - t0
        if reply[0] == "ok":
            return Outcome("ok", value=reply[1], seconds=dt)
        return Outcome("error", error=reply[1], traceback=reply[2], seconds=dt)

    def close(self) -> None:
        if self._conn is not None and self._proc is not None and self._proc.is_alive():
            try:
                self._conn.send(None)
            except OSError:
                pass
            self._proc.join(2)
        self._discard()

    def __enter__(self) -> IsolatedCaller:  # noqa: PYI034 - a final class in practice
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def _describe_exit(code: int | None) -> str:
    if code is None:
        return "worker died (exit code unknown)"
    if code < 0:
        import signal

        try:
            name = signal.Signals(-code).name
        except ValueError:
            name = f"signal {-code}"
        return f"worker killed by {name}"
    return f"worker exited with code {code}"


# --------------------------------------------------------------------------- worker calls


def call_delaunay(dim: int, vertices: np.ndarray) -> np.ndarray:
    """Worker side: ``incremesh.delaunay{dim}d(vertices)`` as a plain int64 array."""
    import incremesh

    fn = incremesh.delaunay3d if dim == 3 else incremesh.delaunay2d
    return np.asarray(fn(np.ascontiguousarray(vertices, dtype=np.float64)), dtype=np.int64)


def call_engine(engine: str, plc: PLC, bounds: Any, budget: float) -> Any:
    """Worker side: mesh ``plc`` with a :mod:`harness.compare` engine (the adapters
    ``harness run`` uses); returns its Mesh. ``bounds`` is a
    :class:`~harness.compare.base.Bounds` or just the radius-edge bound (a float or None)."""
    from harness.compare import get_engine
    from harness.compare.base import Bounds

    if not isinstance(bounds, Bounds):
        bounds = Bounds(radius_edge=bounds)
    mesh = get_engine(engine).mesh(plc, bounds, budget)
    mesh.info = {**(mesh.info or {}), "budget_s": float(budget)}
    return mesh


FUZZ_MAX_STEINER = 200_000  # small fuzz inputs need far fewer; more means "does not terminate"


def call_mesh2d(plc: PLC, radius_edge: float | None, budget: float) -> Any:
    """Worker side: ``incremesh.mesh2d`` with a time and Steiner budget, as a harness Mesh.

    Exact positions come from the documented definition of each segment vertex,
    ``a + s (b - a)`` with (a, b) input vertex ids (``vertex_segment_ab``) and
    ``s = vertex_segment_s``. An incomplete run returns only its
    vertices and ``info`` (complete, stop reason): converting a huge partial mesh would cost
    more than the call."""
    import incremesh

    from harness.mesh import Mesh

    kw: dict[str, Any] = {"time_limit": float(budget), "max_steiner": FUZZ_MAX_STEINER}
    if radius_edge is not None:
        kw["max_radius_edge"] = float(radius_edge)
    if plc.holes is not None and len(plc.holes):
        kw["holes"] = plc.holes
    res = incremesh.mesh2d(plc.vertices, plc.segments, **kw)
    V = np.asarray(res.vertices, dtype=np.float64)
    info = {"complete": bool(res.complete), "stop_reason": str(res.stop_reason)}
    if not res.complete:
        return Mesh(vertices=V, cells=np.zeros((0, 3), dtype=np.int64), dim=2, info=info)
    kind = np.asarray(res.vertex_kind)
    ab = np.asarray(res.vertex_segment_ab)
    sp = np.asarray(res.vertex_segment_s, dtype=np.float64)
    exact_v: list[tuple[Fraction, ...]] = []
    for i in range(len(V)):
        if kind[i] == 1:
            a, b = (tuple(Fraction(float(c)) for c in plc.vertices[int(j)]) for j in ab[i])
            t = Fraction(float(sp[i]))
            exact_v.append(tuple(ai + t * (bi - ai) for ai, bi in zip(a, b)))
        else:
            exact_v.append(tuple(Fraction(float(c)) for c in V[i]))
    return Mesh(vertices=V, cells=np.asarray(res.triangles, dtype=np.int64), dim=2,
                edges=np.asarray(res.subsegments, dtype=np.int64).reshape(-1, 2),
                edge_markers=np.asarray(res.subsegment_ids, dtype=np.int64).ravel(),
                exact_vertices=exact_v, engine="incremesh", info=info)


def probe_abort(dim: int, vertices: np.ndarray) -> np.ndarray:
    """Aborts (SIGABRT, like a failed C++ assertion) on inputs of more than 6 points."""
    if len(vertices) > 6:
        import os

        os.abort()
    return _fan(dim, vertices)


def probe_segfault(dim: int, vertices: np.ndarray) -> np.ndarray:
    """Dereferences address 0 (SIGSEGV) on inputs of more than 6 points."""
    if len(vertices) > 6:
        import ctypes

        ctypes.string_at(0)
    return _fan(dim, vertices)


def probe_hang(dim: int, vertices: np.ndarray) -> np.ndarray:
    """Sleeps for an hour on inputs of more than 6 points."""
    if len(vertices) > 6:
        time.sleep(3600)
    return _fan(dim, vertices)


def probe_raise(dim: int, vertices: np.ndarray) -> np.ndarray:
    """Raises on inputs of more than 6 points."""
    if len(vertices) > 6:
        raise ArithmeticError(f"probe refuses {len(vertices)} points")
    return _fan(dim, vertices)


def probe_mixed(dim: int, vertices: np.ndarray) -> np.ndarray:
    """Two different bugs: raises ValueError above 10 points, ArithmeticError above 6."""
    if len(vertices) > 10:
        raise ValueError(f"probe rejects {len(vertices)} points")
    if len(vertices) > 6:
        raise ArithmeticError(f"probe refuses {len(vertices)} points")
    return _fan(dim, vertices)


def probe_wrong(dim: int, vertices: np.ndarray) -> np.ndarray:
    """Returns the correct answer with the first simplex's orientation flipped."""
    cells = call_delaunay(dim, vertices) if _have("delaunay3d") else _fan(dim, vertices)
    if len(cells):
        cells[0, [0, 1]] = cells[0, [1, 0]]
    return cells


def _have(name: str) -> bool:
    try:
        import incremesh
    except ImportError:
        return False
    return hasattr(incremesh, name)


def _fan(dim: int, vertices: np.ndarray) -> np.ndarray:
    """A placeholder answer for the probes when they do not misbehave: no simplices."""
    return np.zeros((0, dim + 1), dtype=np.int64)


# --------------------------------------------------------------------------- exact checks


def _exact_pts(vertices: np.ndarray) -> list[tuple[Fraction, ...]]:
    return [tuple(Fraction(float(c)) for c in v) for v in vertices]


def _orient(P: list[tuple[Fraction, ...]], ids: Any) -> int:
    from harness.checks import exact

    pts = [P[int(i)] for i in ids]
    return exact.orient3d(*pts) if len(pts) == 4 else exact.orient2d(*pts)


def delaunay_problems(plc: PLC, cells: Any, *, use_checks: bool = True) -> list[str]:
    """Exact properties of a Delaunay triangulation of ``plc.vertices`` (see module doc)."""
    dim, n = plc.dim, plc.n_vertices
    cells = np.asarray(cells)
    if cells.ndim != 2 or cells.shape[1] != dim + 1:
        return [f"output shape {cells.shape}, expected (m, {dim + 1})"]
    if len(cells) == 0:
        return ["no simplices"]
    if cells.min() < 0 or cells.max() >= n:
        return [f"vertex index out of range [0, {n})"]
    out = []
    P = _exact_pts(plc.vertices)
    missing = sorted(set(range(n)) - {int(i) for i in cells.ravel()})
    if missing:
        out.append(f"input points {missing[:5]} are not vertices")
    for c, cell in enumerate(cells):
        s = _orient(P, cell)
        if s != 1:
            out.append(f"simplex {c} {cell.tolist()} has orientation {s}")
            break
    # boundary faces: those in one simplex; all points must be on their inner side
    faces: dict[tuple[int, ...], list[int]] = {}
    for c, cell in enumerate(cells):
        for k in range(dim + 1):
            face = tuple(int(v) for j, v in enumerate(cell) if j != k)
            faces.setdefault(tuple(sorted(face)), []).append(c * (dim + 1) + k)
    for key, uses in faces.items():
        if len(uses) > 2:
            out.append(f"face {list(key)} in {len(uses)} simplices")
            break
        if len(uses) == 1:
            c, k = divmod(uses[0], dim + 1)
            cell = cells[c]
            # replacing the opposite vertex by p keeps orientation >= 0 iff p is inside
            for p in range(n):
                ids = list(cell)
                ids[k] = p
                if _orient(P, ids) < 0:
                    out.append(f"point {p} outside boundary face {list(key)}: not the hull")
                    break
            else:
                continue
            break
    if use_checks and not out:
        out += _run_checks(plc, _as_mesh(plc.vertices, cells), with_plc=False)
    return out


def plane_triangulation_problems(plc: PLC, tris: Any) -> list[str]:
    """Exact properties of a Delaunay triangulation of coplanar 3D points inside their plane:
    consistent orientation, every point a vertex, the hull covered (checked in the projection
    onto the coordinate plane most parallel to the points' plane, which keeps orientation
    and incidence), and no point strictly inside any triangle's open diametral ball (in 3D)."""
    from harness.checks import exact

    tris = np.asarray(tris)
    if tris.ndim != 2 or tris.shape[1] != 3 or len(tris) == 0:
        return [f"output shape {tris.shape}, expected (m >= 1, 3)"]
    if tris.min() < 0 or tris.max() >= plc.n_vertices:
        return [f"vertex index out of range [0, {plc.n_vertices})"]
    P = _exact_pts(plc.vertices)
    normal = None
    for i in range(2, len(P)):
        n = exact.cross(exact.sub(P[1], P[0]), exact.sub(P[i], P[0]))
        if n != (0, 0, 0):
            normal = n
            break
    if normal is None:
        return ["input points are collinear"]
    axis = max(range(3), key=lambda k: abs(normal[k]))
    flat = np.array([[float(c) for c in exact.project(p, axis)] for p in P])
    # keep the plane's orientation: flip when the dropped axis sees the normal from below
    sign = 1 if normal[axis] > 0 else -1
    if axis == 1:
        sign = -sign  # dropping y keeps (x, z), which is (z, x) reversed in the cyclic order
    out = []
    proj = tris if sign > 0 else tris[:, [0, 2, 1]]
    out += delaunay_problems(PLC(dim=2, vertices=flat), proj, use_checks=False)
    for t, (a, b, c) in enumerate(tris):
        for p in range(plc.n_vertices):
            if p not in (a, b, c) and exact.encroaches_triangle(P[a], P[b], P[c], P[p]) == 1:
                out.append(f"point {p} strictly inside the diametral ball of triangle {t}")
                return out
    return out


def call_in_plane(vertices: np.ndarray) -> np.ndarray:
    """Worker side: ``incremesh.triangulate_in_plane(vertices)`` as an int64 array."""
    import incremesh

    return np.asarray(incremesh.triangulate_in_plane(np.ascontiguousarray(vertices)),
                      dtype=np.int64)


def _as_mesh(vertices: np.ndarray, cells: np.ndarray) -> Any:
    from harness.mesh import Mesh

    return Mesh(vertices=vertices, cells=cells)


def _run_checks(plc: PLC, mesh: Any, *, with_plc: bool,
                only: frozenset[str] | None = None,
                keep: frozenset[str] = frozenset()) -> list[str]:
    """:func:`harness.checks.run_all` restricted to the exact structural checks (plus
    ``keep``, and only ``only``, the checks an engine promises); failures as messages."""
    try:
        from harness.checks import CHECKS, run_all
    except ImportError:
        return []
    skip = {"quality", "lfs", "termination", "agreement"} - set(keep)
    if not with_plc:
        skip.add("conformity")
    if only is not None:
        skip |= set(CHECKS) - set(only)
    results = run_all(mesh, plc if with_plc else None, skip=sorted(skip))
    return [f"{r.name}: {r.message}" for r in results if r.applicable and not r.passed]


def mesh_problems(plc: PLC, mesh: Any, checks: frozenset[str] | None = None) -> list[str]:
    """Exact properties of a mesher's output for ``plc`` (see module doc). A run that stopped
    on its budget (``complete`` False) is reported as such: termination is a property too."""
    info = getattr(mesh, "info", {}) or {}
    if info.get("complete") is False:  # the (possibly huge) partial mesh is not checked
        return [(f"incomplete: stopped on {info.get('stop_reason') or 'its budget'} "
                f"with {len(mesh.vertices)} vertices")]
    out = _run_checks(plc, mesh, with_plc=True, only=checks)
    if plc.dim == 2 and getattr(mesh, "exact_vertices", None) is not None and not out:
        from harness.checks import exact
        from harness.generators.families2d import pslg_domain_area

        area = Fraction(0)
        for tri in np.asarray(mesh.cells):
            a, b, c = (mesh.exact_point(int(i)) for i in tri)
            area += exact.det2(exact.sub(b, a), exact.sub(c, a)) / 2
        want = pslg_domain_area(plc)
        if area != want:
            out.append(f"mesh area {area} != domain area {want}")
    return out


# A mesher that returns later than this multiple of the time it was given (plus a second of
# slack for process noise) overran its budget: a finding even though it answered.
BUDGET_OVERRUN_FACTOR = 1.5


def budget_problems(mesh: Any) -> list[str]:
    """The run took longer than the budget the mesher was given (``info["budget_s"]``, set
    by :func:`call_engine`; ``info["time_s"]``, the adapter's own timing of the call)."""
    info = getattr(mesh, "info", {}) or {}
    budget, took = info.get("budget_s"), info.get("time_s")
    if budget is None or took is None:
        return []
    if float(took) > BUDGET_OVERRUN_FACTOR * float(budget) + 1.0:
        msg = f"budget overrun: the call took {float(took):.2f} s for a budget of "
        return [msg + f"{float(budget):.2f} s"]
    return []


def mesh3d_problems(plc: PLC, mesh: Any, checks: frozenset[str] | None = None) -> list[str]:
    """The 3D mesher targets' judgement: :func:`mesh_problems` (completion, then the exact
    structural checks, with the 2D/3D agreement of each facet's own mesh when the mesher
    reports one) and :func:`budget_problems`."""
    out = budget_problems(mesh)
    info = getattr(mesh, "info", {}) or {}
    if info.get("complete") is False:
        return out + mesh_problems(plc, mesh, checks)
    return out + _run_checks(plc, mesh, with_plc=True, only=checks,
                             keep=frozenset({"agreement"}))


# --------------------------------------------------------------------------- targets


@dataclass
class Target:
    """One fuzzing target: what to draw, what to call in the worker, how to judge it."""

    name: str
    dim: int
    strategy: Callable[[], st.SearchStrategy[PLC]]
    func: str  # "module:function" called in the worker
    args: Callable[[PLC, float], tuple[Any, ...]]
    check: Callable[[PLC, Any], list[str]]
    available: Callable[[], tuple[bool, str]]
    probe: bool = False  # misbehaves on purpose; not in the default set
    comparator: bool = False  # another engine through harness.compare; not in the default set
    description: str = ""
    options: str = ""  # the manifest's options column for this target's findings


def _lib(name: str) -> Callable[[], tuple[bool, str]]:
    def avail() -> tuple[bool, str]:
        try:
            import incremesh
        except ImportError as exc:
            return False, f"incremesh is not importable ({exc})"
        if not hasattr(incremesh, name):
            return False, f"incremesh.{name} does not exist yet"
        return True, ""
    return avail


def _engine(name: str) -> Callable[[], tuple[bool, str]]:
    def avail() -> tuple[bool, str]:
        try:
            from harness.compare import get_engine
        except ImportError as exc:
            return False, f"harness.compare unavailable ({exc})"
        return get_engine(name).available()  # type: ignore[no-any-return]
    return avail


SMALL_ANGLE_THRESHOLDS = (60.0, 45.0, 37.5, 70.0)  # rational and irrational cos^2


def call_small_angles(plc: PLC) -> dict[float, int] | None:
    """Worker side: the library's small-angle classification of ``plc`` (the number of
    feature pairs meeting below each threshold of :data:`SMALL_ANGLE_THRESHOLDS`, from
    ``stats["small_angle_pairs"]`` of a run without Steiner points); None when the library
    refuses the input (its validator is fuzzed by the mesher targets)."""
    import incremesh

    out: dict[float, int] = {}
    for theta in SMALL_ANGLE_THRESHOLDS:
        try:
            if plc.dim == 3:
                r = incremesh.mesh3d(plc, max_steiner=0, small_angle=theta,
                                     max_radius_edge=None, max_facet_radius_edge=None)
            else:
                kw: dict[str, Any] = {}
                if plc.holes is not None and len(plc.holes):
                    kw["holes"] = plc.holes
                r = incremesh.mesh2d(plc.vertices, plc.segments, max_steiner=0,
                                     small_angle=theta, convex_hull=not len(plc.segments),
                                     **kw)
        except incremesh.PLCError:
            return None
        out[theta] = int(r.stats["small_angle_pairs"])
    return out


def call_mesh3d_threads(plc: PLC, budget: float) -> dict[int, tuple[Any, ...]]:
    """Worker side: ``incremesh.mesh3d`` (radius-edge 2, a Steiner budget of
    :data:`FUZZ_MAX_STEINER`, ``budget`` seconds each) with one and with two threads. Per thread
    count: ``("ok", digest, stop_reason)``, the digest over every output array and every
    statistic but the timings, or ``("error", exception type, message)``."""
    import hashlib

    import incremesh

    out: dict[int, tuple[Any, ...]] = {}
    for threads in (1, 2):
        try:
            r = incremesh.mesh3d(plc, max_radius_edge=2.0, max_steiner=FUZZ_MAX_STEINER,
                                 time_limit=budget, threads=threads)
        except incremesh.PLCError as exc:
            out[threads] = ("error", type(exc).__name__, str(exc))
            continue
        h = hashlib.sha256()
        for name in sorted(vars(r)):
            x = getattr(r, name)
            if isinstance(x, np.ndarray):
                h.update(name.encode() + str(x.dtype).encode() + repr(x.shape).encode())
                h.update(np.ascontiguousarray(x).tobytes())
            elif isinstance(x, dict):
                h.update(repr(sorted((k, v) for k, v in x.items() if not k.startswith("seconds"))).encode())
        out[threads] = ("ok", h.hexdigest(), str(r.stop_reason))
    return out


def threads_problems(plc: PLC, runs: dict[int, tuple[Any, ...]]) -> list[str]:
    """The two-thread promise (``incremesh.mesh3d(threads=2)``): the same result as one
    thread, bit for bit, or the same named error with the same message. Runs stopped by their
    time limit are not compared (where they stop depends on the machine)."""
    one, two = runs[1], runs[2]
    if "time_limit" in (one[-1], two[-1]):
        return []
    if one == two:
        return []
    return [f"threads=2 differs from threads=1: {two[:2]} against {one[:2]}"]


def small_angle_problems(plc: PLC, counts: dict[float, int] | None) -> list[str]:
    """The library's small-angle pairs against the harness's exact classification
    (:class:`harness.checks.excuses.InputFeatures`, rationals): the counts must be equal."""
    if counts is None:
        return []
    from harness.checks._context import CheckContext
    from harness.checks.excuses import InputFeatures
    from harness.mesh import Mesh

    ctx = CheckContext(Mesh(plc.vertices, np.zeros((0, plc.dim + 1), np.int64)), plc)
    out = []
    for theta, ours in counts.items():
        feats = InputFeatures(ctx, theta)
        if feats.undecided:
            continue  # the harness could not decide an angle: nothing to compare
        if ours != len(feats.small):
            out.append(f"small-angle pairs at {theta} degrees: library {ours}, harness "
                       f"{len(feats.small)} (exact)")
    return out


def _points(dim: int) -> Callable[[], st.SearchStrategy[PLC]]:
    def strat() -> st.SearchStrategy[PLC]:
        from harness.generators.strategies import point_sets

        return point_sets(dim=dim)
    return strat


def _coplanar() -> st.SearchStrategy[PLC]:
    from harness.generators.strategies import coplanar_point_sets

    return coplanar_point_sets()


def _pslg_inputs() -> st.SearchStrategy[PLC]:
    from hypothesis import strategies as st

    from harness.generators.strategies import family_plcs, holed_pslgs, pslgs

    return st.one_of(pslgs(boxed=True), holed_pslgs(), family_plcs(2))


def _plc3_inputs() -> st.SearchStrategy[PLC]:
    from hypothesis import strategies as st

    from harness.generators.strategies import family_plcs, orthogonal_polyhedra, prisms

    return st.one_of(orthogonal_polyhedra(), prisms(), family_plcs(3))


def _plc3_degenerate() -> st.SearchStrategy[PLC]:
    from harness.generators.strategies import plc3_inputs

    return plc3_inputs()


def _engine_args(engine: str, radius_edge: float, plc: PLC, timeout: float
                 ) -> tuple[Any, ...]:
    return (engine, plc, radius_edge, 0.5 * timeout)


def _promised(engine: str) -> frozenset[str] | None:
    try:
        from harness.compare import get_engine

        return frozenset(get_engine(engine).promised)
    except (ImportError, KeyError, AttributeError):
        return None


def _always() -> tuple[bool, str]:
    return True, ""


def _mesher3d_args(engine: str, plc: PLC, timeout: float) -> tuple[Any, ...]:
    return (engine, plc, 2.0, 0.4 * timeout)


def _mesher3d_target(name: str, engine: str, comparator: bool = False) -> Target:
    """A 3D mesher target: ``engine`` (a :mod:`harness.compare` adapter) on the degenerate
    PLC strategies (:func:`harness.generators.strategies.plc3_inputs`), radius-edge 2, a
    budget of 0.4 x ``--timeout`` (the worker is killed at ``--timeout``), judged by
    :func:`mesh3d_problems` (a comparator only by the checks it promises). ``mesh3d`` runs
    ours; ``cmp-tetgen3d`` is the same machinery with TetGen, so that it is proven to work
    on a real engine before ours exists."""
    checks = _promised(engine) if comparator else None
    who = "incremesh 3D mesher" if engine == "incremesh3d" else f"comparator {engine}"
    return Target(name, 3, _plc3_degenerate, f"{__name__}:call_engine",
                  functools.partial(_mesher3d_args, engine),
                  functools.partial(mesh3d_problems, checks=checks), _engine(engine),
                  comparator=comparator, options="-pq2.0",
                  description=f"{who} on degenerate 3D PLCs (cospherical, coplanar, cube "
                              "grids, slanted, one-ulp, thin slabs, small dihedral angles)")


def _targets() -> dict[str, Target]:
    me = __name__
    pts_args = lambda plc, _t: (plc.dim, plc.vertices)
    ts = [
        Target("delaunay3d", 3, _points(3), f"{me}:call_delaunay", pts_args,
               delaunay_problems, _lib("delaunay3d"),
               description="incremesh.delaunay3d on degenerate dyadic point sets"),
        Target("delaunay2d", 2, _points(2), f"{me}:call_delaunay", pts_args,
               delaunay_problems, _lib("delaunay2d"),
               description="incremesh.delaunay2d on degenerate dyadic point sets"),
        Target("in-plane", 3, _coplanar, f"{me}:call_in_plane", lambda plc, _t: (plc.vertices,),
               plane_triangulation_problems, _lib("triangulate_in_plane"),
               description="incremesh.triangulate_in_plane on coplanar (cocircular) 3D sets"),
        Target("mesh2d", 2, _pslg_inputs, f"{me}:call_mesh2d",
               lambda plc, t: (plc, math.sqrt(2.0), 0.5 * t),
               mesh_problems, _lib("mesh2d"), options="-pq20.7",
               description="incremesh.mesh2d (20.7 degrees) on grid PSLGs and 2D families"),
        Target("mesh2d-q30", 2, _pslg_inputs, f"{me}:call_mesh2d",
               lambda plc, t: (plc, 1.0, 0.5 * t),
               mesh_problems, _lib("mesh2d"), options="-pq30",
               description="incremesh.mesh2d at 30 degrees (radius-edge 1): termination"),
        _mesher3d_target("mesh3d", "incremesh3d"),
        Target("threads3d", 3, _plc3_degenerate, f"{me}:call_mesh3d_threads",
               lambda plc, t: (plc, 0.2 * t), threads_problems, _lib("mesh3d"), options="-pq2.0",
               description="incremesh.mesh3d with two threads against one on degenerate 3D PLCs: "
                           "the same result bit for bit"),
        Target("angles3d", 3, _plc3_degenerate, f"{me}:call_small_angles",
               lambda plc, _t: (plc,), small_angle_problems, _lib("mesh3d"), options="-p",
               description="the 3D mesher's small-angle classification (feature pairs below "
                           "60, 45, 37.5, 70 degrees) against the harness's exact one"),
        Target("angles2d", 2, _pslg_inputs, f"{me}:call_small_angles",
               lambda plc, _t: (plc,), small_angle_problems, _lib("mesh2d"), options="-p",
               description="the 2D mesher's small-angle classification against the "
                           "harness's exact one"),
        _mesher3d_target("cmp-tetgen3d", "tetgen", comparator=True),
    ]
    for engine, dim, strat, re_bound in (("triangle", 2, _pslg_inputs, math.sqrt(2.0)),
                                         ("tetgen", 3, _plc3_inputs, 2.0)):
        ts.append(Target(f"cmp-{engine}", dim, strat, f"{me}:call_engine",
                         functools.partial(_engine_args, engine, re_bound),
                         functools.partial(mesh_problems, checks=_promised(engine)),
                         _engine(engine), comparator=True, options="-pq20.7" if dim == 2
                         else "-pq2.0",
                         description=f"comparator {engine} (checks it promises, exactly): "
                                     "exercises the checks on real meshes"))
    for kind in ("abort", "segfault", "hang", "raise", "mixed", "wrong"):
        ts.append(Target(f"probe-{kind}", 3, _points(3), f"{me}:probe_{kind}", pts_args,
                         lambda plc, cells: delaunay_problems(plc, cells, use_checks=False)
                         if len(cells) else [],
                         _always if kind != "wrong" else _lib("delaunay3d"), probe=True,
                         description=f"misbehaves on purpose ({kind}) to test isolation"))
    return {t.name: t for t in ts}


TARGETS = _targets()


# --------------------------------------------------------------------------- campaign


class Finding(Exception):
    """Base of the per-kind exceptions Hypothesis shrinks separately."""


class CrashFinding(Finding):
    pass


class TimeoutFinding(Finding):
    pass


class ErrorFinding(Finding):
    pass


class WrongFinding(Finding):
    pass


class CheckErrorFinding(Finding):
    pass


_FINDING = {"crash": CrashFinding, "timeout": TimeoutFinding, "error": ErrorFinding,
            "wrong": WrongFinding, "check-error": CheckErrorFinding}


@dataclass
class FindingRecord:
    target: str
    kind: str
    error: str
    traceback: str
    exitcode: int | None
    problems: list[str]
    input_file: str
    record_file: str
    n_vertices: int
    dim: int
    seed: int
    examples: int
    options: str = ""
    expected: str = "mesh"


@dataclass
class CampaignResult:
    target: str
    status: str  # "ran" or "skipped"
    message: str = ""
    calls: int = 0  # isolated library calls (a repeated input is judged once: see distinct)
    seconds: float = 0.0
    findings: list[FindingRecord] = field(default_factory=list)
    examples: int = 0  # examples Hypothesis generated (before each round's first finding)
    distinct: int = 0  # distinct inputs among all examples tried (shrinking included)


def plc_key(plc: PLC) -> str:
    """A content hash of an input (vertices, segments, facets, holes)."""
    h = hashlib.sha256()
    h.update(str(plc.dim).encode())
    h.update(np.ascontiguousarray(plc.vertices, dtype=np.float64).tobytes())
    h.update(np.ascontiguousarray(plc.segments, dtype=np.int64).tobytes())
    for f in plc.facets:
        for p in f.polygons:
            h.update(np.asarray(p, dtype=np.int64).tobytes() + b"|")
        h.update(np.asarray(f.holes, dtype=np.float64).tobytes() + b"#")
    h.update(np.asarray(plc.holes, dtype=np.float64).tobytes())
    return h.hexdigest()


def signature(kind: str, problems: list[str]) -> str:
    """What makes two findings "the same bug": the kind and the first problem's wording with
    its numbers blanked (indices and coordinates vary between inputs)."""
    first = problems[0] if problems else ""
    return kind + ": " + re.sub(r"[-+]?\d+(\.\d+)?(e[-+]?\d+)?", "#", first)[:200]


def _judge_with(judge: Callable[[PLC, IsolatedCaller], tuple[str, Outcome, list[str]]],
                caller: IsolatedCaller, plc: PLC) -> tuple[str, Outcome, list[str]]:
    return judge(plc, caller)


class _Round:
    """The state of one Hypothesis run of a campaign; ``body`` is the test Hypothesis drives.

    Outcomes are cached by input content (Hypothesis replays examples, and the final replay of
    a shrunk example must see the same outcome even after the shrink budget is spent)."""

    def __init__(self, target: Target, cache: dict[str, tuple[str, Outcome, list[str]]],
                 known: set[str], shrink_budget: float,
                 judge: Callable[[PLC], tuple[str, Outcome, list[str]]]) -> None:
        self.target, self.cache, self.known = target, cache, known
        self.shrink_budget, self.judge = shrink_budget, judge
        self.last: dict[str, tuple[str, PLC, Outcome, list[str]]] = {}
        self.first_finding: float | None = None
        self.before_failure = 0  # examples tried before the round's first failure

    def body(self, plc: PLC) -> None:
        if self.first_finding is None:
            self.before_failure += 1
        key = plc_key(plc)
        if key in self.cache:
            kind, outcome, problems = self.cache[key]
        elif self.first_finding is not None and \
                time.perf_counter() - self.first_finding > self.shrink_budget:
            return  # shrink budget spent: unseen candidates are treated as passing
        else:
            kind, outcome, problems = self.judge(plc)
            self.cache[key] = (kind, outcome, problems)
        if kind == "ok":
            return
        sig = signature(kind, problems)
        if sig in self.known:
            return  # found and written in an earlier round
        if self.first_finding is None:
            self.first_finding = time.perf_counter()
        self.last[kind] = (sig, plc, outcome, problems)
        raise _FINDING[kind](f"{self.target.name}: {sig}")


def run_campaign(target: Target, *, examples: int = 100, seed: int = 0,
                 out: Path = DEFAULT_OUT, timeout: float = 20.0, shrink: bool = True,
                 shrink_budget: float = 120.0, max_rounds: int = 5,
                 log: Callable[[str], None] = print) -> CampaignResult:
    """Run one target's campaign; write its findings under ``out``.

    Hypothesis stops generating once a test fails, so a campaign runs in rounds: after a
    round's findings are shrunk and written, their signatures count as known (an input that
    reproduces a known finding passes) and a new round with the next seed spends the rest of
    the ``examples`` looking for different failures, up to ``max_rounds`` rounds."""
    from hypothesis import HealthCheck, Phase, Verbosity, given, settings
    from hypothesis import seed as hypothesis_seed

    ok, why = target.available()
    if not ok:
        log(f"[{target.name}] skipped: {why}")
        return CampaignResult(target.name, "skipped", why)
    cache: dict[str, tuple[str, Outcome, list[str]]] = {}
    known: set[str] = set()
    res = CampaignResult(target.name, "ran")
    t_start = time.perf_counter()

    def judge(plc: PLC, caller: IsolatedCaller) -> tuple[str, Outcome, list[str]]:
        outcome = caller.call(target.func, *target.args(plc, timeout))
        res.calls += 1
        if outcome.status != "ok":
            return outcome.status, outcome, [outcome.error]
        try:
            problems = target.check(plc, outcome.value)
        except Exception as exc:  # noqa: BLE001 - a checker bug is a finding too
            outcome.traceback = traceback.format_exc()
            return "check-error", outcome, [f"checker raised {type(exc).__name__}: {exc}"]
        return ("wrong" if problems else "ok"), outcome, problems

    generated = 0
    with IsolatedCaller(timeout) as caller:
        for rnd in range(max_rounds):
            budget = examples - generated
            if budget <= 0:
                break
            state = _Round(target, cache, known, shrink_budget,
                           functools.partial(_judge_with, judge, caller))
            phases = [Phase.explicit, Phase.generate] + ([Phase.shrink] if shrink else [])
            cfg = settings(max_examples=budget, deadline=None, database=None,
                           derandomize=False, phases=phases, verbosity=Verbosity.quiet,
                           suppress_health_check=list(HealthCheck), report_multiple_bugs=True,
                           print_blob=False)
            test = hypothesis_seed(seed + rnd)(cfg(given(target.strategy())(state.body)))
            try:
                test()
            except Finding:
                pass
            except Exception as exc:  # ExceptionGroup of findings, Flaky, ...
                if not state.last:
                    raise
                log(f"[{target.name}] round {rnd}: hypothesis ended with {type(exc).__name__}")
            generated += state.before_failure
            if not state.last:
                break
            for kind in KINDS:
                if kind in state.last:
                    sig, plc, outcome, problems = state.last[kind]
                    known.add(sig)
                    res.findings.append(write_finding(target, kind, plc, outcome, problems,
                                                      out, seed + rnd, examples))
    res.seconds = time.perf_counter() - t_start
    res.examples, res.distinct = generated, len(cache)
    log(f"[{target.name}] {res.examples} examples ({res.distinct} distinct inputs, "
        f"{res.calls} calls) in {res.seconds:.1f} s, "
        f"{len(res.findings)} finding(s)" + "".join(
            f"\n  {f.kind}: {f.error or (f.problems[0] if f.problems else '')} -> {f.input_file}"
            for f in res.findings))
    return res


def write_finding(target: Target, kind: str, plc: PLC, outcome: Outcome, problems: list[str],
                  out: Path, seed: int, examples: int) -> FindingRecord:
    """Write the shrunk input and its JSON record; refresh ``out/MANIFEST.tsv``."""
    from harness.generators.writeout import write_plc_file

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    stem = f"fuzz_{target.name}_{kind}_{plc_key(plc)[:10]}"
    point_set = not len(plc.segments) and not plc.facets
    inp = out / f"{stem}.{'node' if point_set else 'poly'}"
    plc.name = stem
    write_plc_file(plc, inp)
    rec = FindingRecord(
        target=target.name, kind=kind, error=outcome.error, traceback=outcome.traceback,
        exitcode=outcome.exitcode, problems=problems, input_file=inp.name,
        record_file=f"{stem}.json", n_vertices=plc.n_vertices, dim=plc.dim, seed=seed,
        examples=examples, options=target.options,
    )
    (out / rec.record_file).write_text(json.dumps(asdict(rec), indent=2) + "\n")
    write_regression_manifest(out)
    return rec


def _manifest_rows(path: Path) -> dict[str, str]:
    """The data rows of an existing manifest, by file name (empty if there is none)."""
    try:
        lines = path.read_text().splitlines()
    except OSError:
        return {}
    rows = {}
    for line in lines:
        if not line.strip() or line.startswith(("#", "file\t")):
            continue
        rows[line.split("\t", 1)[0]] = line
    return rows


def write_regression_manifest(out: Path) -> None:
    """``out/MANIFEST.tsv`` (file, dim, options, expected, reason) from every JSON record.

    A file the manifest already lists keeps its row as it is: a row whose expected outcome or
    reason was corrected by hand (a known limitation, a ``slow`` tag) survives new findings."""
    rows = []
    existing = _manifest_rows(Path(out) / "MANIFEST.tsv")
    for rec_path in sorted(Path(out).glob("fuzz_*.json")):
        try:
            rec = json.loads(rec_path.read_text())
        except (OSError, json.JSONDecodeError):
            continue
        if rec.get("input_file") in existing:
            rows.append(existing[rec["input_file"]])
            continue
        dim = int(rec.get("dim", 3))
        reason = f"fuzz {rec['target']} {rec['kind']}: {rec['error'] or '; '.join(rec['problems'])}"
        opts = rec.get("options") or "-p"
        rows.append("\t".join([rec["input_file"], str(dim), opts, rec.get("expected", "mesh"),
                               reason.replace("\t", " ").replace("\n", " ")[:300]]))
    text = ["# Regressions found by harness fuzz (shrunk inputs); records in fuzz_*.json",
            "file\tdim\toptions\texpected\treason"] + rows
    (Path(out) / "MANIFEST.tsv").write_text("\n".join(text) + "\n")


# --------------------------------------------------------------------------- CLI


def add_parser(subparsers: Any) -> None:
    names = ", ".join(TARGETS)
    p = subparsers.add_parser(
        "fuzz", help="Hypothesis-driven fuzzing of the library, calls isolated in a worker",
        description="Hypothesis-driven fuzzing of the library; each call runs in an isolated "
                    "worker, so a crash or hang is a finding with its shrunk input.")
    p.add_argument("--examples", type=int, default=100, help="examples per target (100)")
    p.add_argument("--seed", type=int, default=0, help="Hypothesis seed (0): deterministic")
    p.add_argument("--out", default=str(DEFAULT_OUT),
                   help="folder for findings (corpus/regressions)")
    p.add_argument("--target", action="append", default=None, metavar="NAME",
                   help="target to fuzz, repeatable or comma-separated (default: the library "
                        f"targets; probes and comparators only when named): {names}")
    p.add_argument("--timeout", type=float, default=20.0, help="seconds per call (20)")
    p.add_argument("--no-shrink", action="store_true", help="report findings unshrunk")
    p.add_argument("--shrink-budget", type=float, default=120.0,
                   help="seconds of new calls allowed after the first finding (120)")
    p.add_argument("--list", action="store_true", help="list the targets and exit")
    p.set_defaults(func=run)


def run(ns: argparse.Namespace) -> int:
    if ns.list:
        for t in TARGETS.values():
            ok, why = t.available()
            print(f"{t.name:16s} {'available' if ok else 'skipped: ' + why}  {t.description}")
        return 0
    names = []
    for item in ns.target or [n for n, t in TARGETS.items() if not (t.probe or t.comparator)]:
        names += [s for s in item.split(",") if s]
    unknown = [n for n in names if n not in TARGETS]
    if unknown:
        print(f"harness fuzz: unknown target(s) {unknown}; known: {', '.join(TARGETS)}",
              file=sys.stderr)
        return 2
    results = [run_campaign(TARGETS[n], examples=ns.examples, seed=ns.seed, out=Path(ns.out),
                            timeout=ns.timeout, shrink=not ns.no_shrink,
                            shrink_budget=ns.shrink_budget) for n in names]
    ran = [r for r in results if r.status == "ran"]
    n_find = sum(len(r.findings) for r in results)
    print(f"harness fuzz: {len(ran)} target(s) ran, {len(results) - len(ran)} skipped, "
          f"{sum(r.examples for r in ran)} examples ({sum(r.distinct for r in ran)} distinct "
          f"inputs, {sum(r.calls for r in ran)} calls), {n_find} finding(s)"
          + (f" written to {ns.out}" if n_find else ""))
    return 1 if n_find else 0
