"""Benchmark: incremesh.delaunay2d against Triangle (PyPI `triangle`) in the same run.

Owns the 2D Delaunay kernel's performance numbers: uniform random points in the unit square
(default 10^5 and 10^6), best of --repeat runs, time ratio ours / Triangle, and a check that
both return the same number of triangles. Usage:
``python bench/bench_delaunay2d.py [--sizes 100000 1000000] [--repeat 1]``.
"""

from __future__ import annotations

import argparse
import time

import incremesh
import numpy as np


def _best(fn, repeat: int) -> tuple[float, object]:
    """Best CPU time (process_time: robust on a shared machine) over `repeat` runs."""
    best, out = float("inf"), None
    for _ in range(repeat):
        t = time.process_time()
        out = fn()
        best = min(best, time.process_time() - t)
    return best, out


def main() -> None:
    import triangle

    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--sizes", type=int, nargs="*", default=[100_000, 1_000_000])
    ap.add_argument("--repeat", type=int, default=1)
    a = ap.parse_args()
    print(f"{'n':>9} {'ours s':>8} {'triangle s':>10} {'ratio':>6} {'ours m':>9} {'tri m':>9}")
    for n in a.sizes:
        pts = np.random.default_rng(n).random((n, 2))
        t_us, ours = _best(lambda: incremesh.delaunay2d(pts), a.repeat)  # noqa: B023
        t_tr, tri = _best(lambda: triangle.triangulate({"vertices": pts}, "Q"), a.repeat)  # noqa: B023
        print(f"{n:9d} {t_us:8.3f} {t_tr:10.3f} {t_us / t_tr:6.2f} {len(ours):9d} {len(tri['triangles']):9d}")


if __name__ == "__main__":
    main()
