"""Benchmark: what exact Steiner points cost, against the same mesher with rounded ones.

Owns the exactness-cost figure of the 3D mesher. Our segment points A + s (B - A) and facet
points O + u (P - O) + v (Q - O) lie exactly on their features; predicates on them take the
exact stage of the filters when their rounded doubles are not their exact value (slanted
features). The benchmark-only switch ``incremesh.mesh3d(..., _rounded_steiner=True)`` rounds
every such point to doubles and takes the doubles as exact, as a mesher without exact Steiner
points would (the output then promises nothing). Both modes run on the same input in the same
run, each in its own child process, ``--repeat`` times (the minimum is reported); the table
gives time (wall and CPU of the meshing call), vertices, tetrahedra, the predicate calls that
needed the exact stage, and the ratios exact / rounded.

Cases (slanted inputs, radius-edge 2.0): ``octahedron:V`` (the octahedron |x|+|y|+|z| <= 1,
every facet slanted, max volume V), ``sheared:V`` (a sheared box), ``flange`` (a part with
circular holes, from corpus/families), ``fandisk`` (corpus/real).

Usage: python bench/bench_exact_steiner.py [--cases octahedron:1e-4,sheared:1e-4,flange,fandisk]
                                           [--repeat 3] [--json OUT]
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
FILES = {
    "flange": ROOT / "corpus" / "families" / "fam3d_flange_12.poly",
    "fandisk": ROOT / "corpus" / "real" / "cgal__fandisk.off",
}


def _load(case: str) -> tuple[Any, float | None]:
    name, _, vol = case.partition(":")
    v = float(vol) if vol else None
    if name == "octahedron":
        from harness.generators.families3d import octahedron

        return octahedron(), v
    if name == "sheared":
        from harness.generators.families3d import sheared_box

        return sheared_box(), v
    import harness.io as hio

    return hio.read(FILES[name]), v


def child(mode: str, case: str) -> dict[str, Any]:
    import incremesh

    plc, vol = _load(case)
    kw: dict[str, Any] = {"max_radius_edge": 2.0, "_rounded_steiner": mode == "rounded"}
    if vol is not None:
        kw["max_volume"] = vol
    t0, c0 = time.perf_counter(), time.process_time()
    res = incremesh.mesh3d(plc, **kw)
    dt, dc = time.perf_counter() - t0, time.process_time() - c0
    st = res.stats
    return {"mode": mode, "case": case, "time_s": dt, "cpu_s": dc,
            "vertices": len(res.vertices), "tets": len(res.tetrahedra),
            "complete": bool(res.complete), "stop_reason": res.stop_reason,
            "segment_vertices": st["segment_vertices"], "face_vertices": st["face_vertices"],
            "predicate_calls": int(st["predicate_calls"]),
            "predicate_exact": int(st["predicate_exact"])}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cases", default="octahedron:1e-4,sheared:1e-4,flange,fandisk")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--json", default=None)
    ap.add_argument("--child", nargs=2, metavar=("MODE", "CASE"), help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.child:
        print(json.dumps(child(*a.child)))
        return
    best: dict[tuple[str, str], dict[str, Any]] = {}
    for case in a.cases.split(","):
        for _ in range(a.repeat):
            for mode in ("exact", "rounded"):
                p = subprocess.run([sys.executable, __file__, "--child", mode, case],
                                   capture_output=True, text=True, cwd=ROOT, check=False)
                if p.returncode != 0:
                    err = (p.stderr.strip().splitlines() or ["?"])[-1]
                    best.setdefault((case, mode), {"mode": mode, "case": case, "error": err})
                    continue
                r = json.loads(p.stdout.strip().splitlines()[-1])
                old = best.get((case, mode))
                if old is None or "error" in old or r["cpu_s"] < old["cpu_s"]:
                    best[(case, mode)] = r
        for mode in ("exact", "rounded"):
            r = best[(case, mode)]
            if "error" in r:
                print(f"{case:>16} {mode:>8} error: {r['error']}", flush=True)
                continue
            print(f"{case:>16} {mode:>8} {r['time_s']:8.3f} s  cpu {r['cpu_s']:8.3f} s  "
                  f"{r['vertices']:>9,} v  {r['tets']:>10,} t  segment/facet points "
                  f"{r['segment_vertices']:,}/{r['face_vertices']:,}  exact-stage predicates "
                  f"{r['predicate_exact']:,} of {r['predicate_calls']:,}"
                  + ("" if r["complete"] else f"  INCOMPLETE ({r['stop_reason']})"), flush=True)
    print(f"\nratios exact / rounded (min of {a.repeat}, same run):")
    for case in a.cases.split(","):
        e, r = best.get((case, "exact")), best.get((case, "rounded"))
        if e and r and "error" not in e and "error" not in r:
            print(f"{case:>16}  time {e['time_s'] / r['time_s']:.2f}x  "
                  f"cpu {e['cpu_s'] / r['cpu_s']:.2f}x  vertices {e['vertices'] / r['vertices']:.2f}x")
    if a.json:
        Path(a.json).write_text(json.dumps(list(best.values()), indent=1))


if __name__ == "__main__":
    main()
