"""Benchmark: what exact Steiner points cost, mesher against itself with rounded points.

Owns the number behind the performance target "exact Steiner points on slanted inputs: time
<= 1.2x of the same mesher with rounded points". On slanted inputs (faces and segments not
axis-aligned, so that most segment and facet points are implicit: A + t (B - A) and
O + u (P - O) + v (Q - O) are not exactly representable, src_cpp/core/point_store.hpp) each
case runs incremesh.mesh3d / mesh2d twice in the same process, with exact points (the default)
and with the benchmark-only switch ``_rounded_points=True`` (every Steiner point rounded to
its doubles and taken as exact: same mesher, same ordering, predicates on the rounded
coordinates; in 3D the facets' own 2D meshes keep exact points, as they need exactly coplanar
ones; not exactly conforming, certifies nothing). Prints, per case and mode, the best
CPU time of ``--repeat`` runs (the two modes alternate), vertex and cell counts, the Steiner
points whose doubles are not exact (implicit with exact points, rounded otherwise), the
predicate calls that reached the exact stage, complete / stop_reason, and the ratio
exact / rounded. An axis-aligned unit cube is the control (no implicit points: ratio ~1).
Where the rounded 3D mesher does not finish (or does extra work: it is not a faithful mesher
on slanted facets, see EngineOptions::rounded_points in src_cpp/refine/engine.hpp), the same
run also prints the exact mode's time on each rotated cube over the axis-aligned cube at the
same bound: nearly the same mesh, with its Steiner points implicit (rotcube), or nearly all
exact (rotcube_int: integer corners, dyadic midpoints).
With ``--check`` the rounded mesh of each case also runs the engine's self-check (untimed).

Cases (3D): ``cube`` (axis-aligned control), ``rotcube`` (the unit cube under a generic
rotation in doubles, each square face split into two triangles: the rounded corners are not
coplanar), ``rotcube_int`` (the cube of side 60 under the rational rotation of the quaternion
(1, 2, 3, 4): integer corners, planar square faces), ``sheared_box`` and ``octahedron``
(corpus/families), ``fandisk`` (corpus/real/cgal__fandisk.off, no volume bound); (2D):
``rotsquare`` (the unit square rotated by 0.3 rad) and ``ngon`` (a 32-gon). NAME:V sets the
volume (area) bound, relative to the unit cube (square) for the scaled cases.

Usage: python bench/bench_exact_points.py [--cases cube:1e-4,rotcube:1e-4,...] [--repeat 3]
                                          [--check] [--json OUT]
The machine's load average is printed before and after: CPU time is less sensitive to other
load than wall time, but not immune to it.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import time
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_CASES = (
    "cube:1e-5,rotcube:1e-5,rotcube_int:1e-5,sheared_box:1e-4,octahedron:1e-4,fandisk,"
    "rotsquare2d:1e-6,ngon2d:1e-6"
)
TIME_LIMIT = 600.0  # seconds per exact run; a rounded run gets 10x the exact one's CPU time
# (at least 10 s): a rounded run that does not end is reported (complete False), never waited for


def _rotation(ax: float, ay: float, az: float) -> np.ndarray:
    cx, sx, cy, sy, cz, sz = (
        math.cos(ax),
        math.sin(ax),
        math.cos(ay),
        math.sin(ay),
        math.cos(az),
        math.sin(az),
    )
    rx = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    ry = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    rz = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
    return rz @ ry @ rx


_CUBE = np.array([[x, y, z] for z in (0, 1) for y in (0, 1) for x in (0, 1)], dtype=np.float64)
_CUBE_FACES = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]]


def _quaternion_rotation(a: int, b: int, c: int, d: int) -> tuple[np.ndarray, int]:
    """Integer matrix M and n = a^2 + b^2 + c^2 + d^2 with M / n a rotation."""
    n = a * a + b * b + c * c + d * d
    m = np.array(
        [
            [a * a + b * b - c * c - d * d, 2 * (b * c - a * d), 2 * (b * d + a * c)],
            [2 * (b * c + a * d), a * a - b * b + c * c - d * d, 2 * (c * d - a * b)],
            [2 * (b * d - a * c), 2 * (c * d + a * b), a * a - b * b - c * c + d * d],
        ],
        dtype=np.int64,
    )
    return m, n


def load(case: str) -> tuple[int, dict[str, Any], dict[str, Any]]:
    """(dim, positional/keyword input for mesh3d / mesh2d, options) of one case."""
    name, _, bound = case.partition(":")
    size = float(bound) if bound else None
    if name == "cube":
        return 3, {"plc": _CUBE, "facets": _CUBE_FACES}, {"max_volume": size}
    if name == "rotcube":
        v = _CUBE @ _rotation(0.3, 0.7, 1.1).T
        tris = [t for f in _CUBE_FACES for t in ([f[0], f[1], f[2]], [f[0], f[2], f[3]])]
        return 3, {"plc": v, "facets": tris}, {"max_volume": size}
    if name == "rotcube_int":
        m, n = _quaternion_rotation(1, 2, 3, 4)
        v = (2 * _CUBE.astype(np.int64) - 1) @ m.T  # M = n R: side 2 n, centred, integer corners
        return (
            3,
            {"plc": v.astype(np.float64), "facets": _CUBE_FACES},
            {"max_volume": None if size is None else size * float(2 * n) ** 3},
        )
    if name in ("sheared_box", "octahedron"):
        import harness.io as hio

        return (
            3,
            {"plc": hio.read(ROOT / "corpus" / "families" / f"fam3d_{name}.poly")},
            {"max_volume": size},
        )
    if name == "fandisk":
        import harness.io as hio

        return (
            3,
            {"plc": hio.read(ROOT / "corpus" / "real" / "cgal__fandisk.off")},
            {"max_volume": size},
        )
    if name == "rotsquare2d":
        c, s = math.cos(0.3), math.sin(0.3)
        sq = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=np.float64)
        v = sq @ np.array([[c, -s], [s, c]]).T
        return (
            2,
            {"vertices": v, "segments": np.array([[0, 1], [1, 2], [2, 3], [3, 0]])},
            {"max_area": size},
        )
    if name == "ngon2d":
        k = 32
        ang = 2 * math.pi * np.arange(k) / k
        v = np.stack([np.cos(ang), np.sin(ang)], axis=1) * math.sqrt(
            1 / (0.5 * k * math.sin(2 * math.pi / k))
        )
        seg = np.stack([np.arange(k), (np.arange(k) + 1) % k], axis=1)
        return 2, {"vertices": v, "segments": seg}, {"max_area": size}  # area 1, as the square
    raise SystemExit(f"unknown case {case!r}")


def run_once(
    dim: int,
    inp: dict[str, Any],
    opts: dict[str, Any],
    rounded: bool,
    limit: float,
    check: bool = False,
) -> tuple[float, Any]:
    import incremesh

    kw = {k: v for k, v in opts.items() if v is not None}
    t0 = time.process_time()
    if dim == 3:
        res = incremesh.mesh3d(
            inp["plc"],
            inp.get("facets"),
            max_radius_edge=2.0,
            time_limit=limit,
            self_check=check,
            _rounded_points=rounded,
            **kw,
        )
    else:
        res = incremesh.mesh2d(
            inp["vertices"],
            inp["segments"],
            min_angle=30.0,
            time_limit=limit,
            self_check=check,
            _rounded_points=rounded,
            **kw,
        )
    return time.process_time() - t0, res


def row(case: str, dim: int, rounded: bool, cpu: float, res: Any) -> dict[str, Any]:
    st = res.stats
    cells = res.tetrahedra if dim == 3 else res.triangles
    return {
        "case": case,
        "mode": "rounded" if rounded else "exact",
        "cpu_s": cpu,
        "vertices": len(res.vertices),
        "cells": len(cells),
        "segment_points": int(st["segment_vertices"]),
        "face_points": int(st.get("face_vertices", 0)),
        "inexact_steiner": int(st["inexact_steiner"]),
        "predicate_exact": int(st["predicate_exact"]),
        "predicate_calls": int(st["predicate_calls"]),
        "complete": bool(res.complete),
        "stop_reason": res.stop_reason,
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cases", default=DEFAULT_CASES)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--check", action="store_true", help="self-check the rounded meshes (untimed)")
    ap.add_argument("--json", default=None)
    a = ap.parse_args()
    la = os.getloadavg()
    print(f"load average before: {la[0]:.2f} {la[1]:.2f} on {os.cpu_count()} cores")
    w0, c0 = time.perf_counter(), time.process_time()
    rows: list[dict[str, Any]] = []
    for case in a.cases.split(","):
        dim, inp, opts = load(case)
        best = {False: math.inf, True: math.inf}
        last: dict[bool, Any] = {}
        limit = {False: TIME_LIMIT, True: TIME_LIMIT}
        for r in range(a.repeat):
            for rounded in (False, True) if r % 2 == 0 else (True, False):  # alternate the order
                cpu, res = run_once(dim, inp, opts, rounded, limit[rounded])
                best[rounded] = min(best[rounded], cpu)
                last[rounded] = res
                if not rounded:
                    limit[True] = max(10.0, 10.0 * best[False])
                elif not res.complete:
                    break  # a rounded run that fails fails again (deterministic): once is enough
            if not last[True].complete:
                break
        for rounded in (False, True):
            rows.append(row(case, dim, rounded, best[rounded], last[rounded]))
            if rounded and a.check:
                _, chk = run_once(dim, inp, opts, True, limit[True], check=True)
                rows[-1]["self_check"] = chk.stats["self_check"]
            x = rows[-1]
            print(
                f"{case:>18} {x['mode']:>7}  cpu {x['cpu_s']:8.3f} s  {x['vertices']:>8,} v  "
                f"{x['cells']:>9,} cells  steiner seg {x['segment_points']:>7,} face "
                f"{x['face_points']:>7,}  inexact {x['inexact_steiner']:>7,}  exact-stage preds "
                f"{x['predicate_exact']:>9,}/{x['predicate_calls']:,}  {x['stop_reason']}"
                + (f"  self_check {x['self_check']}" if "self_check" in x else ""),
                flush=True,
            )
        e, o = rows[-2], rows[-1]
        print(
            f"{case:>18}  exact / rounded: time {e['cpu_s'] / o['cpu_s']:.3f}x  vertices "
            f"{e['vertices'] / o['vertices']:.3f}x  cells {e['cells'] / o['cells']:.3f}x  "
            f"predicate calls {e['predicate_calls'] / o['predicate_calls']:.3f}x"
            + (
                "" if o["complete"] else f"  (the rounded run did not complete: {o['stop_reason']})"
            ),
            flush=True,
        )
    by = {(x["case"], x["mode"]): x for x in rows}
    for case in a.cases.split(","):
        name, _, bound = case.partition(":")
        base = by.get((f"cube:{bound}" if bound else "cube", "exact"))
        if name.startswith("rotcube") and base and (case, "exact") in by:
            x = by[(case, "exact")]
            print(
                f"{case:>18}  exact / exact on the axis-aligned cube: time "
                f"{x['cpu_s'] / base['cpu_s']:.3f}x  vertices "
                f"{x['vertices'] / base['vertices']:.3f}x  cells {x['cells'] / base['cells']:.3f}x"
                "  (inexact Steiner points "
                f"{x['inexact_steiner']:,} / {base['inexact_steiner']:,})"
            )
    wall, cpu = time.perf_counter() - w0, time.process_time() - c0
    print(
        f"load average after: {os.getloadavg()[0]:.2f} {os.getloadavg()[1]:.2f}; this process "
        f"cpu {cpu:.1f} s over wall {wall:.1f} s ({cpu / wall:.2f})"
    )
    if a.json:
        Path(a.json).write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
