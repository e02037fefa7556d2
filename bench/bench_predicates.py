"""Benchmark: predicate overhead against a plain double determinant, and exact-stage rates.

Run:  python bench/bench_predicates.py [--n 1000000] [--repeat 5]

For 10^6 random point tuples (uniform in the unit cube) it times, in one C++ loop each and in
the same run, our staged orient3d / insphere and the same polynomial evaluated plainly in
doubles (no filter, no exact stage), and prints the ratio. On random tuples of points of a
100^3 integer grid (many exactly coplanar / cospherical tuples) it reports the share of calls
that reach the exact stage (from incremesh.predicates.stats()) and the time ratio there.

The ``*_static`` rows use the static filter (bounds precomputed from the extent of the point
set, as a Delaunay kernel does for its input): one comparison before the semi-static filter.

insphere is timed in two forms: ``insphere_pos`` (the Delaunay kernels' form, orientation of the
first four points known to be positive) and the general ``insphere`` (which also decides the
orientation); the plain reference computes the same quantities.
"""

from __future__ import annotations

import argparse
import json

import numpy as np
from incremesh import _core
from incremesh import predicates as P


def random_tuples(rng: np.random.Generator, n: int, k: int) -> np.ndarray:
    return rng.random((n, k, 3))


def grid_tuples(rng: np.random.Generator, n: int, k: int, side: int = 100) -> np.ndarray:
    return rng.integers(0, side, size=(n, k, 3)).astype(np.float64)


def positive(tuples: np.ndarray) -> np.ndarray:
    """Reorder each tuple's first four points so they are positively oriented (skip flat ones)."""
    a, b, c, d = (tuples[:, i] for i in range(4))
    det = np.einsum("ij,ij->i", b - a, np.cross(c - a, d - a))
    out = tuples.copy()
    neg = det < 0
    out[neg, 1], out[neg, 2] = tuples[neg, 2], tuples[neg, 1]
    return out[det != 0]


def measure(name: str, fn, tuples: np.ndarray, repeat: int, pred: str) -> dict:
    P.reset_stats()
    r = fn(tuples, repeat)
    st = P.stats()[pred]
    calls = st["calls"]
    return {
        "case": name,
        "n": r["n"],
        "t_ours_s": r["t_ours"],
        "t_plain_s": r["t_plain"],
        "ratio": r["t_ours"] / r["t_plain"],
        "exact_stage_share": st["exact"] / calls if calls else 0.0,
        "agree_with_plain": r["agree_with_plain"] / r["n"],
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=1_000_000)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--seed", type=int, default=12345)
    ap.add_argument("--json", default=None)
    args = ap.parse_args()
    rng = np.random.default_rng(args.seed)
    rows = []
    b = _core._bench
    rows.append(measure("orient3d, random", b.orient3d, random_tuples(rng, args.n, 4), args.repeat, "orient3d"))
    rows.append(measure("insphere_pos, random", b.insphere, positive(random_tuples(rng, args.n, 5)), args.repeat, "insphere"))
    rows.append(measure("orient3d_static, random", lambda t, r: b.orient3d_static(t, r, 1.0), random_tuples(rng, args.n, 4), args.repeat, "orient3d"))
    rows.append(measure("insphere_pos_static, random", lambda t, r: b.insphere_static(t, r, 1.0), positive(random_tuples(rng, args.n, 5)), args.repeat, "insphere"))
    rows.append(measure("insphere, random", b.insphere_general, random_tuples(rng, args.n, 5), args.repeat, "insphere"))
    rows.append(measure("orient3d, 100^3 grid", b.orient3d, grid_tuples(rng, args.n, 4), args.repeat, "orient3d"))
    rows.append(measure("insphere_pos, 100^3 grid", b.insphere, positive(grid_tuples(rng, args.n, 5)), args.repeat, "insphere"))
    rows.append(measure("insphere_pos_static, 100^3 grid", lambda t, r: b.insphere_static(t, r, 99.0), positive(grid_tuples(rng, args.n, 5)), args.repeat, "insphere"))
    print(f"{'case':32s} {'n':>9s} {'ours s':>9s} {'plain s':>9s} {'ratio':>7s} {'exact%':>8s} {'=plain%':>8s}")
    for r in rows:
        print(
            f"{r['case']:32s} {r['n']:9d} {r['t_ours_s']:9.4f} {r['t_plain_s']:9.4f} {r['ratio']:7.2f} "
            f"{100 * r['exact_stage_share']:7.3f}% {100 * r['agree_with_plain']:7.3f}%"
        )
    print("ratio = our staged predicate time / plain double determinant time, same tuples, same run")
    print("(calls are counted over all repeats plus one agreement pass; the share is per call)")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(rows, f, indent=2)


if __name__ == "__main__":
    main()
