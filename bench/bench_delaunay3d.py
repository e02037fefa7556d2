"""Benchmark: incremesh.delaunay3d against CGAL Delaunay_triangulation_3 and TetGen.

Owns the 3D Delaunay benchmark. Each (engine, case) runs in its own child process
so that its peak memory (``ru_maxrss``) is its own; the parent prints one table from the same
run with times, ratios to CGAL, tet counts and memory.

Measured per child: ``time`` = wall time of the engine call only (input preparation such as
building CGAL ``Point_3`` objects or meshpy's point list is excluded); ``cpu`` = the user +
system CPU time of that call (less sensitive to other load on the machine); ``peak`` = the child's
ru_maxrss at the end; ``base`` = its RSS just before the call (interpreter, numpy, the points
in the engine's input form); ``delta`` = peak - base, the memory the engine itself needed.
For incremesh the delta includes the returned (m, 4) int64 array; CGAL keeps its cells
inside its own structure, TetGen (meshpy) returns its own element array.

With ``--repeat R`` (default 3) every (engine, case) runs R times, each in a fresh child, the
engines interleaved; the table shows the minimum wall time and the minimum CPU time over the
repeats (the least disturbed run on a shared machine) and the memory of the first repeat
(memory does not depend on the load). ``--json FILE`` also writes every repeat.

Usage: python bench/bench_delaunay3d.py [--cases uniform:100000,uniform:1000000,grid:100]
                                        [--engines incremesh,cgal,tetgen] [--repeat 3]
                                        [--json FILE]
Engines that are not installed are reported as unavailable. Run on a quiet machine.
"""

from __future__ import annotations

import argparse
import json
import resource
import subprocess
import sys
import time
from dataclasses import asdict, dataclass, replace
from typing import Any

import numpy as np

ENGINES = ("incremesh", "cgal", "tetgen")
DEFAULT_CASES = "uniform:100000,uniform:1000000,grid:100"


def make_points(case: str) -> np.ndarray:
    kind, size = case.split(":")
    if kind == "uniform":
        return np.random.default_rng(12345).random((int(size), 3))
    if kind == "grid":
        s = int(size)
        g = np.arange(s, dtype=np.float64)
        return np.stack(np.meshgrid(g, g, g, indexing="ij"), axis=-1).reshape(-1, 3)
    raise ValueError(f"unknown case {case!r} (uniform:N or grid:S)")


def rss_kb() -> int:
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    return 0


def cpu_s() -> float:
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def run_engine(engine: str, pts: np.ndarray) -> dict[str, Any]:
    """Runs one engine in this process; returns time, tets and memory figures."""
    if engine == "incremesh":
        import incremesh

        base = rss_kb()
        c0 = cpu_s()
        t0 = time.perf_counter()
        tets = incremesh.delaunay3d(pts)
        elapsed = time.perf_counter() - t0
        count = len(tets)
    elif engine == "cgal":
        from CGAL.CGAL_Kernel import Point_3
        from CGAL.CGAL_Triangulation_3 import Delaunay_triangulation_3

        plist = [Point_3(float(x), float(y), float(z)) for x, y, z in pts.tolist()]
        dt = Delaunay_triangulation_3()
        base = rss_kb()
        c0 = cpu_s()
        t0 = time.perf_counter()
        dt.insert(plist)
        elapsed = time.perf_counter() - t0
        count = dt.number_of_finite_cells()
    elif engine == "tetgen":
        from meshpy import tet

        info = tet.MeshInfo()
        info.set_points(pts.tolist())
        base = rss_kb()
        c0 = cpu_s()
        t0 = time.perf_counter()
        mesh = tet.build(info, options=tet.Options(switches="Q"))
        elapsed = time.perf_counter() - t0
        count = len(mesh.elements)
    else:
        raise ValueError(engine)
    cpu = cpu_s() - c0
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return {"time": elapsed, "cpu": cpu, "tets": int(count), "peak_kb": peak, "base_kb": base}


@dataclass
class Row:
    case: str
    engine: str
    ok: bool
    time: float = float("nan")
    cpu: float = float("nan")
    tets: int = 0
    peak_mb: float = float("nan")
    delta_mb: float = float("nan")
    error: str = ""


def child(engine: str, case: str) -> Row:
    proc = subprocess.run(
        [sys.executable, __file__, "--child", engine, case],
        capture_output=True,
        text=True,
        check=False,
    )
    if proc.returncode != 0:
        last = (proc.stderr.strip().splitlines() or ["?"])[-1]
        return Row(case, engine, False, error=last[:120])
    r = json.loads(proc.stdout.strip().splitlines()[-1])
    return Row(
        case,
        engine,
        True,
        r["time"],
        r["cpu"],
        r["tets"],
        r["peak_kb"] / 1024,
        (r["peak_kb"] - r["base_kb"]) / 1024,
    )


def best_of(repeats: list[Row]) -> Row:
    """The minimum wall and CPU time over the successful repeats; memory of the first one."""
    ok = [r for r in repeats if r.ok]
    if not ok:
        return repeats[0]
    return replace(ok[0], time=min(r.time for r in ok), cpu=min(r.cpu for r in ok))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--cases", default=DEFAULT_CASES)
    ap.add_argument("--engines", default=",".join(ENGINES))
    ap.add_argument("--repeat", type=int, default=3, help="runs per engine and case (min taken)")
    ap.add_argument("--json", default="", help="also write every repeat to this file")
    ap.add_argument("--child", nargs=2, metavar=("ENGINE", "CASE"), help=argparse.SUPPRESS)
    ns = ap.parse_args(argv)
    if ns.child:
        engine, case = ns.child
        print(json.dumps(run_engine(engine, make_points(case))))
        return 0
    cases, engines = ns.cases.split(","), ns.engines.split(",")
    runs: dict[tuple[str, str], list[Row]] = {(c, e): [] for c in cases for e in engines}
    for _ in range(max(1, ns.repeat)):
        for c in cases:
            for e in engines:
                runs[(c, e)].append(child(e, c))
    if ns.json:
        with open(ns.json, "w") as f:
            json.dump([asdict(r) for rs in runs.values() for r in rs], f, indent=1)
    rows = [best_of(runs[(c, e)]) for c in cases for e in engines]
    print(f"minimum over {max(1, ns.repeat)} repeats per engine and case")
    print(
        f"{'case':>16} {'engine':>10} {'time s':>8} {'x CGAL':>7} {'cpu s':>8} {'x CGAL':>7} "
        f"{'tets':>10} {'peak MB':>8} {'delta MB':>9} {'x CGAL':>7}"
    )
    for r in rows:
        if not r.ok:
            print(f"{r.case:>16} {r.engine:>10} unavailable/failed: {r.error}")
            continue
        ref = next((x for x in rows if x.case == r.case and x.engine == "cgal" and x.ok), None)

        def ratio(mine: float, theirs: float | None) -> str:
            return f"{mine / theirs:7.2f}" if theirs else f"{'-':>7}"

        print(
            f"{r.case:>16} {r.engine:>10} {r.time:8.3f} {ratio(r.time, ref and ref.time)} "
            f"{r.cpu:8.3f} {ratio(r.cpu, ref and ref.cpu)} {r.tets:>10} {r.peak_mb:8.0f} "
            f"{r.delta_mb:9.0f} {ratio(r.delta_mb, ref and ref.delta_mb)}"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
