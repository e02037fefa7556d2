"""Benchmark: incremesh.mesh2d against Triangle (PyPI `triangle`) in the same run.

Owns the 2D mesher's performance numbers: the unit square at minimum angle 30 degrees with
maximum areas 1e-4, 1e-5, 1e-6, and Triangle's A.poly at 30 degrees. For each case: CPU time
of both (best of --repeat runs), output vertex and triangle counts, and the ratios
(ours / Triangle). Usage: ``python bench/bench_mesh2d.py [--areas 1e-4 1e-5 1e-6] [--repeat 1]``.
"""

from __future__ import annotations

import argparse
import json
import os
import time
from pathlib import Path

import incremesh
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
# Triangle's "A" lives in the extra corpus beside the repository (../shared/corpus), or
# $INCREMESH_EXTRA_CORPUS
CORPUS = Path(os.environ.get("INCREMESH_EXTRA_CORPUS", ROOT.parent / "shared" / "corpus"))


def _read_poly(path: Path) -> tuple[np.ndarray, np.ndarray]:
    import harness.io as hio

    plc = hio.read(path)
    return np.asarray(plc.vertices, dtype=np.float64), np.asarray(plc.segments, dtype=np.int64).reshape(-1, 2)


def _best(fn, repeat: int) -> tuple[float, object]:
    """Best CPU time (process_time: robust on a shared machine) over `repeat` runs."""
    best, out = float("inf"), None
    for _ in range(repeat):
        t = time.process_time()
        out = fn()
        best = min(best, time.process_time() - t)
    return best, out


def run_case(name: str, v: np.ndarray, s: np.ndarray, angle: float, area: float | None, repeat: int) -> dict:
    import triangle

    sw = f"pq{angle:g}" + (f"a{area:.12f}" if area else "") + "Q"
    t_tri, tri = _best(lambda: triangle.triangulate({"vertices": v, "segments": s}, sw), repeat)
    # -D: Triangle's conforming Delaunay mode, the promise incremesh makes (no vertex in any
    # circumcircle); plain -q is constrained Delaunay, a weaker promise.
    t_trd, trd = _best(lambda: triangle.triangulate({"vertices": v, "segments": s}, sw + "D"), repeat)
    t_us, ours = _best(lambda: incremesh.mesh2d(v, s, min_angle=angle, max_area=area), repeat)
    row = {
        "case": name, "min_angle": angle, "max_area": area, "triangle_switches": sw,
        "ours_s": t_us, "triangle_s": t_tri, "triangle_D_s": t_trd,
        "time_ratio": t_us / t_tri if t_tri > 0 else float("nan"),
        "time_ratio_D": t_us / t_trd if t_trd > 0 else float("nan"),
        "ours_vertices": len(ours.vertices), "triangle_vertices": len(tri["vertices"]),
        "triangle_D_vertices": len(trd["vertices"]),
        "vertex_ratio": len(ours.vertices) / len(tri["vertices"]),
        "vertex_ratio_D": len(ours.vertices) / len(trd["vertices"]),
        "ours_triangles": len(ours.triangles), "triangle_triangles": len(tri["triangles"]),
        "ours_complete": ours.complete, "ours_unrefined": len(ours.unrefined),
    }
    return row


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--areas", type=float, nargs="*", default=[1e-4, 1e-5, 1e-6])
    ap.add_argument("--repeat", type=int, default=1)
    ap.add_argument("--json", type=str, default="")
    a = ap.parse_args()
    sq_v = np.array([[0, 0], [1, 0], [1, 1], [0, 1.0]])
    sq_s = np.array([[0, 1], [1, 2], [2, 3], [3, 0]])
    rows = [run_case("unit_square", sq_v, sq_s, 30.0, area, a.repeat) for area in a.areas]
    a_poly = CORPUS / "triangle__A.poly"
    if a_poly.is_file():
        av, as_ = _read_poly(a_poly)
        rows.append(run_case("A.poly", av, as_, 30.0, None, max(a.repeat, 5)))
    else:
        print(f"A.poly: {a_poly} not found (the extra corpus; set INCREMESH_EXTRA_CORPUS): left out")
    print("CPU seconds; ratios are ours / Triangle -q (constrained) and / Triangle -qD (conforming)")
    print(f"{'case':12} {'max_area':>9} {'ours s':>8} {'tri s':>8} {'triD s':>8} {'t/q':>6} {'t/qD':>6} "
          f"{'ours V':>8} {'tri V':>8} {'triD V':>8} {'V/q':>6} {'V/qD':>6}")
    for r in rows:
        print(f"{r['case']:12} {r['max_area'] or 0:9.0e} {r['ours_s']:8.3f} {r['triangle_s']:8.3f} "
              f"{r['triangle_D_s']:8.3f} {r['time_ratio']:6.2f} {r['time_ratio_D']:6.2f} {r['ours_vertices']:8d} "
              f"{r['triangle_vertices']:8d} {r['triangle_D_vertices']:8d} {r['vertex_ratio']:6.3f} "
              f"{r['vertex_ratio_D']:6.3f}")
    if a.json:
        Path(a.json).write_text(json.dumps(rows, indent=2))


if __name__ == "__main__":
    main()
