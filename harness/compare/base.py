"""The common interface of every meshing engine the harness compares, and its isolation.

Owns: :class:`Bounds` (the quality/size bounds one case asks every engine for, translated by
each adapter into its own switches), :class:`Engine` (the adapter interface: ``name``, ``dim``,
``promises``, ``available()``, ``mesh(plc, bounds, budget)``), :class:`EngineRun` (the outcome
of one isolated run: a status, never an exception) and :func:`run_isolated`, which runs an
engine in a child process with a wall-clock budget so that a crash, a hang or an exhausted
budget of a third-party tool (or of our library) is a recorded status, not the end of a run.

Statuses of an :class:`EngineRun`:

* ``ok``       the engine returned a mesh;
* ``error``    the engine raised (a named exception, e.g. bad input); ``message`` says which;
* ``crash``    the child process died (signal or non-zero exit without a result);
* ``timeout``  the child process exceeded the wall-clock budget and was killed;
* ``skipped``  the engine is unavailable or does not handle this dimension; ``message`` says why.
"""

from __future__ import annotations

import math
import os
import pickle
import subprocess
import sys
import tempfile
import time
from dataclasses import asdict, dataclass, field
from typing import Any

from harness.mesh import Mesh
from harness.plc import PLC

STATUSES = ("ok", "error", "crash", "timeout", "skipped")


class EngineUnavailable(RuntimeError):
    """The engine (or one of its optional dependencies) cannot run here; the message says why."""


@dataclass(frozen=True)
class Bounds:
    """What a case asks of every engine.

    ``radius_edge``: upper bound on the circumradius-to-shortest-edge ratio of every cell
    (2D: the minimum angle is ``asin(1 / (2 radius_edge))``); ``None`` = no quality refinement.
    ``max_size``: upper bound on cell area (2D) or volume (3D); ``None`` = unbounded.
    """

    radius_edge: float | None = 2.0
    max_size: float | None = None

    @property
    def min_angle_deg(self) -> float | None:
        """The minimum angle (degrees) equivalent to ``radius_edge`` for triangles."""
        if self.radius_edge is None:
            return None
        return math.degrees(math.asin(min(1.0, 1.0 / (2.0 * self.radius_edge))))

    def to_json(self) -> dict[str, Any]:
        return {**asdict(self), "min_angle_deg": self.min_angle_deg}


def fixed(x: float, digits: int = 12) -> str:
    """``x`` in fixed notation without exponent, as Triangle and TetGen parse switch numbers.

    (``a1e-05`` would be read as ``a1`` followed by switches ``e``, ``-``, ``0``, ``5``.)
    """
    if not math.isfinite(x) or x <= 0:
        raise ValueError(f"switch value must be a positive finite number, got {x!r}")
    s = f"{x:.{digits}f}".rstrip("0").rstrip(".")
    if float(s) == 0.0:  # smaller than the fixed precision: widen it
        return fixed(x, digits + 10)
    return s


class Engine:
    """One meshing engine behind the common interface.

    Subclasses set ``name`` (stable identifier used in reports and on the command line),
    ``dims`` (the dimensions it meshes), ``promises`` (one sentence: what its output is
    guaranteed to be) and ``promised`` (the properties, among ``validity``, ``conformity``,
    ``delaunay``, ``constrained_delaunay``, ``quality``, which its documentation guarantees,
    so a failed check on anything else is reported as *not promised* rather than a defect).
    """

    name: str = ""
    dims: tuple[int, ...] = ()
    promises: str = ""
    promised: frozenset[str] = frozenset()
    # True for engines whose boundary only approximates the input (CGAL Mesh_3): checks that
    # fail only when measured against the input domain are then not counted against them.
    approximates_boundary: bool = False

    def available(self) -> tuple[bool, str]:
        """(True, version text) if the engine can run here, else (False, the reason)."""
        raise NotImplementedError

    def mesh(self, plc: PLC, bounds: Bounds, budget: float) -> Mesh:
        """Mesh ``plc`` within ``bounds``; ``budget`` (seconds) is passed on where supported.

        The returned mesh has ``engine`` set and ``info["time_s"]`` (the engine call alone,
        perf_counter), ``info["switches"]`` (what the engine was asked, verbatim) and
        ``info["promise"]``.
        """
        raise NotImplementedError

    def describe(self) -> dict[str, Any]:
        ok, why = self.available()
        return {
            "name": self.name,
            "dims": list(self.dims),
            "promises": self.promises,
            "promised": sorted(self.promised),
            "approximates_boundary": self.approximates_boundary,
            "available": ok,
            "detail": why,
        }


@dataclass
class EngineRun:
    engine: str
    status: str
    message: str = ""
    mesh: Mesh | None = None
    wall_s: float = 0.0  # the child process, start to end (includes imports)
    extra: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if self.status not in STATUSES:
            raise ValueError(f"unknown engine run status {self.status!r}")


def _child_env() -> dict[str, str]:
    env = dict(os.environ)
    # Keep third-party thread pools to one thread each: the machine is shared.
    for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        env.setdefault(var, "1")
    # Make the child import the same harness package as the parent.
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    env["PYTHONPATH"] = root + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    return env


def _kill_group(proc: subprocess.Popen) -> None:
    try:
        os.killpg(proc.pid, 9)
    except ProcessLookupError:
        pass
    proc.communicate()


def run_child(task: dict[str, Any], budget: float) -> tuple[str, Any, str, float]:
    """Run ``harness.compare._worker`` on a pickled ``task`` with a wall-clock ``budget``.

    Returns (status, result, message, wall seconds) with status among ok / error / crash /
    timeout; ``result`` is what the worker returned (unpickled) when status is ok.
    """
    with tempfile.TemporaryDirectory(prefix="incremesh-run-") as tmp:
        src, dst = os.path.join(tmp, "in.pkl"), os.path.join(tmp, "out.pkl")
        with open(src, "wb") as fh:
            pickle.dump(task, fh)
        t0 = time.perf_counter()
        proc = subprocess.Popen(
            [sys.executable, "-m", "harness.compare._worker", src, dst],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            env=_child_env(),
            cwd=tmp,  # files an engine leaves behind (TetGen's tetgen-tmpfile_*) go with it
            start_new_session=True,  # so a timeout kills the child's own children too
        )
        try:
            _out, err = proc.communicate(timeout=budget)
        except subprocess.TimeoutExpired:
            _kill_group(proc)
            wall = time.perf_counter() - t0
            return "timeout", None, f"exceeded the {budget:g} s budget (killed)", wall
        except BaseException:  # interrupted: never leave the child (in its own session) behind
            _kill_group(proc)
            raise
        wall = time.perf_counter() - t0
        tail = err.decode("utf-8", "replace").strip().splitlines()[-3:]
        if proc.returncode != 0 or not os.path.exists(dst):
            how = (
                f"killed by signal {-proc.returncode}"
                if proc.returncode < 0
                else f"exit code {proc.returncode}"
            )
            return "crash", None, f"{how}: {' | '.join(tail)}".strip(), wall
        with open(dst, "rb") as fh:
            payload = pickle.load(fh)
        if payload.get("error"):
            return "error", None, payload["error"], wall
        return "ok", payload.get("result"), "", wall


def run_isolated(engine: Engine, plc: PLC, bounds: Bounds, budget: float) -> EngineRun:
    """Mesh ``plc`` with ``engine`` in a child process; every outcome is an :class:`EngineRun`."""
    if plc.dim not in engine.dims:
        return EngineRun(engine.name, "skipped", f"{engine.name} does not mesh {plc.dim}D inputs")
    ok, why = engine.available()
    if not ok:
        return EngineRun(engine.name, "skipped", why)
    task = {"kind": "mesh", "engine": engine.name, "plc": plc, "bounds": bounds, "budget": budget}
    status, result, message, wall = run_child(task, budget)
    if status == "ok" and result is not None and result.get("unavailable"):
        return EngineRun(engine.name, "skipped", result["unavailable"], wall_s=wall)
    mesh = result.get("mesh") if status == "ok" and result else None
    return EngineRun(engine.name, status, message, mesh=mesh, wall_s=wall)
