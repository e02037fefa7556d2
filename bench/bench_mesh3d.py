"""Benchmark: incremesh.mesh3d against TetGen (and CGAL Mesh_3's throughput) in the same run.

Owns the 3D mesher's performance numbers. Cases: the unit cube at radius-edge 2.0 with maximum
volumes 1e-4, 1e-5 and 1e-6, and parts from the repository's corpus at radius-edge 2.0 (no
volume bound). Each (engine, case) runs in its own child process, so that its peak memory
(``ru_maxrss``) is its own; the parent prints one table with, per case, time (wall and CPU of
the meshing call only), vertices, tetrahedra, worst radius-edge ratio, smallest dihedral angle
and the memory the call needed (peak RSS minus RSS before the call), and the ratios ours /
TetGen; for incremesh also the sha256 of every output array (the same digest before and after
a change means the same mesh, bit for bit). TetGen runs through ``meshpy.tet`` with the same switches (``-pq2.0a<V>``, numbers in
fixed notation). CGAL Mesh_3 (polyhedral domain without feature protection: it approximates
the boundary, so only its throughput is comparable) runs on the cube with cell_radius_edge_ratio
2 and a cell size giving a comparable number of tetrahedra; reported as tets per second.

Usage: python bench/bench_mesh3d.py [--cases cube:1e-4,cube:1e-5,cube:1e-6,flange,fandisk]
                                    [--engines incremesh,incremesh2,incremesh-merge,
                                               incremesh2-merge,tetgen,cgal]
                                    [--repeat N] [--json OUT]
(``--repeat N``: N rounds over the engines, each run a fresh process; each engine's run with the
least CPU time is reported, and ours must give the same digest in every run.
``incremesh2``: ours with ``threads=2``; ``incremesh2-merge``: both; ``incremesh-merge``: ours on
a surface case (fandisk, u_arch) after merging its exactly coplanar edge-adjacent triangles into
polygonal facets (``incremesh.plc.merge_coplanar``), the merge timed with the meshing call. Ours gets
a triangulated surface in the library's array form (vertices, (f, 3) triangles), made before the
clock starts, as TetGen's ``MeshInfo`` is. TetGen merges
coplanar facets itself unless given ``-M`` (within its tolerance ``-T``, 1e-8), inside the time
measured here, so on a triangulated surface this row is the like-for-like one; ``incremesh``
keeps every input triangle's edges, which a conforming mesh must then resolve. The ratios are
given for each of ours.)
Run on a quiet machine; the CPU column is less sensitive to other load.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import resource
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
CORPUS_CASES = {
    "flange": ROOT / "corpus" / "families" / "fam3d_flange_12.poly",
    "plate_hole": ROOT / "corpus" / "families" / "fam3d_plate_hole_16.poly",
    "fandisk": ROOT / "corpus" / "real" / "cgal__fandisk.off",
    "u_arch": ROOT / "corpus" / "real" / "cgal__u_arch.off",
}


# Our engines: incremesh.mesh3d with one thread, and with two (the input checks on the second
# thread; the same mesh, so the same digest); and with one or two threads on the surface whose
# exactly coplanar triangles are merged first (engine: (threads, merge)).
OURS = {"incremesh": (1, False), "incremesh2": (2, False), "incremesh-merge": (1, True),
        "incremesh2-merge": (2, True)}


def _rss_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def _load(case: str) -> tuple[Any, float | None]:
    if case.startswith("cube"):
        from harness.generators.families3d import unit_cube

        vol = float(case.split(":")[1]) if ":" in case else None
        return unit_cube(), vol
    import harness.io as hio

    return hio.read(CORPUS_CASES[case]), None


def _native(plc: Any) -> tuple[tuple[Any, ...], dict[str, Any]]:
    """Ours' input in the library's array form, made before the clock starts (as TetGen's
    ``MeshInfo`` is below): a triangulated surface with no segments, holes or regions (the
    corpus surfaces) as ``(vertices, (f, 3) triangles)`` with its facet markers; any other
    input as the PLC object itself (its conversion is then timed; the cube's six facets)."""
    def count(x: Any) -> int:
        return 0 if x is None else len(x)

    facets = list(plc.facets)
    surface = bool(facets) and all(len(f.polygons) == 1 and len(f.polygons[0]) == 3 and not count(f.holes)
                                   for f in facets)
    if not surface or count(plc.segments) or count(plc.holes) or count(plc.regions):
        return (plc,), {}
    V = np.ascontiguousarray(np.asarray(plc.vertices, dtype=np.float64).reshape(-1, 3))
    F = np.ascontiguousarray(np.array([f.polygons[0] for f in facets], dtype=np.int64))
    return (V, F), {"facet_markers": [int(f.marker) for f in facets]}


def _quality(V: np.ndarray, C: np.ndarray) -> tuple[float, float]:
    """Worst radius-edge ratio and smallest dihedral angle (degrees), from the output (floats)."""
    if len(C) == 0:
        return float("nan"), float("nan")
    a, b, c, d = (V[C[:, k]] for k in range(4))
    B, Cc, D = b - a, c - a, d - a
    det = np.einsum("ij,ij->i", B, np.cross(Cc, D))
    num = (
        np.einsum("ij,ij->i", B, B)[:, None] * np.cross(Cc, D)
        + np.einsum("ij,ij->i", Cc, Cc)[:, None] * np.cross(D, B)
        + np.einsum("ij,ij->i", D, D)[:, None] * np.cross(B, Cc)
    )
    R = np.linalg.norm(num, axis=1) / (2.0 * np.abs(det))
    edges = [b - a, c - a, d - a, c - b, d - b, d - c]
    lmin = np.min([np.linalg.norm(e, axis=1) for e in edges], axis=0)
    faces = [np.cross(c - b, d - b), np.cross(d - a, c - a), np.cross(b - a, d - a), np.cross(c - a, b - a)]
    n = [f / np.linalg.norm(f, axis=1)[:, None] for f in faces]
    ang = []
    for i in range(4):
        for j in range(i + 1, 4):
            cosv = -np.einsum("ij,ij->i", n[i], n[j])
            ang.append(np.degrees(np.arccos(np.clip(cosv, -1.0, 1.0))))
    return float(np.max(R / lmin)), float(np.min(ang))


def _mesh_sha256(res: Any) -> str:
    """sha256 over every array of an incremesh result (by field name: name, dtype, shape, bytes).

    Two runs give the same digest iff they produced the same mesh bit for bit; a change that
    is meant to keep the mesh (a speed-up) is checked by comparing it before and after."""
    h = hashlib.sha256()
    for name in sorted(n for n in dir(res) if not n.startswith("_")):
        v = getattr(res, name)
        if callable(v) or isinstance(v, (str, bytes, bool, int, float, dict)) or v is None:
            continue
        arr = np.asarray(v)
        if arr.dtype == object or arr.ndim == 0:
            continue
        arr = np.ascontiguousarray(arr)
        h.update(f"{name}:{arr.dtype.str}:{arr.shape}".encode())
        h.update(arr.tobytes())
    return h.hexdigest()


def child(engine: str, case: str) -> dict[str, Any]:
    threads, merge = OURS.get(engine, (1, False))
    plc, vol = _load(case)
    base = _rss_mb()
    if engine in OURS:
        import incremesh
        import incremesh.plc

        kw: dict[str, Any] = {"max_radius_edge": 2.0, "threads": threads}
        if vol is not None:
            kw["max_volume"] = vol
        args, akw = _native(plc)
        t0, c0 = time.perf_counter(), time.process_time()
        if merge:  # timed: TetGen's own merge is in its time
            args, akw = (incremesh.plc.merge_coplanar(*args, **akw),), {}
        res = incremesh.mesh3d(*args, **akw, **kw)
        dt, dc = time.perf_counter() - t0, time.process_time() - c0
        V, C = np.asarray(res.vertices), np.asarray(res.tetrahedra)
        extra = {
            "complete": bool(res.complete), "stop_reason": res.stop_reason, "mesh_sha256": _mesh_sha256(res),
            "facets": len(args[0].facets) if merge else len(plc.facets),
        }
    elif engine == "tetgen":
        from meshpy import tet

        from harness.compare.base import fixed

        sw = "pQq2.0" + (f"a{fixed(vol)}" if vol is not None else "")
        mi = tet.MeshInfo()
        mi.set_points([tuple(map(float, p)) for p in plc.vertices])
        facets = [[[int(x) for x in poly] for poly in f.polygons] for f in plc.facets]
        holestarts = [[tuple(map(float, h)) for h in np.asarray(f.holes).reshape(-1, 3)] for f in plc.facets]
        mi.set_facets_ex(facets, facet_holestarts=holestarts)
        if plc.holes is not None and len(plc.holes):
            mi.set_holes([tuple(map(float, h)) for h in plc.holes])
        t0, c0 = time.perf_counter(), time.process_time()
        out = tet.tetrahedralize(mi, tet.Options(sw))
        dt, dc = time.perf_counter() - t0, time.process_time() - c0
        V = np.asarray(out.points, dtype=np.float64).reshape(-1, 3)
        C = np.asarray(out.elements, dtype=np.int64).reshape(-1, 4)
        extra = {"switches": sw}
    elif engine == "cgal":
        from harness.compare.base import Bounds
        from harness.compare.engines3d import CgalMesh3Engine

        t0, c0 = time.perf_counter(), time.process_time()
        m = CgalMesh3Engine().mesh(plc, Bounds(radius_edge=2.0, max_size=vol), 3600.0)
        dt, dc = float(m.info["time_s"]), time.process_time() - c0
        V, C = np.asarray(m.vertices), np.asarray(m.cells)
        extra = {"switches": m.info["switches"]}
    else:
        raise SystemExit(f"unknown engine {engine}")
    peak = _rss_mb()
    worst, mindih = _quality(V, C)
    return {
        "engine": engine, "case": case, "time_s": dt, "cpu_s": dc, "vertices": len(V),
        "tets": len(C), "worst_radius_edge": worst, "min_dihedral_deg": mindih,
        "mem_mb": peak - base, **extra,
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cases", default="cube:1e-4,cube:1e-5,cube:1e-6,flange,fandisk")
    ap.add_argument("--engines", default="incremesh,tetgen,cgal")
    ap.add_argument("--json", default=None)
    ap.add_argument("--repeat", type=int, default=1,
                    help="runs per engine and case (rounds over the engines); the least CPU "
                         "time is kept")
    ap.add_argument("--child", nargs=2, metavar=("ENGINE", "CASE"), help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.child:
        print(json.dumps(child(*a.child)))
        return
    if a.repeat < 1:
        ap.error("--repeat must be >= 1")
    rows: list[dict[str, Any]] = []
    for case in a.cases.split(","):
        engines = [e for e in a.engines.split(",") if not (e == "cgal" and not case.startswith("cube"))]
        runs: dict[str, list[dict[str, Any]]] = {e: [] for e in engines}
        # Rounds over the engines (a fresh process each run), so that load that comes and goes
        # falls on all of them; each engine's run with the least CPU time is kept.
        for _ in range(a.repeat):
            for eng in engines:
                p = subprocess.run(
                    [sys.executable, __file__, "--child", eng, case], capture_output=True, text=True,
                    cwd=ROOT, check=False,  # a failed child is reported below, not raised
                )
                if p.returncode != 0:
                    err = (p.stderr.strip().splitlines() or ["?"])[-1]
                    runs[eng].append({"engine": eng, "case": case, "error": err})
                else:
                    runs[eng].append(json.loads(p.stdout.strip().splitlines()[-1]))
        for eng in engines:
            ok = [r for r in runs[eng] if "error" not in r]
            if ok:
                r = dict(min(ok, key=lambda r: r["cpu_s"]))
                r["cpu_runs_s"] = [x["cpu_s"] for x in ok]
                digests = {x["mesh_sha256"] for x in ok if "mesh_sha256" in x}
                if len(digests) > 1:  # the same input and options must give the same mesh
                    r["error"] = f"the mesh differs between runs ({len(digests)} digests)"
            else:
                r = runs[eng][0]
            rows.append(r)
            print(
                f"{case:>12} {eng:>10} "
                + (
                    f"{r['time_s']:8.2f} s  cpu {r['cpu_s']:8.2f} s  {r['vertices']:>9,} v  {r['tets']:>10,} t  "
                    f"worst r/e {r['worst_radius_edge']:.2f}  min dihedral {r['min_dihedral_deg']:.1f}  "
                    f"mem {r['mem_mb']:.0f} MB {r.get('stop_reason', '')}"
                    if "error" not in r
                    else "error: " + r["error"]
                ),
                flush=True,
            )
            if "mesh_sha256" in r:
                print(f"{'':>12} {'':>10} sha256 of the output arrays {r['mesh_sha256']}", flush=True)
    print("\nratios (same run): ours / TetGen, and throughput against CGAL Mesh_3:")
    by = {(r["case"], r["engine"]): r for r in rows if "error" not in r}
    for case in a.cases.split(","):
        for eng, (threads, merge) in OURS.items():
            o, t = by.get((case, eng)), by.get((case, "tetgen"))
            label = f"{case:>12}  {threads} thread{'s' if threads > 1 else ' '}" + (", merged" if merge else "")
            if o and t:
                print(
                    f"{label}  time {o['time_s'] / t['time_s']:.2f}x  cpu {o['cpu_s'] / t['cpu_s']:.2f}x  "
                    f"vertices {o['vertices'] / t['vertices']:.2f}x  tets {o['tets'] / t['tets']:.2f}x  "
                    f"memory {o['mem_mb'] / max(t['mem_mb'], 1e-9):.2f}x"
                )
            g = by.get((case, "cgal"))
            if o and g:
                for clock in ("time_s", "cpu_s"):  # wall, and CPU (less sensitive to other load)
                    ours, theirs = o["tets"] / o[clock], g["tets"] / g[clock]
                    print(
                        f"{label}  throughput ({'wall' if clock == 'time_s' else 'cpu'}) ours "
                        f"{ours:,.0f} tets/s, CGAL Mesh_3 {theirs:,.0f} tets/s: {ours / theirs:.2f}x"
                    )
    if a.json:
        Path(a.json).write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
