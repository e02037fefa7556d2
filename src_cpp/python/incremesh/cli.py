"""The ``incremesh`` console command: Triangle-compatible 2D meshing from the shell (issue 4).

Owns the command line: ``incremesh INPUT.poly [-pq30a0.01cQV] [-o OUT] [long options]``.
Reads Triangle's ``.poly`` / ``.node`` (through :mod:`harness.io`), meshes with
:func:`incremesh.mesh2d`, writes ``OUT.node``, ``OUT.ele``, ``OUT.poly`` (Triangle's formats,
1-based) and ``OUT.vtu`` (meshio, if installed). Triangle switches understood (in one group):
``p`` (PSLG: use the segments; without it only the vertices are triangulated, with the convex
hull kept), ``q[angle]`` (min angle, default 20.7), ``a[area]`` (max area; bare ``a`` uses the
regional limits only), ``c`` (keep the convex hull), ``Q`` (quiet), ``V`` (statistics and a
minimum-angle histogram). Bad input prints the named error and exits with status 1.
"""

from __future__ import annotations

import argparse
import re
import sys
import threading
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

__all__ = ["main", "parse_switches"]


@dataclass
class Switches:
    pslg: bool = False
    min_angle: float | None = None
    max_area: float | None = None
    regional_area: bool = False
    convex_hull: bool = False
    quiet: bool = False
    verbose: bool = False


_NUM = r"(\d+\.?\d*(?:[eE][-+]?\d+)?|\.\d+(?:[eE][-+]?\d+)?)"


def parse_switches(s: str) -> Switches:
    """Parse one group of Triangle switches (``"pq30a0.01"``; a leading ``-`` is optional)."""
    out = Switches()
    s = s.lstrip("-")
    i = 0
    while i < len(s):
        c = s[i]
        i += 1
        m = re.match(_NUM, s[i:])
        num = float(m.group(1)) if m and c in "qa" else None
        if num is not None and m is not None:
            i += len(m.group(1))
        if c == "p":
            out.pslg = True
        elif c == "q":
            out.min_angle = 20.7 if num is None else num
        elif c == "a":
            if num is None:
                out.regional_area = True
            else:
                out.max_area = num
        elif c == "c":
            out.convex_hull = True
        elif c == "Q":
            out.quiet = True
        elif c == "V":
            out.verbose = True
        elif c in "zeBPNEIYDjn":  # accepted and ignored (output/numbering details)
            continue
        else:
            raise ValueError(f"unknown or unsupported switch '{c}' in '-{s}'")
    return out


def _merge_exact_duplicates(v: np.ndarray, s: np.ndarray) -> tuple[np.ndarray, np.ndarray, int]:
    first: dict[tuple[float, float], int] = {}
    remap = np.zeros(len(v), dtype=np.int64)
    keep: list[int] = []
    for i, p in enumerate(map(tuple, v)):
        if p not in first:
            first[p] = len(keep)
            keep.append(i)
        remap[i] = first[p]
    segs, seen = [], set()
    for a, b in remap[s] if len(s) else []:
        e = (min(a, b), max(a, b))
        if a != b and e not in seen:
            seen.add(e)
            segs.append((a, b))
    return v[keep], np.array(segs, dtype=np.int64).reshape(-1, 2), len(v) - len(keep)


def _min_angles(v: np.ndarray, t: np.ndarray) -> np.ndarray:
    p = v[t]
    ang = []
    for i in range(3):
        a, b, c = p[:, i], p[:, (i + 1) % 3], p[:, (i + 2) % 3]
        u, w = b - a, c - a
        cosv = (u * w).sum(1) / (np.linalg.norm(u, axis=1) * np.linalg.norm(w, axis=1))
        ang.append(np.degrees(np.arccos(np.clip(cosv, -1, 1))))
    return np.min(np.stack(ang), axis=0)


def _write_triangle_files(out: Path, r, quiet: bool) -> list[Path]:
    paths = []
    n = out.with_suffix(".node")
    with open(n, "w") as f:
        f.write(f"{len(r.vertices)} 2 0 1\n")
        f.writelines(f"{i + 1} {float(x)!r} {float(y)!r} {int(r.vertex_kind[i] != 2)}\n" for i, (x, y) in enumerate(r.vertices))
    e = out.with_suffix(".ele")
    with open(e, "w") as f:
        f.write(f"{len(r.triangles)} 3 1\n")
        f.writelines(f"{i + 1} {a + 1} {b + 1} {c + 1} {float(r.triangle_attribute[i])!r}\n" for i, (a, b, c) in enumerate(r.triangles))
    p = out.with_suffix(".poly")
    with open(p, "w") as f:
        f.write("0 2 0 1\n")
        f.write(f"{len(r.subsegments)} 1\n")
        f.writelines(f"{i + 1} {a + 1} {b + 1} {r.subsegment_ids[i] + 1}\n" for i, (a, b) in enumerate(r.subsegments))
        f.write("0\n")
    paths += [n, e, p]
    try:
        import meshio

        vtu = out.with_suffix(".vtu")
        pts = np.column_stack([r.vertices, np.zeros(len(r.vertices))])
        meshio.write(str(vtu), meshio.Mesh(pts, [("triangle", r.triangles)],
                                           cell_data={"region": [r.triangle_region]}))
        paths.append(vtu)
    except ImportError:
        if not quiet:
            print("meshio not installed: no .vtu written", file=sys.stderr)
    return paths


def main(argv: list[str] | None = None) -> int:
    import incremesh

    ap = argparse.ArgumentParser(prog="incremesh", description=__doc__.split("\n\n")[0])
    ap.add_argument("input", help="a Triangle .poly or .node file")
    ap.add_argument("switches", nargs="?", default="", help="Triangle switches, e.g. -pq30a0.01")
    ap.add_argument("-o", "--output", help="output base name (default: INPUT.1)")
    ap.add_argument("--min-angle", type=float)
    ap.add_argument("--max-area", type=float)
    ap.add_argument("--max-steiner", type=int)
    ap.add_argument("--time-limit", type=float)
    ap.add_argument("--convex-hull", action="store_true")
    ap.add_argument("--quiet", action="store_true")
    ap.add_argument("--verbose", action="store_true")
    argv = list(sys.argv[1:] if argv is None else argv)
    # Triangle-style switch groups start with '-' and are not long options
    groups = [a for a in argv if re.fullmatch(r"-[pqacQVzeBPNEIYDjn0-9.eE+-]+", a) and not a.startswith("--")
              and a not in ("-o",)]
    rest = [a for a in argv if a not in groups]
    ns = ap.parse_args(rest)
    try:
        sw = Switches()
        for g in groups + ([ns.switches] if ns.switches else []):
            g_sw = parse_switches(g)
            for k, val in vars(g_sw).items():
                if val not in (None, False):
                    setattr(sw, k, val)
        if ns.min_angle is not None:
            sw.min_angle = ns.min_angle
        if ns.max_area is not None:
            sw.max_area = ns.max_area
        sw.convex_hull = sw.convex_hull or ns.convex_hull
        sw.quiet = sw.quiet or ns.quiet
        sw.verbose = sw.verbose or ns.verbose
        import harness.io as hio

        plc = hio.read(ns.input)
        if plc.dim != 2:
            raise ValueError(f"{ns.input}: a {plc.dim}D input; the incremesh command meshes 2D inputs")
        v = np.asarray(plc.vertices, dtype=np.float64)
        s = np.asarray(plc.segments, dtype=np.int64).reshape(-1, 2) if sw.pslg else np.zeros((0, 2), np.int64)
        v, s, ndup = _merge_exact_duplicates(v, s)
        if ndup and not sw.quiet:
            print(f"warning: {ndup} duplicate vertices merged", file=sys.stderr)
        holes = np.asarray(plc.holes).reshape(-1, 2) if (sw.pslg and plc.holes is not None) else None
        regions = None
        if sw.pslg and plc.regions:
            regions = [[float(r.point[0]), float(r.point[1]), float(r.attribute),
                        float(r.max_size) if (sw.regional_area and r.max_size) else -1.0] for r in plc.regions]
        result: dict = {}

        def work() -> None:
            try:
                result["r"] = incremesh.mesh2d(
                    v, s, holes=holes, regions=regions,
                    min_angle=sw.min_angle if sw.min_angle is not None else 20.7,
                    max_area=sw.max_area, max_steiner=ns.max_steiner, time_limit=ns.time_limit,
                    convex_hull=sw.convex_hull or not sw.pslg,
                )
            except Exception as exc:  # noqa: BLE001 - re-raised in the main thread
                result["e"] = exc

        t0 = time.perf_counter()
        th = threading.Thread(target=work)
        th.start()
        while th.is_alive():
            th.join(2.0)
            if th.is_alive() and not sw.quiet:
                print(f"  ... meshing, {time.perf_counter() - t0:.0f} s", file=sys.stderr)
        if "e" in result:
            raise result["e"]
        r = result["r"]
        out = Path(ns.output) if ns.output else Path(ns.input).with_suffix(".1")
        paths = _write_triangle_files(out, r, sw.quiet)
        if not sw.quiet:
            print(f"{len(r.vertices)} vertices, {len(r.triangles)} triangles, "
                  f"{'complete' if r.complete else 'INCOMPLETE: ' + r.stop_reason}, "
                  f"{time.perf_counter() - t0:.3f} s; wrote {', '.join(str(p) for p in paths)}")
        if sw.verbose:
            for k, val in r.stats.items():
                print(f"  {k}: {val}")
            ang = _min_angles(r.vertices, r.triangles)
            hist, edges = np.histogram(ang, bins=[0, 10, 20, 20.7, 25, 30, 35, 40, 45, 50, 55, 60.0001])
            print("  minimum angle histogram (degrees):")
            for k in range(len(hist)):
                print(f"    {edges[k]:6.1f} - {min(edges[k + 1], 60):5.1f}: {hist[k]}")
            print(f"  smallest angle {ang.min():.3f}, unrefined {len(r.unrefined)}")
        return 0 if r.complete else 2
    except (ValueError, OSError) as exc:
        print(f"incremesh: error: {exc}", file=sys.stderr)
        return 1
    except Exception as exc:  # noqa: BLE001 - a malformed file (ParseError) and the like
        print(f"incremesh: error: {type(exc).__name__}: {exc}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    raise SystemExit(main())
